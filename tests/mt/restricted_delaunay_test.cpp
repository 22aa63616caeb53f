// SPDX-License-Identifier: GPL-3.0-or-later
// Tests of the restricted Delaunay triangulation RDT_|M|(P_h) (§6.2).
#include "hpdsmt/mt/restricted_delaunay.h"

#include <gtest/gtest.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "hpdsmt/io/load_surface.h"
#include "hpdsmt/mesh/exceptions.h"
#include "hpdsmt/mesh/procedural.h"
#include "hpdsmt/metrics/triangle_quality.h"
#include "hpdsmt/sampling/poisson_disk.h"
#include "test_paths.h"

using namespace hpdsmt;

namespace {

std::vector<Vec3> positions(const SamplingResult& sampling) {
  std::vector<Vec3> out;
  out.reserve(sampling.samples.size());
  for (const Sample& s : sampling.samples) out.push_back(s.position);
  return out;
}

SamplingResult sample(const TriangleMesh& mesh, double finest_radius) {
  SamplingOptions options;
  options.finest_radius = finest_radius;
  options.coarsest_samples = 8;
  options.count_misplaced_pairs = false;
  return sample_hierarchy(mesh, options);
}

void print_report(const char* name, const RestrictedDelaunayResult& r) {
  const TopologyReport& t = r.topology;
  const QualityStats q = triangle_quality(r.triangulation);
  std::printf(
      "[rdt] %s: %zu points, %zu dual edges tested, %zu restricted triangles, %zu edges, chi %lld (surface %lld), "
      "genus %s, closed %d manifold %d oriented %d components %zu, boundary edges %zu, non-manifold edges %zu, "
      "non-manifold vertices %zu, isolated %zu, degenerate dual edges %zu, homeomorphic candidate %d, "
      "min angle %.2f deg (mean %.2f), max aspect ratio %.3f (mean %.3f), %.3f s\n",
      name, r.triangulation.points.size(), r.dual_edges_tested, r.restricted_triangles, t.edges,
      t.euler_characteristic, r.surface_euler_characteristic,
      t.genus ? std::to_string(*t.genus).c_str() : "-", t.closed ? 1 : 0, t.manifold ? 1 : 0,
      t.consistently_oriented ? 1 : 0, t.components, t.boundary_edges, t.non_manifold_edges,
      t.non_manifold_vertices, t.isolated_vertices, r.degenerate_dual_edges, r.homeomorphic_candidate ? 1 : 0,
      q.min_angle.min, q.min_angle.mean, q.aspect_ratio.max, q.aspect_ratio.mean, r.seconds);
}

// Checks of a run that must have recovered the surface's topology.
void expect_homeomorphic(const RestrictedDelaunayResult& r, long long genus) {
  const TopologyReport& t = r.topology;
  EXPECT_TRUE(r.homeomorphic_candidate);
  EXPECT_TRUE(t.closed);
  EXPECT_TRUE(t.manifold);
  EXPECT_TRUE(t.consistently_oriented);
  EXPECT_EQ(t.components, 1u);
  ASSERT_TRUE(t.genus.has_value());
  EXPECT_EQ(*t.genus, genus);
  EXPECT_EQ(t.isolated_vertices, 0u) << "every sample must be a vertex";
  EXPECT_EQ(t.used_vertices, r.triangulation.points.size());
  EXPECT_EQ(r.restricted_triangles, r.triangulation.triangles.size());
  EXPECT_EQ(r.degenerate_dual_edges, 0u);
}

// Outward orientation for shapes where the centroid direction is outward (sphere) or the
// direction away from the core circle of the torus.
Vec3 centroid(const TriangleSoup& soup, const Triangle& t) {
  return (soup.points[t[0]] + soup.points[t[1]] + soup.points[t[2]]) / 3.0;
}
Vec3 normal(const TriangleSoup& soup, const Triangle& t) {
  const Vec3& a = soup.points[t[0]];
  return cross(soup.points[t[1]] - a, soup.points[t[2]] - a);
}

// Six times the signed enclosed volume: positive for an outward-oriented closed surface.
double signed_volume6(const TriangleSoup& soup) {
  double v = 0.0;
  for (const Triangle& t : soup.triangles) {
    v += dot(soup.points[t[0]], cross(soup.points[t[1]], soup.points[t[2]]));
  }
  return v;
}

}  // namespace

