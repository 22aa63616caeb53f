// SPDX-License-Identifier: GPL-3.0-or-later
#include "hpdsmt/mesh/hole_filling.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <set>
#include <string>

#include "hpdsmt/io/load_surface.h"
#include "hpdsmt/mesh/exceptions.h"
#include "hpdsmt/mesh/procedural.h"
#include "hpdsmt/mesh/validation.h"
#include "test_paths.h"

using namespace hpdsmt;

namespace {

// The soup without the triangles that have a vertex within `radius` of `center` (their
// vertices stay, isolated when no other triangle uses them).
TriangleSoup cut_hole(const TriangleSoup& closed, const Vec3& center, double radius) {
  TriangleSoup out;
  out.points = closed.points;
  for (const Triangle& t : closed.triangles) {
    const bool near = std::any_of(
        t.begin(), t.end(), [&](std::uint32_t v) { return distance(closed.points[v], center) < radius; });
    if (!near) out.triangles.push_back(t);
  }
  return out;
}

// The input's points and triangles are a prefix of the filled soup, unchanged.
void expect_input_kept(const TriangleSoup& input, const TriangleSoup& filled) {
  ASSERT_GE(filled.points.size(), input.points.size());
  ASSERT_GE(filled.triangles.size(), input.triangles.size());
  for (std::size_t i = 0; i < input.points.size(); ++i) EXPECT_EQ(filled.points[i], input.points[i]) << i;
  for (std::size_t t = 0; t < input.triangles.size(); ++t)
    EXPECT_EQ(filled.triangles[t], input.triangles[t]) << t;
}

}  // namespace

TEST(HoleFilling, SmallHolesOfASphereCloseItWithoutNewVertices) {
  const TriangleSoup sphere = icosphere(3);
  TriangleSoup open = sphere;
  // Two single-triangle holes, far apart.
  open.triangles.erase(open.triangles.begin() + 700);
  open.triangles.erase(open.triangles.begin() + 10);
  ASSERT_EQ(analyze_topology(open).boundary_loops, 2u);
  TriangleSoup filled = open;
  const HoleFillingReport report = fill_holes(filled, "sphere.off");
  ASSERT_EQ(report.holes.size(), 2u);
  EXPECT_LT(report.holes[0].first_vertex, report.holes[1].first_vertex);
  for (const FilledHole& h : report.holes) {
    EXPECT_EQ(h.boundary_edges, 3u);
    EXPECT_EQ(h.faces_added, 1u);  // a triangle hole takes one triangle
    EXPECT_EQ(h.vertices_added, 0u);
  }
  const TopologyReport t = analyze_topology(filled);
  EXPECT_TRUE(t.is_closed_connected_oriented_manifold());
  EXPECT_EQ(t.genus, 0);
  expect_input_kept(open, filled);
  // The removed triangles come back, as vertex sets.
  std::set<std::array<std::uint32_t, 3>> before, after;
  for (Triangle tri : sphere.triangles) {
    std::sort(tri.begin(), tri.end());
    before.insert(tri);
  }
  for (Triangle tri : filled.triangles) {
    std::sort(tri.begin(), tri.end());
    after.insert(tri);
  }
  EXPECT_EQ(before, after);
}

TEST(HoleFilling, LargeHoleIsRefinedAndFairedCloseToTheSphere) {
  const double radius = 1.0;
  const TriangleSoup sphere = icosphere(4, radius);
  const TriangleSoup open = cut_hole(sphere, {0.0, 0.0, 1.0}, 0.45);
  const TopologyReport o = analyze_topology(open);
  ASSERT_EQ(o.boundary_loops, 1u);
  ASSERT_GT(o.boundary_edges, 20u);
  TriangleSoup filled = open;
  const HoleFillingReport report = fill_holes(filled, "cap.off");
  ASSERT_EQ(report.holes.size(), 1u);
  const FilledHole& h = report.holes[0];
  EXPECT_EQ(h.boundary_edges, o.boundary_edges);
  EXPECT_GT(h.vertices_added, 10u);  // refined to the density around the hole
  EXPECT_TRUE(h.faired);
  EXPECT_EQ(filled.points.size(), open.points.size() + h.vertices_added);
  EXPECT_EQ(filled.triangles.size(), open.triangles.size() + h.faces_added);
  const TopologyReport t = analyze_topology(filled);
  EXPECT_EQ(t.boundary_edges, 0u);
  EXPECT_EQ(t.non_manifold_edges, 0u);
  EXPECT_EQ(t.non_manifold_vertices, 0u);
  EXPECT_TRUE(t.consistently_oriented);
  EXPECT_EQ(t.euler_characteristic, 2);  // over used vertices: a sphere again
  expect_input_kept(open, filled);
  // A C1 fair patch on a sphere cap bulges like the sphere: the new vertices lie well above
  // the flat disk of the hole's rim (z ~ 0.9) and close to the unit sphere.
  double worst = 0.0;
  for (std::size_t i = open.points.size(); i < filled.points.size(); ++i) {
    worst = std::max(worst, std::abs(norm(filled.points[i]) - radius));
  }
  EXPECT_LT(worst, 0.03) << "largest deviation of a new vertex from the sphere";
  // Deterministic.
  TriangleSoup again = open;
  (void)fill_holes(again, "cap.off");
  EXPECT_EQ(again.points, filled.points);
  EXPECT_EQ(again.triangles, filled.triangles);
}

