// SPDX-License-Identifier: GPL-3.0-or-later
// Hierarchical, graded, localized restricted Poisson disk sampling (HLR-PDS) of a closed
// mesh: §4.1, §4.2, §6.1, §6.3 and the choice of the finest radius of §6.2.
//
// Level w (1 = coarsest) has radius r_w = r_1 c^(w-1). Each level keeps the samples of the
// previous one and adds a maximal set of new samples (Ebeida-style dart throwing with a
// void-filling phase over the uncovered fragments of the triangles) so that
//   P2: no sample of the level lies in the localized neighbourhood N_{r_w} of another, and
//   P1: the neighbourhoods N_{r_w} of the level's samples cover the whole surface.
// The new samples of each level are then ordered by the inflating-neighbourhood process
// (§6.3), so that every prefix P_{w-1} + {first k new samples} is an LR-PDS with
// alpha >= r_w and beta = r_{w-1} (Proposition 7). See docs/sampling.md.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "hpdsmt/mesh/triangle_mesh.h"
#include "hpdsmt/sampling/surface_point.h"
#include "hpdsmt/util/progress.h"

namespace hpdsmt {

/// How a level's uncovered area is found for the darts (docs/sampling.md, "Void filling").
enum class VoidFilling {
  fragments,  ///< split the uncovered faces 1-to-4 until the fragments are covered
  exact       ///< the exact uncovered pieces of each face (hulls of their corners), then fragments (default)
};

/// Its name, as `--void-filling` takes it and the reports and the .hmt metadata write it.
[[nodiscard]] constexpr const char* void_filling_name(VoidFilling value) noexcept {
  return value == VoidFilling::exact ? "exact" : "fragments";
}

struct SamplingOptions {
  /// Radius ratio c = r_{w+1} / r_w between consecutive levels, in (0, 1).
  double ratio = 0.95;
  /// Finest radius r_h in model units; 0 means the smallest local feature size estimated at
  /// the input vertices by their poles (§6.2).
  double finest_radius = 0.0;
  /// Coarsest radius r_1; 0 means the radius at which about `coarsest_samples` samples cover
  /// the surface. The levels are r_h / c^k, so r_1 is rounded to a power of 1/c times r_h.
  double coarsest_radius = 0.0;
  std::size_t coarsest_samples = 8;
  std::uint64_t seed = 1;
  /// Refuse (unless `force`) a finest radius whose finest level would need more than
  /// `sample_budget` times the input's vertex count samples.
  double sample_budget = 20.0;
  bool force = false;
  /// Subdivision depth of the uncovered triangle fragments before a fragment is declared
  /// unresolved (reported; 0 expected).
  int max_fragment_depth = 24;
  /// The void filling; both give a maximal sampling with the same properties, not the same
  /// samples. `exact` (the default since 2026-12-23) is faster: about a fifth of bunny00's
  /// hierarchy (docs/sampling.md, *Exact voids*).
  VoidFilling void_filling = VoidFilling::exact;
  /// Count the misplaced pairs of every level (§4.1; a diagnostic, not needed to sample).
  bool count_misplaced_pairs = true;
  ProgressCallback progress;
};

struct Sample {
  SurfacePoint where;
  Vec3 position;
  std::uint32_t level = 0;  ///< 1 = coarsest
  double radius = 0.0;      ///< r of its level
  double alpha = 0.0;       ///< conflict radius of the graded prefix ending with this sample
  double beta = 0.0;        ///< covering radius of that prefix (of level-1; +inf on level 1)
  // On level 1, alpha is at most 4 r_1: conflicts farther away are not ordered.
};

struct SamplingLevel {
  std::uint32_t level = 0;
  double radius = 0.0;
  std::size_t total = 0;  ///< samples of P_w
  std::size_t added = 0;  ///< new samples of this level
  std::size_t darts = 0;
  std::size_t rounds = 0;     ///< dart-throwing / refinement rounds
  std::size_t fragments = 0;  ///< fragments refined over all rounds
  std::size_t rejected_darts = 0;
  std::size_t asymmetric_rejections = 0;  ///< uncovered points whose own neighbourhood held a sample
  std::size_t blocked_fragments = 0;      ///< fragments no sample can take (see covering_radius)
  std::size_t unresolved_fragments = 0;   ///< fragments left at the depth limit (coverage not certified)
  std::size_t ungraded = 0;               ///< new samples no old sample reached within r_{w-1}
  /// Certified covering radius of P_w: r_w, or more where the radius exceeds the local
  /// feature size and some points can lie in no N_{r_w} (measured at fragment corners).
  double covering_radius = 0.0;
  std::size_t close_pairs = 0;      ///< pairs of P_w closer than r_w in space (not on the surface)
  std::size_t misplaced_pairs = 0;  ///< of those, the adjacent ones (§4.1)
  double seconds = 0.0;
};

struct SamplingResult {
  std::vector<Sample> samples;  ///< graded order, coarse to fine
  std::vector<SamplingLevel> levels;
  double finest_radius = 0.0;
  double coarsest_radius = 0.0;
  double ratio = 0.0;
  double lfs_min = 0.0;  ///< 0 when the finest radius was given
  double lfs_median = 0.0;
  std::size_t estimated_finest_samples = 0;
  double seconds_lfs = 0.0;
  double seconds_sampling = 0.0;
  double seconds_grading = 0.0;
};

/// Expected size of a maximal Poisson disk sampling of radius r over `area`.
[[nodiscard]] double expected_sample_count(double area, double radius);

/// Throws TopologyError when the mesh has a boundary, InvalidArgument for bad options or a
/// radius over the budget (the message reports the lfs found and how to override it).
[[nodiscard]] SamplingResult sample_hierarchy(const TriangleMesh& mesh, const SamplingOptions& options = {});

}  // namespace hpdsmt
