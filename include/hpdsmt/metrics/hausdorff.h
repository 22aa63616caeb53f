// SPDX-License-Identifier: GPL-3.0-or-later
// Sampled Hausdorff distance between two triangle soups (§5.2 and Table 1 of the paper).
//
// H(A, B) = sup_{a in A} inf_{b in B} |a - b| is estimated by sampling A: area-uniform
// random points on its triangles (stratified: each triangle gets floor or ceil of its share
// of the samples) plus, optionally, its vertices and points along its edges. The distance
// from every sample to B is exact (closest point on B's triangles through a
// TriangleAabbTree). The maximum is over all samples; the mean and standard deviation are
// over the area samples only, so they estimate the area-weighted mean of the distance
// function without depending on the tessellation of A. Results are in the units of the input; Table 1 reports
// them relative to the bounding-box diagonal of the reference (`reference_diagonal`), as percentages: 100 *
// value / reference_diagonal.
//
// Determinism: the samples depend only on the inputs, the options and the seed. The work is
// split into chunks fixed by the input (not by the thread count), each with its own random
// stream derived from the seed, and the per-chunk statistics are merged in chunk order, so
// the result is bit-identical whatever the number of threads.
#pragma once

#include <cstddef>
#include <cstdint>

#include "hpdsmt/geometry/aabb_tree.h"
#include "hpdsmt/mesh/triangle_soup.h"
#include "hpdsmt/mesh/vec3.h"

namespace hpdsmt {

struct HausdorffOptions {
  std::uint64_t seed = 1;  ///< seed of the sample positions
  /// Area samples per unit area (input units squared); 0 = auto. The number of area samples
  /// on a surface of area S is max(ceil(samples_per_unit_area * S), min_samples).
  double samples_per_unit_area = 0.0;
  std::size_t min_samples = 200000;  ///< at least this many area samples per direction
  bool include_vertices = true;      ///< also measure from every vertex (counts for the max only)
  /// Also measure along every edge, ceil(length * sqrt(area samples / area)) stratified
  /// points per edge, i.e. the spacing of the area samples (counts for the max only). The
  /// distance function peaks on the creases of a coarse surface, so this sharpens the max.
  bool include_edges = true;
};

/// Distances from the samples of one surface to another, absolute units.
struct OneSidedDistance {
  double max = 0.0;         ///< over area and vertex samples: the one-sided Hausdorff distance estimate
  double mean = 0.0;        ///< over the area samples
  double sd = 0.0;          ///< population standard deviation over the area samples
  std::size_t samples = 0;  ///< area samples
  std::size_t vertex_samples = 0;  ///< vertices measured (0 unless include_vertices)
  std::size_t edge_samples = 0;    ///< points measured on the edges (0 unless include_edges)
  Vec3 max_location;               ///< the sample realising `max`
};

struct HausdorffResult {
  OneSidedDistance a_to_b;          ///< samples on a, distances to the reference b
  OneSidedDistance b_to_a;          ///< samples on b, distances to a
  double max = 0.0;                 ///< two-sided Hausdorff distance: max(a_to_b.max, b_to_a.max)
  double mean = 0.0;                ///< over the union of both sets of area samples
  double sd = 0.0;                  ///< population standard deviation over that union
  double reference_diagonal = 0.0;  ///< bounding-box diagonal of b, the reference
};

/// Two-sided sampled Hausdorff distance between a and the reference. Throws InvalidArgument
/// when a soup has no triangle or no area, refers to missing points, has non-finite
/// coordinates, or when the options ask for no samples.
[[nodiscard]] HausdorffResult hausdorff_distance(const TriangleSoup& a, const TriangleSoup& reference,
                                                 const HausdorffOptions& options = {});

/// One-sided distance from the samples of `from` to `to`; the same samples (same seed) as
/// hausdorff_distance(from, to).a_to_b.
[[nodiscard]] OneSidedDistance one_sided_hausdorff_distance(const TriangleSoup& from, const TriangleSoup& to,
                                                            const HausdorffOptions& options = {});

/// Same, against a prebuilt tree of `to` (to measure many surfaces against one reference).
[[nodiscard]] OneSidedDistance one_sided_hausdorff_distance(const TriangleSoup& from,
                                                            const TriangleAabbTree& to,
                                                            const HausdorffOptions& options = {});

/// Diagonal of the axis-aligned bounding box of the points used by the triangles (0 when
/// there are none).
[[nodiscard]] double bounding_box_diagonal(const TriangleSoup& soup);

/// Total area of the triangles.
[[nodiscard]] double surface_area(const TriangleSoup& soup);

}  // namespace hpdsmt
