// SPDX-License-Identifier: GPL-3.0-or-later
// Spatial statistics of a sample set, the blue-noise check of the sampler's report: the
// nearest-neighbour distance histogram and the radial distribution function, both in units
// of the Poisson disk radius r. A Poisson disk sampling has no neighbour closer than r on
// the surface, a peak of the radial distribution just above r and g(d) -> 1 far away.
#pragma once

#include <cstddef>
#include <vector>

#include "hpdsmt/mesh/vec3.h"

namespace hpdsmt {

struct BlueNoiseStats {
  double radius = 0.0;
  double min_nn = 0.0;   ///< smallest Euclidean nearest-neighbour distance / r
  double mean_nn = 0.0;  ///< mean nearest-neighbour distance / r
  double bin_width = 0.1;  ///< in units of r, for both histograms
  std::vector<std::size_t> nn_histogram;  ///< bins of nearest-neighbour distance / r over [0, 3)
  std::vector<double> radial_distribution;  ///< g(d) over [0, 4) in units of r
  std::size_t pairs_closer_than_r = 0;  ///< Euclidean pairs closer than r (across thin parts)
};

/// `area` is the surface area, used to normalize g(d) by the mean density n / area (the
/// annulus of a flat surface, 2 pi d dd, is used as the reference measure).
[[nodiscard]] BlueNoiseStats blue_noise_stats(const std::vector<Vec3>& points, double radius, double area);

}  // namespace hpdsmt
