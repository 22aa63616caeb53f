// SPDX-License-Identifier: GPL-3.0-or-later
#include "hpdsmt/mesh/triangle_mesh.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_invoke.h>
#include <tbb/parallel_sort.h>

#include <algorithm>
#include <sstream>
#include <tuple>

#include "hpdsmt/mesh/exceptions.h"

namespace hpdsmt {

namespace {

struct DirectedEdgeRecord {
  std::uint32_t lo, hi;   // sorted endpoints
  std::uint32_t corner;   // 3 * face + local index of the halfedge tri[i] -> tri[i+1]
};

}  // namespace

TriangleMesh TriangleMesh::from_soup(const TriangleSoup& soup) {
  TriangleMesh mesh;
  const auto nv = static_cast<std::uint32_t>(soup.points.size());
  const auto nf = static_cast<std::uint32_t>(soup.triangles.size());
  if (soup.points.size() >= Vertex::invalid_index || soup.triangles.size() * 3 >= Halfedge::invalid_index / 2) {
    throw TopologyError("mesh too large for 32-bit handles");
  }
  mesh.points_ = soup.points;
  mesh.vertex_halfedge_.assign(nv, Halfedge());
  mesh.face_halfedge_.assign(nf, Halfedge());

  std::vector<DirectedEdgeRecord> records;
  records.reserve(std::size_t{3} * nf);
  for (std::uint32_t f = 0; f < nf; ++f) {
    const Triangle& t = soup.triangles[f];
    for (unsigned i = 0; i < 3; ++i) {
      if (t[i] >= nv) {
        std::ostringstream msg;
        msg << "triangle " << f << " refers to vertex " << t[i] << " but there are only " << nv << " vertices";
        throw TopologyError(msg.str());
      }
    }
    if (t[0] == t[1] || t[1] == t[2] || t[2] == t[0]) {
      std::ostringstream msg;
      msg << "triangle " << f << " (" << t[0] << ", " << t[1] << ", " << t[2] << ") repeats a vertex";
      throw TopologyError(msg.str());
    }
    for (unsigned i = 0; i < 3; ++i) {
      const std::uint32_t a = t[i];
      const std::uint32_t b = t[(i + 1) % 3];
      records.push_back({std::min(a, b), std::max(a, b), 3 * f + i});
    }
  }
  // Corners are distinct: a total order, the same result from the parallel sort.
  tbb::parallel_sort(records.begin(), records.end(),
                     [](const DirectedEdgeRecord& x, const DirectedEdgeRecord& y) {
                       return std::tie(x.lo, x.hi, x.corner) < std::tie(y.lo, y.hi, y.corner);
                     });

  // corner -> halfedge index
  std::vector<std::uint32_t> corner_halfedge(records.size());
  const std::size_t n_records = records.size();
  std::size_t n_edges = 0;
  for (std::size_t i = 0; i < n_records;) {
    std::size_t j = i + 1;
    while (j < n_records && records[j].lo == records[i].lo && records[j].hi == records[i].hi) ++j;
    if (j - i > 2) {
      std::ostringstream msg;
      msg << "edge (" << records[i].lo << ", " << records[i].hi << ") is shared by " << (j - i)
          << " triangles (non-manifold edge), first triangle " << records[i].corner / 3;
      throw TopologyError(msg.str());
    }
    if (j - i == 2) {
      const auto dir = [&](const DirectedEdgeRecord& r) {
        const Triangle& t = soup.triangles[r.corner / 3];
        return t[r.corner % 3];
      };
      if (dir(records[i]) == dir(records[i + 1])) {
        std::ostringstream msg;
        msg << "triangles " << records[i].corner / 3 << " and " << records[i + 1].corner / 3
            << " disagree on the orientation of their shared edge (" << records[i].lo << ", " << records[i].hi << ")";
        throw TopologyError(msg.str());
      }
      corner_halfedge[records[i + 1].corner] = static_cast<std::uint32_t>(2 * n_edges + 1);
    }
    corner_halfedge[records[i].corner] = static_cast<std::uint32_t>(2 * n_edges);
    ++n_edges;
    i = j;
  }

  const std::size_t nh = 2 * n_edges;
  mesh.to_vertex_.assign(nh, Vertex());
  mesh.next_.assign(nh, Halfedge());
  mesh.prev_.assign(nh, Halfedge());
  mesh.face_.assign(nh, Face());

  for (std::uint32_t f = 0; f < nf; ++f) {
    const Triangle& t = soup.triangles[f];
    std::array<Halfedge, 3> h;
    for (unsigned i = 0; i < 3; ++i) h[i] = Halfedge(corner_halfedge[3 * f + i]);
    for (unsigned i = 0; i < 3; ++i) {
      mesh.to_vertex_[h[i].idx] = Vertex(t[(i + 1) % 3]);
      mesh.to_vertex_[h[i].idx ^ 1U] = Vertex(t[i]);  // provisional for boundary twins
      mesh.face_[h[i].idx] = Face(f);
      mesh.link(h[i], h[(i + 1) % 3]);
      mesh.vertex_halfedge_[t[i]] = h[i];
    }
    mesh.face_halfedge_[f] = h[0];
  }
  // Interior twins got their to_vertex written by their own face, which is the same value.

  // Boundary halfedges: link each to the boundary halfedge leaving its target.
  std::vector<Halfedge> boundary_out(nv, Halfedge());
  for (std::uint32_t hi = 0; hi < nh; ++hi) {
    const Halfedge h(hi);
    if (!mesh.is_boundary(h)) continue;
    const Vertex from = mesh.from_vertex(h);
    if (boundary_out[from.idx].is_valid()) {
      std::ostringstream msg;
      msg << "vertex " << from.idx << " is on two boundary loops at once (non-manifold vertex)";
      throw TopologyError(msg.str());
    }
    boundary_out[from.idx] = h;
    mesh.vertex_halfedge_[from.idx] = h;
  }
  for (std::uint32_t hi = 0; hi < nh; ++hi) {
    const Halfedge h(hi);
    if (!mesh.is_boundary(h)) continue;
    mesh.link(h, boundary_out[mesh.to_vertex(h).idx]);
  }

  // Every vertex must have a single fan: circulating from its halfedge must visit all
  // its incident corners.
  std::vector<std::uint32_t> corner_count(nv, 0);
  for (const Triangle& t : soup.triangles) {
    for (unsigned i = 0; i < 3; ++i) ++corner_count[t[i]];
  }
  for (std::uint32_t v = 0; v < nv; ++v) {
    const Halfedge start = mesh.vertex_halfedge_[v];
    if (!start.is_valid()) continue;
    std::uint32_t faces_seen = 0;
    Halfedge h = start;
    std::size_t guard = 0;
    do {
      if (!mesh.is_boundary(h)) ++faces_seen;
      h = mesh.rotate(h);
      if (++guard > nh) break;
    } while (h != start);
    if (faces_seen != corner_count[v]) {
      std::ostringstream msg;
      msg << "vertex " << v << " joins " << corner_count[v] << " triangles that form more than one fan "
          << "(non-manifold vertex)";
      throw TopologyError(msg.str());
    }
  }
  return mesh;
}

TriangleSoup TriangleMesh::to_soup() const {
  TriangleSoup soup;
  soup.points = points_;
  soup.triangles.reserve(n_faces());
  for (Face f : faces()) {
    const auto v = vertices(f);
    soup.triangles.push_back({v[0].idx, v[1].idx, v[2].idx});
  }
  return soup;
}

std::vector<Halfedge> TriangleMesh::outgoing_halfedges(Vertex v) const {
  std::vector<Halfedge> out;
  const Halfedge start = halfedge(v);
  if (!start.is_valid()) return out;
  Halfedge h = start;
  do {
    out.push_back(h);
    h = rotate(h);
  } while (h != start);
  return out;
}

std::vector<Vertex> TriangleMesh::one_ring(Vertex v) const {
  std::vector<Vertex> ring;
  for (Halfedge h : outgoing_halfedges(v)) ring.push_back(to_vertex(h));
  return ring;
}

std::vector<Face> TriangleMesh::incident_faces(Vertex v) const {
  std::vector<Face> fs;
  for (Halfedge h : outgoing_halfedges(v)) {
    if (!is_boundary(h)) fs.push_back(face(h));
  }
  return fs;
}

std::uint32_t TriangleMesh::valence(Vertex v) const {
  const Halfedge start = halfedge(v);
  if (!start.is_valid()) return 0;
  std::uint32_t n = 0;
  Halfedge h = start;
  do {
    ++n;
    h = rotate(h);
  } while (h != start);
  return n;
}

Halfedge TriangleMesh::find_halfedge(Vertex a, Vertex b) const {
  const Halfedge start = halfedge(a);
  if (!start.is_valid()) return {};
  Halfedge h = start;
  do {
    if (to_vertex(h) == b) return h;
    h = rotate(h);
  } while (h != start);
  return {};
}

void TriangleMesh::reserve(std::size_t vertices, std::size_t edges, std::size_t faces) {
  points_.reserve(vertices);
  vertex_halfedge_.reserve(vertices);
  to_vertex_.reserve(2 * edges);
  next_.reserve(2 * edges);
  prev_.reserve(2 * edges);
  face_.reserve(2 * edges);
  face_halfedge_.reserve(faces);
}

void TriangleMesh::permute_vertices(const std::vector<std::uint32_t>& new_index) {
  const std::uint32_t n = n_vertices();
  if (new_index.size() != n) {
    throw InvalidArgument("permute_vertices: " + std::to_string(new_index.size()) + " indices for " +
                          std::to_string(n) + " vertices");
  }
  std::vector<bool> taken(n, false);
  for (std::uint32_t v = 0; v < n; ++v) {
    const std::uint32_t w = new_index[v];
    if (w >= n || taken[w]) throw InvalidArgument("permute_vertices: not a permutation (index " + std::to_string(w) + ")");
    taken[w] = true;
  }
  // In place, cycle by cycle: no second copy of the arrays (fresh memory, whose first touch
  // is what costs on a virtual machine), and a reserve() made before (room for later
  // additions) is kept.
  std::vector<bool> placed(n, false);
  for (std::uint32_t start = 0; start < n; ++start) {
    if (placed[start]) continue;
    Vec3 point = points_[start];  // the element that goes to new_index[at]
    Halfedge out = vertex_halfedge_[start];
    std::uint32_t at = start;
    do {
      placed[at] = true;
      const std::uint32_t to = new_index[at];
      std::swap(point, points_[to]);
      std::swap(out, vertex_halfedge_[to]);
      at = to;
    } while (at != start);
  }
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, to_vertex_.size(), 65536),
                    [&](const tbb::blocked_range<std::size_t>& r) {
                      for (std::size_t i = r.begin(); i != r.end(); ++i) {
                        Vertex& v = to_vertex_[i];
                        if (v.is_valid()) v = Vertex(new_index[v.idx]);
                      }
                    });
}

