// SPDX-License-Identifier: GPL-3.0-or-later
// Reading an input surface for the HPDS-MT pipeline: read, check the contract of §3
// (closed, connected, oriented 2-manifold), drop unused vertices, build the halfedge mesh;
// on request, fill the holes of an open surface first (mesh/hole_filling.h).
#pragma once

#include <filesystem>

#include "hpdsmt/mesh/hole_filling.h"
#include "hpdsmt/mesh/triangle_mesh.h"
#include "hpdsmt/mesh/validation.h"

namespace hpdsmt {

struct LoadedSurface {
  TriangleMesh mesh;
  TopologyReport topology;       ///< of the file as read
  std::size_t dropped_vertices;  ///< isolated vertices removed
  HoleFillingReport holes;       ///< the holes filled (none unless asked for)
};

/// Throws IoError for an unreadable file and TopologyError (naming the file and every
/// violation, e.g. "12 boundary edges in 1 loop, first at vertex 4711") when the contract fails.
/// With `fill_holes`, an oriented manifold with boundary has its holes filled before the
/// contract is checked (the message then says so).
[[nodiscard]] LoadedSurface load_closed_surface(const std::filesystem::path& file, bool fill_holes = false);

}  // namespace hpdsmt
