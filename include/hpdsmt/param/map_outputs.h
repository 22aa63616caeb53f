// SPDX-License-Identifier: GPL-3.0-or-later
// What a dense-to-coarse parametrization (param/base_domain.h) gives to look at and to use:
// the base edges traced on the input surface (Fig. 1 right, Fig. 13 right of the paper), the
// input faces grouped by base triangle, and a semi-regular remesh lifted through the inverse
// map. See docs/parametrization.md.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "hpdsmt/mesh/triangle_mesh.h"
#include "hpdsmt/param/base_domain.h"

namespace hpdsmt {

/// Base edges on the input surface: polylines through the points where the input edges cross
/// the base edges (computed once per input edge, so neighbouring triangles agree), ending at
/// the preimages of the base vertices.
struct TracedEdges {
  std::vector<Vec3> points;
  std::vector<std::vector<std::uint32_t>> polylines;  ///< one per traced base edge, point indices
  std::size_t base_edges = 0;
  std::size_t complete = 0;    ///< base edges traced as one polyline from end to end
  std::size_t incomplete = 0;  ///< base edges traced in pieces or not at all
};

[[nodiscard]] TracedEdges trace_base_edges(const Parametrization& param, const TriangleMesh& input);

/// Per input face, the base face holding the image of its centroid.
[[nodiscard]] std::vector<std::uint32_t> face_charts(const Parametrization& param, const TriangleMesh& input);

/// The semi-regular remesh: every base triangle subdivided regularly (k segments per edge,
/// k^2 triangles), each parameter point lifted to the input surface by locating it among the
/// images of the input triangles in that base triangle. Points shared by base faces are
/// lifted once, so the remesh is closed like the base mesh.
struct Remesh {
  TriangleSoup mesh;
  std::size_t unlocated = 0;  ///< parameter points in no input triangle's image (nearest one used)
  double worst_outside = 0.0; ///< the most negative barycentric coordinate clamped for those
};

/// Throws InvalidArgument when k < 1.
[[nodiscard]] Remesh semi_regular_remesh(const Parametrization& param, const TriangleMesh& input, int k);

}  // namespace hpdsmt
