// SPDX-License-Identifier: GPL-3.0-or-later
#include "hpdsmt/metrics/quality_bounds.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "hpdsmt/mesh/exceptions.h"
#include "hpdsmt/metrics/triangle_quality.h"

namespace hpdsmt {
namespace {

constexpr double deg = std::numbers::pi / 180.0;

TEST(QualityBounds, AspectRatioAtPaperRatio) {
  const double c = 0.95;
  const double theta_min = std::asin(c / 2);
  EXPECT_NEAR(aspect_ratio_bound(c), std::sqrt(3.0) / std::tan(theta_min), 1e-12);
  EXPECT_NEAR(aspect_ratio_bound(c), 3.2088, 1e-4);
  // Not the ~2.79 of §7: that is the formula at 1/c.
  EXPECT_GT(aspect_ratio_bound(c), 3.2);
}

TEST(QualityBounds, AnglesAtPaperRatio) {
  EXPECT_NEAR(min_angle_bound_degrees(0.95), 28.36, 0.01);
  EXPECT_NEAR(max_angle_bound_degrees(0.95), 123.28, 0.01);
  EXPECT_NEAR(min_angle_bound_degrees(0.95) * 2 + max_angle_bound_degrees(0.95), 180.0, 1e-12);
}

TEST(QualityBounds, PaperQuotedValueIsTheFormulaAtTheInverseRatio) {
  EXPECT_NEAR(paper_quoted_aspect_ratio(0.95), 2.798, 1e-3);
  EXPECT_NEAR(paper_quoted_aspect_ratio(0.95),
              2.0 * std::sqrt(3.0) * 0.95 * std::sqrt(1 - std::pow(1 / (2 * 0.95), 2)), 1e-12);
  EXPECT_LT(paper_quoted_aspect_ratio(0.95), aspect_ratio_bound(0.95));
}

// c = 1 (alpha = beta): angles >= 30 deg, worst triangle 30-30-120 with Q = sqrt(3) cot 30 = 3.
// There the formula is its own inverse-ratio twin, so the paper's value coincides.
TEST(QualityBounds, RatioOne) {
  EXPECT_NEAR(aspect_ratio_bound(1.0), 3.0, 1e-14);
  EXPECT_NEAR(min_angle_bound_degrees(1.0), 30.0, 1e-12);
  EXPECT_NEAR(max_angle_bound_degrees(1.0), 120.0, 1e-12);
  EXPECT_NEAR(paper_quoted_aspect_ratio(1.0), 3.0, 1e-14);
}

TEST(QualityBounds, MonotonicInTheRatio) {
  for (int i = 1; i < 20; ++i) {
    const double c = 0.05 * i;
    EXPECT_GT(aspect_ratio_bound(c), aspect_ratio_bound(c + 0.05 - 1e-12));
    EXPECT_LT(min_angle_bound_degrees(c), min_angle_bound_degrees(c + 0.05 - 1e-12));
  }
}

// The worst triangle allowed by "every angle >= theta_min": isosceles with two angles
// theta_min. Its aspect ratio is the bound, and its angles are the two angle bounds.
TEST(QualityBounds, IsoscelesWorstCaseTriangleAttainsTheBounds) {
  for (const double c : {0.95, 0.8, 0.5, 1.0}) {
    const double theta = std::asin(c / 2);
    const Vec3 a{-1, 0, 0}, b{1, 0, 0}, apex{0, std::tan(theta), 0};
    const TriangleShape s = triangle_shape(a, b, apex);
    EXPECT_NEAR(s.aspect_ratio, aspect_ratio_bound(c), 1e-12) << c;
    EXPECT_NEAR(s.aspect_ratio, std::sqrt(3.0) / std::tan(theta), 1e-12) << c;
    EXPECT_NEAR(s.min_angle_degrees, min_angle_bound_degrees(c), 1e-10) << c;
    EXPECT_NEAR(s.max_angle_degrees, max_angle_bound_degrees(c), 1e-10) << c;
    EXPECT_NEAR(s.min_angle_degrees, theta / deg, 1e-10) << c;
  }
}

TEST(QualityBounds, InvalidRatios) {
  EXPECT_THROW((void)aspect_ratio_bound(0.0), InvalidArgument);
  EXPECT_THROW((void)aspect_ratio_bound(1.5), InvalidArgument);
  EXPECT_THROW((void)min_angle_bound_degrees(-1.0), InvalidArgument);
  EXPECT_THROW((void)max_angle_bound_degrees(std::nan("")), InvalidArgument);
  EXPECT_THROW((void)paper_quoted_aspect_ratio(0.0), InvalidArgument);
  EXPECT_THROW((void)paper_quoted_aspect_ratio(1.01), InvalidArgument);
  EXPECT_TRUE(std::isnan(paper_quoted_aspect_ratio(0.4)));  // 1/c > 2: undefined
}

}  // namespace
}  // namespace hpdsmt