Vertex TriangleMesh::add_vertex(const Vec3& p) {
  points_.push_back(p);
  vertex_halfedge_.emplace_back();
  return Vertex(static_cast<std::uint32_t>(points_.size() - 1));
}

Halfedge TriangleMesh::new_edge(Vertex from, Vertex to) {
  const auto h = static_cast<std::uint32_t>(to_vertex_.size());
  to_vertex_.push_back(to);
  to_vertex_.push_back(from);
  for (int i = 0; i < 2; ++i) {  // push_back, not resize: the hot path of sqrt3 stays inline
    next_.emplace_back();
    prev_.emplace_back();
    face_.emplace_back();
  }
  return Halfedge(h);
}

bool TriangleMesh::is_flip_ok(Edge e) const {
  const Halfedge h = halfedge(e, 0);
  const Halfedge o = halfedge(e, 1);
  if (is_boundary(h) || is_boundary(o)) return false;
  const Vertex c = to_vertex(next(h));
  const Vertex d = to_vertex(next(o));
  if (c == d) return false;
  // Valence above 3 at both ends: only the first four outgoing halfedges are looked at.
  const auto more_than_three = [&](Vertex v) {
    Halfedge g = halfedge(v);
    for (int k = 0; k < 3; ++k) {
      g = rotate(g);
      if (g == halfedge(v)) return false;
    }
    return true;
  };
  if (!more_than_three(to_vertex(h)) || !more_than_three(to_vertex(o))) return false;
  return !find_halfedge(c, d).is_valid();
}

