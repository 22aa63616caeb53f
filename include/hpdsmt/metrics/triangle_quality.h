// SPDX-License-Identifier: GPL-3.0-or-later
// Shape statistics of a triangulation, as in Table 1 of the paper: minimum angle, maximum
// angle, aspect ratio (§5.1) and vertex valence, each as max / mean / standard deviation,
// plus the share of triangles whose minimum angle is below 30 degrees (Fig. 10).
// Pure functions of a TriangleSoup; they need no manifold structure.
#pragma once

#include <cstddef>
#include <limits>
#include <optional>
#include <span>
#include <vector>

#include "hpdsmt/mesh/triangle_soup.h"
#include "hpdsmt/mesh/vec3.h"

namespace hpdsmt {

// -- one triangle -------------------------------------------------------------------------

/// Angles and aspect ratio of one triangle.
struct TriangleShape {
  double min_angle_degrees = 0.0;  ///< best 60 (equilateral), worst 0
  double max_angle_degrees = 0.0;  ///< best 60, worst 180
  double aspect_ratio = 0.0;       ///< sqrt(3) L^2 / (4 A): best 1 (equilateral), worst +infinity (zero area)
};

/// The two angles at the ends of the longest edge are computed as atan2(|u x v|, u . v)
/// (accurate for every angle); the third is 180 minus their sum, so the three always add to
/// 180. A zero-area triangle (collinear or repeated corners) has angles 0, 0, 180 and an
/// infinite aspect ratio.
[[nodiscard]] TriangleShape triangle_shape(const Vec3& a, const Vec3& b, const Vec3& c);

[[nodiscard]] inline double min_angle_degrees(const Vec3& a, const Vec3& b, const Vec3& c) {
  return triangle_shape(a, b, c).min_angle_degrees;
}
[[nodiscard]] inline double max_angle_degrees(const Vec3& a, const Vec3& b, const Vec3& c) {
  return triangle_shape(a, b, c).max_angle_degrees;
}
/// Q = sqrt(3) L^2 / (4 A), L the longest edge, A the area (§5.1): 1 for an equilateral
/// triangle, larger for skinnier ones, +infinity for zero area.
[[nodiscard]] inline double aspect_ratio(const Vec3& a, const Vec3& b, const Vec3& c) {
  return triangle_shape(a, b, c).aspect_ratio;
}

// -- statistics ---------------------------------------------------------------------------

/// Summary of a set of values. sd is the population standard deviation
/// sqrt(sum (x - mean)^2 / count) (divides by count, not count - 1), as a description of
/// the whole mesh rather than an estimate from a sample. With count == 0 every field but
/// count is NaN.
struct ScalarStats {
  double min = std::numeric_limits<double>::quiet_NaN();
  double max = std::numeric_limits<double>::quiet_NaN();
  double mean = std::numeric_limits<double>::quiet_NaN();
  double sd = std::numeric_limits<double>::quiet_NaN();
  std::size_t count = 0;
};

/// Two-pass mean and population sd, summed in index order (deterministic).
[[nodiscard]] ScalarStats scalar_stats(std::span<const double> values);

/// counts[i] holds the values in [lo + i w, lo + (i + 1) w), w = (hi - lo) / counts.size();
/// values outside [lo, hi) are clamped into the first or last bin, so the counts always add
/// up to the number of values.
struct Histogram {
  double lo = 0.0;
  double hi = 0.0;
  std::vector<std::size_t> counts;
};

struct QualityOptions {
  bool histograms = false;  ///< also fill the three histograms
  int histogram_bins =
      18;  ///< bins per histogram (>= 1): 3.33 deg for the min angle, 6.67 deg for the max angle
  double aspect_ratio_histogram_hi =
      4.0;  ///< aspect ratio histogram covers [1, this) (> 1); larger values go to the last bin
};

struct QualityStats {
  std::size_t triangles = 0;
  ScalarStats min_angle;  ///< per-triangle minimum angle, degrees, over all triangles (worst: its min)
  ScalarStats max_angle;  ///< per-triangle maximum angle, degrees, over all triangles (worst: its max)
  ScalarStats
      aspect_ratio;     ///< over the non-degenerate triangles only (count = triangles - degenerate_triangles)
  ScalarStats valence;  ///< distinct neighbours per vertex, over vertices used by at least one triangle
  double share_min_angle_below_30 =
      0.0;  ///< fraction in [0, 1] of the triangles whose minimum angle is < 30 deg
  std::size_t degenerate_triangles =
      0;  ///< zero area (infinite aspect ratio); included in the angle stats as 0/0/180
  std::optional<Histogram> min_angle_histogram;  ///< [0, 60] degrees
  std::optional<Histogram> max_angle_histogram;  ///< [60, 180] degrees
  std::optional<Histogram>
      aspect_ratio_histogram;  ///< [1, aspect_ratio_histogram_hi), non-degenerate triangles
};

/// Shape statistics of every triangle of soup. Throws InvalidArgument when a triangle
/// refers to a missing point or options are out of range.
[[nodiscard]] QualityStats triangle_quality(const TriangleSoup& soup, const QualityOptions& options = {});

/// Number of distinct neighbours of every point (0 for points used by no triangle).
[[nodiscard]] std::vector<std::size_t> vertex_valences(const TriangleSoup& soup);

// -- the theoretical bounds ---------------------------------------------------------------

struct BoundCheckOptions {
  /// A value counts as a violation only beyond bound * (1 +- relative_tolerance), so that
  /// triangles exactly at the bound (e.g. the extremal isosceles triangle) do not count.
  double relative_tolerance = 1e-9;
};

/// How many triangles break the bounds of quality_bounds.h for radius ratio c.
struct BoundViolations {
  double ratio = 0.0;
  double aspect_ratio_bound = 0.0;
  double min_angle_bound_degrees = 0.0;
  double max_angle_bound_degrees = 0.0;
  std::size_t triangles = 0;
  std::size_t above_aspect_ratio_bound = 0;  ///< Q > bound (degenerate triangles count)
  std::size_t below_min_angle_bound = 0;     ///< min angle < bound
  std::size_t above_max_angle_bound = 0;     ///< max angle > bound
  std::size_t violating_triangles = 0;       ///< breaking at least one of the three
};

/// Throws InvalidArgument unless 0 < ratio <= 1 and relative_tolerance >= 0.
[[nodiscard]] BoundViolations count_bound_violations(const TriangleSoup& soup, double ratio,
                                                     const BoundCheckOptions& options = {});

}  // namespace hpdsmt
