// SPDX-License-Identifier: GPL-3.0-or-later
// Reading an input surface for the HPDS-MT pipeline: read, check the contract of §3
// (closed, connected, oriented 2-manifold), drop unused vertices, build the halfedge mesh.
#pragma once

#include <filesystem>

#include "hpdsmt/mesh/triangle_mesh.h"
#include "hpdsmt/mesh/validation.h"

namespace hpdsmt {

struct LoadedSurface {
  TriangleMesh mesh;
  TopologyReport topology;       ///< of the file as read
  std::size_t dropped_vertices;  ///< isolated vertices removed
};

/// Throws IoError for an unreadable file and TopologyError (naming the file and every
/// violation, e.g. "12 boundary edges in 1 loop, first at vertex 4711") when the contract fails.
[[nodiscard]] LoadedSurface load_closed_surface(const std::filesystem::path& file);

}  // namespace hpdsmt