TEST(RestrictedDelaunay, IcosphereIsClosedGenusZeroOutward) {
  const TriangleMesh mesh = TriangleMesh::from_soup(icosphere(4));
  const SamplingResult sampling = sample(mesh, 0.15);
  const RestrictedDelaunayResult r = restricted_delaunay(mesh, positions(sampling));
  print_report("icosphere(4) r=0.15", r);
  EXPECT_EQ(r.triangulation.points.size(), sampling.samples.size());
  for (std::size_t i = 0; i < sampling.samples.size(); ++i) {
    ASSERT_EQ(r.triangulation.points[i], sampling.samples[i].position) << "points keep the sample order";
  }
  expect_homeomorphic(r, 0);
  EXPECT_EQ(r.surface_euler_characteristic, 2);
  std::size_t inward = 0;
  for (const Triangle& t : r.triangulation.triangles) {
    if (!(dot(normal(r.triangulation, t), centroid(r.triangulation, t)) > 0.0)) ++inward;
  }
  EXPECT_EQ(inward, 0u);
  EXPECT_GT(signed_volume6(r.triangulation), 0.0);
}

TEST(RestrictedDelaunay, TorusIsClosedGenusOneOutward) {
  const double major = 2.0;
  const TriangleMesh mesh = TriangleMesh::from_soup(torus(major, 0.7, 64, 32));
  const SamplingResult sampling = sample(mesh, 0.12);
  const RestrictedDelaunayResult r = restricted_delaunay(mesh, positions(sampling));
  print_report("torus(2, 0.7) r=0.12", r);
  expect_homeomorphic(r, 1);
  std::size_t inward = 0;
  for (const Triangle& t : r.triangulation.triangles) {
    // Outward = away from the nearest point of the core circle of radius `major` in z = 0.
    const Vec3 c = centroid(r.triangulation, t);
    const double rho = std::hypot(c.x, c.y);
    const Vec3 core{major * c.x / rho, major * c.y / rho, 0.0};
    if (!(dot(normal(r.triangulation, t), c - core) > 0.0)) ++inward;
  }
  EXPECT_EQ(inward, 0u);
}

TEST(RestrictedDelaunay, CoarserRadiiAreReportedNotAsserted) {
  // Diagnostic only: how the RDT of the torus behaves as r_h approaches its minor radius.
  const TriangleMesh mesh = TriangleMesh::from_soup(torus(2.0, 0.7, 64, 32));
  for (const double radius : {0.3, 0.5, 0.7}) {
    const RestrictedDelaunayResult r = restricted_delaunay(mesh, positions(sample(mesh, radius)));
    const std::string name = "torus(2, 0.7) r=" + std::to_string(radius);
    print_report(name.c_str(), r);
    EXPECT_EQ(r.restricted_triangles, r.triangulation.triangles.size());
  }
}

TEST(RestrictedDelaunay, IsDeterministic) {
  const TriangleMesh mesh = TriangleMesh::from_soup(icosphere(3));
  const std::vector<Vec3> points = positions(sample(mesh, 0.25));
  const RestrictedDelaunayResult a = restricted_delaunay(mesh, points);
  const RestrictedDelaunayResult b = restricted_delaunay(mesh, points);
  EXPECT_EQ(a.triangulation.triangles, b.triangulation.triangles);
  // Reversing the input order gives the same triangles up to renumbering.
  std::vector<Vec3> reversed(points.rbegin(), points.rend());
  const RestrictedDelaunayResult c = restricted_delaunay(mesh, reversed);
  ASSERT_EQ(c.triangulation.triangles.size(), a.triangulation.triangles.size());
  const auto n = static_cast<std::uint32_t>(points.size());
  std::vector<Triangle> renumbered;
  for (const Triangle& t : c.triangulation.triangles) {
    Triangle u{n - 1 - t[0], n - 1 - t[1], n - 1 - t[2]};
    // Canonical rotation: smallest index first.
    while (u[0] > u[1] || u[0] > u[2]) u = {u[1], u[2], u[0]};
    renumbered.push_back(u);
  }
  std::vector<Triangle> expected = a.triangulation.triangles;
  std::sort(renumbered.begin(), renumbered.end());
  std::sort(expected.begin(), expected.end());
  EXPECT_EQ(renumbered, expected);
}

