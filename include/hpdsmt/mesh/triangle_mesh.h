// SPDX-License-Identifier: GPL-3.0-or-later
// Index-based halfedge triangle mesh with typed 32-bit handles and
// structure-of-arrays storage (after pmp-library's SurfaceMesh).
//
// Halfedges come in pairs: edge e owns halfedges 2e and 2e+1, so opposite(h) == h ^ 1.
// A halfedge without a face is a boundary halfedge; boundary halfedges are linked by
// next/prev around their hole, so vertex circulation works on open meshes too.
// The mesh is always an oriented 2-manifold, possibly with boundary; non-manifold
// inputs are described by mesh/validation.h on the TriangleSoup instead.
#pragma once

#include <array>
#include <compare>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "hpdsmt/mesh/triangle_soup.h"
#include "hpdsmt/mesh/vec3.h"

namespace hpdsmt {

/// A typed index. Tag only distinguishes the handle kinds at compile time.
template <class Tag>
struct Handle {
  static constexpr std::uint32_t invalid_index = std::numeric_limits<std::uint32_t>::max();
  std::uint32_t idx = invalid_index;

  constexpr Handle() = default;
  constexpr explicit Handle(std::uint32_t i) : idx(i) {}
  [[nodiscard]] constexpr bool is_valid() const { return idx != invalid_index; }
  friend constexpr auto operator<=>(const Handle&, const Handle&) = default;  // NOLINT(modernize-use-nullptr): clang-tidy 14 misreads the defaulted comparison
};

struct VertexTag {};
struct HalfedgeTag {};
struct EdgeTag {};
struct FaceTag {};
using Vertex = Handle<VertexTag>;
using Halfedge = Handle<HalfedgeTag>;
using Edge = Handle<EdgeTag>;
using Face = Handle<FaceTag>;

/// Iterable range 0..n of handles.
template <class H>
class HandleRange {
 public:
  class Iterator {
   public:
    constexpr explicit Iterator(std::uint32_t i) : i_(i) {}
    constexpr H operator*() const { return H(i_); }
    constexpr Iterator& operator++() { ++i_; return *this; }
    constexpr bool operator!=(const Iterator& o) const { return i_ != o.i_; }
    constexpr bool operator==(const Iterator& o) const { return i_ == o.i_; }

   private:
    std::uint32_t i_;
  };
  constexpr explicit HandleRange(std::uint32_t n) : n_(n) {}
  [[nodiscard]] constexpr Iterator begin() const { return Iterator(0); }
  [[nodiscard]] constexpr Iterator end() const { return Iterator(n_); }
  [[nodiscard]] constexpr std::uint32_t size() const { return n_; }

 private:
  std::uint32_t n_;
};

class TriangleMesh {
 public:
  TriangleMesh() = default;

  /// Builds the halfedge structure of a soup. Throws TopologyError (naming the first
  /// offending triangle, edge or vertex) when the soup is not an oriented 2-manifold
  /// with or without boundary: an index out of range, a triangle with a repeated vertex,
  /// an edge shared by more than two triangles, two triangles that disagree on the
  /// orientation of their shared edge, or a vertex whose triangles form several fans.
  /// Vertices used by no triangle are kept, isolated.
  static TriangleMesh from_soup(const TriangleSoup& soup);

  /// The points and triangles, with faces in index order.
  [[nodiscard]] TriangleSoup to_soup() const;

  // -- sizes and ranges --------------------------------------------------------------
  [[nodiscard]] std::uint32_t n_vertices() const { return static_cast<std::uint32_t>(points_.size()); }
  [[nodiscard]] std::uint32_t n_halfedges() const { return static_cast<std::uint32_t>(to_vertex_.size()); }
  [[nodiscard]] std::uint32_t n_edges() const { return n_halfedges() / 2; }
  [[nodiscard]] std::uint32_t n_faces() const { return static_cast<std::uint32_t>(face_halfedge_.size()); }
  [[nodiscard]] HandleRange<Vertex> vertices() const { return HandleRange<Vertex>(n_vertices()); }
  [[nodiscard]] HandleRange<Halfedge> halfedges() const { return HandleRange<Halfedge>(n_halfedges()); }
  [[nodiscard]] HandleRange<Edge> edges() const { return HandleRange<Edge>(n_edges()); }
  [[nodiscard]] HandleRange<Face> faces() const { return HandleRange<Face>(n_faces()); }

