// SPDX-License-Identifier: GPL-3.0-or-later
// The uncovered part of a triangle under a union of open discs of its plane, as convex
// polygons holding its connected pieces: the exact voids of the Poisson disk sampling's void
// filling (docs/sampling.md, "Void filling").
//
// The part of the triangle outside the discs is bounded by stretches of the triangle's edges
// and by arcs of the circles, and each arc bulges into it (the disc is on its other side).
// So each connected piece lies in the convex hull of its corners: the triangle's corners in
// no disc, the points where a circle crosses an edge and where two circles cross inside the
// triangle, in no other disc. The corners are grouped into pieces along the free stretches
// and arcs joining them (union-find), and each group's hull is a polygon.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

namespace hpdsmt {

/// An open disc of the plane: centre (x, y) and squared radius.
struct PlaneDisc {
  double x, y, r2;
};

enum class UncoveredResult {
  pieces,     ///< some piece with area was found
  covered,    ///< no corner of an uncovered piece exists: the discs cover the triangle
  degenerate  ///< uncovered corners, but their hulls have no area (tangencies, roundoff)
};

/// Reusable state (one per thread).
class UncoveredPieces {
 public:
  /// The triangle (0, 0), (a, 0), (bx, by), with a > 0 and by > 0, minus the open `discs`.
  /// The discs should meet the triangle (others only cost time).
  UncoveredResult find(double a, double bx, double by, std::span<const PlaneDisc> discs);

  /// The polygons of the last find(), one per piece with area: corners in the triangle's
  /// barycentric coordinates (u, v), the point (1 - u - v) P0 + u P1 + v P2, counterclockwise.
  [[nodiscard]] std::size_t size() const { return begin_.empty() ? 0 : begin_.size() - 1; }
  [[nodiscard]] std::span<const std::array<double, 2>> polygon(std::size_t k) const {
    return {corners_.data() + begin_[k], begin_[k + 1] - begin_[k]};
  }
  /// Twice polygon k's area in (u, v) (1 for the whole triangle).
  [[nodiscard]] double twice_area(std::size_t k) const { return twice_area_[k]; }
  /// Groups of uncovered corners of the last find() left out for want of area (fewer than
  /// three corners, or a flat hull): a piece they stand for, if real, is held by no polygon.
  [[nodiscard]] std::size_t dropped() const { return dropped_; }

 private:
  struct Point {
    double x, y;  // in the plane
    double u, v;  // barycentric
    bool free;    // in no disc but those whose circles give it
  };
  std::vector<Point> points_;
  std::vector<std::uint32_t> parent_;
  std::vector<std::vector<std::pair<double, std::uint32_t>>> on_circle_;  // (pseudo-angle, point)
  std::array<std::vector<std::pair<double, std::uint32_t>>, 3> on_edge_;  // (t, point)
  std::vector<std::pair<std::uint32_t, std::uint32_t>> groups_;           // (root, point)
  std::vector<std::array<double, 2>> piece_;
  std::vector<std::array<double, 2>> hull_;
  // The result.
  std::vector<std::array<double, 2>> corners_;
  std::vector<std::size_t> begin_;
  std::vector<double> twice_area_;
  std::size_t dropped_ = 0;
};

}  // namespace hpdsmt
