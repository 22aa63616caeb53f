// SPDX-License-Identifier: GPL-3.0-or-later
// The local defects topology recovery looks for, on hand-made soups.
#include "hpdsmt/mt/topology_recovery.h"

#include <gtest/gtest.h>

#include "hpdsmt/mesh/procedural.h"

using namespace hpdsmt;

namespace {
TriangleSoup tetrahedron() {
  TriangleSoup s;
  s.points = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  s.triangles = {{0, 2, 1}, {0, 1, 3}, {1, 2, 3}, {0, 3, 2}};
  return s;
}
}  // namespace

TEST(TopologicalDefects, ClosedSurfacesHaveNone) {
  EXPECT_TRUE(topological_defect_vertices(tetrahedron()).empty());
  EXPECT_TRUE(topological_defect_vertices(icosphere(2)).empty());
  EXPECT_TRUE(topological_defect_vertices(torus(2.0, 0.5, 16, 8)).empty());
}

TEST(TopologicalDefects, BoundaryAndUnusedVertices) {
  TriangleSoup s = tetrahedron();
  s.triangles.pop_back();  // open: the edges of face {0, 3, 2} are boundary
  s.points.push_back({5, 5, 5});  // unused
  EXPECT_EQ(topological_defect_vertices(s), (std::vector<std::uint32_t>{0, 2, 3, 4}));
}

TEST(TopologicalDefects, FlippedTriangleAndNonManifoldEdge) {
  TriangleSoup s = tetrahedron();
  s.triangles[2] = {1, 3, 2};  // inconsistent orientation: its edges run the wrong way
  const auto flipped = topological_defect_vertices(s);
  EXPECT_FALSE(flipped.empty());
  TriangleSoup t = tetrahedron();
  t.points.push_back({1, 1, 1});
  t.triangles.push_back({0, 1, 4});  // a third triangle on edge 0-1
  const auto d = topological_defect_vertices(t);
  EXPECT_NE(std::find(d.begin(), d.end(), 0u), d.end());
  EXPECT_NE(std::find(d.begin(), d.end(), 1u), d.end());
}

TEST(TopologicalDefects, TwoFansAtAVertex) {
  // Two tetrahedra sharing only vertex 0: a non-manifold vertex, every edge fine.
  TriangleSoup s = tetrahedron();
  s.points.push_back({0, 0, -1});
  s.points.push_back({-1, 0, 0});
  s.points.push_back({0, -1, 0});
  for (const Triangle& t : tetrahedron().triangles) {
    Triangle u = t;
    for (auto& i : u) {
      if (i != 0) i += 3;
    }
    s.triangles.push_back(u);
  }
  EXPECT_EQ(topological_defect_vertices(s), (std::vector<std::uint32_t>{0}));
}
