// SPDX-License-Identifier: GPL-3.0-or-later
#include "hpdsmt/io/polygon_triangulation.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <numeric>

#include "hpdsmt/mesh/exceptions.h"
#include "io_test_support.h"

using namespace hpdsmt;
using namespace hpdsmt::io_test;

namespace {

std::vector<std::uint32_t> iota_polygon(std::size_t n) {
  std::vector<std::uint32_t> p(n);
  std::iota(p.begin(), p.end(), 0u);
  return p;
}

Vec3 triangle_normal(const std::vector<Vec3>& pts, const Triangle& t) {
  return cross(pts[t[1]] - pts[t[0]], pts[t[2]] - pts[t[0]]);
}

// The triangles tile the polygon: its edges once, in order; diagonals twice, opposite.
void expect_tiles(const std::vector<std::uint32_t>& polygon, const std::vector<Triangle>& triangles) {
  TriangleSoup soup;
  soup.triangles = triangles;
  std::vector<std::uint64_t> directed;
  for (const Triangle& t : triangles) {
    for (int k = 0; k < 3; ++k)
      directed.push_back((std::uint64_t{t[static_cast<std::size_t>(k)]} << 32) |
                         t[static_cast<std::size_t>((k + 1) % 3)]);
  }
  std::sort(directed.begin(), directed.end());
  for (std::size_t i = 0; i < polygon.size(); ++i) {
    const std::uint64_t e = (std::uint64_t{polygon[i]} << 32) | polygon[(i + 1) % polygon.size()];
    EXPECT_TRUE(std::binary_search(directed.begin(), directed.end(), e))
        << "boundary edge " << i << " missing";
  }
  EXPECT_EQ(edge_stats(soup).border_edges, polygon.size());
  EXPECT_EQ(edge_stats(soup).repeated_directed, 0u);
}

TEST(PolygonTriangulation, ConvexAndNonConvexPolygonsAreEarClipped) {
  // A star-shaped, strongly non-convex decagon in a tilted plane.
  std::vector<Vec3> pts;
  const Vec3 u = normalized(Vec3{1, 1, 0});
  const Vec3 v = normalized(Vec3{-1, 1, 2});
  for (int i = 0; i < 10; ++i) {
    const double angle = 2.0 * std::numbers::pi * i / 10.0;
    const double r = i % 2 == 0 ? 1.0 : 0.3;
    pts.push_back(Vec3{5, -3, 2} + r * std::cos(angle) * u + r * std::sin(angle) * v);
  }
  const Vec3 plane_normal = cross(u, v);
  const auto polygon = iota_polygon(10);
  std::vector<Triangle> out;
  EXPECT_TRUE(triangulate_polygon(pts, polygon, out));
  ASSERT_EQ(out.size(), 8u);
  double area = 0.0;
  for (const Triangle& t : out) {
    const Vec3 n = triangle_normal(pts, t);
    EXPECT_GT(dot(n, plane_normal), 0.0) << "flipped or outside triangle";
    area += 0.5 * norm(n);
  }
  // Star area: 10 triangles (centre, outer, inner) of area 0.5 * 1 * 0.3 * sin(36 deg).
  EXPECT_NEAR(area, 10 * 0.5 * 0.3 * std::sin(std::numbers::pi / 5.0), 1e-12);
  expect_tiles(polygon, out);

  // Reversed orientation keeps the reversed winding.
  std::vector<std::uint32_t> reversed(polygon.rbegin(), polygon.rend());
  out.clear();
  EXPECT_TRUE(triangulate_polygon(pts, reversed, out));
  for (const Triangle& t : out) EXPECT_LT(dot(triangle_normal(pts, t), plane_normal), 0.0);
  expect_tiles(reversed, out);
}

TEST(PolygonTriangulation, IsDeterministicAndUsesOnlyPolygonIndices) {
  const std::vector<Vec3> pts = {{9, 9, 9}, {0, 0, 0}, {2, 0, 0}, {2, 1, 0}, {1, 1, 0}, {1, 2, 0}, {0, 2, 0}};
  const std::vector<std::uint32_t> polygon = {1, 2, 3, 4, 5, 6};
  std::vector<Triangle> a, b;
  triangulate_polygon(pts, polygon, a);
  triangulate_polygon(pts, polygon, b);
  EXPECT_EQ(a, b);
  ASSERT_EQ(a.size(), 4u);
  for (const Triangle& t : a) {
    for (std::uint32_t i : t) EXPECT_NE(i, 0u);
    EXPECT_GT(triangle_normal(pts, t).z, 0.0);
  }
  expect_tiles(polygon, a);
}

TEST(PolygonTriangulation, DegeneratePolygonsFallBackToAFan) {
  // All corners on a line: no normal.
  const std::vector<Vec3> line = {{0, 0, 0}, {1, 0, 0}, {2, 0, 0}, {3, 0, 0}, {4, 0, 0}};
  std::vector<Triangle> out;
  EXPECT_FALSE(triangulate_polygon(line, iota_polygon(5), out));
  EXPECT_EQ(out, (std::vector<Triangle>{{0, 1, 2}, {0, 2, 3}, {0, 3, 4}}));
  // A repeated corner blocks every ear through it.
  const std::vector<Vec3> square = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}};
  out.clear();
  triangulate_polygon(square, std::vector<std::uint32_t>{0, 1, 2, 2, 3}, out);
  EXPECT_EQ(out.size(), 3u);
  // Non-finite coordinates do not crash.
  const std::vector<Vec3> bad = {{0, 0, 0}, {1e308, 0, 0}, {1e308, 1e308, 0}, {-1e308, 1e308, 0}};
  out.clear();
  triangulate_polygon(bad, iota_polygon(4), out);
  EXPECT_EQ(out.size(), 2u);
}

TEST(PolygonTriangulation, LargePolygonsAreFanned) {
  const std::size_t n = max_ear_clipping_vertices + 1;
  std::vector<Vec3> circle;
  for (std::size_t i = 0; i < n; ++i) {
    const double a = 2.0 * std::numbers::pi * static_cast<double>(i) / static_cast<double>(n);
    circle.push_back({std::cos(a), std::sin(a), 0.0});
  }
  std::vector<Triangle> out;
  EXPECT_FALSE(triangulate_polygon(circle, iota_polygon(n), out));
  EXPECT_EQ(out.size(), n - 2);
  out.clear();
  circle.resize(max_ear_clipping_vertices);
  EXPECT_TRUE(triangulate_polygon(circle, iota_polygon(circle.size()), out));
  EXPECT_EQ(out.size(), circle.size() - 2);
}

TEST(PolygonTriangulation, RejectsBadArguments) {
  const std::vector<Vec3> pts = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  std::vector<Triangle> out;
  EXPECT_THROW(triangulate_polygon(pts, std::vector<std::uint32_t>{0, 1}, out), InvalidArgument);
  EXPECT_THROW(triangulate_polygon(pts, std::vector<std::uint32_t>{0, 1, 3}, out), InvalidArgument);
  EXPECT_TRUE(out.empty());
}

}  // namespace
