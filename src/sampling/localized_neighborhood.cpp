// SPDX-License-Identifier: GPL-3.0-or-later
#include "hpdsmt/sampling/localized_neighborhood.h"

#include <algorithm>
#include <queue>

namespace hpdsmt {

double point_segment_distance(const Vec3& p, const Vec3& a, const Vec3& b) {
  const Vec3 ab = b - a;
  const double len2 = squared_norm(ab);
  double t = len2 > 0.0 ? dot(p - a, ab) / len2 : 0.0;
  t = std::clamp(t, 0.0, 1.0);
  return distance(p, a + ab * t);
}

NeighborhoodQuery::NeighborhoodQuery(const TriangleMesh& mesh)
    : mesh_(mesh), stamp_(mesh.n_faces(), 0), best_(mesh.n_faces(), 0.0) {}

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
  faces_.clear();
  stack_.clear();
  stamp_[start_face] = generation_;
  faces_.push_back(start_face);
  stack_.push_back(start_face);
  while (!stack_.empty()) {
    const std::uint32_t f = stack_.back();
    stack_.pop_back();
    const Halfedge h0 = mesh_.halfedge(Face(f));
    Halfedge h = h0;
    do {
      const Halfedge o = TriangleMesh::opposite(h);
      const Face g = mesh_.face(o);
      if (g.is_valid() && stamp_[g.idx] != generation_) {
        const Vec3& a = mesh_.position(mesh_.from_vertex(h));
        const Vec3& b = mesh_.position(mesh_.to_vertex(h));
        if (point_segment_distance(center, a, b) < radius) {
          stamp_[g.idx] = generation_;
          faces_.push_back(g.idx);
          stack_.push_back(g.idx);
        }
      }
      h = mesh_.next(h);
    } while (h != h0);
  }
  return faces_;
}

const std::vector<std::pair<std::uint32_t, double>>& NeighborhoodQuery::entry_radii(const Vec3& center,
                                                                                    std::uint32_t start_face,
                                                                                    double limit) {
  next_generation();
  entries_.clear();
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
    entries_.emplace_back(f, d);
    best_[f] = -1.0;  // finished
    const Halfedge h0 = mesh_.halfedge(Face(f));
    Halfedge h = h0;
    do {
      const Face g = mesh_.face(TriangleMesh::opposite(h));
      if (g.is_valid()) {
        const bool seen = stamp_[g.idx] == generation_;
        if (!seen || best_[g.idx] >= 0.0) {
          const Vec3& a = mesh_.position(mesh_.from_vertex(h));
          const Vec3& b = mesh_.position(mesh_.to_vertex(h));
          const double enter = std::max(d, point_segment_distance(center, a, b));
          if (enter < limit && (!seen || enter < best_[g.idx])) {
            stamp_[g.idx] = generation_;
            best_[g.idx] = enter;
            push(enter, g.idx);
          }
        }
      }
      h = mesh_.next(h);
    } while (h != h0);
  }
  // Faces are finished in (entry radius, face index) order: already sorted.
  return entries_;
}

}  // namespace hpdsmt
