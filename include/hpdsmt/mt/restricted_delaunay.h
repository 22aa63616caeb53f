// SPDX-License-Identifier: GPL-3.0-or-later
// The restricted Delaunay triangulation RDT_|M|(P) of a point set P on a closed surface |M|
// (§6.2 of the paper: the initial triangulation T_0 = RDT_|M|(P_h)).
//
// A triangle of the 3D Delaunay triangulation of P is restricted when its dual Voronoi edge
// meets |M|: the segment between the circumcenters of its two cells, or, for a convex hull
// triangle, the ray from the circumcenter of its finite cell away from that cell. Each
// restricted triangle is oriented so that its normal agrees with the normal of the input
// triangle its dual edge meets first. See docs/restricted-delaunay.md.
#pragma once

#include <cstddef>
#include <limits>
#include <vector>

#include "hpdsmt/mesh/triangle_mesh.h"
#include "hpdsmt/mesh/triangle_soup.h"
#include "hpdsmt/mesh/validation.h"
#include "hpdsmt/mesh/vec3.h"

namespace hpdsmt {

struct RestrictedDelaunayOptions {
  /// Facets whose triangle has a circumradius at or above this are not tested (counted as
  /// skipped). Exact when the points cover the surface at this radius: a restricted facet's
  /// dual edge meets the surface at a point x whose nearest points are the facet's three
  /// corners, all at the same distance d(x) below the covering radius, and the triangle's
  /// circumradius is at most d(x). For the same reason only the part of a tested dual edge
  /// within (a hair more than) this distance of the corners is tested. Infinite (the default)
  /// tests every facet along its whole dual edge.
  double max_circumradius = std::numeric_limits<double>::infinity();
};

struct RestrictedDelaunayResult {
  /// points = the given points (same order); triangles = the restricted Delaunay triangles,
  /// oriented along the input surface's normal, each rotated so that its smallest index comes
  /// first, sorted by their sorted vertex triple (deterministic).
  TriangleSoup triangulation;
  TopologyReport topology;  ///< analyze_topology(triangulation)
  long long surface_euler_characteristic = 0;  ///< of the input surface (used vertices - edges + faces)
  /// Closed, manifold, consistently oriented, connected, every point a vertex (no isolated
  /// points) and the same Euler characteristic as the input surface. Necessary for
  /// |RDT| ~ |M| (not sufficient: it does not check the geometric embedding).
  bool homeomorphic_candidate = false;
  std::size_t dual_edges_tested = 0;     ///< finite Delaunay facets whose dual edge was tested
  std::size_t facets_skipped = 0;        ///< finite facets not tested (circumradius over the option's)
  std::size_t restricted_triangles = 0;  ///< facets whose dual edge meets the surface
  std::size_t degenerate_dual_edges = 0;  ///< dual segments of zero length (cospherical cells), not restricted
  /// Triangles whose orientation along the surface normal disagreed with their component's
  /// consistent orientation, flipped to it (orient_consistently; 0 in the usual case).
  std::size_t reoriented_triangles = 0;
  std::size_t duplicate_points = 0;  ///< points equal to an earlier one: CGAL keeps one, the others stay isolated
  double seconds = 0;
};

/// Throws InvalidArgument when a point has a non-finite coordinate or the surface has no
/// face. Fewer than four points, or coplanar points, give an empty triangulation (a 3D
/// Delaunay triangulation is needed for Voronoi edges).
[[nodiscard]] RestrictedDelaunayResult restricted_delaunay(const TriangleMesh& surface, const std::vector<Vec3>& points,
                                                           const RestrictedDelaunayOptions& options = {});

}  // namespace hpdsmt
