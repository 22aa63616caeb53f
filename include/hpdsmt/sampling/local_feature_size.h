// SPDX-License-Identifier: GPL-3.0-or-later
// Local feature size of a closed mesh, estimated at its vertices by the distance to the
// nearest Voronoi pole (Amenta & Bern, "Surface reconstruction by Voronoi filtering").
// The minimum over the vertices is the paper's initial finest radius r_h (§6.2).
// docs/local-feature-size.md describes the method, the convex-hull case and the limits.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "hpdsmt/mesh/triangle_mesh.h"

namespace hpdsmt {

struct LfsOptions {
  /// Outward direction of the first pole of a vertex on the convex hull of the vertices
  /// (that pole lies at infinity). true: the area-weighted average of the vertex's incident
  /// face normals (the mesh must be outward oriented; when that average is zero or points
  /// into the hull, the hull normal below is used instead). false: the area-weighted average
  /// of the outward normals of the convex-hull facets at the vertex (Amenta & Bern's choice;
  /// ignores the mesh orientation).
  bool use_face_normals_for_hull = true;
};

struct LfsEstimate {
  /// One value per mesh vertex: the distance from the vertex to its nearest pole, an
  /// approximation of lfs (same units as the positions). Always finite and > 0, and at most
  /// the bounding-box diagonal of the vertices (estimates are clamped to it).
  std::vector<double> per_vertex;
  /// Statistics over per_vertex. Percentiles interpolate linearly between order statistics
  /// (median of an even count = mean of the two middle values); p01 and p05 are the 1st and
  /// 5th percentiles.
  double min = 0, max = 0, median = 0, p01 = 0, p05 = 0;
  /// The vertex with the smallest estimate (smallest index among ties).
  std::uint32_t argmin_vertex = 0;
  /// Mesh vertices on the convex hull of the vertices (first pole at infinity). In the
  /// flat fallback (all vertices coplanar) every vertex counts.
  std::size_t hull_vertices = 0;
  /// Wall-clock time of the whole estimate.
  double seconds = 0;
};

/// Estimates the local feature size at every vertex of `mesh` from the poles of the
/// Voronoi diagram of its vertices. Coincident vertices get the same estimate. When all
/// vertices are coplanar (or collinear) there are no poles: every estimate is the
/// bounding-box diagonal. Deterministic: the result depends only on the set of (vertex,
/// position) pairs and the faces, not on the vertex order. Throws InvalidArgument when the
/// mesh has fewer than 4 vertices, a non-finite coordinate, or all its vertices coincide.
[[nodiscard]] LfsEstimate estimate_local_feature_size(const TriangleMesh& mesh, const LfsOptions& options = {});

}  // namespace hpdsmt