  // -- geometry ----------------------------------------------------------------------
  [[nodiscard]] const Vec3& position(Vertex v) const { return points_[v.idx]; }
  Vec3& position(Vertex v) { return points_[v.idx]; }
  [[nodiscard]] const std::vector<Vec3>& positions() const { return points_; }

  // -- connectivity ------------------------------------------------------------------
  /// An outgoing halfedge of v; for a boundary vertex, its outgoing boundary halfedge;
  /// invalid for an isolated vertex.
  [[nodiscard]] Halfedge halfedge(Vertex v) const { return vertex_halfedge_[v.idx]; }
  [[nodiscard]] Halfedge halfedge(Face f) const { return face_halfedge_[f.idx]; }
  [[nodiscard]] static Halfedge halfedge(Edge e, unsigned i) { return Halfedge(2 * e.idx + (i & 1U)); }
  [[nodiscard]] static Edge edge(Halfedge h) { return Edge(h.idx / 2); }
  [[nodiscard]] static Halfedge opposite(Halfedge h) { return Halfedge(h.idx ^ 1U); }
  [[nodiscard]] Halfedge next(Halfedge h) const { return next_[h.idx]; }
  [[nodiscard]] Halfedge prev(Halfedge h) const { return prev_[h.idx]; }
  [[nodiscard]] Vertex to_vertex(Halfedge h) const { return to_vertex_[h.idx]; }
  [[nodiscard]] Vertex from_vertex(Halfedge h) const { return to_vertex_[h.idx ^ 1U]; }
  /// Invalid for a boundary halfedge.
  [[nodiscard]] Face face(Halfedge h) const { return face_[h.idx]; }
  /// The outgoing halfedge after h in the rotation around from_vertex(h).
  [[nodiscard]] Halfedge rotate(Halfedge h) const { return opposite(prev(h)); }

  [[nodiscard]] bool is_boundary(Halfedge h) const { return !face(h).is_valid(); }
  [[nodiscard]] bool is_boundary(Edge e) const {
    return is_boundary(halfedge(e, 0)) || is_boundary(halfedge(e, 1));
  }
  [[nodiscard]] bool is_boundary(Vertex v) const {
    const Halfedge h = halfedge(v);
    return !h.is_valid() || is_boundary(h);
  }
  [[nodiscard]] bool is_isolated(Vertex v) const { return !halfedge(v).is_valid(); }

  [[nodiscard]] std::array<Vertex, 3> vertices(Face f) const {
    const Halfedge h = halfedge(f);
    return {from_vertex(h), to_vertex(h), to_vertex(next(h))};
  }
  [[nodiscard]] std::array<Vertex, 2> vertices(Edge e) const {
    return {to_vertex(halfedge(e, 1)), to_vertex(halfedge(e, 0))};
  }

  /// Outgoing halfedges of v, in rotation order (empty for an isolated vertex).
  [[nodiscard]] std::vector<Halfedge> outgoing_halfedges(Vertex v) const;
  /// The one-ring of v, in rotation order.
  [[nodiscard]] std::vector<Vertex> one_ring(Vertex v) const;
  /// Faces incident to v, in rotation order.
  [[nodiscard]] std::vector<Face> incident_faces(Vertex v) const;
  /// Calls f(h) for every outgoing halfedge of v in rotation order, without allocating
  /// (for hot loops; outgoing_halfedges is the allocating form).
  template <class F>
  void for_each_outgoing(Vertex v, F&& f) const {
    const Halfedge start = halfedge(v);
    if (!start.is_valid()) return;
    Halfedge h = start;
    do {
      f(h);
      h = rotate(h);
    } while (h != start);
  }
  /// Number of edges incident to v.
  [[nodiscard]] std::uint32_t valence(Vertex v) const;
  /// The halfedge from a to b, or invalid.
  [[nodiscard]] Halfedge find_halfedge(Vertex a, Vertex b) const;

