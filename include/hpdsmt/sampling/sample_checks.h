// SPDX-License-Identifier: GPL-3.0-or-later
// Independent checks of the LR-PDS properties (§4.1) of a set of surface samples, used by
// the tests and the sampler's diagnostics. They rely only on the neighbourhood flood.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "hpdsmt/mesh/triangle_mesh.h"
#include "hpdsmt/sampling/surface_point.h"

namespace hpdsmt {

struct ConflictCheck {
  std::size_t violations = 0;  ///< ordered pairs (p, q) with q in N_alpha(p)
  double closest_localized = 0.0;  ///< smallest |p - q| over pairs with q in a face of the flood of p
  std::size_t euclidean_closer = 0;  ///< unordered pairs closer than alpha in space (on the surface or not)
};

/// P2: no sample lies in the localized alpha-neighbourhood of another.
[[nodiscard]] ConflictCheck check_conflict_free(const TriangleMesh& mesh, const std::vector<SurfacePoint>& samples,
                                                double alpha);

struct CoverageCheck {
  std::size_t test_points = 0;
  std::size_t uncovered = 0;  ///< test points in no N_beta(sample)
  std::uint32_t first_uncovered = 0;
};

/// P1: the localized beta-neighbourhoods of the samples cover every test point.
[[nodiscard]] CoverageCheck check_coverage(const TriangleMesh& mesh, const std::vector<SurfacePoint>& samples,
                                           double beta, const std::vector<SurfacePoint>& test_points);

/// `count` area-uniform random points (seeded) plus every vertex and every face centroid.
[[nodiscard]] std::vector<SurfacePoint> dense_test_points(const TriangleMesh& mesh, std::size_t count,
                                                          std::uint64_t seed);

}  // namespace hpdsmt
