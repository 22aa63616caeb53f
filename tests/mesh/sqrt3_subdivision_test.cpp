// SPDX-License-Identifier: GPL-3.0-or-later
#include "hpdsmt/mesh/sqrt3_subdivision.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <iostream>
#include <numbers>
#include <string>
#include <vector>

#include <tbb/task_arena.h>

#include "hpdsmt/mesh/exceptions.h"
#include "hpdsmt/mesh/procedural.h"

using namespace hpdsmt;

namespace {

long long euler(const TriangleMesh& m) {
  return static_cast<long long>(m.n_vertices()) - m.n_edges() + m.n_faces();
}

double min_angle_degrees(const TriangleMesh& m) {
  double best = 180.0;
  for (Face f : m.faces()) {
    const auto v = m.vertices(f);
    for (int i = 0; i < 3; ++i) {
      const Vec3 a = m.position(v[static_cast<std::size_t>(i)]);
      const Vec3 b = m.position(v[static_cast<std::size_t>((i + 1) % 3)]);
      const Vec3 c = m.position(v[static_cast<std::size_t>((i + 2) % 3)]);
      const double cosine = dot(normalized(b - a), normalized(c - a));
      best = std::min(best, std::acos(std::clamp(cosine, -1.0, 1.0)) * 180.0 / std::numbers::pi);
    }
  }
  return best;
}

std::vector<Vec3> centroids(const TriangleMesh& m) {
  std::vector<Vec3> out;
  for (Face f : m.faces()) out.push_back(face_centroid(m, f));
  return out;
}

// Everything a uniform step must satisfy on a closed mesh.
void check_uniform_step(const TriangleSoup& soup, const std::string& name) {
  SCOPED_TRACE(name);
  TriangleMesh m = TriangleMesh::from_soup(soup);
  ASSERT_EQ(m.check_invariants(), "");
  const std::uint32_t nv = m.n_vertices();
  const std::uint32_t ne = m.n_edges();
  const std::uint32_t nf = m.n_faces();
  const long long chi = euler(m);
  std::vector<std::uint32_t> valence;
  for (Vertex v : m.vertices()) valence.push_back(m.valence(v));
  const std::vector<Vec3> centre = centroids(m);

  const Sqrt3Result r = sqrt3_subdivide(m);
  EXPECT_EQ(m.check_invariants(), "");
  EXPECT_EQ(m.n_faces(), 3 * nf);
  EXPECT_EQ(m.n_vertices(), nv + nf);
  EXPECT_EQ(m.n_edges(), ne + 3 * nf);
  EXPECT_EQ(euler(m), chi);
  EXPECT_EQ(r.flipped_edges, ne);
  EXPECT_EQ(r.unflipped_edges, 0u);
  ASSERT_EQ(r.new_vertices.size(), nf);
  ASSERT_EQ(r.vertex_face.size(), nf);
  for (Vertex v : m.vertices()) {
    if (v.idx < nv) {
      EXPECT_EQ(m.valence(v), valence[v.idx]) << "old vertex " << v.idx;
    } else {
      EXPECT_EQ(m.valence(v), 6u) << "new vertex " << v.idx;
    }
  }
  for (std::size_t i = 0; i < nf; ++i) {
    EXPECT_EQ(r.new_vertices[i].idx, nv + i);
    EXPECT_EQ(m.position(r.new_vertices[i]), centre[r.vertex_face[i].idx]);
  }
  // Every new triangle is flipped: one old vertex and the centroids of the two old faces
  // around one of its edges, so each old face is a parent of 6 new triangles (2 per edge).
  ASSERT_EQ(r.parent_faces.size(), m.n_faces());
  std::vector<int> children(nf, 0);
  for (Face f : m.faces()) {
    const auto& p = r.parent_faces[f.idx];
    ASSERT_TRUE(p[0].is_valid() && p[1].is_valid());
    EXPECT_LT(p[0], p[1]);
    ++children[p[0].idx];
    ++children[p[1].idx];
    int old_corners = 0;
    for (Vertex v : m.vertices(f)) old_corners += v.idx < nv ? 1 : 0;
    EXPECT_EQ(old_corners, 1);
  }
  for (std::uint32_t f = 0; f < nf; ++f) EXPECT_EQ(children[f], 6) << "old face " << f;
}

TriangleSoup hexagon_fan() {
  TriangleSoup disk;
  disk.points.push_back({0, 0, 0});
  for (int i = 0; i < 6; ++i) {
    const double a = i * std::numbers::pi / 3.0;
    disk.points.push_back({std::cos(a), std::sin(a), 0});
  }
  for (std::uint32_t i = 0; i < 6; ++i) disk.triangles.push_back({0, 1 + i, 1 + (i + 1) % 6});
  return disk;
}

// A uniform step on an open mesh: boundary edges stay as they are, interior ones flip.
void check_open_step(const TriangleSoup& soup, const std::string& name) {
  SCOPED_TRACE(name);
  TriangleMesh m = TriangleMesh::from_soup(soup);
  ASSERT_EQ(m.check_invariants(), "");
  const std::uint32_t nv = m.n_vertices();
  const std::uint32_t ne = m.n_edges();
  const std::uint32_t nf = m.n_faces();
  const long long chi = euler(m);
  std::vector<std::array<Vertex, 2>> ends;
  std::size_t boundary = 0;
  for (Edge e : m.edges()) {
    ends.push_back(m.vertices(e));
    boundary += m.is_boundary(e) ? 1 : 0;
  }
  ASSERT_GT(boundary, 0u);

  const Sqrt3Result r = sqrt3_subdivide(m);
  EXPECT_EQ(m.check_invariants(), "");
  EXPECT_EQ(m.n_faces(), 3 * nf);
  EXPECT_EQ(m.n_vertices(), nv + nf);
  EXPECT_EQ(m.n_edges(), ne + 3 * nf);
  EXPECT_EQ(euler(m), chi);
  EXPECT_EQ(r.flipped_edges, ne - boundary);
  std::size_t boundary_after = 0;
  for (std::uint32_t e = 0; e < ne; ++e) {
    if (m.is_boundary(Edge(e))) {
      ++boundary_after;
      EXPECT_EQ(m.vertices(Edge(e)), ends[e]) << "boundary edge " << e << " moved";
    } else {
      const auto v = m.vertices(Edge(e));
      EXPECT_TRUE(v[0].idx >= nv && v[1].idx >= nv) << "interior edge " << e << " not flipped";
    }
  }
  EXPECT_EQ(boundary_after, boundary);
  for (std::uint32_t e = ne; e < m.n_edges(); ++e) EXPECT_FALSE(m.is_boundary(Edge(e)));
  // Thirds next to the boundary were not flipped: they lie in one old face.
  for (Face f : m.faces()) {
    const auto& p = r.parent_faces[f.idx];
    bool on_boundary = false;
    const Halfedge h0 = m.halfedge(f);
    for (Halfedge h : {h0, m.next(h0), m.next(m.next(h0))}) on_boundary |= m.is_boundary(TriangleMesh::opposite(h));
    EXPECT_EQ(p[1].is_valid(), !on_boundary) << "face " << f.idx;
  }
}

}  // namespace

