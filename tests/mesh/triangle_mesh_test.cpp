// SPDX-License-Identifier: GPL-3.0-or-later
#include "hpdsmt/mesh/triangle_mesh.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <set>

#include "hpdsmt/mesh/exceptions.h"
#include "hpdsmt/mesh/procedural.h"
#include "hpdsmt/mesh/validation.h"

using namespace hpdsmt;

namespace {

long long euler(const TriangleMesh& m) {
  return static_cast<long long>(m.n_vertices()) - m.n_edges() + m.n_faces();
}

std::multiset<std::array<std::uint32_t, 3>> face_sets(const TriangleMesh& m) {
  std::multiset<std::array<std::uint32_t, 3>> out;
  for (Face f : m.faces()) {
    const auto v = m.vertices(f);
    std::array<std::uint32_t, 3> k{v[0].idx, v[1].idx, v[2].idx};
    std::sort(k.begin(), k.end());
    out.insert(k);
  }
  return out;
}

// Every face's normal agrees with the soup's winding: the mesh keeps the input orientation.
void expect_same_winding(const TriangleSoup& soup, const TriangleMesh& m) {
  ASSERT_EQ(soup.triangles.size(), m.n_faces());
  for (Face f : m.faces()) {
    const auto v = m.vertices(f);
    const Triangle& t = soup.triangles[f.idx];
    // Same cyclic order.
    const bool same = (v[0].idx == t[0] && v[1].idx == t[1] && v[2].idx == t[2]) ||
                      (v[0].idx == t[1] && v[1].idx == t[2] && v[2].idx == t[0]) ||
                      (v[0].idx == t[2] && v[1].idx == t[0] && v[2].idx == t[1]);
    ASSERT_TRUE(same) << "face " << f.idx;
  }
}

}  // namespace

TEST(TriangleMesh, ClosedShapesHaveTheirEulerCharacteristic) {
  struct Case {
    const char* name;
    TriangleSoup soup;
    long long chi;
  };
  std::vector<Case> cases;
  cases.push_back({"icosphere", icosphere(2), 2});
  cases.push_back({"torus", torus(2.0, 0.6, 24, 12), 0});
  cases.push_back({"double torus", double_torus(2, 5), -2});
  cases.push_back({"box", box({1.0, 1.0, 0.1}, 0.25), 2});
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    const TriangleMesh m = TriangleMesh::from_soup(c.soup);
    EXPECT_EQ(m.check_invariants(), "");
    EXPECT_EQ(euler(m), c.chi);
    for (Vertex v : m.vertices()) EXPECT_FALSE(m.is_boundary(v));
    expect_same_winding(c.soup, m);
  }
}

TEST(TriangleMesh, OneRingIsClosedAndOrdered) {
  const TriangleMesh m = TriangleMesh::from_soup(icosphere(2));
  for (Vertex v : m.vertices()) {
    const auto ring = m.one_ring(v);
    ASSERT_TRUE(ring.size() == 5 || ring.size() == 6) << ring.size();
    EXPECT_EQ(m.valence(v), ring.size());
    EXPECT_EQ(m.incident_faces(v).size(), ring.size());
    // Consecutive ring vertices are joined by an edge (the ring is a cycle).
    for (std::size_t i = 0; i < ring.size(); ++i) {
      EXPECT_TRUE(m.find_halfedge(ring[i], ring[(i + 1) % ring.size()]).is_valid() ||
                  m.find_halfedge(ring[(i + 1) % ring.size()], ring[i]).is_valid());
    }
  }
}

TEST(TriangleMesh, RandomFlipsKeepInvariants) {
  TriangleMesh m = TriangleMesh::from_soup(torus(2.0, 0.7, 16, 10));
  const auto nv = m.n_vertices();
  const auto ne = m.n_edges();
  const auto nf = m.n_faces();
  std::mt19937 rng(7);
  int flips = 0;
  for (int i = 0; i < 2000; ++i) {
    const Edge e(static_cast<std::uint32_t>(rng() % m.n_edges()));
    if (!m.is_flip_ok(e)) continue;
    m.flip(e);
    ++flips;
  }
  EXPECT_GT(flips, 500);
  EXPECT_EQ(m.check_invariants(), "");
  EXPECT_EQ(m.n_vertices(), nv);
  EXPECT_EQ(m.n_edges(), ne);
  EXPECT_EQ(m.n_faces(), nf);
  const TopologyReport t = analyze_topology(m.to_soup());
  EXPECT_TRUE(t.is_closed_connected_oriented_manifold());
  EXPECT_EQ(t.genus, 1);
}

TEST(TriangleMesh, FlipTwiceRestoresTheFaces) {
  TriangleMesh m = TriangleMesh::from_soup(icosphere(1));
  const auto before = face_sets(m);
  const Edge e(5);
  ASSERT_TRUE(m.is_flip_ok(e));
  m.flip(e);
  EXPECT_NE(face_sets(m), before);
  ASSERT_TRUE(m.is_flip_ok(e));
  m.flip(e);
  EXPECT_EQ(face_sets(m), before);
  EXPECT_EQ(m.check_invariants(), "");
}

