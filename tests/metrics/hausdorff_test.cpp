// SPDX-License-Identifier: GPL-3.0-or-later
#include "hpdsmt/metrics/hausdorff.h"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_mesh_processing/distance.h>
#include <CGAL/Polygon_mesh_processing/triangulate_faces.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/Surface_mesh_simplification/Policies/Edge_collapse/Count_ratio_stop_predicate.h>
#include <CGAL/Surface_mesh_simplification/edge_collapse.h>
#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <cmath>
#include <filesystem>
#include <iostream>
#include <string>

#include "../geometry/procedural_shapes.h"
#include "hpdsmt/mesh/exceptions.h"

namespace hpdsmt {
namespace {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using CgalMesh = CGAL::Surface_mesh<Kernel::Point_3>;
namespace PMP = CGAL::Polygon_mesh_processing;

CgalMesh to_cgal(const TriangleSoup& s) {
  CgalMesh m;
  std::vector<CgalMesh::Vertex_index> v;
  for (const Vec3& p : s.points) v.push_back(m.add_vertex({p.x, p.y, p.z}));
  for (const Triangle& t : s.triangles) m.add_face(v[t[0]], v[t[1]], v[t[2]]);
  return m;
}

TriangleSoup from_cgal(const CgalMesh& m) {  // m without garbage
  TriangleSoup s;
  for (const auto v : m.vertices()) {
    const auto& p = m.point(v);
    s.points.push_back({p.x(), p.y(), p.z()});
  }
  for (const auto f : m.faces()) {
    Triangle t{};
    unsigned i = 0;
    for (const auto v : CGAL::vertices_around_face(m.halfedge(f), m))
      t[i++] = static_cast<std::uint32_t>(v.idx());
    s.triangles.push_back(t);
  }
  return s;
}

// Points per unit area matching our default sample count on `s`.
double default_density(const TriangleSoup& s) {
  return 200000.0 / surface_area(s);
}

TEST(Hausdorff, IdenticalMeshesGiveZero) {
  const TriangleSoup s = test::jitter(test::icosphere(3), 0.01, 1);
  const HausdorffResult r = hausdorff_distance(s, s);
  EXPECT_LT(r.max, 1e-12);
  EXPECT_LT(r.mean, 1e-14);
  EXPECT_EQ(r.a_to_b.samples, 200000u);
  EXPECT_EQ(r.a_to_b.vertex_samples, s.points.size());
  EXPECT_DOUBLE_EQ(r.reference_diagonal, bounding_box_diagonal(s));
}

TEST(Hausdorff, TranslatedSphere) {
  const TriangleSoup s = test::icosphere(4);
  const Vec3 t{0.1, 0.05, -0.02};
  const HausdorffResult r = hausdorff_distance(s, test::translated(s, t));
  const double len = norm(t);
  EXPECT_LE(r.max, len + 1e-12);  // every point moved by |t|
  EXPECT_GT(r.max, 0.98 * len);   // a sphere's translate is |t| away at the trailing pole
  EXPECT_NEAR(r.a_to_b.max, r.b_to_a.max, 0.01 * len);  // symmetric configuration
  EXPECT_LT(r.mean, r.max);
  EXPECT_GT(r.mean, 0.3 * len);  // the mean of |t . n| over a sphere is |t| / 2
  EXPECT_LT(r.mean, 0.7 * len);
}

// A unit square at z = 0 against the larger tilted plane z = s x: the distance from
// (x, y, 0) is s x / sqrt(1 + s^2), uniform in x, so the mean, sd and max are known.
TEST(Hausdorff, MeanAndSdOnAnAnalyticConfiguration) {
  auto grid = [](double lo, double hi, int n, double slope) {
    TriangleSoup g;
    for (int j = 0; j <= n; ++j) {
      for (int i = 0; i <= n; ++i) {
        const double x = lo + (hi - lo) * i / n, y = lo + (hi - lo) * j / n;
        g.points.push_back({x, y, slope * x});
      }
    }
    auto id = [&](int i, int j) { return static_cast<std::uint32_t>(j * (n + 1) + i); };
    for (int j = 0; j < n; ++j) {
      for (int i = 0; i < n; ++i) {
        g.triangles.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1)});
        g.triangles.push_back({id(i, j), id(i + 1, j + 1), id(i, j + 1)});
      }
    }
    return g;
  };
  const double slope = 0.3;
  const TriangleSoup square = grid(0, 1, 7, 0.0);
  const TriangleSoup plane = grid(-1, 2, 5, slope);
  const OneSidedDistance d = one_sided_hausdorff_distance(square, plane);
  const double k = slope / std::sqrt(1 + slope * slope);
  EXPECT_NEAR(d.max, k, 1e-12);  // attained at the vertices x = 1
  EXPECT_NEAR(d.mean, k / 2, 2e-3 * k);
  EXPECT_NEAR(d.sd, k / std::sqrt(12.0), 2e-3 * k);
  EXPECT_EQ(d.samples, 200000u);
  EXPECT_EQ(d.vertex_samples, 64u);
  const HausdorffResult r = hausdorff_distance(square, plane);
  EXPECT_EQ(r.a_to_b.max, d.max);
  EXPECT_EQ(r.a_to_b.mean, d.mean);  // same samples as the one-sided call
}

