// SPDX-License-Identifier: GPL-3.0-or-later
#include "hpdsmt/sampling/local_feature_size.h"

#include <gtest/gtest.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numeric>
#include <random>
#include <vector>

#include "hpdsmt/io/mesh_io.h"
#include "hpdsmt/mesh/exceptions.h"
#include "hpdsmt/mesh/procedural.h"
#include "test_paths.h"

namespace hpdsmt {
namespace {

LfsEstimate estimate(const TriangleSoup& soup, const LfsOptions& options = {}) {
  return estimate_local_feature_size(TriangleMesh::from_soup(soup), options);
}

void expect_consistent(const LfsEstimate& e, std::size_t n) {
  ASSERT_EQ(e.per_vertex.size(), n);
  for (const double x : e.per_vertex) {
    ASSERT_TRUE(std::isfinite(x));
    ASSERT_GT(x, 0.0);
  }
  EXPECT_EQ(e.min, *std::min_element(e.per_vertex.begin(), e.per_vertex.end()));
  EXPECT_EQ(e.max, *std::max_element(e.per_vertex.begin(), e.per_vertex.end()));
  EXPECT_EQ(e.per_vertex[e.argmin_vertex], e.min);
  EXPECT_LE(e.min, e.p01);
  EXPECT_LE(e.p01, e.p05);
  EXPECT_LE(e.p05, e.median);
  EXPECT_LE(e.median, e.max);
  EXPECT_LE(e.hull_vertices, n);
  EXPECT_GE(e.seconds, 0.0);
}

// The same surface with its vertices renumbered by `perm` (new index of old vertex v is perm[v]).
TriangleSoup renumbered(const TriangleSoup& soup, const std::vector<std::uint32_t>& perm) {
  TriangleSoup out;
  out.points.resize(soup.points.size());
  for (std::uint32_t v = 0; v < soup.points.size(); ++v) out.points[perm[v]] = soup.points[v];
  for (const Triangle& t : soup.triangles) out.triangles.push_back({perm[t[0]], perm[t[1]], perm[t[2]]});
  return out;
}

std::vector<std::uint32_t> random_permutation(std::size_t n, std::uint64_t seed) {
  std::vector<std::uint32_t> perm(n);
  std::iota(perm.begin(), perm.end(), 0U);
  std::shuffle(perm.begin(), perm.end(), std::mt19937_64(seed));
  return perm;
}

class LocalFeatureSizeSphere : public ::testing::TestWithParam<double> {};

// The medial axis of a sphere is its centre: lfs = R everywhere.
TEST_P(LocalFeatureSizeSphere, EveryVertexNearRadius) {
  const double radius = GetParam();
  const TriangleSoup soup = icosphere(4, radius);
  const LfsEstimate e = estimate(soup);
  expect_consistent(e, soup.points.size());
  EXPECT_NEAR(e.min, radius, 0.03 * radius);
  EXPECT_NEAR(e.median, radius, 0.03 * radius);
  EXPECT_NEAR(e.max, radius, 0.03 * radius);
  EXPECT_EQ(e.hull_vertices, soup.points.size());  // every vertex of a sphere is on the hull
}

INSTANTIATE_TEST_SUITE_P(Radii, LocalFeatureSizeSphere, ::testing::Values(1.0, 3.0));

TEST(LocalFeatureSize, SphereWithHullNormalsAgrees) {
  const TriangleSoup soup = icosphere(3, 2.0);
  const LfsEstimate faces = estimate(soup);
  const LfsEstimate hull = estimate(soup, {.use_face_normals_for_hull = false});
  expect_consistent(hull, soup.points.size());
  EXPECT_NEAR(hull.min, 2.0, 0.06);
  EXPECT_NEAR(hull.median, faces.median, 1e-6);
}

// Inward-oriented faces would send the infinite pole inside; the hull normal takes over.
TEST(LocalFeatureSize, InvertedOrientationFallsBackToHullNormals) {
  TriangleSoup soup = torus(3.0, 1.0, 48, 24);
  for (Triangle& t : soup.triangles) std::swap(t[1], t[2]);
  const LfsEstimate inverted = estimate(soup);
  const LfsEstimate hull = estimate(soup, {.use_face_normals_for_hull = false});
  EXPECT_EQ(inverted.per_vertex, hull.per_vertex);
  EXPECT_GE(inverted.min, 0.9);
  EXPECT_LE(inverted.max, 1.1);
}

// Torus R = 3, r = 1: the inner medial axis is the core circle (distance r), the outer one
// the z axis (distance R - r = 2 from the inner equator), so lfs = r everywhere.
TEST(LocalFeatureSize, TorusMinorRadius) {
  const TriangleSoup soup = torus(3.0, 1.0, 64, 32);
  const LfsEstimate e = estimate(soup);
  expect_consistent(e, soup.points.size());
  EXPECT_GE(e.min, 0.9);
  EXPECT_LE(e.min, 1.1);
  EXPECT_NEAR(e.median, 1.0, 0.05);
  EXPECT_LE(e.max, 1.1);
  EXPECT_GT(e.hull_vertices, 0U);
  EXPECT_LT(e.hull_vertices, soup.points.size());
}

// A thin plate 0.1 thick: the medial axis runs between the two large faces, so lfs = 0.05 in
// the middle of them. Sampled every 0.04, the inner pole of a middle vertex is a corner of the
// top of its Voronoi cell, sqrt(2 * 0.02^2 + 0.05^2) ~ 0.0574 away.
TEST(LocalFeatureSize, ThinBoxHalfThickness) {
  const TriangleSoup soup = box({2.0, 2.0, 0.1}, 0.04);
  const LfsEstimate e = estimate(soup);
  expect_consistent(e, soup.points.size());
  EXPECT_LE(e.min, 0.06);
  EXPECT_LE(e.max, 0.06);
  int middle = 0;
  for (std::uint32_t v = 0; v < soup.points.size(); ++v) {
    const Vec3& p = soup.points[v];
    if (p.x > 0.5 && p.x < 1.5 && p.y > 0.5 && p.y < 1.5) {
      ++middle;
      EXPECT_GE(e.per_vertex[v], 0.05 - 1e-9) << "vertex " << v;
      EXPECT_LE(e.per_vertex[v], 0.06) << "vertex " << v;
    }
  }
  EXPECT_GT(middle, 0);
}

// The same plate sampled as coarsely as it is thick (spacing 0.1, twice lfs, far outside the
// sampling theory): the top and bottom grids make cubes whose centres are the inner poles,
// sqrt(3) * 0.05 ~ 0.0866 from the middle vertices; the estimate stays bounded by that and
// is smallest at the rims.
TEST(LocalFeatureSize, ThinBoxCoarselySampled) {
  const TriangleSoup soup = box({2.0, 2.0, 0.1}, 0.1);
  const LfsEstimate e = estimate(soup);
  expect_consistent(e, soup.points.size());
  EXPECT_LE(e.max, std::sqrt(3.0) * 0.05 + 1e-9);
  EXPECT_LE(e.min, 0.075);
}

TEST(LocalFeatureSize, DoubleTorusIsFiniteAndPositive) {
  const TriangleSoup soup = double_torus(2, 10);
  const LfsEstimate e = estimate(soup);
  expect_consistent(e, soup.points.size());
}

TEST(LocalFeatureSize, Deterministic) {
  const TriangleSoup soup = torus(3.0, 1.0, 48, 24);
  const LfsEstimate a = estimate(soup);
  const LfsEstimate b = estimate(soup);
  EXPECT_EQ(a.per_vertex, b.per_vertex);
  EXPECT_EQ(a.min, b.min);
  EXPECT_EQ(a.median, b.median);
  EXPECT_EQ(a.argmin_vertex, b.argmin_vertex);
  EXPECT_EQ(a.hull_vertices, b.hull_vertices);
}

// The Delaunay insertion and the poles run in parallel; a box's grid vertices are cospherical
// by the thousand. The estimates must be the same bit for bit with 1, 2 or 4 threads.
TEST(LocalFeatureSize, SameEstimatesWithAnyThreadCount) {
  const TriangleMesh mesh = TriangleMesh::from_soup(box({4.0, 3.0, 2.0}, 0.25));
  ASSERT_GT(mesh.n_vertices(), 500u);
  const auto run = [&](int threads) {
    tbb::task_arena arena(threads);
    return arena.execute([&] { return estimate_local_feature_size(mesh); });
  };
  const LfsEstimate reference = run(1);
  for (const int threads : {2, 4, 2, 4}) {
    const LfsEstimate e = run(threads);
    EXPECT_EQ(e.per_vertex, reference.per_vertex) << threads << " threads";
    EXPECT_EQ(e.hull_vertices, reference.hull_vertices);
    EXPECT_EQ(e.argmin_vertex, reference.argmin_vertex);
  }
}

// Renumbering the vertices permutes the estimates and changes nothing else, bit for bit.
TEST(LocalFeatureSize, PermutationOnlyReordersVertices) {
  for (const TriangleSoup& soup : {torus(3.0, 1.0, 48, 24), icosphere(3, 1.5), box({2.0, 2.0, 0.1}, 0.1)}) {
    const auto perm = random_permutation(soup.points.size(), 7);
    const LfsEstimate a = estimate(soup);
    const LfsEstimate b = estimate(renumbered(soup, perm));
    ASSERT_EQ(a.per_vertex.size(), b.per_vertex.size());
    for (std::uint32_t v = 0; v < soup.points.size(); ++v) {
      ASSERT_EQ(a.per_vertex[v], b.per_vertex[perm[v]]) << "vertex " << v;
    }
    EXPECT_EQ(a.min, b.min);
    EXPECT_EQ(a.max, b.max);
    EXPECT_EQ(a.median, b.median);
    EXPECT_EQ(a.p01, b.p01);
    EXPECT_EQ(a.p05, b.p05);
    EXPECT_EQ(a.hull_vertices, b.hull_vertices);
    EXPECT_EQ(a.per_vertex[a.argmin_vertex], b.per_vertex[b.argmin_vertex]);
  }
}

// Two coincident copies of a sphere: every point is duplicated; each copy gets the estimate
// of the single sphere.
TEST(LocalFeatureSize, CoincidentVerticesShareTheirEstimate) {
  const TriangleSoup single = icosphere(3, 1.0);
  TriangleSoup twice = single;
  const auto n = static_cast<std::uint32_t>(single.points.size());
  twice.points.insert(twice.points.end(), single.points.begin(), single.points.end());
  for (const Triangle& t : single.triangles) twice.triangles.push_back({t[0] + n, t[1] + n, t[2] + n});
  const LfsEstimate one = estimate(single);
  const LfsEstimate two = estimate(twice);
  expect_consistent(two, 2 * n);
  EXPECT_EQ(two.hull_vertices, 2 * n);
  for (std::uint32_t v = 0; v < n; ++v) {
    EXPECT_EQ(two.per_vertex[v], two.per_vertex[v + n]);
    EXPECT_NEAR(two.per_vertex[v], one.per_vertex[v], 1e-9);
  }
}

// A flattened tetrahedron: all points coplanar, no poles; the fallback is the bbox diagonal.
TEST(LocalFeatureSize, CoplanarFallsBackToDiagonal) {
  TriangleSoup soup;
  soup.points = {{0, 0, 0}, {3, 0, 0}, {0, 4, 0}, {1, 1, 0}};
  soup.triangles = {{0, 2, 1}, {0, 1, 3}, {1, 2, 3}, {2, 0, 3}};
  const LfsEstimate e = estimate(soup);
  expect_consistent(e, 4);
  for (const double x : e.per_vertex) EXPECT_DOUBLE_EQ(x, 5.0);
  EXPECT_EQ(e.hull_vertices, 4U);
}

TEST(LocalFeatureSize, TetrahedronIsFinite) {
  TriangleSoup soup;
  soup.points = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  soup.triangles = {{0, 2, 1}, {0, 1, 3}, {1, 2, 3}, {2, 0, 3}};
  const LfsEstimate e = estimate(soup);
  expect_consistent(e, 4);
  EXPECT_EQ(e.hull_vertices, 4U);
  EXPECT_LE(e.max, std::sqrt(3.0));
}

// A real scan (genus 1, 2,500 vertices): thin parts make the minimum a small fraction of the
// bounding-box diagonal, well below the median; both hull-normal choices agree there.
TEST(LocalFeatureSize, KittenFromSharedData) {
  HPDSMT_REQUIRE_DATA(file, "kitten.off");
  const TriangleSoup soup = read_mesh(file);
  const LfsEstimate e = estimate(soup);
  expect_consistent(e, soup.points.size());
  Vec3 lo = soup.points[0];
  Vec3 hi = soup.points[0];
  for (const Vec3& p : soup.points) {
    lo = component_min(lo, p);
    hi = component_max(hi, p);
  }
  const double diagonal = distance(lo, hi);
  EXPECT_GT(e.min, 1e-3 * diagonal);
  EXPECT_LT(e.min, 0.5 * e.median);
  EXPECT_LT(e.max, 0.5 * diagonal);
  EXPECT_GT(e.hull_vertices, 0U);
  const LfsEstimate hull = estimate(soup, {.use_face_normals_for_hull = false});
  EXPECT_NEAR(hull.min, e.min, 1e-9 * diagonal);
}

TEST(LocalFeatureSize, RejectsTooFewVertices) {
  TriangleSoup soup;
  soup.points = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  soup.triangles = {{0, 1, 2}};
  EXPECT_THROW((void)estimate(soup), InvalidArgument);
  EXPECT_THROW((void)estimate_local_feature_size(TriangleMesh{}), InvalidArgument);
}

TEST(LocalFeatureSize, RejectsDegenerateInputs) {
  TriangleSoup soup = icosphere(1);
  TriangleSoup all_same = soup;
  for (Vec3& p : all_same.points) p = {1, 2, 3};
  EXPECT_THROW((void)estimate(all_same), InvalidArgument);
  TriangleSoup with_nan = soup;
  with_nan.points[5].y = std::nan("");
  EXPECT_THROW((void)estimate(with_nan), InvalidArgument);
}

}  // namespace
}  // namespace hpdsmt