TEST(Sqrt3Subdivision, UniformStepOnClosedShapes) {
  check_uniform_step(icosphere(2), "icosphere");
  check_uniform_step(torus(3.0, 1.0, 24, 12), "torus");
  check_uniform_step(double_torus(2, 10), "double torus");
}

TEST(Sqrt3Subdivision, TwoStepsOnIcosphere) {
  TriangleMesh m = TriangleMesh::from_soup(icosphere(1));
  const std::uint32_t nf = m.n_faces();
  const double before = min_angle_degrees(m);
  const Sqrt3Result first = sqrt3_subdivide(m);
  const double after_one = min_angle_degrees(m);
  const std::vector<Vec3> centre = centroids(m);
  const Sqrt3Result second = sqrt3_subdivide(m);
  const double after_two = min_angle_degrees(m);
  EXPECT_EQ(m.check_invariants(), "");
  EXPECT_EQ(m.n_faces(), 9 * nf);
  EXPECT_EQ(euler(m), 2);
  for (std::size_t i = 0; i < second.new_vertices.size(); ++i) {
    EXPECT_EQ(m.position(second.new_vertices[i]), centre[second.vertex_face[i].idx]);
  }
  std::cout << "[ sqrt3    ] icosphere(1) min angle: " << before << " deg, after one step " << after_one
            << ", after two " << after_two << "\n";
  // Measured: 55.6 deg, then 55.2 after one step and 53.3 after two: a regular planar
  // triangulation maps to a regular one, so only the curvature distorts the angles.
  EXPECT_GT(after_one, 50.0);
  EXPECT_GT(after_two, 48.0);
}