TEST(TriangleMesh, FlipRefusedWhereItWouldDuplicateAnEdge) {
  // In a tetrahedron every flip would create an existing edge.
  TriangleSoup s{{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}}, {{0, 2, 1}, {0, 1, 3}, {1, 2, 3}, {0, 3, 2}}};
  const TriangleMesh m = TriangleMesh::from_soup(s);
  for (Edge e : m.edges()) EXPECT_FALSE(m.is_flip_ok(e));
}

TEST(TriangleMesh, FaceSplitAndSqrt3Step) {
  TriangleMesh m = TriangleMesh::from_soup(icosphere(1));
  const auto nf = m.n_faces();
  const auto ne = m.n_edges();
  const auto nv = m.n_vertices();
  // Kobbelt's sqrt3 without smoothing: split every face at its centroid, flip every old edge.
  for (std::uint32_t f = 0; f < nf; ++f) m.split(Face(f), face_centroid(m, Face(f)));
  EXPECT_EQ(m.check_invariants(), "");
  EXPECT_EQ(m.n_faces(), 3 * nf);
  EXPECT_EQ(m.n_vertices(), nv + nf);
  for (std::uint32_t e = 0; e < ne; ++e) {
    ASSERT_TRUE(m.is_flip_ok(Edge(e)));
    m.flip(Edge(e));
  }
  EXPECT_EQ(m.check_invariants(), "");
  EXPECT_EQ(m.n_faces(), 3 * nf);
  // After a sqrt3 step every old vertex keeps its valence and every new vertex has valence 6.
  for (std::uint32_t v = nv; v < m.n_vertices(); ++v) EXPECT_EQ(m.valence(Vertex(v)), 6u);
  for (std::uint32_t v = 0; v < nv; ++v) {
    const auto val = m.valence(Vertex(v));
    EXPECT_TRUE(val == 5 || val == 6);
  }
  EXPECT_EQ(euler(m), 2);
}

TEST(TriangleMesh, EdgeSplitInteriorAndBoundary) {
  TriangleMesh closed = TriangleMesh::from_soup(icosphere(1));
  const auto nf = closed.n_faces();
  for (std::uint32_t e = 0; e < 30; e += 3) {
    const auto ends = closed.vertices(Edge(e));
    closed.split(Edge(e), (closed.position(ends[0]) + closed.position(ends[1])) * 0.5);
    ASSERT_EQ(closed.check_invariants(), "") << "after splitting edge " << e;
  }
  EXPECT_EQ(closed.n_faces(), nf + 20);
  EXPECT_EQ(euler(closed), 2);

  // An open fan: a hexagon around a centre vertex.
  TriangleSoup disk;
  disk.points.push_back({0, 0, 0});
  for (int i = 0; i < 6; ++i) disk.points.push_back({std::cos(i * 1.0471975512), std::sin(i * 1.0471975512), 0});
  for (std::uint32_t i = 0; i < 6; ++i) disk.triangles.push_back({0, 1 + i, 1 + (i + 1) % 6});
  TriangleMesh open = TriangleMesh::from_soup(disk);
  EXPECT_EQ(open.check_invariants(), "");
  EXPECT_FALSE(open.is_boundary(Vertex(0)));
  for (std::uint32_t v = 1; v <= 6; ++v) EXPECT_TRUE(open.is_boundary(Vertex(v)));
  int boundary_splits = 0;
  for (std::uint32_t e = 0; e < open.n_edges(); ++e) {
    if (!open.is_boundary(Edge(e))) continue;
    const auto ends = open.vertices(Edge(e));
    const Vertex v = open.split(Edge(e), (open.position(ends[0]) + open.position(ends[1])) * 0.5);
    ASSERT_EQ(open.check_invariants(), "");
    EXPECT_TRUE(open.is_boundary(v));
    ++boundary_splits;
    break;
  }
  EXPECT_EQ(boundary_splits, 1);
  EXPECT_EQ(open.n_faces(), 7u);
  const TopologyReport t = analyze_topology(open.to_soup());
  EXPECT_EQ(t.boundary_edges, 7u);
  EXPECT_EQ(t.boundary_loops, 1u);
  EXPECT_TRUE(t.manifold);
}

