// SPDX-License-Identifier: GPL-3.0-or-later
#include "hpdsmt/geometry/aabb_tree.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <thread>

#include "hpdsmt/mesh/exceptions.h"
#include "procedural_shapes.h"

namespace hpdsmt {
namespace {

struct BruteHit {
  std::uint32_t face = ClosestHit::no_face;
  double d2 = std::numeric_limits<double>::infinity();
};

// Same tie rule as the tree: smallest face index among equal distances.
BruteHit brute_closest(const TriangleSoup& s, const Vec3& q) {
  BruteHit best;
  for (std::uint32_t f = 0; f < s.triangles.size(); ++f) {
    const Triangle& t = s.triangles[f];
    const double d2 = squared_distance_to_triangle(q, s.points[t[0]], s.points[t[1]], s.points[t[2]]);
    if (d2 < best.d2) best = {f, d2};
  }
  return best;
}

std::vector<std::uint32_t> brute_ball(const TriangleSoup& s, const Vec3& c, double r) {
  std::vector<std::uint32_t> out;
  for (std::uint32_t f = 0; f < s.triangles.size(); ++f) {
    const Triangle& t = s.triangles[f];
    if (squared_distance_to_triangle(c, s.points[t[0]], s.points[t[1]], s.points[t[2]]) <= r * r)
      out.push_back(f);
  }
  return out;
}

std::vector<Vec3> random_queries(std::size_t n, double extent, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-extent, extent);
  std::vector<Vec3> q(n);
  for (Vec3& p : q) p = {u(rng), u(rng), u(rng)};
  return q;
}

TriangleSoup test_mesh() {
  return test::jitter(test::icosphere(4), 0.01, 3);
}  // 5120 triangles

class AabbTreeVsBruteForce : public ::testing::TestWithParam<AabbTreeOptions> {};

TEST_P(AabbTreeVsBruteForce, ClosestPoint) {
  const TriangleSoup s = test_mesh();
  const TriangleAabbTree tree(s, GetParam());
  ASSERT_EQ(tree.size(), s.triangles.size());
  // Near the surface, inside, outside and far away.
  std::vector<Vec3> queries = random_queries(3000, 1.6, 11);
  for (const Vec3& p : random_queries(300, 30.0, 12)) queries.push_back(p);
  for (const Vec3& p : random_queries(300, 0.1, 13)) queries.push_back(p);
  for (std::size_t i = 0; i < 500; ++i) queries.push_back(s.points[i]);  // exactly on vertices: ties
  for (const Vec3& q : queries) {
    const ClosestHit hit = tree.closest_point(q);
    const BruteHit ref = brute_closest(s, q);
    ASSERT_TRUE(hit.found());
    ASSERT_EQ(hit.squared_distance, ref.d2);
    ASSERT_EQ(hit.face, ref.face);
    const Triangle& t = s.triangles[hit.face];
    const Vec3 from_bary = s.points[t[0]] * hit.barycentric[0] + s.points[t[1]] * hit.barycentric[1] +
                           s.points[t[2]] * hit.barycentric[2];
    ASSERT_NEAR(distance(from_bary, hit.point), 0.0, 1e-12);
  }
}

TEST_P(AabbTreeVsBruteForce, BallQueries) {
  const TriangleSoup s = test_mesh();
  const TriangleAabbTree tree(s, GetParam());
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> radius(0.0, 0.5);
  for (const Vec3& c : random_queries(400, 1.3, 21)) {
    const double r = radius(rng);
    ASSERT_EQ(tree.triangles_in_ball(c, r), brute_ball(s, c, r));
  }
  EXPECT_EQ(tree.triangles_in_ball({}, 100.0).size(), s.triangles.size());
  EXPECT_TRUE(tree.triangles_in_ball(s.points[0], -1.0).empty());
  EXPECT_TRUE(tree.triangles_in_ball(s.points[0], std::nan("")).empty());
  // radius 0 at a vertex: exactly the triangles sharing it (jittered, so 5 or 6)
  const auto at_vertex = tree.triangles_in_ball(s.points[12], 0.0);
  EXPECT_GE(at_vertex.size(), 5u);
  EXPECT_LE(at_vertex.size(), 6u);
}

INSTANTIATE_TEST_SUITE_P(Options, AabbTreeVsBruteForce,
                         ::testing::Values(AabbTreeOptions{}, AabbTreeOptions{.split = AabbSplit::median},
                                           AabbTreeOptions{.max_leaf_size = 1},
                                           AabbTreeOptions{.split = AabbSplit::median, .max_leaf_size = 16},
                                           AabbTreeOptions{.max_leaf_size = 8, .sah_bins = 2}));

TEST(AabbTree, HintAndBound) {
  const TriangleSoup s = test_mesh();
  const TriangleAabbTree tree(s);
  std::mt19937_64 rng(8);
  std::uniform_int_distribution<std::uint32_t> face(0, static_cast<std::uint32_t>(s.triangles.size() - 1));
  for (const Vec3& q : random_queries(1000, 1.5, 31)) {
    const ClosestHit plain = tree.closest_point(q);
    const ClosestHit hinted = tree.closest_point(q, {.hint_face = face(rng)});
    EXPECT_EQ(hinted.face, plain.face);
    EXPECT_EQ(hinted.squared_distance, plain.squared_distance);
    const double bound = plain.squared_distance * (q.x > 0 ? 1.0 : 0.999);
    const ClosestHit bounded = tree.closest_point(q, {.max_squared_distance = bound});
    if (q.x > 0) {
      EXPECT_EQ(bounded.face, plain.face);  // a bound equal to the distance still finds it
    } else if (plain.squared_distance > 0) {
      EXPECT_FALSE(bounded.found());
    }
  }
}

TEST(AabbTree, CallbackCanStopEarly) {
  const TriangleSoup s = test_mesh();
  const TriangleAabbTree tree(s);
  int calls = 0;
  tree.for_each_triangle_in_ball({}, 10.0, [&](std::uint32_t) { return ++calls < 3; });
  EXPECT_EQ(calls, 3);
}

TEST(AabbTree, EmptySingleAndDuplicates) {
  const TriangleAabbTree empty;
  EXPECT_TRUE(empty.empty());
  EXPECT_FALSE(empty.closest_point({1, 2, 3}).found());
  EXPECT_TRUE(empty.triangles_in_ball({}, 1e9).empty());
  const TriangleAabbTree empty2(TriangleSoup{{{0, 0, 0}}, {}});
  EXPECT_FALSE(empty2.closest_point({}).found());

  const TriangleSoup one{{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}, {{0, 1, 2}}};
  const TriangleAabbTree single(one);
  const ClosestHit h = single.closest_point({0.25, 0.25, 1});
  EXPECT_EQ(h.face, 0u);
  EXPECT_DOUBLE_EQ(h.squared_distance, 1.0);

  // 1000 copies of the same triangle plus degenerate ones: all centroids coincide.
  TriangleSoup dup{{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}, {}};
  for (int i = 0; i < 1000; ++i)
    dup.triangles.push_back({static_cast<std::uint32_t>(i % 3), static_cast<std::uint32_t>((i + 1) % 3),
                             static_cast<std::uint32_t>((i + 2) % 3)});
  dup.triangles.push_back({0, 0, 0});
  const TriangleAabbTree dtree(dup);
  const ClosestHit d = dtree.closest_point({0.2, 0.2, 3});
  EXPECT_EQ(d.face, 0u);  // smallest index among equals
  EXPECT_EQ(dtree.triangles_in_ball({0, 0, 0.5}, 0.5).size(), dup.triangles.size());
  EXPECT_LT(dtree.depth(), 20u);
}

TEST(AabbTree, Deterministic) {
  const TriangleSoup s = test::torus(120, 40, 1.0, 0.3, 0.2);
  const TriangleAabbTree t1(s), t2(s);
  EXPECT_EQ(t1.node_count(), t2.node_count());
  EXPECT_EQ(t1.depth(), t2.depth());
  for (const Vec3& q : random_queries(500, 1.5, 41)) {
    const ClosestHit a = t1.closest_point(q), b = t2.closest_point(q);
    EXPECT_EQ(a.face, b.face);
    EXPECT_EQ(a.point, b.point);
  }
}

TEST(AabbTree, ConcurrentQueries) {
  const TriangleSoup s = test::torus(200, 60, 1.0, 0.3, 0.2);
  const TriangleAabbTree tree(s);
  const std::vector<Vec3> queries = random_queries(20000, 1.5, 51);
  std::vector<std::uint32_t> serial(queries.size());
  for (std::size_t i = 0; i < queries.size(); ++i) serial[i] = tree.closest_point(queries[i]).face;
  std::vector<std::uint32_t> parallel(queries.size());
  std::vector<std::thread> threads;
  for (unsigned t = 0; t < 4; ++t) {
    threads.emplace_back([&, t] {
      for (std::size_t i = t; i < queries.size(); i += 4) parallel[i] = tree.closest_point(queries[i]).face;
    });
  }
  for (auto& th : threads) th.join();
  EXPECT_EQ(serial, parallel);
}

TEST(AabbTree, CoordinatesBeyondTheFloatRange) {
  // Squares stay finite (1e200), but the float boxes need infinite bounds.
  TriangleSoup s{{{1e100, 0, 0},
                  {1e100, 1, 0},
                  {1e100, 0, 1},
                  {-1e100, 0, 0},
                  {-1e100, 1, 0},
                  {-1e100, 0, 1},
                  {0, 0, 0},
                  {1, 0, 0},
                  {0, 1, 0}},
                 {{0, 1, 2}, {3, 4, 5}, {6, 7, 8}}};
  const TriangleAabbTree tree(s, {.max_leaf_size = 1});
  EXPECT_EQ(tree.closest_point({0.1, 0.1, 1}).face, 2u);
  EXPECT_EQ(tree.closest_point({2e100, 0, 0}).face, 0u);
  EXPECT_EQ(tree.closest_point({-2e100, 0.2, 0.2}).face, 1u);
  EXPECT_EQ(tree.triangles_in_ball({1e100, 0, 0}, 1.0), (std::vector<std::uint32_t>{0}));
}

TEST(AabbTree, InvalidInput) {
  EXPECT_THROW(TriangleAabbTree(TriangleSoup{{{0, 0, 0}}, {{0, 0, 1}}}), InvalidArgument);
  EXPECT_THROW(TriangleAabbTree(TriangleSoup{{{0, 0, 0}, {1, 0, 0}, {0, std::nan(""), 0}}, {{0, 1, 2}}}),
               InvalidArgument);
  const TriangleSoup one{{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}, {{0, 1, 2}}};
  EXPECT_THROW(TriangleAabbTree(one, {.max_leaf_size = 0}), InvalidArgument);
  EXPECT_THROW(TriangleAabbTree(one, {.sah_bins = 1}), InvalidArgument);
  EXPECT_THROW((void)TriangleAabbTree(one).triangle(1), InvalidArgument);
}

}  // namespace
}  // namespace hpdsmt
