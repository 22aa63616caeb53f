// SPDX-License-Identifier: GPL-3.0-or-later
#include "hpdsmt/mesh/hole_filling.h"

// GCC 12 reports false positives inside CGAL's Surface_mesh and PMP once inlined; silence them
// for CGAL's code only (as geometry/delaunay_3.h does).
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wnull-dereference"
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_mesh_processing/triangulate_hole.h>
#include <CGAL/Surface_mesh.h>
#pragma GCC diagnostic pop

#include <algorithm>
#include <iterator>
#include <string>
#include <tuple>
#include <vector>

#include "hpdsmt/mesh/exceptions.h"
#include "hpdsmt/mesh/validation.h"

namespace hpdsmt {

namespace {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Mesh = CGAL::Surface_mesh<Kernel::Point_3>;
using VertexIndex = Mesh::Vertex_index;
using FaceIndex = Mesh::Face_index;
using HalfedgeIndex = Mesh::Halfedge_index;
namespace PMP = CGAL::Polygon_mesh_processing;

struct Loop {
  HalfedgeIndex start;
  std::uint32_t first_vertex;
  std::size_t edges;
};

// The cycle of face f starting at the vertex `first`, or empty when first is not on it.
std::vector<std::uint32_t> cycle_from(const Mesh& mesh, FaceIndex f, std::uint32_t first) {
  std::vector<std::uint32_t> out;
  for (const VertexIndex v : CGAL::vertices_around_face(mesh.halfedge(f), mesh)) out.push_back(v.idx());
  const auto it = std::find(out.begin(), out.end(), first);
  if (it == out.end()) return {};
  std::rotate(out.begin(), it, out.end());
  return out;
}

}  // namespace

std::size_t HoleFillingReport::faces_added() const {
  std::size_t n = 0;
  for (const FilledHole& h : holes) n += h.faces_added;
  return n;
}

std::size_t HoleFillingReport::vertices_added() const {
  std::size_t n = 0;
  for (const FilledHole& h : holes) n += h.vertices_added;
  return n;
}

HoleFillingReport fill_holes(TriangleSoup& soup, const std::string& what, const HoleFillingOptions& options) {
  const TopologyReport topology = analyze_topology(soup);
  {
    std::string problems;
    const auto add = [&](std::size_t count, const std::string& text) {
      if (count == 0) return;
      if (!problems.empty()) problems += ", ";
      problems += std::to_string(count) + " " + text;
    };
    add(topology.out_of_range_indices, "out-of-range indices");
    add(topology.non_manifold_edges, "non-manifold edges");
    add(topology.non_manifold_vertices, "non-manifold vertices");
    add(topology.degenerate_triangles, "degenerate triangles");
    add(topology.duplicate_triangles, "duplicate triangles");
    add(topology.inconsistent_edges, "inconsistently oriented edges");
    if (!problems.empty()) {
      throw TopologyError(what + ": cannot fill holes of a surface that is not an oriented manifold (" +
                          problems + ")");
    }
  }
  HoleFillingReport report;
  if (topology.boundary_edges == 0) return report;

  Mesh mesh;
  mesh.reserve(static_cast<Mesh::size_type>(soup.points.size()),
               static_cast<Mesh::size_type>(3 * soup.triangles.size()),
               static_cast<Mesh::size_type>(soup.triangles.size()));
  for (const Vec3& p : soup.points) (void)mesh.add_vertex(Kernel::Point_3(p.x, p.y, p.z));
  for (std::size_t t = 0; t < soup.triangles.size(); ++t) {
    const Triangle& tri = soup.triangles[t];
    if (mesh.add_face(VertexIndex(tri[0]), VertexIndex(tri[1]), VertexIndex(tri[2])) == Mesh::null_face()) {
      throw TopologyError(what + ": cannot fill holes: triangle " + std::to_string(t) +
                          " does not fit a manifold halfedge mesh");
    }
  }
  const auto n_points = static_cast<std::uint32_t>(soup.points.size());
  const auto n_triangles = static_cast<std::uint32_t>(soup.triangles.size());

  // The boundary loops, by their smallest vertex.
  std::vector<Loop> loops;
  {
    std::vector<char> seen(mesh.number_of_halfedges(), 0);
    for (const HalfedgeIndex h : mesh.halfedges()) {
      if (!mesh.is_border(h) || seen[h.idx()] != 0) continue;
      Loop loop{h, n_points, 0};
      HalfedgeIndex g = h;
      do {
        seen[g.idx()] = 1;
        loop.first_vertex = std::min(loop.first_vertex, static_cast<std::uint32_t>(mesh.target(g).idx()));
        ++loop.edges;
        g = mesh.next(g);
      } while (g != h);
      loops.push_back(loop);
    }
  }
  std::sort(loops.begin(), loops.end(),
            [](const Loop& a, const Loop& b) { return a.first_vertex < b.first_vertex; });
  for (const Loop& loop : loops) {
    if (options.max_boundary_edges != 0 && loop.edges > options.max_boundary_edges) {
      throw TopologyError(what + ": the hole at vertex " + std::to_string(loop.first_vertex) + " has " +
                          std::to_string(loop.edges) + " boundary edges, more than the limit of " +
                          std::to_string(options.max_boundary_edges));
    }
  }

  for (const Loop& loop : loops) {
    std::vector<FaceIndex> faces;
    std::vector<VertexIndex> vertices;
    FilledHole hole{loop.edges, loop.first_vertex, 0, 0, false};
    if (options.refine_and_fair) {
      hole.faired = std::get<0>(PMP::triangulate_refine_and_fair_hole(
          mesh, loop.start, std::back_inserter(faces), std::back_inserter(vertices),
          CGAL::parameters::use_delaunay_triangulation(true)));
    } else {
      PMP::triangulate_hole(mesh, loop.start, std::back_inserter(faces),
                            CGAL::parameters::use_delaunay_triangulation(true));
    }
    if (faces.empty() || mesh.is_border(loop.start)) {
      throw TopologyError(what + ": no triangulation found for the hole of " + std::to_string(loop.edges) +
                          " boundary edges at vertex " + std::to_string(loop.first_vertex));
    }
    hole.faces_added = faces.size();
    hole.vertices_added = vertices.size();
    report.holes.push_back(hole);
  }

  // Back to the soup: the input's triangles as they were (checked), then the new ones.
  TriangleSoup out;
  out.points.reserve(mesh.number_of_vertices());
  for (const VertexIndex v : mesh.vertices()) {
    const Kernel::Point_3& p = mesh.point(v);
    out.points.push_back({p.x(), p.y(), p.z()});
  }
  if (out.points.size() < n_points || mesh.has_garbage()) {
    throw Error(what + ": hole filling removed mesh elements (unexpected)");
  }
  for (std::uint32_t i = 0; i < n_points; ++i) {
    if (!(out.points[i] == soup.points[i]))
      throw Error(what + ": hole filling moved an input vertex (unexpected)");
  }
  out.triangles.reserve(mesh.number_of_faces());
  for (const FaceIndex f : mesh.faces()) {
    if (f.idx() < n_triangles) {
      const Triangle& tri = soup.triangles[f.idx()];
      const std::vector<std::uint32_t> cycle = cycle_from(mesh, f, tri[0]);
      if (cycle.size() != 3 || cycle[1] != tri[1] || cycle[2] != tri[2]) {
        throw Error(what + ": hole filling changed input triangle " + std::to_string(f.idx()) +
                    " (unexpected)");
      }
      out.triangles.push_back(tri);
    } else {
      std::vector<std::uint32_t> cycle;
      for (const VertexIndex v : CGAL::vertices_around_face(mesh.halfedge(f), mesh)) cycle.push_back(v.idx());
      if (cycle.size() != 3)
        throw Error(what + ": hole filling made a face that is not a triangle (unexpected)");
      out.triangles.push_back({cycle[0], cycle[1], cycle[2]});
    }
  }
  soup = std::move(out);
  return report;
}

}  // namespace hpdsmt
