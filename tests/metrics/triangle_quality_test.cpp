// SPDX-License-Identifier: GPL-3.0-or-later
#include "hpdsmt/metrics/triangle_quality.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numeric>
#include <random>

#include "../geometry/procedural_shapes.h"
#include "hpdsmt/mesh/exceptions.h"
#include "hpdsmt/metrics/quality_bounds.h"

namespace hpdsmt {
namespace {

std::size_t total(const Histogram& h) {
  return std::accumulate(h.counts.begin(), h.counts.end(), std::size_t{0});
}

TEST(TriangleShape, Equilateral) {
  const Vec3 a{0, 0, 0}, b{2, 0, 0}, c{1, std::sqrt(3.0), 0};
  const TriangleShape s = triangle_shape(a, b, c);
  EXPECT_NEAR(s.aspect_ratio, 1.0, 1e-14);
  EXPECT_NEAR(s.min_angle_degrees, 60.0, 1e-12);
  EXPECT_NEAR(s.max_angle_degrees, 60.0, 1e-12);
  EXPECT_NEAR(aspect_ratio(a, b, c), 1.0, 1e-14);
  EXPECT_NEAR(min_angle_degrees(c, a, b), 60.0, 1e-12);
}

TEST(TriangleShape, RightIsosceles) {
  // Legs 1: longest edge sqrt(2), area 1/2, so Q = sqrt(3) * 2 / (4 * 0.5) = sqrt(3).
  const Vec3 a{0, 0, 0}, b{1, 0, 0}, c{0, 1, 0};
  const double expected_q = std::sqrt(3.0) * 2.0 / (4.0 * 0.5);
  for (const auto& t : {std::array{a, b, c}, std::array{b, c, a}, std::array{c, b, a}}) {
    const TriangleShape s = triangle_shape(t[0], t[1], t[2]);
    EXPECT_NEAR(s.aspect_ratio, expected_q, 1e-14);
    EXPECT_NEAR(s.min_angle_degrees, 45.0, 1e-12);
    EXPECT_NEAR(s.max_angle_degrees, 90.0, 1e-12);
  }
}

TEST(TriangleShape, ScaleAndRotationInvariant) {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int i = 0; i < 100; ++i) {
    const Vec3 a{u(rng), u(rng), u(rng)}, b{u(rng), u(rng), u(rng)}, c{u(rng), u(rng), u(rng)};
    const TriangleShape s = triangle_shape(a, b, c);
    const TriangleShape t =
        triangle_shape(a * 1000.0 + Vec3{5, 6, 7}, b * 1000.0 + Vec3{5, 6, 7}, c * 1000.0 + Vec3{5, 6, 7});
    EXPECT_NEAR(s.aspect_ratio, t.aspect_ratio, 1e-9 * s.aspect_ratio);
    EXPECT_NEAR(s.min_angle_degrees, t.min_angle_degrees, 1e-9);
    // Q >= 1 and the usual relation to the angles: Q >= sqrt(3) cot(min angle) / ... at least 1
    EXPECT_GE(s.aspect_ratio, 1.0 - 1e-12);
    EXPECT_LE(s.min_angle_degrees, 60.0 + 1e-12);
    EXPECT_GE(s.max_angle_degrees, 60.0 - 1e-12);
  }
}

TEST(TriangleShape, Degenerate) {
  const Vec3 a{0, 0, 0}, b{1, 0, 0}, m{0.3, 0, 0};
  for (const auto& t :
       {std::array{a, b, m}, std::array{a, a, b}, std::array{a, a, a}, std::array{a, b, Vec3{3, 0, 0}}}) {
    const TriangleShape s = triangle_shape(t[0], t[1], t[2]);
    EXPECT_TRUE(std::isinf(s.aspect_ratio));
    EXPECT_EQ(s.min_angle_degrees, 0.0);
    EXPECT_NEAR(s.max_angle_degrees, 180.0, 1e-12);
  }
}

TEST(ScalarStats, KnownSets) {
  const std::vector<double> v{2, 4, 4, 4, 5, 5, 7, 9};
  const ScalarStats s = scalar_stats(v);
  EXPECT_EQ(s.count, 8u);
  EXPECT_DOUBLE_EQ(s.mean, 5.0);
  EXPECT_DOUBLE_EQ(s.sd, 2.0);  // population sd
  EXPECT_EQ(s.min, 2.0);
  EXPECT_EQ(s.max, 9.0);
  const ScalarStats one = scalar_stats(std::vector<double>{3.5});
  EXPECT_EQ(one.sd, 0.0);
  EXPECT_EQ(one.mean, 3.5);
  const ScalarStats none = scalar_stats({});
  EXPECT_EQ(none.count, 0u);
  EXPECT_TRUE(std::isnan(none.mean));
  // large offset: the two-pass sd stays exact
  const ScalarStats big = scalar_stats(std::vector<double>{1e9 + 1, 1e9 + 3});
  EXPECT_DOUBLE_EQ(big.sd, 1.0);
}

TEST(TriangleQuality, Valence) {
  const QualityStats tet = triangle_quality(test::tetrahedron());
  EXPECT_EQ(tet.valence.min, 3.0);
  EXPECT_EQ(tet.valence.max, 3.0);
  EXPECT_EQ(tet.valence.count, 4u);
  const QualityStats oct = triangle_quality(test::octahedron());
  EXPECT_EQ(oct.valence.min, 4.0);
  EXPECT_EQ(oct.valence.max, 4.0);
  EXPECT_EQ(oct.valence.sd, 0.0);
  const QualityStats ico = triangle_quality(test::icosahedron());
  EXPECT_EQ(ico.valence.min, 5.0);
  EXPECT_EQ(ico.valence.max, 5.0);
  EXPECT_EQ(ico.valence.mean, 5.0);
  EXPECT_NEAR(ico.aspect_ratio.max, 1.0, 1e-12);
  EXPECT_NEAR(ico.min_angle.min, 60.0, 1e-10);

  // Icosphere(2): 12 vertices of valence 5, 150 of valence 6; mean 2E/V.
  const TriangleSoup s = test::icosphere(2);
  const QualityStats q = triangle_quality(s);
  EXPECT_EQ(q.valence.count, 162u);
  EXPECT_EQ(q.valence.min, 5.0);
  EXPECT_EQ(q.valence.max, 6.0);
  EXPECT_NEAR(q.valence.mean, 2.0 * 480 / 162, 1e-12);
  const double p5 = 12.0 / 162;
  EXPECT_NEAR(q.valence.sd, std::sqrt(p5 * (1 - p5)), 1e-12);
}

TEST(TriangleQuality, UnusedVerticesAreIgnored) {
  TriangleSoup s = test::tetrahedron();
  s.points.push_back({9, 9, 9});
  const QualityStats q = triangle_quality(s);
  EXPECT_EQ(q.valence.count, 4u);
  EXPECT_EQ(q.valence.min, 3.0);
  EXPECT_EQ(vertex_valences(s).back(), 0u);
}

TEST(TriangleQuality, StatsAndHistograms) {
  const TriangleSoup s = test::jitter(test::icosphere(3), 0.01, 17);
  const QualityStats plain = triangle_quality(s);
  EXPECT_FALSE(plain.min_angle_histogram.has_value());
  const QualityStats q = triangle_quality(s, {.histograms = true, .histogram_bins = 12});
  EXPECT_EQ(q.triangles, s.triangles.size());
  ASSERT_TRUE(q.min_angle_histogram && q.max_angle_histogram && q.aspect_ratio_histogram);
  EXPECT_EQ(q.min_angle_histogram->counts.size(), 12u);
  EXPECT_EQ(total(*q.min_angle_histogram), q.triangles);
  EXPECT_EQ(total(*q.max_angle_histogram), q.triangles);
  EXPECT_EQ(total(*q.aspect_ratio_histogram), q.aspect_ratio.count);
  EXPECT_EQ(q.min_angle_histogram->lo, 0.0);
  EXPECT_EQ(q.max_angle_histogram->hi, 180.0);

  // Independent recomputation of the per-triangle stats.
  std::vector<double> mins, maxs, qs;
  std::size_t below = 0;
  for (const Triangle& t : s.triangles) {
    const TriangleShape sh = triangle_shape(s.points[t[0]], s.points[t[1]], s.points[t[2]]);
    mins.push_back(sh.min_angle_degrees);
    maxs.push_back(sh.max_angle_degrees);
    qs.push_back(sh.aspect_ratio);
    below += sh.min_angle_degrees < 30 ? 1 : 0;
  }
  EXPECT_EQ(q.min_angle.min, *std::min_element(mins.begin(), mins.end()));
  EXPECT_EQ(q.max_angle.max, *std::max_element(maxs.begin(), maxs.end()));
  EXPECT_EQ(q.aspect_ratio.max, *std::max_element(qs.begin(), qs.end()));
  EXPECT_NEAR(q.aspect_ratio.mean, std::accumulate(qs.begin(), qs.end(), 0.0) / qs.size(), 1e-12);
  EXPECT_DOUBLE_EQ(q.share_min_angle_below_30, static_cast<double>(below) / s.triangles.size());
  EXPECT_EQ(q.degenerate_triangles, 0u);
}

TEST(TriangleQuality, DegenerateTrianglesAreCountedNotAveraged) {
  TriangleSoup s{{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {2, 0, 0}}, {{0, 1, 2}, {0, 1, 3}, {2, 2, 2}}};
  const QualityStats q = triangle_quality(s, {.histograms = true});
  EXPECT_EQ(q.triangles, 3u);
  EXPECT_EQ(q.degenerate_triangles, 2u);
  EXPECT_EQ(q.aspect_ratio.count, 1u);
  EXPECT_NEAR(q.aspect_ratio.max, std::sqrt(3.0), 1e-14);
  EXPECT_EQ(q.min_angle.count, 3u);
  EXPECT_EQ(q.min_angle.min, 0.0);
  EXPECT_NEAR(q.max_angle.max, 180.0, 1e-12);
  EXPECT_NEAR(q.share_min_angle_below_30, 2.0 / 3.0, 1e-15);
  EXPECT_EQ(total(*q.aspect_ratio_histogram), 1u);
  EXPECT_EQ(total(*q.max_angle_histogram), 3u);
}

TEST(TriangleQuality, EmptyAndInvalid) {
  const QualityStats q = triangle_quality(TriangleSoup{});
  EXPECT_EQ(q.triangles, 0u);
  EXPECT_TRUE(std::isnan(q.min_angle.mean));
  EXPECT_THROW((void)triangle_quality(TriangleSoup{{{0, 0, 0}}, {{0, 1, 2}}}), InvalidArgument);
  EXPECT_THROW((void)triangle_quality(test::tetrahedron(), {.histogram_bins = 0}), InvalidArgument);
}

TEST(BoundViolations, AtAndBeyondTheBound) {
  const double c = 0.95;
  const double theta = std::asin(c / 2);
  // Exactly at the bound: no violation (tolerance). Slightly worse: all three.
  TriangleSoup s{{{-1, 0, 0},
                  {1, 0, 0},
                  {0, std::tan(theta), 0},
                  {0, std::tan(theta) * 0.99, 0},
                  {0, std::sqrt(3.0), 0}},
                 {{0, 1, 2}, {0, 1, 3}, {0, 1, 4}}};
  const BoundViolations v = count_bound_violations(s, c);
  EXPECT_EQ(v.triangles, 3u);
  EXPECT_EQ(v.above_aspect_ratio_bound, 1u);
  EXPECT_EQ(v.below_min_angle_bound, 1u);
  EXPECT_EQ(v.above_max_angle_bound, 1u);
  EXPECT_EQ(v.violating_triangles, 1u);
  EXPECT_NEAR(v.aspect_ratio_bound, 3.2088, 1e-4);
  EXPECT_NEAR(v.min_angle_bound_degrees, 28.36, 0.01);
  // A zero tolerance still accepts the equilateral triangle; a degenerate one breaks all.
  TriangleSoup d{{{0, 0, 0}, {1, 0, 0}, {2, 0, 0}}, {{0, 1, 2}}};
  const BoundViolations dv = count_bound_violations(d, c, {.relative_tolerance = 0});
  EXPECT_EQ(dv.above_aspect_ratio_bound + dv.below_min_angle_bound + dv.above_max_angle_bound, 3u);
  EXPECT_THROW((void)count_bound_violations(d, 0.0), InvalidArgument);
}

}  // namespace
}  // namespace hpdsmt
