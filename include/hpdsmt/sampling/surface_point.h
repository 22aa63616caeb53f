// SPDX-License-Identifier: GPL-3.0-or-later
// A point on a triangle mesh: a face and barycentric coordinates (after geometry-central's
// SurfacePoint). position = (1 - u - v) * p0 + u * p1 + v * p2 for the face's vertices p0, p1, p2.
#pragma once

#include <cstdint>

#include "hpdsmt/mesh/triangle_mesh.h"

namespace hpdsmt {

struct SurfacePoint {
  std::uint32_t face = 0;
  double u = 0.0;
  double v = 0.0;
};

inline Vec3 position(const TriangleMesh& mesh, const SurfacePoint& p) {
  const auto v = mesh.vertices(Face(p.face));
  const Vec3& a = mesh.position(v[0]);
  return a + (mesh.position(v[1]) - a) * p.u + (mesh.position(v[2]) - a) * p.v;
}

}  // namespace hpdsmt
