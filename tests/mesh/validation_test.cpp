// SPDX-License-Identifier: GPL-3.0-or-later
#include "hpdsmt/mesh/validation.h"

#include <gtest/gtest.h>

#include "hpdsmt/mesh/exceptions.h"
#include "hpdsmt/mesh/procedural.h"

using namespace hpdsmt;

TEST(Validation, ClosedShapesOfKnownGenus) {
  const TopologyReport s = analyze_topology(icosphere(3));
  EXPECT_TRUE(s.is_closed_connected_oriented_manifold());
  EXPECT_EQ(s.genus, 0);
  EXPECT_EQ(s.euler_characteristic, 2);
  EXPECT_EQ(s.components, 1u);
  EXPECT_EQ(s.triangles, 20u * 64u);
  EXPECT_EQ(s.edges, 30u * 64u);
  EXPECT_NEAR(s.bbox_diagonal, 2.0 * std::sqrt(3.0), 0.3);

  const TopologyReport t = analyze_topology(torus(3.0, 1.0, 20, 10));
  EXPECT_TRUE(t.is_closed_connected_oriented_manifold());
  EXPECT_EQ(t.genus, 1);

  const TopologyReport d = analyze_topology(double_torus(2, 3));
  EXPECT_TRUE(d.is_closed_connected_oriented_manifold());
  EXPECT_EQ(d.genus, 2);
  EXPECT_TRUE(d.contract_violations().empty());
}

TEST(Validation, OpenMeshReportsItsBoundary) {
  TriangleSoup s = icosphere(2);
  s.triangles.erase(s.triangles.begin() + 10);
  s.triangles.erase(s.triangles.begin() + 100);
  const TopologyReport r = analyze_topology(s);
  EXPECT_FALSE(r.closed);
  EXPECT_EQ(r.boundary_edges, 6u);
  EXPECT_EQ(r.boundary_loops, 2u);
  EXPECT_TRUE(r.manifold);
  EXPECT_FALSE(r.genus.has_value());
  EXPECT_EQ(r.euler_characteristic, 0);
  ASSERT_TRUE(r.first_boundary_vertex.has_value());
  EXPECT_THROW(require_closed_manifold(r, "sphere.off"), TopologyError);
  try {
    require_closed_manifold(r, "sphere.off");
  } catch (const TopologyError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("sphere.off"), std::string::npos);
    EXPECT_NE(msg.find("6 boundary edges in 2 loops, first at vertex"), std::string::npos) << msg;
  }
}