TEST(Hausdorff, DeterministicAndIndependentOfThreads) {
  const TriangleSoup a = test::jitter(test::icosphere(4), 0.02, 5);
  const TriangleSoup b = test::icosphere(2);
  const HausdorffResult r1 = hausdorff_distance(a, b, {.seed = 42});
  const HausdorffResult r2 = hausdorff_distance(a, b, {.seed = 42});
  HausdorffResult r3_value;
  {
    tbb::global_control one_thread(tbb::global_control::max_allowed_parallelism, 1);
    r3_value = hausdorff_distance(a, b, {.seed = 42});
  }
  const HausdorffResult& r3 = r3_value;
  for (const HausdorffResult* r : {&r2, &r3}) {
    EXPECT_EQ(r1.max, r->max);
    EXPECT_EQ(r1.mean, r->mean);
    EXPECT_EQ(r1.sd, r->sd);
    EXPECT_EQ(r1.a_to_b.mean, r->a_to_b.mean);
    EXPECT_EQ(r1.b_to_a.sd, r->b_to_a.sd);
    EXPECT_EQ(r1.a_to_b.max_location, r->a_to_b.max_location);
  }
  const HausdorffResult other = hausdorff_distance(a, b, {.seed = 43});
  EXPECT_NE(r1.a_to_b.mean, other.a_to_b.mean);
  EXPECT_NEAR(r1.a_to_b.mean, other.a_to_b.mean, 0.01 * r1.a_to_b.mean);
}

TEST(Hausdorff, SampleCounts) {
  const TriangleSoup a = test::icosphere(2);
  const double area = surface_area(a);
  const OneSidedDistance d = one_sided_hausdorff_distance(
      a, a, {.samples_per_unit_area = 50000, .min_samples = 10, .include_vertices = false});
  EXPECT_EQ(d.samples, static_cast<std::size_t>(std::ceil(50000 * area)));
  EXPECT_EQ(d.vertex_samples, 0u);
  const OneSidedDistance few = one_sided_hausdorff_distance(a, a, {.min_samples = 1000});
  EXPECT_EQ(few.samples, 1000u);
}

TEST(Hausdorff, InvalidInput) {
  const TriangleSoup a = test::icosphere(1);
  EXPECT_THROW((void)hausdorff_distance(a, TriangleSoup{}), InvalidArgument);
  EXPECT_THROW((void)hausdorff_distance(TriangleSoup{{{0, 0, 0}}, {{0, 0, 0}}}, a),
               InvalidArgument);  // no area
  EXPECT_THROW((void)hausdorff_distance(TriangleSoup{{{0, 0, 0}}, {{0, 1, 2}}}, a), InvalidArgument);
  EXPECT_THROW((void)hausdorff_distance(a, a, {.samples_per_unit_area = -1}), InvalidArgument);
  EXPECT_THROW((void)hausdorff_distance(a, a, {.min_samples = 0}), InvalidArgument);
}

TEST(Hausdorff, BoundingBoxDiagonal) {
  TriangleSoup s{{{0, 0, 0}, {1, 2, 2}, {0, 2, 0}, {100, 100, 100}}, {{0, 1, 2}}};
  EXPECT_DOUBLE_EQ(bounding_box_diagonal(s), 3.0);  // the unused point is ignored
  EXPECT_EQ(bounding_box_diagonal(TriangleSoup{}), 0.0);
}

