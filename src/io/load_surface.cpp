// SPDX-License-Identifier: GPL-3.0-or-later
#include "hpdsmt/io/load_surface.h"

#include <string>

#include "hpdsmt/io/mesh_io.h"

namespace hpdsmt {

LoadedSurface load_closed_surface(const std::filesystem::path& file, bool fill_holes) {
  TriangleSoup soup = read_mesh(file);
  const TopologyReport topology = analyze_topology(soup);
  HoleFillingReport holes;
  if (fill_holes && topology.boundary_edges > 0) {
    holes = hpdsmt::fill_holes(soup, file.string());
    require_closed_manifold(analyze_topology(soup),
                            file.string() + " (after filling " + std::to_string(holes.holes.size()) + " holes)");
  } else {
    // When holes are the only problem, the message says how to go on.
    require_closed_manifold(topology, file.string(),
                            topology.only_holes_violate() ? "--fill-holes fills the holes" : "");
  }
  const std::size_t dropped = remove_isolated_vertices(soup);
  return {TriangleMesh::from_soup(soup), topology, dropped, std::move(holes)};
}

}  // namespace hpdsmt