void TriangleMesh::flip(Edge e) {
  const Halfedge h0 = halfedge(e, 0);  // a -> b
  const Halfedge o0 = halfedge(e, 1);  // b -> a
  const Vertex a = to_vertex(o0);
  const Vertex b = to_vertex(h0);
  const Halfedge o1 = next(o0);  // a -> d
  const Halfedge h1 = next(h0);  // b -> c
  relink_flip(e);
  if (vertex_halfedge_[a.idx] == h0) vertex_halfedge_[a.idx] = o1;
  if (vertex_halfedge_[b.idx] == o0) vertex_halfedge_[b.idx] = h1;
}

void TriangleMesh::flip_split_edges(std::uint32_t old_vertices, std::uint32_t old_edges) {
  // Each flip writes only the halfedges and faces of its two thirds, and no two old edges
  // share a third; the only shared state, an old vertex's halfedge, is mended afterwards.
  tbb::parallel_for(tbb::blocked_range<std::uint32_t>(0, old_edges, 4096),
                    [&](const tbb::blocked_range<std::uint32_t>& r) {
                      for (std::uint32_t i = r.begin(); i != r.end(); ++i) relink_flip(Edge(i));
                    });
  // flip(e) moves v's halfedge from h0 = a -> b to o1 = a -> d (for a; from o0 to h1 for b),
  // and that is prev(h0) (prev(o0)) once e is flipped. An old vertex's halfedge is an old
  // halfedge (split_all_faces does not change it) and no flip makes it one again, so it
  // moves exactly once.
  tbb::parallel_for(tbb::blocked_range<std::uint32_t>(0, old_vertices, 4096),
                    [&](const tbb::blocked_range<std::uint32_t>& r) {
                      for (std::uint32_t v = r.begin(); v != r.end(); ++v) {
                        Halfedge& h = vertex_halfedge_[v];
                        if (h.is_valid() && h.idx < 2 * old_edges) h = prev(h);
                      }
                    });
}

