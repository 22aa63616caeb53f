// SPDX-License-Identifier: GPL-3.0-or-later
// The exact voids of the void filling: the polygons of UncoveredPieces hold every uncovered
// point of the triangle, their corners are uncovered points, and "covered" means covered.
#include "hpdsmt/sampling/uncovered_pieces.h"

#include <array>
#include <cmath>
#include <random>
#include <vector>

#include <gtest/gtest.h>

namespace hpdsmt {
namespace {

struct Triangle {
  double a, bx, by;
  [[nodiscard]] std::array<double, 2> at(double u, double v) const { return {u * a + v * bx, v * by}; }
};

// A uniform random point of the triangle, in (u, v).
std::array<double, 2> random_uv(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  double u = unit(rng);
  double v = unit(rng);
  if (u + v > 1.0) {
    u = 1.0 - u;
    v = 1.0 - v;
  }
  return {u, v};
}

bool in_some_disc(const std::vector<PlaneDisc>& discs, double x, double y) {
  for (const PlaneDisc& d : discs) {
    if ((x - d.x) * (x - d.x) + (y - d.y) * (y - d.y) < d.r2) return true;
  }
  return false;
}

// (u, v) in the convex polygon (counterclockwise), with a little slack.
bool in_polygon(std::span<const std::array<double, 2>> poly, double u, double v) {
  for (std::size_t i = 0; i < poly.size(); ++i) {
    const auto& p = poly[i];
    const auto& q = poly[(i + 1) % poly.size()];
    if ((q[0] - p[0]) * (v - p[1]) - (q[1] - p[1]) * (u - p[0]) < -1e-12) return false;
  }
  return true;
}

TEST(UncoveredPieces, NoDiscLeavesTheWholeTriangle) {
  UncoveredPieces pieces;
  ASSERT_EQ(pieces.find(1.0, 0.3, 0.8, {}), UncoveredResult::pieces);
  ASSERT_EQ(pieces.size(), 1u);
  EXPECT_EQ(pieces.polygon(0).size(), 3u);
  EXPECT_DOUBLE_EQ(pieces.twice_area(0), 1.0);
}

TEST(UncoveredPieces, OneDiscHoldingTheCornersCoversTheTriangle) {
  UncoveredPieces pieces;
  const std::vector<PlaneDisc> discs = {{0.4, 0.3, 0.8}};
  EXPECT_EQ(pieces.find(1.0, 0.3, 0.8, discs), UncoveredResult::covered);
  EXPECT_EQ(pieces.size(), 0u);
}

TEST(UncoveredPieces, ADiscOverTheMiddleLeavesThreeCornerPieces) {
  // Equilateral triangle of side 1; a disc at its centroid reaching past the edges' middles
  // (0.289 away) but not the corners (0.577 away) leaves three separate pieces.
  const Triangle t{1.0, 0.5, std::sqrt(3.0) / 2.0};
  const std::vector<PlaneDisc> discs = {{0.5, t.by / 3.0, 0.45 * 0.45}};
  UncoveredPieces pieces;
  ASSERT_EQ(pieces.find(t.a, t.bx, t.by, discs), UncoveredResult::pieces);
  ASSERT_EQ(pieces.size(), 3u);
  for (std::size_t k = 0; k < 3; ++k) {
    // Each a corner and the two points where the circle crosses its edges.
    EXPECT_EQ(pieces.polygon(k).size(), 3u);
  }
}

TEST(UncoveredPieces, PolygonsHoldEveryUncoveredPointOfRandomConfigurations) {
  std::mt19937_64 rng(20261218);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  UncoveredPieces pieces;
  std::size_t multi_piece = 0;
  std::size_t covered = 0;
  std::size_t uncovered_points = 0;
  for (int config = 0; config < 400; ++config) {
    const Triangle t{0.5 + 1.5 * unit(rng), -1.0 + 3.0 * unit(rng), 0.3 + 1.7 * unit(rng)};
    // Up to twelve discs of similar radii near the triangle, as a level's balls are.
    const double r = 0.3 + 0.5 * unit(rng);
    std::vector<PlaneDisc> discs;
    const int n = 1 + static_cast<int>(unit(rng) * 12.0);
    for (int i = 0; i < n; ++i) {
      const auto [u, v] = random_uv(rng);
      const auto c = t.at(u, v);
      const double rho = r * (0.6 + 0.4 * unit(rng));
      discs.push_back({c[0] + (unit(rng) - 0.5) * r, c[1] + (unit(rng) - 0.5) * r, rho * rho});
    }
    const UncoveredResult result = pieces.find(t.a, t.bx, t.by, discs);
    if (result == UncoveredResult::covered) ++covered;
    if (pieces.size() >= 2) ++multi_piece;
    // The corners: in the triangle, in no open disc (up to roundoff).
    for (std::size_t k = 0; k < pieces.size(); ++k) {
      EXPECT_GT(pieces.twice_area(k), 0.0);
      for (const auto& uv : pieces.polygon(k)) {
        EXPECT_GE(uv[0], -1e-12);
        EXPECT_GE(uv[1], -1e-12);
        EXPECT_LE(uv[0] + uv[1], 1.0 + 1e-12);
        const auto p = t.at(uv[0], uv[1]);
        for (const PlaneDisc& d : discs) {
          EXPECT_GE((p[0] - d.x) * (p[0] - d.x) + (p[1] - d.y) * (p[1] - d.y), d.r2 * (1.0 - 1e-9))
              << "configuration " << config;
        }
      }
    }
    // Every uncovered point of the triangle is in some polygon.
    for (int s = 0; s < 3000; ++s) {
      const auto [u, v] = random_uv(rng);
      const auto p = t.at(u, v);
      if (in_some_disc(discs, p[0], p[1])) continue;
      ++uncovered_points;
      ASSERT_NE(result, UncoveredResult::covered) << "configuration " << config << ": (" << u << ", " << v
                                                  << ") is uncovered";
      bool held = false;
      for (std::size_t k = 0; k < pieces.size() && !held; ++k) held = in_polygon(pieces.polygon(k), u, v);
      ASSERT_TRUE(held) << "configuration " << config << ": uncovered (" << u << ", " << v
                        << ") in no polygon";
    }
  }
  // The configurations exercise every case.
  EXPECT_GT(covered, 20u);
  EXPECT_GT(multi_piece, 20u);
  EXPECT_GT(uncovered_points, 10000u);
}

}  // namespace
}  // namespace hpdsmt
