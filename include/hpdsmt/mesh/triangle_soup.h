// SPDX-License-Identifier: GPL-3.0-or-later
// The raw output of the mesh readers: points and index triples, no adjacency.
// Validation (mesh/validation.h) works on this form so that non-manifold inputs
// can be described before a halfedge mesh is built from them.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "hpdsmt/mesh/vec3.h"

namespace hpdsmt {

using Triangle = std::array<std::uint32_t, 3>;

struct TriangleSoup {
  std::vector<Vec3> points;
  std::vector<Triangle> triangles;
};

}  // namespace hpdsmt
