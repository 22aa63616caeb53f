// SPDX-License-Identifier: GPL-3.0-or-later
// Filling the holes of an open surface so that the closed-surface pipeline can take it
// (`--fill-holes`): every boundary loop is triangulated (Liepa's minimal-area / dihedral search
// over the 3D Delaunay triangles of the loop, CGAL's triangulate_hole), the patch refined to the
// density of its surroundings and faired (C1, a bi-Laplacian system solved with Eigen's sparse
// LU), CGAL Polygon_mesh_processing's triangulate_refine_and_fair_hole. See docs/hole-filling.md.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "hpdsmt/mesh/triangle_soup.h"

namespace hpdsmt {

struct HoleFillingOptions {
  /// Refine the patch to the density of the surrounding faces and fair it; false: the
  /// boundary loop is triangulated without new vertices.
  bool refine_and_fair = true;
  /// Refuse a hole with more boundary edges than this (0: no limit).
  std::size_t max_boundary_edges = 0;
};

struct FilledHole {
  std::size_t boundary_edges = 0;
  std::uint32_t first_vertex = 0;  ///< smallest vertex index on the loop (as in the input)
  std::size_t faces_added = 0;
  std::size_t vertices_added = 0;
  bool faired = false;  ///< the fairing system was solved (false: the refined patch is kept as is)
};

struct HoleFillingReport {
  std::vector<FilledHole> holes;  ///< in increasing order of first_vertex
  [[nodiscard]] std::size_t faces_added() const;
  [[nodiscard]] std::size_t vertices_added() const;
};

/// Fills every hole of `soup`, an oriented 2-manifold with boundary (no non-manifold edge or
/// vertex, no degenerate or duplicate triangle, consistently oriented; isolated vertices are
/// allowed and kept). The input's points and triangles keep their indices and positions; the
/// new points and triangles are appended. Deterministic. Throws TopologyError, naming
/// `what` and the problem, for an input it cannot fill (not such a manifold, a hole over the
/// limit, or a loop CGAL finds no triangulation for); `soup` is then unchanged.
HoleFillingReport fill_holes(TriangleSoup& soup, const std::string& what,
                             const HoleFillingOptions& options = {});

}  // namespace hpdsmt