// Our estimate against CGAL's approximate_Hausdorff_distance on two different meshes. Both
// are sampled lower bounds of the true value. CGAL picks triangles at random (with
// replacement) and puts only #vertices random points on the edges, so at equal density its
// estimate of the max scatters more than ours (stratified, edges sampled at the area
// spacing): on the kitten its one-sided values at our density range over 10% from seed to
// seed. CGAL therefore gets `cgal_density_factor` times our density, with fixed seeds so the
// test is reproducible.
void expect_agrees_with_cgal(const TriangleSoup& a, const TriangleSoup& b, double tolerance,
                             double cgal_density_factor, bool symmetric_too) {
  const CgalMesh ca = to_cgal(a), cb = to_cgal(b);
  const auto np_a = CGAL::parameters::number_of_points_per_area_unit(cgal_density_factor * default_density(a))
                        .random_seed(7);
  const auto np_b = CGAL::parameters::number_of_points_per_area_unit(cgal_density_factor * default_density(b))
                        .random_seed(8);
  const double cgal_ab = PMP::approximate_Hausdorff_distance<CGAL::Sequential_tag>(ca, cb, np_a);
  const double cgal_ba = PMP::approximate_Hausdorff_distance<CGAL::Sequential_tag>(cb, ca, np_b);
  const HausdorffResult r = hausdorff_distance(a, b);
  std::cout << "one-sided max a->b: ours " << r.a_to_b.max << ", CGAL " << cgal_ab << "; b->a: ours "
            << r.b_to_a.max << ", CGAL " << cgal_ba << "\n";
  EXPECT_NEAR(r.a_to_b.max, cgal_ab, tolerance * cgal_ab);
  EXPECT_NEAR(r.b_to_a.max, cgal_ba, tolerance * cgal_ba);
  EXPECT_NEAR(r.max, std::max(cgal_ab, cgal_ba), tolerance * std::max(cgal_ab, cgal_ba));
  if (symmetric_too) {
    const double symmetric =
        PMP::approximate_symmetric_Hausdorff_distance<CGAL::Sequential_tag>(ca, cb, np_a, np_b);
    EXPECT_NEAR(r.max, symmetric, tolerance * symmetric);
  }
}

TEST(Hausdorff, AgreesWithCgalOnSubdividedSpheres) {
  expect_agrees_with_cgal(test::icosphere(3), test::icosphere(1), 0.03, 1.0, true);
}

TEST(Hausdorff, AgreesWithCgalOnDeformedTorus) {
  expect_agrees_with_cgal(test::torus(90, 30, 1.0, 0.35, 0.1), test::torus(40, 16, 1.0, 0.35, 0.0), 0.03, 1.0,
                          true);
}

TEST(Hausdorff, AgreesWithCgalOnKittenAndItsSimplification) {
  const std::filesystem::path path = std::filesystem::path(HPDSMT_DATA_DIR) / "kitten.off";
  if (!std::filesystem::exists(path)) GTEST_SKIP() << "kitten.off not found in " << HPDSMT_DATA_DIR;
  CgalMesh fine;
  ASSERT_TRUE(CGAL::IO::read_polygon_mesh(path.string(), fine)) << path;
  ASSERT_TRUE(CGAL::is_triangle_mesh(fine));
  CgalMesh coarse = fine;
  namespace SMS = CGAL::Surface_mesh_simplification;
  SMS::edge_collapse(coarse, SMS::Count_ratio_stop_predicate<CgalMesh>(0.1));
  coarse.collect_garbage();
  const TriangleSoup a = from_cgal(fine), b = from_cgal(coarse);
  ASSERT_EQ(a.triangles.size(), 5000u);
  ASSERT_LT(b.triangles.size(), 600u);
  expect_agrees_with_cgal(a, b, 0.05, 4.0, false);
  // Relative to the reference's diagonal, as Table 1 reports it: a fraction of a percent.
  const HausdorffResult r = hausdorff_distance(a, b);
  EXPECT_GT(r.a_to_b.edge_samples, 0u);
  const double percent = 100.0 * r.max / r.reference_diagonal;
  EXPECT_GT(percent, 0.01);
  EXPECT_LT(percent, 10.0);
  std::cout << "kitten (5000 triangles) vs " << b.triangles.size() << "-triangle simplification: max "
            << percent << "% mean " << 100.0 * r.mean / r.reference_diagonal << "% of the diagonal\n";
}

}  // namespace
}  // namespace hpdsmt