// Without parent records (the dense mesh of build_mt) the step gives the same mesh, also
// after a permutation of the vertices into a mesh with room reserved (the arrays then grow in
// parallel into memory reserved before, and keep that room through permute_vertices).
TEST(Sqrt3Subdivision, WithoutParentsTheSameMesh) {
  const TriangleSoup soup = torus(3.0, 1.0, 24, 12);
  TriangleMesh with = TriangleMesh::from_soup(soup);
  TriangleMesh without = TriangleMesh::from_soup(soup);
  without.reserve(4 * without.n_vertices(), 40 * without.n_edges(), 40 * without.n_faces());
  for (int step = 0; step < 2; ++step) {
    const Sqrt3Result a = sqrt3_subdivide(with);
    const Sqrt3Result b = sqrt3_subdivide(without, /*record_parents=*/false);
    EXPECT_EQ(a.parent_faces.size(), with.n_faces());
    EXPECT_TRUE(b.parent_faces.empty());
    EXPECT_EQ(a.new_vertices, b.new_vertices);
    EXPECT_EQ(a.flipped_edges, b.flipped_edges);
  }
  EXPECT_EQ(without.check_invariants(), "");
  EXPECT_EQ(with.to_soup().triangles, without.to_soup().triangles);
  EXPECT_EQ(with.positions(), without.positions());
  // Permuted and refined once more: the same mesh up to the vertex numbering.
  std::vector<std::uint32_t> order(with.n_vertices());
  for (std::uint32_t v = 0; v < order.size(); ++v) order[v] = static_cast<std::uint32_t>(order.size()) - 1 - v;
  with.permute_vertices(order);
  without.permute_vertices(order);
  (void)sqrt3_subdivide(with);
  (void)sqrt3_subdivide(without, false);
  EXPECT_EQ(without.check_invariants(), "");
  EXPECT_EQ(with.to_soup().triangles, without.to_soup().triangles);
  EXPECT_EQ(euler(without), 0);
}

TEST(Sqrt3Subdivision, OpenMeshesKeepTheirBoundary) {
  check_open_step(hexagon_fan(), "hexagon fan");
  TriangleSoup open_box = box({1.0, 1.0, 1.0}, 0.5);
  open_box.triangles.erase(open_box.triangles.begin());
  check_open_step(open_box, "box without a triangle");
  // A single triangle: nothing to flip.
  TriangleSoup one{{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}, {{0, 1, 2}}};
  check_open_step(one, "one triangle");
}

TEST(Sqrt3Subdivision, AdaptiveRefinementOfAPatch) {
  TriangleMesh m = TriangleMesh::from_soup(icosphere(3));
  const Vec3 centre = m.position(Vertex(0));
  std::vector<Face> patch;
  for (Face f : m.faces()) {
    if (distance(face_centroid(m, f), centre) < 0.5) patch.push_back(f);
  }
  ASSERT_GT(patch.size(), 20u);
  ASSERT_LT(patch.size(), m.n_faces() / 4);

  for (int round = 0; round < 2; ++round) {
    SCOPED_TRACE("round " + std::to_string(round));
    const std::uint32_t nv = m.n_vertices();
    const std::uint32_t ne = m.n_edges();
    const std::uint32_t nf = m.n_faces();
    std::vector<bool> in_patch(nf, false);
    for (Face f : patch) in_patch[f.idx] = true;
    std::vector<std::array<Vertex, 3>> corners;
    for (Face f : m.faces()) corners.push_back(m.vertices(f));
    std::vector<std::array<Vertex, 2>> ends;
    std::vector<int> refined_sides;
    for (Edge e : m.edges()) {
      ends.push_back(m.vertices(e));
      int sides = 0;
      for (unsigned i = 0; i < 2; ++i) sides += in_patch[m.face(TriangleMesh::halfedge(e, i)).idx] ? 1 : 0;
      refined_sides.push_back(sides);
    }
    const std::size_t both = static_cast<std::size_t>(std::count(refined_sides.begin(), refined_sides.end(), 2));
    const std::size_t mixed = static_cast<std::size_t>(std::count(refined_sides.begin(), refined_sides.end(), 1));
    ASSERT_GT(mixed, 0u);
    const auto r_count = static_cast<std::uint32_t>(patch.size());

    const Sqrt3Result r = sqrt3_refine(m, patch);
    EXPECT_EQ(m.check_invariants(), "");
    EXPECT_EQ(euler(m), 2);
    EXPECT_EQ(m.n_vertices(), nv + r_count);
    EXPECT_EQ(m.n_edges(), ne + 3 * r_count);
    EXPECT_EQ(m.n_faces(), nf + 2 * r_count);
    EXPECT_EQ(r.flipped_edges, both);
    EXPECT_EQ(r.unflipped_edges, 0u);
    for (std::uint32_t f = 0; f < nf; ++f) {
      if (in_patch[f]) continue;
      EXPECT_EQ(m.vertices(Face(f)), corners[f]) << "unrefined face " << f << " changed";
      EXPECT_EQ(r.parent_faces[f][0], Face(f));
      EXPECT_FALSE(r.parent_faces[f][1].is_valid());
    }
    for (std::uint32_t e = 0; e < ne; ++e) {
      if (refined_sides[e] == 2) {
        const auto v = m.vertices(Edge(e));
        EXPECT_TRUE(v[0].idx >= nv && v[1].idx >= nv) << "edge " << e << " inside the patch not flipped";
      } else {
        EXPECT_EQ(m.vertices(Edge(e)), ends[e]) << "edge " << e << " outside the patch flipped";
      }
    }

    // The next patch: every face lying over the old patch.
    std::vector<Face> next_patch;
    for (Face f : m.faces()) {
      const auto& p = r.parent_faces[f.idx];
      if (in_patch[p[0].idx]) {
        if (p[1].is_valid()) {
          EXPECT_TRUE(in_patch[p[1].idx]);
        }
        next_patch.push_back(f);
      }
    }
    EXPECT_EQ(next_patch.size(), 3 * patch.size());
    // Informative only: the thirds along the patch border are not flipped, so they stay thin.
    std::cout << "[ sqrt3    ] adaptive round " << round << ": min angle " << min_angle_degrees(m) << " deg\n";
    patch = next_patch;
  }
}

