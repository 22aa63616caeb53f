// SPDX-License-Identifier: GPL-3.0-or-later
#include "hpdsmt/sampling/blue_noise.h"

#include "sampling/point_grid.h"

#include <algorithm>
#include <array>
#include <cstdint>
#include <cmath>
#include <limits>
#include <numbers>
#include <vector>

#include <tbb/parallel_for.h>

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
  // Per point in parallel, by fixed chunks: the nearest-neighbour distance (kept per point,
  // summed in order below) and the chunk's pair counts (whole numbers: any order sums them
  // exactly). The nearest distance is the square root of the least squared one (the root
  // is monotonic), so only pairs closer than 4 r take a root.
  const auto n_points = static_cast<std::uint32_t>(points.size());
  constexpr std::uint32_t chunk = 2048;
  const std::uint32_t n_chunks = (n_points + chunk - 1) / chunk;
  std::vector<double> nearest(n_points);
  std::vector<std::vector<double>> chunk_pairs(n_chunks, std::vector<double>(rdf_bins, 0.0));
  std::vector<std::size_t> chunk_closer(n_chunks, 0);
  const double reach2 = reach * reach * (1.0 + 1e-9);
  tbb::parallel_for(std::uint32_t{0}, n_chunks, [&](std::uint32_t c) {
    std::vector<double>& pairs = chunk_pairs[c];
    for (std::uint32_t i = c * chunk; i < std::min(n_points, (c + 1) * chunk); ++i) {
      double nn2 = std::numeric_limits<double>::infinity();
      grid.for_each_near(points[i], [&](std::uint32_t j) {
        if (j == i) return;
        const double d2 = squared_distance(points[i], points[j]);
        nn2 = std::min(nn2, d2);
        if (!(d2 < reach2)) return;
        const double d = std::sqrt(d2) / radius;
        if (d < 4.0) pairs[static_cast<std::size_t>(d / s.bin_width)] += 1.0;
        if (d < 1.0 && j > i) ++chunk_closer[c];
      });
      nearest[i] = std::isfinite(nn2) ? std::sqrt(nn2) / radius : 4.0;  // 4: isolated within 4 r
    }
  });
  std::vector<double> pair_counts(rdf_bins, 0.0);
  for (std::uint32_t c = 0; c < n_chunks; ++c) {
    for (std::size_t b = 0; b < rdf_bins; ++b) pair_counts[b] += chunk_pairs[c][b];
    s.pairs_closer_than_r += chunk_closer[c];
  }
  double nn_sum = 0.0;
  s.min_nn = std::numeric_limits<double>::infinity();
  for (const double nn : nearest) {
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