void TriangleMesh::relink_flip(Edge e) {
  const Halfedge h0 = halfedge(e, 0);  // a -> b
  const Halfedge h1 = next(h0);        // b -> c
  const Halfedge h2 = next(h1);        // c -> a
  const Halfedge o0 = halfedge(e, 1);  // b -> a
  const Halfedge o1 = next(o0);        // a -> d
  const Halfedge o2 = next(o1);        // d -> b
  const Vertex c = to_vertex(h1);
  const Vertex d = to_vertex(o1);
  const Face fh = face(h0);
  const Face fo = face(o0);

  // New faces: fh = (d -> c, c -> a, a -> d), fo = (c -> d, d -> b, b -> c).
  to_vertex_[h0.idx] = c;
  to_vertex_[o0.idx] = d;
  link(h0, h2);
  link(h2, o1);
  link(o1, h0);
  link(o0, o2);
  link(o2, h1);
  link(h1, o0);
  face_[o1.idx] = fh;
  face_[h1.idx] = fo;
  face_halfedge_[fh.idx] = h0;
  face_halfedge_[fo.idx] = o0;
}

void TriangleMesh::wire_split(Face f, Face f1, Face f2, Halfedge h0, Halfedge ta, Halfedge tb, Halfedge tc,
                              Vertex v) {
  const Halfedge h1 = next(h0);  // b -> c (h0 = a -> b still links to it)
  const Halfedge h2 = next(h1);  // c -> a
  face_halfedge_[f1.idx] = h1;
  face_halfedge_[f2.idx] = h2;
  // For x in {a, b, c}: t_x = v -> x, and its twin f_x = x -> v.
  const Halfedge fa = opposite(ta);
  const Halfedge fb = opposite(tb);
  const Halfedge fc = opposite(tc);
  // f  = (a -> b, b -> v, v -> a)
  link(h0, fb);
  link(fb, ta);
  link(ta, h0);
  face_[fb.idx] = f;
  face_[ta.idx] = f;
  // f1 = (b -> c, c -> v, v -> b)
  link(h1, fc);
  link(fc, tb);
  link(tb, h1);
  face_[h1.idx] = f1;
  face_[fc.idx] = f1;
  face_[tb.idx] = f1;
  // f2 = (c -> a, a -> v, v -> c)
  link(h2, fa);
  link(fa, tc);
  link(tc, h2);
  face_[h2.idx] = f2;
  face_[fa.idx] = f2;
  face_[tc.idx] = f2;
  face_halfedge_[f.idx] = h0;
  vertex_halfedge_[v.idx] = ta;
}

