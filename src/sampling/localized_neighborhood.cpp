// SPDX-License-Identifier: GPL-3.0-or-later
#include "hpdsmt/sampling/localized_neighborhood.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <queue>

namespace hpdsmt {

namespace {

// Squared distance from p to the segment's nearest point as point_segment_distance computes
// it: point_segment_distance(p, a, b) == std::sqrt(segment_distance2(p, a, b)) exactly.
[[gnu::always_inline]] inline double segment_distance2(const Vec3& p, const Vec3& a, const Vec3& b) {
  const Vec3 ab = b - a;
  const double len2 = squared_norm(ab);
  double t = len2 > 0.0 ? dot(p - a, ab) / len2 : 0.0;
  t = std::clamp(t, 0.0, 1.0);
  return squared_distance(p, a + ab * t);
}

[[gnu::always_inline]] inline double segment_distance(const Vec3& p, const Vec3& a, const Vec3& b) {
  return std::sqrt(segment_distance2(p, a, b));
}

// Margins around r^2 outside which sqrt(d2) < r is decided without the square root (the
// rounding of d2 vs r^2 is some 1e-16 relative); inside them the exact test decides.
constexpr double below = 1.0 - 1e-9;
constexpr double above = 1.0 + 1e-9;

}  // namespace

double point_segment_distance(const Vec3& p, const Vec3& a, const Vec3& b) { return segment_distance(p, a, b); }

FaceAdjacency::FaceAdjacency(const TriangleMesh& mesh)
    : neighbor(3 * static_cast<std::size_t>(mesh.n_faces())), corner(3 * static_cast<std::size_t>(mesh.n_faces())) {
  for (std::uint32_t f = 0; f < mesh.n_faces(); ++f) {
    Halfedge h = mesh.halfedge(Face(f));
    for (std::uint32_t k = 0; k < 3; ++k) {
      const Face g = mesh.face(TriangleMesh::opposite(h));
      neighbor[3 * f + k] = g.is_valid() ? g.idx : Face::invalid_index;
      corner[3 * f + k] = mesh.from_vertex(h).idx;
      h = mesh.next(h);
    }
  }
}

NeighborhoodQuery::NeighborhoodQuery(const TriangleMesh& mesh)
    : NeighborhoodQuery(mesh, std::make_shared<const FaceAdjacency>(mesh)) {}

NeighborhoodQuery::NeighborhoodQuery(const TriangleMesh& mesh, std::shared_ptr<const FaceAdjacency> adjacency)
    : mesh_(mesh), adjacency_(std::move(adjacency)), stamp_(mesh.n_faces(), 0), best_(mesh.n_faces(), 0.0) {}

bool NeighborhoodQuery::next_generation() {
  if (++generation_ == 0) {
    std::fill(stamp_.begin(), stamp_.end(), 0);
    generation_ = 1;
  }
  return true;
}

const std::vector<std::uint32_t>& NeighborhoodQuery::faces_within(const Vec3& center, std::uint32_t start_face,
                                                                  double radius) {
  next_generation();
  const std::uint32_t* neighbor = adjacency_->neighbor.data();
  const std::uint32_t* corner = adjacency_->corner.data();
  const Vec3* points = mesh_.positions().data();
  const double r2_in = radius * radius * below;
  const double r2_out = radius * radius * above;
  faces_.clear();
  stack_.clear();
  stamp_[start_face] = generation_;
  faces_.push_back(start_face);
  stack_.push_back(start_face);
  while (!stack_.empty()) {
    const std::uint32_t f = stack_.back();
    stack_.pop_back();
    for (std::uint32_t k = 0; k < 3; ++k) {
      const std::uint32_t g = neighbor[3 * f + k];
      if (g != Face::invalid_index && stamp_[g] != generation_) {
        const Vec3& a = points[corner[3 * f + k]];
        const Vec3& b = points[corner[3 * f + (k == 2 ? 0 : k + 1)]];
        const double d2 = segment_distance2(center, a, b);
        if (d2 < r2_in || (d2 <= r2_out && std::sqrt(d2) < radius)) {
          stamp_[g] = generation_;
          faces_.push_back(g);
          stack_.push_back(g);
        }
      }
    }
  }
  return faces_;
}

template <bool kToTarget>
double NeighborhoodQuery::bottleneck_flood(const Vec3& center, std::uint32_t start_face, std::uint32_t target_face,
                                           double limit) {
  next_generation();
  const std::uint32_t* neighbor = adjacency_->neighbor.data();
  const std::uint32_t* corner = adjacency_->corner.data();
  const Vec3* points = mesh_.positions().data();
  const double limit2_out = limit * limit * above;
  if (!kToTarget) entries_.clear();
  std::vector<HeapItem>& heap = heap_;
  heap.clear();
  const auto push = [&heap](double d, std::uint32_t f) {
    heap.emplace_back(d, f);
    std::push_heap(heap.begin(), heap.end(), std::greater<>());
  };
  // stamp_ == generation_: tentative value in best_; finished faces are marked in entries_.
  stamp_[start_face] = generation_;
  best_[start_face] = 0.0;
  push(0.0, start_face);
  while (!heap.empty()) {
    std::pop_heap(heap.begin(), heap.end(), std::greater<>());
    const auto [d, f] = heap.back();
    heap.pop_back();
    if (d > best_[f]) continue;
    if (best_[f] < 0.0) continue;  // already finished
    if (kToTarget) {
      if (f == target_face) return d;
    } else {
      entries_.emplace_back(f, d);
    }
    best_[f] = -1.0;  // finished
    for (std::uint32_t k = 0; k < 3; ++k) {
      const std::uint32_t g = neighbor[3 * f + k];
      if (g != Face::invalid_index) {
        const bool seen = stamp_[g] == generation_;
        if (!seen || best_[g] >= 0.0) {
          const Vec3& a = points[corner[3 * f + k]];
          const Vec3& b = points[corner[3 * f + (k == 2 ? 0 : k + 1)]];
          const double d2 = segment_distance2(center, a, b);
          if (d2 > limit2_out) continue;  // sqrt(d2) >= limit: not entered below the limit
          const double enter = std::max(d, std::sqrt(d2));
          if (enter < limit && (!seen || enter < best_[g])) {
            stamp_[g] = generation_;
            best_[g] = enter;
            push(enter, g);
          }
        }
      }
    }
  }
  return std::numeric_limits<double>::infinity();
}

const std::vector<std::pair<std::uint32_t, double>>& NeighborhoodQuery::entry_radii(const Vec3& center,
                                                                                    std::uint32_t start_face,
                                                                                    double limit) {
  bottleneck_flood<false>(center, start_face, Face::invalid_index, limit);
  // Faces are finished in (entry radius, face index) order: already sorted.
  return entries_;
}

double NeighborhoodQuery::entry_radius(const Vec3& center, std::uint32_t start_face, std::uint32_t target_face,
                                       double limit) {
  return bottleneck_flood<true>(center, start_face, target_face, limit);
}

}  // namespace hpdsmt
