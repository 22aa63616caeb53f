// SPDX-License-Identifier: GPL-3.0-or-later
#include "hpdsmt/io/load_surface.h"

#include "hpdsmt/io/mesh_io.h"

namespace hpdsmt {

LoadedSurface load_closed_surface(const std::filesystem::path& file) {
  TriangleSoup soup = read_mesh(file);
  TopologyReport topology = analyze_topology(soup);
  require_closed_manifold(topology, file.string());
  const std::size_t dropped = remove_isolated_vertices(soup);
  return {TriangleMesh::from_soup(soup), topology, dropped};
}

}  // namespace hpdsmt