Vertex TriangleMesh::split(Face f, const Vec3& p) {
  const auto [a, b, c] = vertices(f);  // from halfedge(f) = a -> b
  const Vertex v = add_vertex(p);
  // For x in {a, b, c}: t_x = v -> x.
  const Halfedge ta = new_edge(v, a);
  const Halfedge tb = new_edge(v, b);
  const Halfedge tc = new_edge(v, c);
  const auto f1 = Face(n_faces());
  const auto f2 = Face(n_faces() + 1);
  face_halfedge_.resize(face_halfedge_.size() + 2);
  wire_split(f, f1, f2, halfedge(f), ta, tb, tc, v);
  return v;
}

void TriangleMesh::split_all_faces() {
  const std::uint32_t nv = n_vertices();
  const std::uint32_t nh = n_halfedges();
  const std::uint32_t nf = n_faces();
  if (std::size_t{nv} + nf >= Vertex::invalid_index ||
      std::size_t{nh} + 6 * std::size_t{nf} >= Halfedge::invalid_index) {
    throw TopologyError("split_all_faces: mesh too large for 32-bit handles");
  }
  // The arrays grow side by side: their first writes (page faults, for a large mesh most of
  // the step's time) then run on every core.
  tbb::parallel_invoke([&] { points_.resize(nv + nf); }, [&] { vertex_halfedge_.resize(nv + nf); },
                       [&] { to_vertex_.resize(nh + 6 * nf); }, [&] { next_.resize(nh + 6 * nf); },
                       [&] { prev_.resize(nh + 6 * nf); }, [&] { face_.resize(nh + 6 * nf); },
                       [&] { face_halfedge_.resize(3 * nf); });
  // Face i touches only its own halfedges, its new ones and its new vertex, all at indices
  // fixed by i: the same writes as split(Face(i), centroid) for i = 0, 1, ... in turn.
  const auto split_range = [&](const tbb::blocked_range<std::uint32_t>& r) {
    for (std::uint32_t i = r.begin(); i != r.end(); ++i) {
      const Face f(i);
      const auto [a, b, c] = vertices(f);  // from halfedge(f) = a -> b
      const Vertex v(nv + i);
      points_[v.idx] = (position(a) + position(b) + position(c)) / 3.0;  // face_centroid
      const Halfedge ta(nh + 6 * i);  // v -> a, then v -> b and v -> c (new_edge's order)
      const Halfedge tb(nh + 6 * i + 2);
      const Halfedge tc(nh + 6 * i + 4);
      const Halfedge fa = opposite(ta);
      const Halfedge fb = opposite(tb);
      const Halfedge fc = opposite(tc);
      to_vertex_[ta.idx] = a;
      to_vertex_[fa.idx] = v;
      to_vertex_[tb.idx] = b;
      to_vertex_[fb.idx] = v;
      to_vertex_[tc.idx] = c;
      to_vertex_[fc.idx] = v;
      wire_split(f, Face(nf + 2 * i), Face(nf + 2 * i + 1), halfedge(f), ta, tb, tc, v);
    }
  };
  tbb::parallel_for(tbb::blocked_range<std::uint32_t>(0, nf, 4096), split_range);
}