// CGAL inserts the points in parallel. The grid points of a box are cospherical by the
// thousand (every cube of the grid), the case where an insertion order could show; the
// triangles and every count must still be the same with 1, 2 or 4 threads and from run to run.
TEST(RestrictedDelaunay, SameResultWithAnyThreadCount) {
  const TriangleMesh mesh = TriangleMesh::from_soup(box({4.0, 3.0, 2.0}, 0.25));
  const std::vector<Vec3>& points = mesh.positions();
  ASSERT_GT(points.size(), 500u);  // CGAL inserts the first 100 points alone, the rest in parallel
  const auto run = [&](int threads) {
    tbb::task_arena arena(threads);
    return arena.execute([&] { return restricted_delaunay(mesh, points); });
  };
  const RestrictedDelaunayResult reference = run(1);
  EXPECT_GT(reference.degenerate_dual_edges, 0u) << "the grid should give cospherical cells";
  EXPECT_FALSE(reference.triangulation.triangles.empty());
  for (const int threads : {2, 4, 2, 4}) {
    const RestrictedDelaunayResult r = run(threads);
    EXPECT_EQ(r.triangulation.triangles, reference.triangulation.triangles) << threads << " threads";
    EXPECT_EQ(r.dual_edges_tested, reference.dual_edges_tested);
    EXPECT_EQ(r.restricted_triangles, reference.restricted_triangles);
    EXPECT_EQ(r.degenerate_dual_edges, reference.degenerate_dual_edges);
    EXPECT_EQ(r.reoriented_triangles, reference.reoriented_triangles);
    EXPECT_EQ(r.topology.euler_characteristic, reference.topology.euler_characteristic);
  }
}

TEST(RestrictedDelaunay, DuplicatesAndDegenerateInputs) {
  const TriangleMesh mesh = TriangleMesh::from_soup(icosphere(3));
  std::vector<Vec3> points = positions(sample(mesh, 0.3));
  const std::size_t n = points.size();
  points.push_back(points[0]);
  const RestrictedDelaunayResult r = restricted_delaunay(mesh, points);
  EXPECT_EQ(r.duplicate_points, 1u);
  EXPECT_EQ(r.topology.isolated_vertices, 1u);
  EXPECT_FALSE(r.homeomorphic_candidate);
  for (const Triangle& t : r.triangulation.triangles) {
    for (const std::uint32_t v : t) EXPECT_LT(v, n) << "the later copy stays isolated";
  }

  const RestrictedDelaunayResult few = restricted_delaunay(mesh, {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}});
  EXPECT_TRUE(few.triangulation.triangles.empty());
  EXPECT_FALSE(few.homeomorphic_candidate);

  EXPECT_THROW((void)restricted_delaunay(mesh, {{std::nan(""), 0, 0}, {0, 1, 0}, {0, 0, 1}, {1, 1, 1}}),
               InvalidArgument);
}

TEST(RestrictedDelaunay, KittenAtDefaultRadius) {
  HPDSMT_REQUIRE_DATA(path, "kitten.off");
  const LoadedSurface loaded = load_closed_surface(path);
  const SamplingResult sampling = sample_hierarchy(loaded.mesh);
  std::printf("[rdt] kitten: finest radius %.4f (lfs min %.4f, median %.4f), %zu samples, %zu levels\n",
              sampling.finest_radius, sampling.lfs_min, sampling.lfs_median, sampling.samples.size(),
              sampling.levels.size());
  const RestrictedDelaunayResult r = restricted_delaunay(loaded.mesh, positions(sampling));
  print_report("kitten", r);
  EXPECT_EQ(r.restricted_triangles, r.triangulation.triangles.size());
  EXPECT_EQ(r.surface_euler_characteristic, 0);
  const double surface_volume = signed_volume6(loaded.mesh.to_soup());
  const double rdt_volume = signed_volume6(r.triangulation);
  std::printf("[rdt] kitten: enclosed volume %.1f (surface %.1f)\n", rdt_volume / 6.0, surface_volume / 6.0);
  EXPECT_GT(rdt_volume * surface_volume, 0.0) << "the RDT follows the surface's orientation";
  if (r.topology.closed && r.topology.manifold && r.topology.genus == 1) {
    expect_homeomorphic(r, 1);
  } else {
    std::printf("[rdt] kitten: NOT homeomorphic at the default radius: %zu non-manifold edges, %zu boundary edges "
                "-> topology recovery (TOPORECOV, §6.2) needed\n",
                r.topology.non_manifold_edges, r.topology.boundary_edges);
  }
}

