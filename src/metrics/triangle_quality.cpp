// SPDX-License-Identifier: GPL-3.0-or-later
#include "hpdsmt/metrics/triangle_quality.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <sstream>
#include <utility>

#include "hpdsmt/mesh/exceptions.h"
#include "hpdsmt/metrics/quality_bounds.h"

namespace hpdsmt {

namespace {

constexpr double degrees_per_radian = 180.0 / std::numbers::pi;

double angle_degrees(const Vec3& u, const Vec3& v) {
  return std::atan2(norm(cross(u, v)), dot(u, v)) * degrees_per_radian;
}

void check_indices(const TriangleSoup& soup, const char* function) {
  const std::size_t n = soup.points.size();
  for (std::size_t f = 0; f < soup.triangles.size(); ++f) {
    for (const std::uint32_t v : soup.triangles[f]) {
      if (v >= n) {
        std::ostringstream msg;
        msg << function << ": triangle " << f << " refers to point " << v << " but there are only " << n
            << " points";
        throw InvalidArgument(msg.str());
      }
    }
  }
}

TriangleShape shape_of(const TriangleSoup& soup, const Triangle& t) {
  return triangle_shape(soup.points[t[0]], soup.points[t[1]], soup.points[t[2]]);
}

std::size_t bin_of(double x, double lo, double hi, std::size_t bins) {
  const double b = (x - lo) / (hi - lo) * static_cast<double>(bins);
  if (!(b > 0.0)) return 0;
  if (b >= static_cast<double>(bins - 1)) return bins - 1;
  return static_cast<std::size_t>(b);
}

Histogram histogram(std::span<const double> values, double lo, double hi, std::size_t bins) {
  Histogram h{lo, hi, std::vector<std::size_t>(bins, 0)};
  for (const double x : values) ++h.counts[bin_of(x, lo, hi, bins)];
  return h;
}

}  // namespace

TriangleShape triangle_shape(const Vec3& a, const Vec3& b, const Vec3& c) {
  const std::array<Vec3, 3> p{a, b, c};
  // Edge i is opposite corner i.
  const std::array<double, 3> len2{squared_distance(b, c), squared_distance(c, a), squared_distance(a, b)};
  std::size_t k = 0;  // corner opposite the longest edge
  if (len2[1] > len2[k]) k = 1;
  if (len2[2] > len2[k]) k = 2;
  const std::size_t i = (k + 1) % 3;
  const std::size_t j = (k + 2) % 3;
  const double angle_i = angle_degrees(p[j] - p[i], p[k] - p[i]);
  const double angle_j = angle_degrees(p[k] - p[j], p[i] - p[j]);
  const double angle_k = 180.0 - angle_i - angle_j;

  TriangleShape s;
  s.min_angle_degrees = std::min({angle_i, angle_j, angle_k});
  s.max_angle_degrees = std::max({angle_i, angle_j, angle_k});
  // Twice the area from the two shorter edges, which meet at corner k (the best-conditioned
  // cross product).
  const double twice_area = norm(cross(p[i] - p[k], p[j] - p[k]));
  s.aspect_ratio = twice_area > 0.0 ? std::numbers::sqrt3 * len2[k] / (2.0 * twice_area)
                                    : std::numeric_limits<double>::infinity();
  return s;
}

ScalarStats scalar_stats(std::span<const double> values) {
  ScalarStats s;
  s.count = values.size();
  if (values.empty()) return s;
  double sum = 0.0;
  s.min = values[0];
  s.max = values[0];
  for (const double x : values) {
    sum += x;
    s.min = std::min(s.min, x);
    s.max = std::max(s.max, x);
  }
  s.mean = sum / static_cast<double>(values.size());
  double squares = 0.0;
  for (const double x : values) squares += (x - s.mean) * (x - s.mean);
  s.sd = std::sqrt(squares / static_cast<double>(values.size()));
  return s;
}

std::vector<std::size_t> vertex_valences(const TriangleSoup& soup) {
  check_indices(soup, "vertex_valences");
  std::vector<std::pair<std::uint32_t, std::uint32_t>> edges;
  edges.reserve(3 * soup.triangles.size());
  for (const Triangle& t : soup.triangles) {
    for (unsigned e = 0; e < 3; ++e) {
      const std::uint32_t u = t[e];
      const std::uint32_t v = t[(e + 1) % 3];
      if (u != v) edges.push_back(std::minmax(u, v));
    }
  }
  std::sort(edges.begin(), edges.end());
  edges.erase(std::unique(edges.begin(), edges.end()), edges.end());
  std::vector<std::size_t> valence(soup.points.size(), 0);
  for (const auto& [u, v] : edges) {
    ++valence[u];
    ++valence[v];
  }
  return valence;
}

QualityStats triangle_quality(const TriangleSoup& soup, const QualityOptions& options) {
  if (options.histogram_bins < 1) {
    throw InvalidArgument("triangle_quality: histogram_bins must be >= 1, got " +
                          std::to_string(options.histogram_bins));
  }
  if (!(options.aspect_ratio_histogram_hi > 1.0)) {
    throw InvalidArgument("triangle_quality: aspect_ratio_histogram_hi must be > 1, got " +
                          std::to_string(options.aspect_ratio_histogram_hi));
  }
  check_indices(soup, "triangle_quality");

  QualityStats q;
  q.triangles = soup.triangles.size();
  std::vector<double> min_angles, max_angles, aspect_ratios;
  min_angles.reserve(q.triangles);
  max_angles.reserve(q.triangles);
  aspect_ratios.reserve(q.triangles);
  std::size_t below_30 = 0;
  for (const Triangle& t : soup.triangles) {
    const TriangleShape s = shape_of(soup, t);
    min_angles.push_back(s.min_angle_degrees);
    max_angles.push_back(s.max_angle_degrees);
    if (s.min_angle_degrees < 30.0) ++below_30;
    if (std::isfinite(s.aspect_ratio)) {
      aspect_ratios.push_back(s.aspect_ratio);
    } else {
      ++q.degenerate_triangles;
    }
  }
  q.min_angle = scalar_stats(min_angles);
  q.max_angle = scalar_stats(max_angles);
  q.aspect_ratio = scalar_stats(aspect_ratios);
  q.share_min_angle_below_30 =
      q.triangles > 0 ? static_cast<double>(below_30) / static_cast<double>(q.triangles) : 0.0;

  // Valence over the points used by at least one triangle.
  std::vector<bool> used(soup.points.size(), false);
  for (const Triangle& t : soup.triangles) {
    for (const std::uint32_t v : t) used[v] = true;
  }
  const std::vector<std::size_t> valence = vertex_valences(soup);
  std::vector<double> used_valences;
  for (std::size_t v = 0; v < valence.size(); ++v) {
    if (used[v]) used_valences.push_back(static_cast<double>(valence[v]));
  }
  q.valence = scalar_stats(used_valences);

  if (options.histograms) {
    const auto bins = static_cast<std::size_t>(options.histogram_bins);
    q.min_angle_histogram = histogram(min_angles, 0.0, 60.0, bins);
    q.max_angle_histogram = histogram(max_angles, 60.0, 180.0, bins);
    q.aspect_ratio_histogram = histogram(aspect_ratios, 1.0, options.aspect_ratio_histogram_hi, bins);
  }
  return q;
}

BoundViolations count_bound_violations(const TriangleSoup& soup, double ratio,
                                       const BoundCheckOptions& options) {
  if (!(options.relative_tolerance >= 0.0)) {
    throw InvalidArgument("count_bound_violations: relative_tolerance must be >= 0, got " +
                          std::to_string(options.relative_tolerance));
  }
  check_indices(soup, "count_bound_violations");
  BoundViolations v;
  v.ratio = ratio;
  v.aspect_ratio_bound = aspect_ratio_bound(ratio);  // validates ratio
  v.min_angle_bound_degrees = min_angle_bound_degrees(ratio);
  v.max_angle_bound_degrees = max_angle_bound_degrees(ratio);
  v.triangles = soup.triangles.size();
  const double tol = options.relative_tolerance;
  for (const Triangle& t : soup.triangles) {
    const TriangleShape s = shape_of(soup, t);
    const bool aspect = !(s.aspect_ratio <= v.aspect_ratio_bound * (1.0 + tol));
    const bool min_angle = s.min_angle_degrees < v.min_angle_bound_degrees * (1.0 - tol);
    const bool max_angle = s.max_angle_degrees > v.max_angle_bound_degrees * (1.0 + tol);
    v.above_aspect_ratio_bound += aspect ? 1 : 0;
    v.below_min_angle_bound += min_angle ? 1 : 0;
    v.above_max_angle_bound += max_angle ? 1 : 0;
    v.violating_triangles += (aspect || min_angle || max_angle) ? 1 : 0;
  }
  return v;
}

}  // namespace hpdsmt
