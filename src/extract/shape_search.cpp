// SPDX-License-Identifier: GPL-3.0-or-later
#include "hpdsmt/extract/shape_search.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <string>
#include <utility>

#include "front_search.h"
#include "hpdsmt/mesh/exceptions.h"

namespace hpdsmt {

using front_search::Distance;
using front_search::FrontDistance;
using front_search::Measures;
using front_search::Move;
using front_search::MovingFront;

ShapeSearchResult search_front_shape(const MtGraph& graph, std::span<const std::uint8_t> start,
                                     const TriangleSoup& reference, const ShapeSearchOptions& options) {
  if (options.triangles == 0) throw InvalidArgument("shape search: the triangle budget is 0");
  if (!(options.tolerance >= 0.0 && options.tolerance < 1.0)) {
    throw InvalidArgument("shape search: the tolerance must be in [0, 1)");
  }
  if (options.depth < 1 || options.first_choices == 0 || options.later_choices == 0 ||
      options.measured_per_round == 0 || options.max_rounds < 0) {
    throw InvalidArgument("shape search: depth, choices and measured candidates must be at least 1");
  }
  // A round evaluates about 2 first_choices (2 later_choices)^(depth - 1) chains.
  if (options.depth > 10 || options.first_choices > 64 || options.later_choices > 8) {
    throw InvalidArgument(
        "shape search: depth at most 10, first choices at most 64, later choices at most 8");
  }
  if (!(options.hausdorff_goal >= 0.0)) throw InvalidArgument("shape search: the distance goal must be >= 0");
  if (start.size() != graph.n_nodes())
    throw InvalidArgument("shape search: the start front has the wrong size");
  if (const std::string bad = check_front(graph, start); !bad.empty()) {
    throw InvalidArgument("shape search: the start is not a valid front: " + bad);
  }
  const MultiTriangulation& mt = graph.mt();

  // Every triangle's minimum angle and aspect ratio, once.
  const front_search::TriangleShapes shapes = front_search::triangle_shapes(mt);
  const std::vector<double>& angle = shapes.angle;
  const std::vector<double>& aspect = shapes.aspect;

  FrontDistance distances(mt, reference, options.hausdorff);
  ShapeSearchResult result;
  MovingFront front(graph, start, angle, aspect);
  const auto measure_distance = [&] {
    ++result.distances_measured;
    return distances.measure(front.triangles());
  };

  const std::size_t n = options.triangles;
  const front_search::CountRange range = front_search::count_range(n, options.tolerance);
  const std::size_t lo = range.lo;
  const std::size_t hi = range.hi;
  // Chains may pass through counts this far outside the range on their way back into it.
  const std::size_t slack = std::max<std::size_t>(8, hi - lo);
  const auto in_range = [&](std::size_t c) { return range.contains(c); };
  const auto gap = [&](std::size_t c) { return c > n ? c - n : n - c; };
  constexpr double eps = 1e-9;
  const auto better_shape = [&](const Measures& a, const Measures& b) {
    // (Never a smaller minimum angle, not even by eps.)
    return a.min_angle > b.min_angle + eps ||
           (a.min_angle >= b.min_angle && a.max_aspect < b.max_aspect - eps);
  };

  Measures current = front.measures();
  Distance current_distance = measure_distance();
  result.start = {current.triangles, current.min_angle, current.max_aspect, current_distance.value};

  struct Candidate {
    Measures m;
    std::vector<Move> chain;
  };
  std::vector<Candidate> candidates;
  std::vector<Move> chain;
  // Chains of moves on the worst triangles, followed while they have not improved the shape.
  const auto explore = [&](const auto& self, int d) -> void {
    const std::vector<std::uint32_t> worst =
        front.worst(d == 0 ? options.first_choices : options.later_choices);
    for (const std::uint32_t t : worst) {
      const MtTriangle& tri = mt.triangles[t];
      for (const bool coarsen : {true, false}) {
        if (coarsen ? tri.destroyer == graph.drain() : tri.creator == mt.root()) continue;
        const MovingFront::Mark mark = front.mark();
        const Move move{coarsen ? tri.destroyer : tri.creator, coarsen};
        front.apply(move);
        chain.push_back(move);
        ++result.chains_evaluated;
        const Measures m = front.measures();
        if (in_range(m.triangles) && better_shape(m, current)) candidates.push_back({m, chain});
        if (d + 1 < options.depth && !(m.min_angle > current.min_angle + eps) && m.triangles + slack >= lo &&
            m.triangles <= hi + slack) {
          self(self, d + 1);
        }
        chain.pop_back();
        front.undo(mark);
      }
    }
  };
  const auto replay = [&](const std::vector<Move>& moves) {
    for (const Move& m : moves) front.apply(m);
  };

  for (int round = 0; round < options.max_rounds; ++round) {
    bool moved = false;
    // Shape step: the best chain whose distance stays within max(goal, current).
    candidates.clear();
    explore(explore, 0);
    std::stable_sort(candidates.begin(), candidates.end(), [&](const Candidate& a, const Candidate& b) {
      if (a.m.min_angle != b.m.min_angle) return a.m.min_angle > b.m.min_angle;
      if (a.m.max_aspect != b.m.max_aspect) return a.m.max_aspect < b.m.max_aspect;
      return gap(a.m.triangles) < gap(b.m.triangles);
    });
    const double allowed = std::max(options.hausdorff_goal, current_distance.value);
    for (std::size_t i = 0; i < std::min(candidates.size(), options.measured_per_round); ++i) {
      const MovingFront::Mark mark = front.mark();
      replay(candidates[i].chain);
      const Distance d = measure_distance();
      if (d.value <= allowed) {
        current = candidates[i].m;
        current_distance = d;
        front.rebase();
        moved = true;
        break;
      }
      front.undo(mark);
    }
    // Distance step: refine next to the farthest point, keeping the shape.
    if (current_distance.value > options.hausdorff_goal) {
      // The applied nodes nearest to the farthest point. (Most of the nearest are fine samples
      // whose return refines far too much: up to 8 first_choices nearest are tried until
      // first_choices fronts in range were measured.)
      const std::vector<std::uint32_t> near = front_search::nearest_applied(
          graph, front.applied(), current_distance.farthest, 8 * options.first_choices);
      std::size_t tried = 0;
      std::optional<std::pair<Move, Distance>> best;
      Measures best_m{};
      for (std::size_t i = 0; i < near.size() && tried < options.first_choices; ++i) {
        const MovingFront::Mark mark = front.mark();
        const Move move{near[i], false};
        front.apply(move);
        ++result.chains_evaluated;
        const Measures m = front.measures();
        if (in_range(m.triangles)) ++tried;
        // With a goal, the distance comes first until it is reached: the shape may get worse
        // than the current front's, but never worse than the start's (a minimum angle at least
        // the start's, and a maximum aspect ratio at most the start's unless the angle rose);
        // without a goal it may not get worse than the current front's.
        const bool shape_kept = m.min_angle >= current.min_angle && m.max_aspect <= current.max_aspect;
        const bool start_kept =
            m.min_angle >= result.start.min_angle_deg &&
            (m.min_angle > result.start.min_angle_deg || m.max_aspect <= result.start.max_aspect);
        if (in_range(m.triangles) && (shape_kept || (options.hausdorff_goal > 0.0 && start_kept))) {
          const Distance d = measure_distance();
          const bool closer = best ? d.value < best->second.value ||
                                         (d.value == best->second.value && better_shape(m, best_m))
                                   : d.value < current_distance.value;
          if (closer) {
            best = std::pair{move, d};
            best_m = m;
          }
        }
        front.undo(mark);
      }
      if (best) {
        front.apply(best->first);
        current = best_m;
        current_distance = best->second;
        front.rebase();
        moved = true;
      }
    }
    if (!moved) break;
    ++result.rounds;
    report_progress(options.progress, "shape search", static_cast<double>(round + 1) / options.max_rounds);
  }
  report_progress(options.progress, "shape search", 1.0);
  result.applied = front.applied();
  result.end = {current.triangles, current.min_angle, current.max_aspect, current_distance.value};
  return result;
}

}  // namespace hpdsmt