Vertex TriangleMesh::split(Edge e, const Vec3& p) {
  const Halfedge h0 = halfedge(e, 0);  // a -> b
  const Halfedge o0 = halfedge(e, 1);  // b -> a
  const Vertex a = to_vertex(o0);
  const Vertex b = to_vertex(h0);
  const Vertex v = add_vertex(p);

  // h0 becomes a -> v; the new edge (v, b) has n0 = v -> b and n1 = b -> v.
  const Halfedge n0 = new_edge(v, b);
  const Halfedge n1 = opposite(n0);
  to_vertex_[h0.idx] = v;
  // o0 stays b -> a but will become v -> a: its origin moves, which is n1's target.

  const bool h_boundary = is_boundary(h0);
  const bool o_boundary = is_boundary(o0);

  if (!h_boundary) {
    // face (a -> b, b -> c, c -> a) becomes (a -> v, v -> c, c -> a) and (v -> b, b -> c, c -> v).
    const Halfedge h1 = next(h0);
    const Halfedge h2 = next(h1);
    const Vertex c = to_vertex(h1);
    const Face fh = face(h0);
    const Halfedge m0 = new_edge(v, c);  // v -> c
    const Halfedge m1 = opposite(m0);    // c -> v
    const auto fnew = Face(n_faces());
    face_halfedge_.push_back(n0);
    link(h0, m0);
    link(m0, h2);
    link(h2, h0);
    face_[m0.idx] = fh;
    link(n0, h1);
    link(h1, m1);
    link(m1, n0);
    face_[n0.idx] = fnew;
    face_[h1.idx] = fnew;
    face_[m1.idx] = fnew;
    face_halfedge_[fh.idx] = h0;
  } else {
    // boundary chain ... -> a -> b -> ... becomes a -> v -> b.
    const Halfedge after = next(h0);
    link(h0, n0);
    link(n0, after);
  }

  if (!o_boundary) {
    // face (b -> a, a -> d, d -> b) becomes (v -> a, a -> d, d -> v) and (b -> v, v -> d, d -> b).
    const Halfedge o1 = next(o0);
    const Halfedge o2 = next(o1);
    const Vertex d = to_vertex(o1);
    const Face fo = face(o0);
    const Halfedge k0 = new_edge(v, d);  // v -> d
    const Halfedge k1 = opposite(k0);    // d -> v
    const auto fnew = Face(n_faces());
    face_halfedge_.push_back(n1);
    link(o0, o1);
    link(o1, k1);
    link(k1, o0);
    face_[k1.idx] = fo;
    link(n1, k0);
    link(k0, o2);
    link(o2, n1);
    face_[n1.idx] = fnew;
    face_[k0.idx] = fnew;
    face_[o2.idx] = fnew;
    face_halfedge_[fo.idx] = o0;
  } else {
    // boundary chain ... -> b -> a -> ... becomes b -> v -> a.
    const Halfedge before = prev(o0);
    link(before, n1);
    link(n1, o0);
  }

  if (vertex_halfedge_[b.idx] == o0) vertex_halfedge_[b.idx] = n1;
  vertex_halfedge_[v.idx] = (o_boundary ? o0 : (h_boundary ? n0 : o0));
  (void)a;
  return v;
}