TEST(Sqrt3Subdivision, RefineRejectsBadFaceLists) {
  TriangleMesh m = TriangleMesh::from_soup(icosphere(0));
  EXPECT_THROW(sqrt3_refine(m, {Face(3), Face(3)}), InvalidArgument);
  EXPECT_THROW(sqrt3_refine(m, {Face(20)}), InvalidArgument);
  EXPECT_THROW(sqrt3_refine(m, {Face()}), InvalidArgument);
  EXPECT_EQ(m.n_faces(), 20u);
  const Sqrt3Result nothing = sqrt3_refine(m, {});
  EXPECT_EQ(m.n_faces(), 20u);
  EXPECT_EQ(nothing.flipped_edges, 0u);
  EXPECT_EQ(m.check_invariants(), "");
}

TEST(Sqrt3Subdivision, SingleFaceRefinementIsAPlainSplit) {
  TriangleMesh m = TriangleMesh::from_soup(icosphere(1));
  const Sqrt3Result r = sqrt3_refine(m, {Face(7)});
  EXPECT_EQ(m.check_invariants(), "");
  EXPECT_EQ(r.flipped_edges, 0u);
  ASSERT_EQ(r.new_vertices.size(), 1u);
  EXPECT_EQ(m.valence(r.new_vertices[0]), 3u);
  EXPECT_EQ(r.vertex_face[0], Face(7));
}

// The uniform step flips its old edges in parallel (flip_split_edges); it must leave the mesh
// exactly as flipping them one by one in index order does: every vertex's, halfedge's and
// face's links equal, in TBB arenas of 1, 2 and 4 threads.
TEST(Sqrt3Subdivision, ParallelFlipsAreTheOneByOneFlips) {
  const auto one_by_one = [](TriangleMesh m) {
    const std::uint32_t old_edges = m.n_edges();
    m.split_all_faces();
    for (std::uint32_t i = 0; i < old_edges; ++i) {
      EXPECT_TRUE(m.is_flip_ok(Edge(i))) << "edge " << i;
      m.flip(Edge(i));
    }
    return m;
  };
  const auto expect_same = [](const TriangleMesh& a, const TriangleMesh& b, const std::string& what) {
    ASSERT_EQ(a.n_vertices(), b.n_vertices()) << what;
    ASSERT_EQ(a.n_halfedges(), b.n_halfedges()) << what;
    ASSERT_EQ(a.n_faces(), b.n_faces()) << what;
    std::size_t differing = 0;
    for (Vertex v : a.vertices()) {
      differing += a.halfedge(v) != b.halfedge(v) || !(a.position(v) == b.position(v)) ? 1 : 0;
    }
    for (Halfedge h : a.halfedges()) {
      differing += a.next(h) != b.next(h) || a.prev(h) != b.prev(h) || a.to_vertex(h) != b.to_vertex(h) ||
                           a.face(h) != b.face(h)
                       ? 1
                       : 0;
    }
    for (Face f : a.faces()) differing += a.halfedge(f) != b.halfedge(f) ? 1 : 0;
    EXPECT_EQ(differing, 0U) << what;
    EXPECT_EQ(a.check_invariants(), "") << what;
  };
  const std::vector<std::pair<std::string, TriangleSoup>> shapes = {
      {"icosphere", icosphere(3)}, {"torus", torus(3.0, 1.0, 40, 16)}, {"double torus", double_torus(3, 10)}};
  for (const auto& [name, soup] : shapes) {
    const TriangleMesh input = TriangleMesh::from_soup(soup);
    const TriangleMesh expected = one_by_one(input);
    for (const int threads : {1, 2, 4}) {
      tbb::task_arena arena(threads);
      TriangleMesh m = input;
      Sqrt3Result r;
      arena.execute([&] { r = sqrt3_subdivide(m); });
      EXPECT_EQ(r.flipped_edges, input.n_edges()) << name;
      EXPECT_EQ(r.unflipped_edges, 0U) << name;
      expect_same(m, expected, name + ", " + std::to_string(threads) + " threads");
    }
  }
}