TEST(TriangleMesh, FromSoupRefusesNonManifoldInput) {
  const TriangleSoup tet{{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {1, 1, 1}},
                         {{0, 2, 1}, {0, 1, 3}, {1, 2, 3}, {0, 3, 2}}};
  {
    TriangleSoup s = tet;  // a fifth triangle on edge (0, 1): three triangles share it
    s.triangles.push_back({0, 1, 4});
    EXPECT_THROW(TriangleMesh::from_soup(s), TopologyError);
  }
  {
    TriangleSoup s = tet;  // one triangle flipped
    std::swap(s.triangles[0][0], s.triangles[0][1]);
    EXPECT_THROW(TriangleMesh::from_soup(s), TopologyError);
  }
  {
    TriangleSoup s = tet;
    s.triangles.push_back({0, 0, 1});
    EXPECT_THROW(TriangleMesh::from_soup(s), TopologyError);
  }
  {
    TriangleSoup s = tet;
    s.triangles.push_back({0, 1, 9});
    EXPECT_THROW(TriangleMesh::from_soup(s), TopologyError);
  }
  {
    // Bowtie: two triangles meeting at vertex 0 only.
    TriangleSoup s{{{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {-1, 0, 0}, {-1, -1, 0}}, {{0, 1, 2}, {0, 3, 4}}};
    EXPECT_THROW(TriangleMesh::from_soup(s), TopologyError);
  }
  {
    // Two closed tetrahedra glued at one vertex: interior non-manifold vertex (two fans).
    TriangleSoup s = tet;
    s.points.resize(4);
    const auto base = static_cast<std::uint32_t>(s.points.size());
    s.points.push_back({-1, 0, 0});
    s.points.push_back({0, -1, 0});
    s.points.push_back({0, 0, -1});
    s.triangles.push_back({0, base, base + 1});
    s.triangles.push_back({0, base + 2, base});
    s.triangles.push_back({0, base + 1, base + 2});
    s.triangles.push_back({base, base + 2, base + 1});
    EXPECT_THROW(TriangleMesh::from_soup(s), TopologyError);
  }
}

TEST(TriangleMesh, SplitAllFacesMatchesSplittingInTurn) {
  TriangleSoup open = icosphere(2);
  open.triangles.resize(open.triangles.size() - 7);  // a boundary too
  for (const TriangleSoup& soup : {torus(2.0, 0.6, 24, 12), open}) {
    TriangleMesh one_by_one = TriangleMesh::from_soup(soup);
    TriangleMesh all = one_by_one;
    const std::uint32_t nf = one_by_one.n_faces();
    for (std::uint32_t f = 0; f < nf; ++f) one_by_one.split(Face(f), face_centroid(one_by_one, Face(f)));
    all.split_all_faces();
    EXPECT_EQ(all.check_invariants(), "");
    ASSERT_EQ(all.n_vertices(), one_by_one.n_vertices());
    ASSERT_EQ(all.n_halfedges(), one_by_one.n_halfedges());
    ASSERT_EQ(all.n_faces(), one_by_one.n_faces());
    for (Vertex v : all.vertices()) {
      EXPECT_EQ(all.position(v), one_by_one.position(v));
      EXPECT_EQ(all.halfedge(v), one_by_one.halfedge(v));
    }
    for (Halfedge h : all.halfedges()) {
      EXPECT_EQ(all.to_vertex(h), one_by_one.to_vertex(h));
      EXPECT_EQ(all.next(h), one_by_one.next(h));
      EXPECT_EQ(all.prev(h), one_by_one.prev(h));
      EXPECT_EQ(all.face(h), one_by_one.face(h));
    }
    for (Face f : all.faces()) EXPECT_EQ(all.halfedge(f), one_by_one.halfedge(f));
  }
}

TEST(TriangleMesh, PermuteVerticesKeepsTheSurface) {
  TriangleMesh mesh = TriangleMesh::from_soup(torus(2.0, 0.5, 12, 8));
  const TriangleSoup before = mesh.to_soup();
  const std::uint32_t n = mesh.n_vertices();
  std::vector<std::uint32_t> new_index(n);
  for (std::uint32_t v = 0; v < n; ++v) new_index[v] = (v * 37U + 11U) % n;  // 37 is prime to 96
  ASSERT_EQ(std::set<std::uint32_t>(new_index.begin(), new_index.end()).size(), n);
  mesh.permute_vertices(new_index);
  EXPECT_EQ(mesh.check_invariants(), "");
  const TriangleSoup after = mesh.to_soup();
  ASSERT_EQ(after.triangles.size(), before.triangles.size());
  for (std::size_t f = 0; f < before.triangles.size(); ++f) {
    for (int i = 0; i < 3; ++i) {
      EXPECT_EQ(after.triangles[f][i], new_index[before.triangles[f][i]]);
      EXPECT_EQ(after.points[after.triangles[f][i]], before.points[before.triangles[f][i]]);
    }
  }
  std::vector<std::uint32_t> twice(n, 0);
  EXPECT_THROW(mesh.permute_vertices(twice), InvalidArgument);
  EXPECT_THROW(mesh.permute_vertices({0, 1}), InvalidArgument);
  EXPECT_EQ(mesh.check_invariants(), "");  // refused calls change nothing
}
