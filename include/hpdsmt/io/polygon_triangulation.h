// SPDX-License-Identifier: GPL-3.0-or-later
// Triangulation of the polygonal faces the mesh readers meet (OFF, OBJ and PLY allow faces
// with any number of sides).
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "hpdsmt/mesh/triangle_soup.h"
#include "hpdsmt/mesh/vec3.h"

namespace hpdsmt {

/// Polygons with more vertices than this are fanned without trying ear clipping, which
/// costs O(n^2) to O(n^3) per polygon.
inline constexpr std::size_t max_ear_clipping_vertices = 1024;

/// Appends exactly polygon.size() - 2 triangles covering `polygon` (indices into `points`,
/// in boundary order) to `out`, each with the polygon's orientation.
///
/// Ear clipping on the plane of the polygon: the polygon is projected along its Newell
/// normal, then the first strictly convex corner (scanning on from the last one clipped,
/// starting at corner 0) whose triangle contains no other polygon corner, including on
/// its edges, is cut off, until three corners remain. When no such corner exists
/// (self-intersecting, degenerate or zero-area polygons, repeated corners) the rest is
/// triangulated as a fan from its first remaining corner, as it also is for polygons with
/// more than max_ear_clipping_vertices corners. Deterministic: depends only on the input.
///
/// Returns true when ear clipping finished, false when the fan was used.
/// Throws InvalidArgument when the polygon has fewer than 3 corners or an index is out of range.
bool triangulate_polygon(std::span<const Vec3> points, std::span<const std::uint32_t> polygon,
                         std::vector<Triangle>& out);

}  // namespace hpdsmt
