// SPDX-License-Identifier: GPL-3.0-or-later
// Distance search over the fronts of an MT near a triangle budget (docs/extraction.md,
// "Distance search"). The uniform front closest to N spreads its samples evenly, so at a small
// N its Hausdorff distance is set by the features it misses (an ear tip, a tail). Starting from
// a finer uniform front, the search coarsens it greedily: each step applies the node (with the
// nodes validity needs) whose front has the smallest Hausdorff distance to a reference, among
// those whose triangles are no worse shaped than the uniform front closest to N, until the
// count falls below the tolerance; the front in range with the smallest distance is the result.
// Every front of the MT keeps the bounds of Proposition 4, so the result does too.
// Deterministic: the same MT, reference and options give the same front.
#pragma once

#include <cstddef>
#include <cstdint>
#include <limits>
#include <vector>

#include "hpdsmt/extract/front.h"
#include "hpdsmt/extract/shape_search.h"
#include "hpdsmt/metrics/hausdorff.h"
#include "hpdsmt/util/progress.h"

namespace hpdsmt {

struct DistanceSearchOptions {
  std::size_t triangles = 0;  ///< N; the counts allowed are [N (1 - tolerance), N (1 + tolerance)]
  double tolerance = 0.15;
  /// The coarsening starts from the uniform front whose count is closest to start_factor N
  /// (at least 1: 1 only keeps the uniform front closest to N when it is in range).
  double start_factor = 2.5;
  /// When no front in range keeps the shape from that start, or only fronts farther than the
  /// uniform front closest to N (a floor asked for that the start front's triangles are far
  /// from), the search runs again from these, in order, until one finds a front in range no
  /// farther than the uniform one; the result is the closest front in range found by any of
  /// them. Empty: no other start.
  std::vector<double> other_start_factors{2.0, 3.0, 1.5, 4.0};
  /// Run the shape search (search_front_shape, default options) on the start front first, so
  /// that the coarsening starts from better triangles than the uniform front's.
  bool shape_first = true;
  /// The shape the result keeps: a minimum angle (degrees) of at least min_angle and a maximum
  /// aspect ratio of at most max_aspect; NaN (the default) takes the uniform front's.
  double min_angle = std::numeric_limits<double>::quiet_NaN();
  double max_aspect = std::numeric_limits<double>::quiet_NaN();
  /// Polish: afterwards, up to polish_rounds times, the applied samples nearest the farthest
  /// point are tried (up to polish_tries that keep the count and the shape), and the one that
  /// lowers the distance most is put back. 0 tries: no polish.
  std::size_t polish_tries = 8;
  std::size_t polish_rounds = 50;
  /// The distance measured, as ShapeSearchOptions::hausdorff: samples fixed once on every MT
  /// triangle and min_samples stratified points on the reference.
  HausdorffOptions hausdorff{.min_samples = 20000};
  /// Called after each step ("distance search", fraction of the way from the start's count
  /// down to the range's lower end) and with 1 at the end.
  ProgressCallback progress{};
};

struct DistanceSearchResult {
  std::vector<std::uint8_t> applied;  ///< the front found (a valid front, see check_front)
  /// The uniform front closest to N. Without min_angle / max_aspect the result's minimum
  /// angle is at least its and its maximum aspect ratio at most its, and the result's distance
  /// is at most its when it is in range.
  ShapeSearchMeasures uniform;
  double min_angle = 0.0, max_aspect = 0.0;  ///< the shape kept (options', or the uniform front's)
  ShapeSearchMeasures start;                 ///< the finer uniform front the coarsening starts from
  ShapeSearchMeasures end;
  /// false: no front in range with the shape kept was found; `applied` is the uniform front.
  bool in_range = false;
  std::size_t steps = 0;            ///< coarsening steps taken
  std::size_t polish_steps = 0;     ///< samples put back by the polish
  std::size_t moves_evaluated = 0;  ///< candidate coarsenings whose distance was estimated (all starts)
  double start_factor = 0.0;        ///< the start factor of the result's search
  std::size_t start_tries = 0;      ///< searches from other_start_factors (0: the first start only)
};

/// Throws InvalidArgument when N is 0 or the options are out of range.
[[nodiscard]] DistanceSearchResult search_front_distance(const MtGraph& graph, const TriangleSoup& reference,
                                                         const DistanceSearchOptions& options);

}  // namespace hpdsmt