  // -- modification ------------------------------------------------------------------
  Vertex add_vertex(const Vec3& p);

  /// True when the interior edge e can be flipped without creating a duplicate edge
  /// or a degenerate configuration.
  [[nodiscard]] bool is_flip_ok(Edge e) const;
  /// Flips interior edge e (requires is_flip_ok). Keeps the face and halfedge indices of e.
  void flip(Edge e);
  /// Reserves room for this many vertices, edges and faces in all (growth by split and
  /// add_vertex then does not reallocate).
  void reserve(std::size_t vertices, std::size_t edges, std::size_t faces);
  /// Renumbers the vertices: vertex v becomes new_index[v.idx] (a permutation of
  /// 0..n_vertices()-1; throws InvalidArgument otherwise). Halfedges and faces keep their
  /// indices. For memory locality, e.g. vertices in spatial order.
  void permute_vertices(const std::vector<std::uint32_t>& new_index);
  /// Splits face f 1-to-3 at a new vertex placed at p. Returns the new vertex.
  /// Face f is reused for the triangle containing halfedge(f); two faces are appended.
  Vertex split(Face f, const Vec3& p);
  /// Splits every face at its centroid, with the result (indices included) of
  /// split(Face(i), face_centroid(*this, Face(i))) for i = 0 .. n_faces() - 1 in turn; in
  /// parallel. The uniform step of sqrt3 subdivision.
  void split_all_faces();
  /// The flips of sqrt3's uniform step, in parallel: right after split_all_faces() of a closed
  /// mesh with `old_vertices` vertices and `old_edges` edges in which no two faces share two
  /// edges, flips every old edge, with the result (indices included) of flip(Edge(i)) for
  /// i = 0 .. old_edges - 1 in turn (each of which is then is_flip_ok).
  void flip_split_edges(std::uint32_t old_vertices, std::uint32_t old_edges);
  /// Splits edge e at a new vertex at p: each incident triangle becomes two.
  Vertex split(Edge e, const Vec3& p);

  /// Checks every connectivity invariant; returns an empty string when all hold,
  /// otherwise a description of the first violation. O(n); meant for tests and
  /// opt-in debug checks.
  [[nodiscard]] std::string check_invariants() const;

 private:
  Halfedge new_edge(Vertex from, Vertex to);
  // The links of a face split: f = (a, b, c) with h0 = a -> b becomes f, f1, f2 around v,
  // with the new edges ta = v -> a, tb = v -> b, tc = v -> c (split() and split_all_faces()); it
  // sets the three faces' halfedges and v's (face_halfedge_ must already hold f1 and f2).
  void wire_split(Face f, Face f1, Face f2, Halfedge h0, Halfedge ta, Halfedge tb, Halfedge tc, Vertex v);
  // flip(e) without moving its end vertices' halfedges.
  void relink_flip(Edge e);
  void link(Halfedge h, Halfedge n) {
    next_[h.idx] = n;
    prev_[n.idx] = h;
  }

  std::vector<Vec3> points_;
  std::vector<Halfedge> vertex_halfedge_;
  std::vector<Vertex> to_vertex_;
  std::vector<Halfedge> next_;
  std::vector<Halfedge> prev_;
  std::vector<Face> face_;
  std::vector<Halfedge> face_halfedge_;
};

// -- geometric helpers ----------------------------------------------------------------
[[nodiscard]] Vec3 face_normal(const TriangleMesh& mesh, Face f);  // unit, or zero if degenerate
[[nodiscard]] double face_area(const TriangleMesh& mesh, Face f);
[[nodiscard]] Vec3 face_centroid(const TriangleMesh& mesh, Face f);
[[nodiscard]] double edge_length(const TriangleMesh& mesh, Edge e);

}  // namespace hpdsmt
