// SPDX-License-Identifier: GPL-3.0-or-later
#include "hpdsmt/mesh/sqrt3_subdivision.h"

#include <algorithm>
#include <atomic>
#include <cstdint>
#include <string>
#include <utility>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include "hpdsmt/mesh/exceptions.h"

namespace hpdsmt {
namespace {

// Whether the uniform step of `mesh` flips every edge, each is_flip_ok in its turn, so that
// the flips can run in parallel (TriangleMesh::flip_split_edges): when the mesh is closed and
// no two faces share two edges (so every vertex has valence 3 or more). After the splits both
// sides of an old edge are thirds around two distinct centroids that no other old edge
// joins, and an old vertex of valence k >= 3 keeps at least k + 1 edges until its last flip.
bool every_old_edge_flips(const TriangleMesh& mesh) {
  std::atomic<bool> ok{true};
  tbb::parallel_for(tbb::blocked_range<std::uint32_t>(0, mesh.n_faces(), 4096),
                    [&](const tbb::blocked_range<std::uint32_t>& r) {
                      if (!ok.load(std::memory_order_relaxed)) return;  // a face already failed
                      for (std::uint32_t i = r.begin(); i != r.end(); ++i) {
                        const Face f(i);
                        const Halfedge h = mesh.halfedge(f);
                        const Face g0 = mesh.face(TriangleMesh::opposite(h));
                        const Face g1 = mesh.face(TriangleMesh::opposite(mesh.next(h)));
                        const Face g2 = mesh.face(TriangleMesh::opposite(mesh.prev(h)));
                        const bool simple = g0.is_valid() && g1.is_valid() && g2.is_valid() && g0 != g1 &&
                                            g1 != g2 && g0 != g2 && g0 != f && g1 != f && g2 != f;
                        if (!simple) ok.store(false, std::memory_order_relaxed);
                      }
                    });
  return ok.load();
}

// Splits `faces` (all distinct and in range), then flips the old edges with both sides in
// `faces`. `refined(f)` says whether old face f is in `faces`.
// `all`: `faces` is every face of the mesh.
template <class Refined>
Sqrt3Result refine_faces(TriangleMesh& mesh, const std::vector<Face>& faces, const Refined& refined, bool all,
                         bool record_parents) {
  const std::uint32_t old_vertices = mesh.n_vertices();

  // Decide the flips before splitting: split reuses a face's index for only one of its thirds,
  // so afterwards the faces on both sides of an old edge no longer name the old faces.
  // Only the edges of the refined faces are candidates (each seen from its lower face),
  // so a local step costs O(r), not O(E).
  std::vector<Edge> to_flip;
  const bool parallel_flips = all && every_old_edge_flips(mesh);
  const std::uint32_t old_edges = mesh.n_edges();
  if (all && !parallel_flips) {  // every interior edge, already in index order
    to_flip.reserve(mesh.n_edges());
    for (Edge e : mesh.edges()) {
      if (!mesh.is_boundary(e)) to_flip.push_back(e);
    }
  } else if (!all) {
    for (Face f : faces) {
      Halfedge h = mesh.halfedge(f);
      for (int i = 0; i < 3; ++i, h = mesh.next(h)) {
        const Face g = mesh.face(TriangleMesh::opposite(h));
        if (g.is_valid() && f < g && refined(g)) to_flip.push_back(TriangleMesh::edge(h));
      }
    }
    std::sort(to_flip.begin(), to_flip.end());
  }

  Sqrt3Result result;
  result.new_vertices.reserve(faces.size());
  result.vertex_face = faces;
  if (all) {
    mesh.split_all_faces();
    for (std::uint32_t i = 0; i < faces.size(); ++i) result.new_vertices.emplace_back(old_vertices + i);
  } else {
    for (Face f : faces) result.new_vertices.push_back(mesh.split(f, face_centroid(mesh, f)));
  }

  // Split keeps the old edges' indices and appends the new ones, and flip keeps them too.
  if (parallel_flips) {
    mesh.flip_split_edges(old_vertices, old_edges);
    result.flipped_edges = old_edges;
  }
  for (Edge e : to_flip) {
    // After the splits both sides of an old edge are thirds whose apex is a new centroid, so
    // a flip only fails where the two centroids are already joined: two old faces sharing
    // two edges, a degenerate input.
    if (mesh.is_flip_ok(e)) {
      mesh.flip(e);
      ++result.flipped_edges;
    } else {
      ++result.unflipped_edges;
    }
  }

  if (!record_parents) return result;
  // Parents: a face's new vertices name the old faces it overlaps (see the header).
  result.parent_faces.resize(mesh.n_faces(), {Face(), Face()});
  for (Face f : mesh.faces()) {
    std::array<Face, 2>& parents = result.parent_faces[f.idx];
    unsigned n = 0;
    for (Vertex v : mesh.vertices(f)) {
      if (v.idx >= old_vertices && n < 2) parents[n++] = result.vertex_face[v.idx - old_vertices];
    }
    if (n == 0) parents[0] = f;  // unrefined: it kept its index
    if (n == 2 && parents[1] < parents[0]) std::swap(parents[0], parents[1]);
  }
  return result;
}

}  // namespace

Sqrt3Result sqrt3_subdivide(TriangleMesh& mesh, bool record_parents) {
  // V -> V + F, E -> E + 3F, F -> 3F: one allocation per array. (Not in sqrt3_refine: an
  // exact reserve per small patch would reallocate every time.)
  mesh.reserve(mesh.n_vertices() + mesh.n_faces(), mesh.n_edges() + 3 * static_cast<std::size_t>(mesh.n_faces()),
               3 * static_cast<std::size_t>(mesh.n_faces()));
  std::vector<Face> faces;
  faces.reserve(mesh.n_faces());
  for (Face f : mesh.faces()) faces.push_back(f);
  const auto every_face = [](Face) { return true; };
  return refine_faces(mesh, faces, every_face, /*all=*/true, record_parents);
}

Sqrt3Result sqrt3_refine(TriangleMesh& mesh, const std::vector<Face>& faces, bool record_parents) {
  // Membership by binary search in a sorted copy: a patch is small, the mesh is not.
  std::vector<Face> sorted = faces;
  std::sort(sorted.begin(), sorted.end());
  const bool bad = (!sorted.empty() && (!sorted.back().is_valid() || sorted.back().idx >= mesh.n_faces())) ||
                   std::adjacent_find(sorted.begin(), sorted.end()) != sorted.end();
  if (bad) {  // name the first bad entry in the given order
    std::vector<bool> seen(mesh.n_faces(), false);
    for (Face f : faces) {
      if (!f.is_valid() || f.idx >= mesh.n_faces()) {
        throw InvalidArgument("sqrt3_refine: face " + std::to_string(f.idx) +
                              " is out of range (the mesh has " + std::to_string(mesh.n_faces()) + " faces)");
      }
      if (seen[f.idx]) {
        throw InvalidArgument("sqrt3_refine: face " + std::to_string(f.idx) + " is listed twice");
      }
      seen[f.idx] = true;
    }
  }
  const auto refined = [&](Face g) { return std::binary_search(sorted.begin(), sorted.end(), g); };
  return refine_faces(mesh, faces, refined, /*all=*/false, record_parents);
}

}  // namespace hpdsmt
