// SPDX-License-Identifier: GPL-3.0-or-later
#include "hpdsmt/geometry/closest_point.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

namespace hpdsmt {
namespace {

// Reference closest point, computed differently from Ericson's method: the projection onto
// the plane (from the 2x2 normal equations) when it falls inside, else the nearest of the
// three edges, each edge by its own clamped projection.
double reference_segment_d2(const Vec3& p, const Vec3& a, const Vec3& b) {
  const Vec3 d = b - a;
  const double l2 = dot(d, d);
  const double t = l2 > 0 ? std::clamp(dot(p - a, d) / l2, 0.0, 1.0) : 0.0;
  return squared_distance(p, a + d * t);
}

double reference_triangle_d2(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c) {
  double best =
      std::min({reference_segment_d2(p, a, b), reference_segment_d2(p, b, c), reference_segment_d2(p, c, a)});
  const Vec3 e0 = b - a, e1 = c - a, r = p - a;
  const double a00 = dot(e0, e0), a01 = dot(e0, e1), a11 = dot(e1, e1);
  const double det = a00 * a11 - a01 * a01;
  if (det > 1e-12 * a00 * a11) {
    const double b0 = dot(r, e0), b1 = dot(r, e1);
    const double s = (a11 * b0 - a01 * b1) / det;
    const double t = (a00 * b1 - a01 * b0) / det;
    if (s >= 0 && t >= 0 && s + t <= 1) best = std::min(best, squared_distance(p, a + e0 * s + e1 * t));
  }
  return best;
}

void expect_consistent(const TriangleClosestPoint& r, const Vec3& p, const Vec3& a, const Vec3& b,
                       const Vec3& c) {
  const auto& w = r.barycentric;
  for (double x : w) {
    EXPECT_GE(x, 0.0);
    EXPECT_LE(x, 1.0);
  }
  EXPECT_NEAR(w[0] + w[1] + w[2], 1.0, 1e-12);
  const Vec3 q = a * w[0] + b * w[1] + c * w[2];
  const double scale = std::max({norm(a), norm(b), norm(c), 1.0});
  EXPECT_NEAR(distance(q, r.point), 0.0, 1e-12 * scale);
  EXPECT_DOUBLE_EQ(r.squared_distance, squared_distance(p, r.point));
}

TEST(ClosestPoint, MatchesReferenceOnRandomTriangles) {
  std::mt19937_64 rng(20240601);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  auto rp = [&](double s) { return Vec3{u(rng), u(rng), u(rng)} * s; };
  for (int i = 0; i < 200000; ++i) {
    const Vec3 a = rp(1), b = rp(1), c = rp(1), p = rp(2);
    const TriangleClosestPoint r = closest_point_on_triangle(p, a, b, c);
    const double ref = reference_triangle_d2(p, a, b, c);
    ASSERT_NEAR(r.squared_distance, ref, 1e-12 * (1 + ref)) << "case " << i;
    if (i % 50 == 0) expect_consistent(r, p, a, b, c);
  }
}

TEST(ClosestPoint, NoSampledPointOfTheTriangleIsCloser) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0), v(0.0, 1.0);
  for (int i = 0; i < 300; ++i) {
    const Vec3 a{u(rng), u(rng), u(rng)}, b{u(rng), u(rng), u(rng)}, c{u(rng), u(rng), u(rng)};
    const Vec3 p = Vec3{u(rng), u(rng), u(rng)} * 1.5;
    const TriangleClosestPoint r = closest_point_on_triangle(p, a, b, c);
    for (int k = 0; k < 500; ++k) {
      const double s = std::sqrt(v(rng)), t = v(rng);
      const Vec3 q = a * (1 - s) + b * (s * (1 - t)) + c * (s * t);
      ASSERT_GE(squared_distance(p, q), r.squared_distance - 1e-14);
    }
  }
}

