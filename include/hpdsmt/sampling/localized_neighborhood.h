// SPDX-License-Identifier: GPL-3.0-or-later
// Localized restricted neighbourhoods (§3.3 of the paper) computed on the mesh itself.
//
// N_r(p) is the connected component of (open ball B(p, r)) ∩ |M| that contains p. Each
// triangle meets the ball in a convex piece, and the pieces of two triangles sharing an edge
// are connected through that edge exactly when the edge meets the open ball (a shared vertex
// inside the ball puts every edge around it inside too). So N_r(p) is the union of the pieces
// of the faces reached by a flood from face(p) across edges closer than r to p, and a surface
// point q lies in N_r(p) iff its face was reached and |q - p| < r.
//
// The bottleneck variant answers, for every face g near p, the smallest radius at which the
// inflating neighbourhood of p enters g: min over face paths of the max edge distance crossed.
// The localized distance of q in g is then max(enter(g), |q - p|): the radius at which the
// inflating neighbourhood first reaches q (used for grading, §6.3).
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <memory>
#include <utility>
#include <vector>

#include "hpdsmt/mesh/triangle_mesh.h"

namespace hpdsmt {

/// Distance from p to the segment [a, b].
double point_segment_distance(const Vec3& p, const Vec3& a, const Vec3& b);

namespace neighborhood_detail {

/// Squared distance from p to the segment's nearest point as point_segment_distance computes
/// it: point_segment_distance(p, a, b) == std::sqrt(segment_distance2(p, a, b)) exactly.
[[gnu::always_inline]] inline double segment_distance2(const Vec3& p, const Vec3& a, const Vec3& b) {
  const Vec3 ab = b - a;
  const double len2 = squared_norm(ab);
  double t = len2 > 0.0 ? dot(p - a, ab) / len2 : 0.0;
  t = std::clamp(t, 0.0, 1.0);
  return squared_distance(p, a + ab * t);
}

/// Margins around r^2 outside which sqrt(d2) < r is decided without the square root (the
/// rounding of d2 vs r^2 is some 1e-16 relative); inside them the exact test decides.
inline constexpr double below = 1.0 - 1e-9;
inline constexpr double above = 1.0 + 1e-9;

}  // namespace neighborhood_detail

/// Flat face adjacency of a mesh for the floods, in a numbering of its own: record i is mesh
/// face order[i] (the identity without `order`), and for its k-th halfedge h (from
/// halfedge(f), following next) faces[i].neighbor[k] is the record of the face across h (or
/// invalid) and faces[i].corner[k] the position of from_vertex(h), so that a flood step reads
/// one record. A numbering in which neighbouring faces are close (see spatial_face_order)
/// keeps the floods in cache. The queries below take and return faces in this numbering.
/// Immutable once built; share it between queries.
struct FaceAdjacency {
  explicit FaceAdjacency(const TriangleMesh& mesh);
  /// `order`: a permutation of the mesh's faces.
  FaceAdjacency(const TriangleMesh& mesh, const std::vector<std::uint32_t>& order);
  struct Record {
    std::array<Vec3, 3> corner;
    std::array<std::uint32_t, 3> neighbor;
  };
  std::vector<Record> faces;
};

/// The faces sorted along a Morton curve of their centroids (ties by index): a numbering in
/// which faces close on the surface are mostly close, for FaceAdjacency.
[[nodiscard]] std::vector<std::uint32_t> spatial_face_order(const TriangleMesh& mesh);

/// Reusable flood state for one mesh (not thread-safe: one per thread).
class NeighborhoodQuery {
 public:
  explicit NeighborhoodQuery(const TriangleMesh& mesh);
  /// Shares a precomputed adjacency of `mesh` (cheap to construct, e.g. one per thread).
  NeighborhoodQuery(const TriangleMesh& mesh, std::shared_ptr<const FaceAdjacency> adjacency);

  /// Faces of N_r(center), center being a point of `start_face`; flood order, start first.
  /// The reference stays valid until the next query.
  const std::vector<std::uint32_t>& faces_within(const Vec3& center, std::uint32_t start_face, double radius);

  /// The first face of faces_within's order for which `stop(face)` holds, the flood going no
  /// further; Face::invalid_index when there is none.
  template <class Stop>
  std::uint32_t first_within(const Vec3& center, std::uint32_t start_face, double radius, Stop&& stop);

  /// For each face reached with entry radius < limit: (face, entry radius), the start face
  /// first, with 0. The entry radius of a face is the smallest r for which N_r(center) meets
  /// it. The faces (in the adjacency's numbering) are in the order the flood first reached
  /// them: the same for the same query, not sorted by radius.
  const std::vector<std::pair<std::uint32_t, double>>& entry_radii(const Vec3& center, std::uint32_t start_face,
                                                                    double limit);

  /// The entry radius of `target_face` alone (the flood stops there), +inf when it is not
  /// below the limit. Equal to its value in entry_radii.
  double entry_radius(const Vec3& center, std::uint32_t start_face, std::uint32_t target_face, double limit);

  [[nodiscard]] const TriangleMesh& mesh() const { return mesh_; }

 private:
  bool next_generation();
  double bottleneck_flood(const Vec3& center, std::uint32_t start_face, std::uint32_t target_face, double limit);

  const TriangleMesh& mesh_;
  std::shared_ptr<const FaceAdjacency> adjacency_;
  // Per face: the generation of the query that last reached it, and (bottleneck floods) its
  // tentative entry radius, -1 once finished.
  struct Mark {
    double best = 0.0;
    std::uint32_t stamp = 0;
    std::uint32_t queued = 0;  // entry_radii: the generation of the query whose queue holds the face
  };
  std::vector<Mark> marks_;
  std::uint32_t generation_ = 0;
  std::vector<std::uint32_t> faces_;
  std::vector<std::uint32_t> stack_;
  std::vector<std::pair<std::uint32_t, double>> entries_;
  using HeapItem = std::pair<double, std::uint32_t>;
  std::vector<HeapItem> heap_;
};

template <class Stop>
std::uint32_t NeighborhoodQuery::first_within(const Vec3& center, std::uint32_t start_face, double radius,
                                              Stop&& stop) {
  next_generation();
  const FaceAdjacency::Record* faces = adjacency_->faces.data();
  Mark* marks = marks_.data();
  const double r2_in = radius * radius * neighborhood_detail::below;
  const double r2_out = radius * radius * neighborhood_detail::above;
  stack_.clear();
  marks[start_face].stamp = generation_;
  if (stop(start_face)) return start_face;
  stack_.push_back(start_face);
  while (!stack_.empty()) {
    const std::uint32_t f = stack_.back();
    stack_.pop_back();
    const FaceAdjacency::Record& rec = faces[f];
    for (std::uint32_t k = 0; k < 3; ++k) {
      const std::uint32_t g = rec.neighbor[k];
      if (g != Face::invalid_index && marks[g].stamp != generation_) {
        const Vec3& a = rec.corner[k];
        const Vec3& b = rec.corner[k == 2 ? 0 : k + 1];
        const double d2 = neighborhood_detail::segment_distance2(center, a, b);
        if (d2 < r2_in || (d2 <= r2_out && std::sqrt(d2) < radius)) {
          marks[g].stamp = generation_;
          if (stop(g)) return g;
          stack_.push_back(g);
        }
      }
    }
  }
  return Face::invalid_index;
}

}  // namespace hpdsmt