TEST(RestrictedDelaunay, Bunny00Seed3HasConsistentOrientation) {
  // With seed 3, a few of bunny00's restricted triangles took the orientation of a surface
  // triangle crossed at a grazing angle and disagreed with their neighbours; the RDT was a
  // closed manifold of the right genus refused for its orientation alone ("3 edges used twice
  // in the same direction"), and `hpdsmt build --seed 3` failed. Now they are re-oriented.
  HPDSMT_REQUIRE_DATA(path, "bunny00.off");
  const LoadedSurface loaded = load_closed_surface(path);
  SamplingOptions options;
  options.seed = 3;
  const SamplingResult sampling = sample_hierarchy(loaded.mesh, options);
  const RestrictedDelaunayResult r = restricted_delaunay(loaded.mesh, positions(sampling));
  std::printf("[rdt] bunny00 seed 3: %zu triangles, %zu re-oriented\n", r.triangulation.triangles.size(),
              r.reoriented_triangles);
  expect_homeomorphic(r, 0);
  EXPECT_LT(r.reoriented_triangles, r.triangulation.triangles.size() / 1000) << "a repair, not a re-orientation";
  const double surface_volume = signed_volume6(loaded.mesh.to_soup());
  EXPECT_GT(signed_volume6(r.triangulation) * surface_volume, 0.0) << "the RDT follows the surface's orientation";
}

// Skipping facets by circumradius (RestrictedDelaunayOptions::max_circumradius), and clipping the
// tested dual edges to that distance of their corners, gives the same triangles when the radius
// bounds the points' covering radius, testing a fraction of the facets; a radius below the
// spacing drops restricted triangles (the option does act).
TEST(RestrictedDelaunay, CircumradiusFilterAtTheCoveringRadiusIsExact) {
  struct Case {
    const char* name;
    TriangleMesh mesh;
    double radius;
  };
  std::vector<Case> cases;
  cases.push_back({"torus", TriangleMesh::from_soup(torus(2.0, 0.7, 64, 32)), 0.12});
  cases.push_back({"icosphere", TriangleMesh::from_soup(icosphere(4)), 0.1});
  cases.push_back({"double torus", TriangleMesh::from_soup(double_torus(4, 30)), 0.0});
  for (const Case& c : cases) {
    SamplingOptions options;
    options.finest_radius = c.radius;
    const SamplingResult sampling = sample_hierarchy(c.mesh, options);
    const std::vector<Vec3> points = positions(sampling);
    const RestrictedDelaunayResult all = restricted_delaunay(c.mesh, points);
    RestrictedDelaunayOptions filter;
    filter.max_circumradius = sampling.levels.back().covering_radius;
    const RestrictedDelaunayResult some = restricted_delaunay(c.mesh, points, filter);
    EXPECT_EQ(all.facets_skipped, 0u) << c.name;
    EXPECT_GT(some.facets_skipped, all.dual_edges_tested / 4) << c.name;
    EXPECT_EQ(some.dual_edges_tested + some.facets_skipped, all.dual_edges_tested) << c.name;
    EXPECT_EQ(some.triangulation.triangles, all.triangulation.triangles) << c.name;
    EXPECT_EQ(some.homeomorphic_candidate, all.homeomorphic_candidate) << c.name;
    std::printf("[rdt] %s: %zu facets, %zu skipped at the covering radius %.4g, %zu restricted\n", c.name,
                all.dual_edges_tested, some.facets_skipped, filter.max_circumradius, all.restricted_triangles);
    filter.max_circumradius = 0.5 * sampling.finest_radius;
    const RestrictedDelaunayResult too_small = restricted_delaunay(c.mesh, points, filter);
    EXPECT_LT(too_small.restricted_triangles, all.restricted_triangles) << c.name;
  }
}