TEST(ClosestPoint, Regions) {
  const Vec3 a{0, 0, 0}, b{1, 0, 0}, c{0, 1, 0};
  // face
  auto r = closest_point_on_triangle({0.25, 0.25, 2}, a, b, c);
  EXPECT_DOUBLE_EQ(r.squared_distance, 4.0);
  EXPECT_NEAR(r.barycentric[0], 0.5, 1e-15);
  EXPECT_NEAR(r.barycentric[1], 0.25, 1e-15);
  EXPECT_NEAR(r.barycentric[2], 0.25, 1e-15);
  // vertices
  r = closest_point_on_triangle({-1, -1, 0}, a, b, c);
  EXPECT_EQ(r.point, a);
  EXPECT_EQ(r.barycentric, (std::array<double, 3>{1, 0, 0}));
  r = closest_point_on_triangle({2, -1, 1}, a, b, c);
  EXPECT_EQ(r.point, b);
  EXPECT_DOUBLE_EQ(r.squared_distance, 3.0);
  r = closest_point_on_triangle({-0.5, 3, 0}, a, b, c);
  EXPECT_EQ(r.point, c);
  // edges
  r = closest_point_on_triangle({0.5, -2, 0}, a, b, c);
  EXPECT_EQ(r.point, (Vec3{0.5, 0, 0}));
  r = closest_point_on_triangle({-3, 0.25, 1}, a, b, c);
  EXPECT_EQ(r.point, (Vec3{0, 0.25, 0}));
  EXPECT_DOUBLE_EQ(r.squared_distance, 10.0);
  r = closest_point_on_triangle({1, 1, 0}, a, b, c);
  EXPECT_NEAR(r.point.x, 0.5, 1e-15);
  EXPECT_NEAR(r.point.y, 0.5, 1e-15);
  EXPECT_NEAR(r.barycentric[1], 0.5, 1e-15);
  EXPECT_NEAR(r.barycentric[2], 0.5, 1e-15);
  // a point of the triangle is its own closest point
  r = closest_point_on_triangle({0.2, 0.3, 0}, a, b, c);
  EXPECT_LT(r.squared_distance, 1e-30);
}

TEST(ClosestPoint, DegenerateTriangles) {
  std::mt19937_64 rng(99);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  auto rp = [&] { return Vec3{u(rng), u(rng), u(rng)}; };
  for (int i = 0; i < 20000; ++i) {
    const Vec3 a = rp(), b = rp(), p = rp() * 2;
    const double s = u(rng) * 2;  // collinear, inside or outside [a, b]
    const Vec3 cases[][3] = {
        {a, a, a},                                               // a point
        {a, a, b},                                               // repeated corner
        {a, b, b},                                               //
        {a, b, a + (b - a) * s},                                 // collinear
        {a + (b - a) * s, a, b},                                 //
        {a, a + (b - a) * 0.3 + Vec3{1e-14, -2e-14, 1e-14}, b},  // sliver, rounding-level area
    };
    int k = 0;
    for (const auto& t : cases) {
      ++k;
      const TriangleClosestPoint r = closest_point_on_triangle(p, t[0], t[1], t[2]);
      ASSERT_TRUE(is_finite(r.point));
      const double ref = std::min({reference_segment_d2(p, t[0], t[1]), reference_segment_d2(p, t[1], t[2]),
                                   reference_segment_d2(p, t[2], t[0])});
      ASSERT_NEAR(r.squared_distance, ref, 1e-12 * (1 + ref)) << "case " << i << " kind " << k;
      expect_consistent(r, p, t[0], t[1], t[2]);
    }
  }
}

TEST(ClosestPoint, Segment) {
  const Vec3 a{0, 0, 0}, b{2, 0, 0};
  EXPECT_EQ(closest_point_on_segment({1, 1, 0}, a, b).t, 0.5);
  EXPECT_EQ(closest_point_on_segment({-1, 1, 0}, a, b).t, 0.0);
  EXPECT_EQ(closest_point_on_segment({5, 1, 0}, a, b).point, b);
  const auto r = closest_point_on_segment({1, 1, 0}, a, a);
  EXPECT_EQ(r.t, 0.0);
  EXPECT_DOUBLE_EQ(r.squared_distance, 2.0);
}

}  // namespace
}  // namespace hpdsmt