TEST(HoleFilling, TorusWithTwoHolesKeepsItsGenus) {
  const TriangleSoup torus_soup = torus(3.0, 1.0, 40, 20);
  TriangleSoup open = cut_hole(torus_soup, {4.0, 0.0, 0.0}, 0.5);
  open = cut_hole(open, {-2.0, 0.0, 0.0}, 0.4);
  ASSERT_EQ(analyze_topology(open).boundary_loops, 2u);
  TriangleSoup filled = open;
  const HoleFillingReport report = fill_holes(filled, "torus.off");
  EXPECT_EQ(report.holes.size(), 2u);
  TriangleSoup used = filled;
  (void)remove_isolated_vertices(used);
  const TopologyReport t = analyze_topology(used);
  EXPECT_TRUE(t.is_closed_connected_oriented_manifold());
  EXPECT_EQ(t.genus, 1);
}

TEST(HoleFilling, ClosedInputIsLeftAlone) {
  TriangleSoup sphere = icosphere(2);
  const TriangleSoup copy = sphere;
  EXPECT_TRUE(fill_holes(sphere, "sphere.off").holes.empty());
  EXPECT_EQ(sphere.points, copy.points);
  EXPECT_EQ(sphere.triangles, copy.triangles);
}

TEST(HoleFilling, RefusesNonManifoldInputsAndHolesOverTheLimitLeavingTheSoupUnchanged) {
  {
    TriangleSoup s = icosphere(2);
    s.triangles.erase(s.triangles.begin());
    s.points.push_back({5, 5, 5});
    const Triangle fin{s.triangles[0][0], s.triangles[0][1], static_cast<std::uint32_t>(s.points.size() - 1)};
    s.triangles.push_back(fin);  // a third triangle on an edge
    const TriangleSoup copy = s;
    try {
      (void)fill_holes(s, "fin.off");
      ADD_FAILURE() << "a non-manifold edge was accepted";
    } catch (const TopologyError& e) {
      const std::string msg = e.what();
      EXPECT_NE(msg.find("fin.off"), std::string::npos) << msg;
      EXPECT_NE(msg.find("1 non-manifold edges"), std::string::npos) << msg;
    }
    EXPECT_EQ(s.triangles, copy.triangles);
  }
  {
    TriangleSoup s = cut_hole(icosphere(4), {0.0, 0.0, 1.0}, 0.45);
    const std::size_t edges = analyze_topology(s).boundary_edges;
    const TriangleSoup copy = s;
    HoleFillingOptions options;
    options.max_boundary_edges = edges - 1;
    try {
      (void)fill_holes(s, "cap.off", options);
      ADD_FAILURE() << "a hole over the limit was filled";
    } catch (const TopologyError& e) {
      const std::string msg = e.what();
      EXPECT_NE(msg.find(std::to_string(edges) + " boundary edges, more than the limit of"),
                std::string::npos)
          << msg;
    }
    EXPECT_EQ(s.triangles, copy.triangles);
    EXPECT_EQ(s.points, copy.points);
    options.max_boundary_edges = edges;
    EXPECT_EQ(fill_holes(s, "cap.off", options).holes.size(), 1u);
  }
}

TEST(HoleFilling, ChineseDragonFromTheSharedDataIsClosedOfGenusZero) {
  HPDSMT_REQUIRE_DATA(dragon, "ChineseDragon-10kv.off");
  EXPECT_THROW((void)load_closed_surface(dragon), TopologyError);
  const LoadedSurface s = load_closed_surface(dragon, /*fill_holes=*/true);
  EXPECT_FALSE(s.topology.closed);  // of the file as read
  EXPECT_EQ(s.topology.boundary_edges, 6u);
  ASSERT_EQ(s.holes.holes.size(), 2u);
  std::size_t edges = 0;
  for (const FilledHole& h : s.holes.holes) edges += h.boundary_edges;
  EXPECT_EQ(edges, 6u);
  const TopologyReport t = analyze_topology(s.mesh.to_soup());
  EXPECT_TRUE(t.is_closed_connected_oriented_manifold());
  EXPECT_EQ(t.genus, 0);
  EXPECT_EQ(t.triangles, 19994u + s.holes.faces_added());
}
