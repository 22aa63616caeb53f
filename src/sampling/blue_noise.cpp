// SPDX-License-Identifier: GPL-3.0-or-later
#include "hpdsmt/sampling/blue_noise.h"

#include "sampling/point_grid.h"

#include <algorithm>
#include <array>
#include <cstdint>
#include <cmath>
#include <limits>
#include <numbers>
#include <unordered_map>

namespace hpdsmt {

BlueNoiseStats blue_noise_stats(const std::vector<Vec3>& points, double radius, double area) {
  BlueNoiseStats s;
  s.radius = radius;
  const std::size_t nn_bins = 30;
  const std::size_t rdf_bins = 40;
  s.nn_histogram.assign(nn_bins, 0);
  s.radial_distribution.assign(rdf_bins, 0.0);
  if (points.size() < 2 || !(radius > 0.0)) return s;
  const double reach = 4.0 * radius;
  const PointGrid grid(points, reach);
  std::vector<double> pair_counts(rdf_bins, 0.0);
  double nn_sum = 0.0;
  s.min_nn = std::numeric_limits<double>::infinity();
  for (std::uint32_t i = 0; i < points.size(); ++i) {
    double nn = std::numeric_limits<double>::infinity();
    grid.for_each_near(points[i], [&](std::uint32_t j) {
      if (j == i) return;
      const double d = distance(points[i], points[j]) / radius;
      nn = std::min(nn, d);
      if (d < 4.0) pair_counts[static_cast<std::size_t>(d / s.bin_width)] += 1.0;
      if (d < 1.0 && j > i) ++s.pairs_closer_than_r;
    });
    if (!std::isfinite(nn)) nn = 4.0;  // isolated within 4 r
    s.min_nn = std::min(s.min_nn, nn);
    nn_sum += nn;
    ++s.nn_histogram[std::min(nn_bins - 1, static_cast<std::size_t>(nn / s.bin_width))];
  }
  s.mean_nn = nn_sum / static_cast<double>(points.size());
  const double n = static_cast<double>(points.size());
  const double density = n / area;
  for (std::size_t b = 0; b < rdf_bins; ++b) {
    const double d0 = b * s.bin_width * radius;
    const double d1 = (b + 1) * s.bin_width * radius;
    const double annulus = std::numbers::pi * (d1 * d1 - d0 * d0);
    s.radial_distribution[b] = pair_counts[b] / (n * density * annulus);
  }
  return s;
}

}  // namespace hpdsmt