TEST(Validation, NonManifoldEdgeAndVertex) {
  TriangleSoup tet{{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {1, 1, 1}},
                   {{0, 2, 1}, {0, 1, 3}, {1, 2, 3}, {0, 3, 2}}};
  {
    TriangleSoup s = tet;
    s.triangles = {tet.triangles[0], tet.triangles[1], tet.triangles[2], tet.triangles[3], {0, 1, 4}};
    const TopologyReport r = analyze_topology(s);
    EXPECT_EQ(r.non_manifold_edges, 1u);
    EXPECT_FALSE(r.manifold);
    EXPECT_EQ(r.boundary_edges, 2u);
  }
  {
    // Bowtie
    TriangleSoup s{{{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {-1, 0, 0}, {-1, -1, 0}}, {{0, 1, 2}, {0, 3, 4}}};
    const TopologyReport r = analyze_topology(s);
    EXPECT_EQ(r.non_manifold_vertices, 1u);
    EXPECT_EQ(r.first_non_manifold_vertex, 0u);
    EXPECT_EQ(r.components, 1u);
    EXPECT_EQ(r.boundary_loops, 1u);  // the two triangles' boundaries meet at the bowtie vertex
  }
}

TEST(Validation, OrientationDuplicatesDegeneratesComponents) {
  TriangleSoup s = icosphere(1);
  std::swap(s.triangles[3][0], s.triangles[3][1]);
  TopologyReport r = analyze_topology(s);
  EXPECT_FALSE(r.consistently_oriented);
  EXPECT_EQ(r.inconsistent_edges, 3u);
  EXPECT_FALSE(r.genus.has_value());

  s = icosphere(1);
  s.triangles.push_back(s.triangles[0]);
  r = analyze_topology(s);
  EXPECT_EQ(r.duplicate_triangles, 1u);
  EXPECT_EQ(r.first_duplicate_triangle, s.triangles.size() - 1);
  EXPECT_FALSE(r.manifold);

  s = icosphere(1);
  s.points[s.triangles[0][0]] = s.points[s.triangles[0][1]];  // collapse an edge: zero area
  r = analyze_topology(s);
  EXPECT_GE(r.degenerate_triangles, 1u);

  TriangleSoup two = icosphere(1);
  const TriangleSoup other = icosphere(1, 0.5);
  const auto base = static_cast<std::uint32_t>(two.points.size());
  for (const Vec3& p : other.points) two.points.push_back(p + Vec3{5, 0, 0});
  for (const Triangle& t : other.triangles) two.triangles.push_back({t[0] + base, t[1] + base, t[2] + base});
  two.points.push_back({100, 100, 100});  // isolated
  r = analyze_topology(two);
  EXPECT_EQ(r.components, 2u);
  EXPECT_EQ(r.isolated_vertices, 1u);
  EXPECT_EQ(r.euler_characteristic, 4);
  EXPECT_FALSE(r.genus.has_value());
  EXPECT_FALSE(r.is_closed_connected_oriented_manifold());
  EXPECT_EQ(remove_isolated_vertices(two), 1u);
  EXPECT_EQ(analyze_topology(two).isolated_vertices, 0u);
}

TEST(Validation, OutOfRangeIndicesAreCountedNotFollowed) {
  TriangleSoup s = icosphere(0);
  s.triangles.push_back({0, 1, 99});
  const TopologyReport r = analyze_topology(s);
  EXPECT_EQ(r.out_of_range_indices, 1u);
  EXPECT_FALSE(r.manifold);
}

TEST(Validation, OrientConsistentlyRepairsAFewFlippedTrianglesPerComponent) {
  // Two spheres (two components); a few triangles of each flipped. The repair flips exactly
  // those back (the majority keeps its orientation) and leaves a consistent soup.
  TriangleSoup a = hpdsmt::icosphere(3);
  TriangleSoup b = hpdsmt::icosphere(2, 0.5);
  for (Vec3& p : b.points) p += Vec3{3.0, 0.0, 0.0};
  TriangleSoup both = a;
  const auto offset = static_cast<std::uint32_t>(both.points.size());
  both.points.insert(both.points.end(), b.points.begin(), b.points.end());
  for (Triangle t : b.triangles) both.triangles.push_back({t[0] + offset, t[1] + offset, t[2] + offset});
  const TriangleSoup reference = both;
  const std::vector<std::size_t> flipped = {0, 17, 400, 1000, 1280 + 3, 1280 + 200};
  for (std::size_t t : flipped) std::swap(both.triangles[t][1], both.triangles[t][2]);
  ASSERT_FALSE(analyze_topology(both).consistently_oriented);
  const auto n = orient_consistently(both);
  ASSERT_TRUE(n.has_value());
  EXPECT_EQ(*n, flipped.size());
  EXPECT_TRUE(analyze_topology(both).consistently_oriented);
  EXPECT_EQ(both.triangles, reference.triangles);
  // A consistent soup is left as it is.
  EXPECT_EQ(orient_consistently(both), std::optional<std::size_t>(0));
  // An open soup is refused and untouched.
  TriangleSoup open = a;
  open.triangles.pop_back();
  std::swap(open.triangles[5][1], open.triangles[5][2]);
  const TriangleSoup before = open;
  EXPECT_FALSE(orient_consistently(open).has_value());
  EXPECT_EQ(open.triangles, before.triangles);
}
