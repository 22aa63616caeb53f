// SPDX-License-Identifier: GPL-3.0-or-later
#include "hpdsmt/sampling/localized_neighborhood.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <queue>

namespace hpdsmt {

namespace {

using neighborhood_detail::above;
using neighborhood_detail::below;
using neighborhood_detail::segment_distance2;

[[gnu::always_inline]] inline double segment_distance(const Vec3& p, const Vec3& a, const Vec3& b) {
  return std::sqrt(segment_distance2(p, a, b));
}

}  // namespace

double point_segment_distance(const Vec3& p, const Vec3& a, const Vec3& b) { return segment_distance(p, a, b); }

FaceAdjacency::FaceAdjacency(const TriangleMesh& mesh) : FaceAdjacency(mesh, [&mesh] {
  std::vector<std::uint32_t> identity(mesh.n_faces());
  std::iota(identity.begin(), identity.end(), 0U);
  return identity;
}()) {}

FaceAdjacency::FaceAdjacency(const TriangleMesh& mesh, const std::vector<std::uint32_t>& order)
    : faces(mesh.n_faces()) {
  std::vector<std::uint32_t> rank(mesh.n_faces());
  for (std::uint32_t i = 0; i < order.size(); ++i) rank[order[i]] = i;
  for (std::uint32_t i = 0; i < order.size(); ++i) {
    Halfedge h = mesh.halfedge(Face(order[i]));
    for (std::uint32_t k = 0; k < 3; ++k) {
      const Face g = mesh.face(TriangleMesh::opposite(h));
      faces[i].neighbor[k] = g.is_valid() ? rank[g.idx] : Face::invalid_index;
      faces[i].corner[k] = mesh.position(mesh.from_vertex(h));
      h = mesh.next(h);
    }
  }
}

std::vector<std::uint32_t> spatial_face_order(const TriangleMesh& mesh) {
  const std::uint32_t nf = mesh.n_faces();
  std::vector<Vec3> centroid(nf);
  Vec3 lo{std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity(),
          std::numeric_limits<double>::infinity()};
  Vec3 hi = -lo;
  for (std::uint32_t f = 0; f < nf; ++f) {
    const auto v = mesh.vertices(Face(f));
    centroid[f] = (mesh.position(v[0]) + mesh.position(v[1]) + mesh.position(v[2])) * (1.0 / 3.0);
    for (std::size_t a = 0; a < 3; ++a) {
      lo[a] = std::min(lo[a], centroid[f][a]);
      hi[a] = std::max(hi[a], centroid[f][a]);
    }
  }
  // 21 bits per axis, interleaved.
  const auto spread = [](std::uint64_t x) {
    x &= 0x1fffffULL;
    x = (x | x << 32) & 0x1f00000000ffffULL;
    x = (x | x << 16) & 0x1f0000ff0000ffULL;
    x = (x | x << 8) & 0x100f00f00f00f00fULL;
    x = (x | x << 4) & 0x10c30c30c30c30c3ULL;
    x = (x | x << 2) & 0x1249249249249249ULL;
    return x;
  };
  std::vector<std::pair<std::uint64_t, std::uint32_t>> keys(nf);
  for (std::uint32_t f = 0; f < nf; ++f) {
    std::uint64_t key = 0;
    for (std::size_t a = 0; a < 3; ++a) {
      const double extent = hi[a] - lo[a];
      const double t = extent > 0.0 ? (centroid[f][a] - lo[a]) / extent : 0.0;
      key |= spread(static_cast<std::uint64_t>(std::clamp(t, 0.0, 1.0) * 2097151.0)) << a;
    }
    keys[f] = {key, f};
  }
  std::sort(keys.begin(), keys.end());
  std::vector<std::uint32_t> order(nf);
  for (std::uint32_t i = 0; i < nf; ++i) order[i] = keys[i].second;
  return order;
}

NeighborhoodQuery::NeighborhoodQuery(const TriangleMesh& mesh)
    : NeighborhoodQuery(mesh, std::make_shared<const FaceAdjacency>(mesh)) {}

NeighborhoodQuery::NeighborhoodQuery(const TriangleMesh& mesh, std::shared_ptr<const FaceAdjacency> adjacency)
    : mesh_(mesh), adjacency_(std::move(adjacency)), marks_(adjacency_->faces.size()) {}

bool NeighborhoodQuery::next_generation() {
  if (++generation_ == 0) {
    for (Mark& m : marks_) m.stamp = m.queued = 0;
    generation_ = 1;
  }
  return true;
}

const std::vector<std::uint32_t>& NeighborhoodQuery::faces_within(const Vec3& center, std::uint32_t start_face,
                                                                  double radius) {
  faces_.clear();
  first_within(center, start_face, radius, [this](std::uint32_t g) {
    faces_.push_back(g);
    return false;
  });
  return faces_;
}

// entry_radius(): a Dijkstra-like flood in (entry radius, face) order, which stops at the
// target.
double NeighborhoodQuery::bottleneck_flood(const Vec3& center, std::uint32_t start_face, std::uint32_t target_face,
                                           double limit) {
  next_generation();
  const FaceAdjacency::Record* faces = adjacency_->faces.data();
  Mark* marks = marks_.data();
  const std::uint32_t generation = generation_;
  const double limit2_out = limit * limit * above;
  std::vector<HeapItem>& heap = heap_;
  heap.clear();
  const auto push = [&heap](double d, std::uint32_t f) {
    heap.emplace_back(d, f);
    std::push_heap(heap.begin(), heap.end(), std::greater<>());
  };
  // stamp == generation: tentative value in best; finished faces have best -1.
  marks[start_face] = {0.0, generation};
  push(0.0, start_face);
  while (!heap.empty()) {
    std::pop_heap(heap.begin(), heap.end(), std::greater<>());
    const auto [d, f] = heap.back();
    heap.pop_back();
    Mark& mf = marks[f];
    if (d > mf.best) continue;
    if (mf.best < 0.0) continue;  // already finished
    if (f == target_face) return d;
    mf.best = -1.0;  // finished
    const FaceAdjacency::Record& rec = faces[f];
    for (std::uint32_t k = 0; k < 3; ++k) {
      const std::uint32_t g = rec.neighbor[k];
      if (g != Face::invalid_index) {
        Mark& mg = marks[g];
        const bool seen = mg.stamp == generation;
        if (!seen || mg.best >= 0.0) {
          const double d2 = segment_distance2(center, rec.corner[k], rec.corner[k == 2 ? 0 : k + 1]);
          if (d2 > limit2_out) continue;  // sqrt(d2) >= limit: not entered below the limit
          const double enter = std::max(d, std::sqrt(d2));
          if (enter < limit && (!seen || enter < mg.best)) {
            mg = {enter, generation};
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
  // The entry radius of a face is the smallest, over the paths of faces from the start face,
  // of the largest distance from the centre to an edge crossed: the fixed point of
  // e(g) = min over neighbours f of max(e(f), |centre - shared edge|), e(start) = 0. It is
  // found here by relaxing in first-in first-out order until nothing changes (a face whose
  // value drops is visited again): no heap, and on a surface a face's value seldom drops
  // once set. min and max round nothing, so the values are those of a Dijkstra-like flood
  // (entry_radius's) bit for bit, whatever the order of the relaxations.
  next_generation();
  const FaceAdjacency::Record* faces = adjacency_->faces.data();
  Mark* marks = marks_.data();
  const std::uint32_t generation = generation_;
  const double limit2_out = limit * limit * above;
  entries_.clear();
  // entries_ lists the faces as they are first reached; their values are read at the end.
  std::vector<std::uint32_t>& queue = stack_;
  queue.clear();
  marks[start_face] = {0.0, generation, generation};
  queue.push_back(start_face);
  entries_.emplace_back(start_face, 0.0);
  for (std::size_t head = 0; head < queue.size(); ++head) {
    const std::uint32_t f = queue[head];
    marks[f].queued = 0;
    const double d = marks[f].best;
    const FaceAdjacency::Record& rec = faces[f];
    for (std::uint32_t k = 0; k < 3; ++k) {
      const std::uint32_t g = rec.neighbor[k];
      if (g == Face::invalid_index) continue;
      Mark& mg = marks[g];
      const bool seen = mg.stamp == generation;
      if (seen && !(d < mg.best)) continue;  // max(d, .) >= d cannot improve it
      const double d2 = segment_distance2(center, rec.corner[k], rec.corner[k == 2 ? 0 : k + 1]);
      if (d2 > limit2_out) continue;  // sqrt(d2) >= limit: not entered below the limit
      const double enter = std::max(d, std::sqrt(d2));
      if (!(enter < limit)) continue;
      if (!seen) {
        mg = {enter, generation, generation};
        queue.push_back(g);
        entries_.emplace_back(g, enter);
      } else if (enter < mg.best) {
        mg.best = enter;
        if (mg.queued != generation) {
          mg.queued = generation;
          queue.push_back(g);
        }
      }
    }
  }
  for (auto& [g, enter] : entries_) enter = marks[g].best;
  return entries_;
}

double NeighborhoodQuery::entry_radius(const Vec3& center, std::uint32_t start_face, std::uint32_t target_face,
                                       double limit) {
  return bottleneck_flood(center, start_face, target_face, limit);
}

}  // namespace hpdsmt