std::string TriangleMesh::check_invariants() const {
  std::ostringstream msg;
  const std::uint32_t nh = n_halfedges();
  for (std::uint32_t i = 0; i < nh; ++i) {
    const Halfedge h(i);
    if (!next(h).is_valid() || !prev(h).is_valid()) {
      msg << "halfedge " << i << " has no next/prev";
      return msg.str();
    }
    if (prev(next(h)) != h || next(prev(h)) != h) {
      msg << "halfedge " << i << ": next/prev are not inverse";
      return msg.str();
    }
    if (to_vertex(h) == from_vertex(h)) {
      msg << "halfedge " << i << " is a loop";
      return msg.str();
    }
    if (from_vertex(next(h)) != to_vertex(h)) {
      msg << "halfedge " << i << ": next does not start where it ends";
      return msg.str();
    }
    if (face(next(h)) != face(h)) {
      msg << "halfedge " << i << ": next lies in another face";
      return msg.str();
    }
    if (is_boundary(h) && is_boundary(opposite(h))) {
      msg << "edge " << i / 2 << " has no face on either side";
      return msg.str();
    }
  }
  for (Face f : faces()) {
    const Halfedge h = halfedge(f);
    if (face(h) != f || next(next(next(h))) != h) {
      msg << "face " << f.idx << " is not a triangle of its halfedge";
      return msg.str();
    }
  }
  for (Vertex v : vertices()) {
    const Halfedge h = halfedge(v);
    if (!h.is_valid()) continue;
    if (from_vertex(h) != v) {
      msg << "vertex " << v.idx << ": its halfedge does not leave it";
      return msg.str();
    }
    // One fan and, on the boundary, the stored halfedge is the boundary one.
    std::uint32_t boundary_count = 0;
    Halfedge g = h;
    std::uint32_t guard = 0;
    do {
      if (is_boundary(g)) ++boundary_count;
      g = rotate(g);
      if (++guard > nh) {
        msg << "vertex " << v.idx << ": rotation does not close";
        return msg.str();
      }
    } while (g != h);
    if (boundary_count > 1 || (boundary_count == 1 && !is_boundary(h))) {
      msg << "vertex " << v.idx << ": bad boundary fan";
      return msg.str();
    }
  }
  // Every halfedge must be reached by the rotation around its origin.
  std::vector<char> seen(nh, 0);
  for (Vertex v : vertices()) {
    for (Halfedge h : outgoing_halfedges(v)) seen[h.idx] = 1;
  }
  for (std::uint32_t i = 0; i < nh; ++i) {
    if (!seen[i]) {
      msg << "halfedge " << i << " is not reached from its origin vertex (several fans)";
      return msg.str();
    }
  }
  return {};
}

Vec3 face_normal(const TriangleMesh& mesh, Face f) {
  const auto v = mesh.vertices(f);
  const Vec3& a = mesh.position(v[0]);
  return normalized(cross(mesh.position(v[1]) - a, mesh.position(v[2]) - a));
}

double face_area(const TriangleMesh& mesh, Face f) {
  const auto v = mesh.vertices(f);
  const Vec3& a = mesh.position(v[0]);
  return 0.5 * norm(cross(mesh.position(v[1]) - a, mesh.position(v[2]) - a));
}

Vec3 face_centroid(const TriangleMesh& mesh, Face f) {
  const auto v = mesh.vertices(f);
  return (mesh.position(v[0]) + mesh.position(v[1]) + mesh.position(v[2])) / 3.0;
}

double edge_length(const TriangleMesh& mesh, Edge e) {
  const auto v = mesh.vertices(e);
  return distance(mesh.position(v[0]), mesh.position(v[1]));
}

}  // namespace hpdsmt
