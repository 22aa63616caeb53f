// SPDX-License-Identifier: GPL-3.0-or-later
// Shape search over the fronts of an MT near a triangle budget (docs/extraction.md, "Shape
// search"). Every front of the MT keeps the bounds of Proposition 4; among the fronts with
// about N triangles some have better triangles than the uniform one. Starting from a front
// (the uniform front closest to N), the search moves it, a few nodes at a time, to fronts
// with a larger minimum angle and then a smaller maximum aspect ratio, with no larger
// Hausdorff distance to a reference surface (or down to a goal), keeping the triangle count
// within a tolerance of N. Deterministic: the same MT, start, reference and options give the
// same front.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "hpdsmt/extract/front.h"
#include "hpdsmt/mesh/triangle_soup.h"
#include "hpdsmt/metrics/hausdorff.h"
#include "hpdsmt/util/progress.h"

namespace hpdsmt {

struct ShapeSearchOptions {
  std::size_t triangles = 0;  ///< N; the counts allowed are [N (1 - tolerance), N (1 + tolerance)]
  double tolerance = 0.15;
  /// A move kills one triangle of the front: it applies the triangle's destroyer (coarser
  /// there) or un-applies its creator (finer there), each with the nodes the front's validity
  /// needs with it. A chain is up to `depth` moves, each on one of the worst triangles of the
  /// front the chain has reached so far (`first_choices` of them for the first move,
  /// `later_choices` for the others); chains are followed while they have not improved yet.
  int depth = 5;                   ///< 1..10
  std::size_t first_choices = 8;   ///< 1..64
  std::size_t later_choices = 2;   ///< 1..8
  int max_rounds = 200;                 ///< rounds of (shape step, distance step)
  std::size_t measured_per_round = 12;  ///< best chains of a shape step whose distance is measured
  /// Distance goal, in the reference's units. A shape step takes the best chain whose
  /// Hausdorff distance to the reference is at most max(goal, the current distance); while the
  /// distance is above the goal (always, with 0), a distance step puts back one of the samples
  /// nearest the farthest point when that brings the distance down without a worse minimum
  /// angle or aspect ratio (with a goal > 0: without a shape worse than the start's, i.e. a
  /// minimum angle at least the start's and, unless it is larger, an aspect ratio at most the
  /// start's). Either way the end front's shape is never worse than the start's in that sense;
  /// its distance is at most max(goal, the start's).
  double hausdorff_goal = 0.0;
  /// The distance measured by the search, two-sided, with samples fixed once: on each MT
  /// triangle (its corners and edge points when include_vertices / include_edges, and area
  /// points at min_samples / the reference's area; each triangle's largest distance to the
  /// reference is kept once computed) and min_samples stratified area points on the
  /// reference, measured against each front. `seed` seeds the points.
  HausdorffOptions hausdorff{.min_samples = 20000};
  /// Called after each round ("shape search", rounds / max_rounds) and with 1 at the end.
  ProgressCallback progress{};
};

struct ShapeSearchMeasures {
  std::size_t triangles = 0;
  double min_angle_deg = 0.0;
  double max_aspect = 0.0;
  double hausdorff = 0.0;  ///< as the search measures it (ShapeSearchOptions::hausdorff)
};

struct ShapeSearchResult {
  std::vector<std::uint8_t> applied;  ///< the front found (a valid front, see check_front)
  ShapeSearchMeasures start, end;
  int rounds = 0;                      ///< rounds that moved the front
  std::size_t chains_evaluated = 0;    ///< chains of moves whose front was evaluated
  std::size_t distances_measured = 0;  ///< Hausdorff distances measured
};

/// Searches from the front `start` (a valid front of `graph`). `reference`: the surface the
/// distance is measured to (the input mesh, or the MT's root front). Throws InvalidArgument
/// when `start` is not a valid front, N is 0 or the options are out of range.
[[nodiscard]] ShapeSearchResult search_front_shape(const MtGraph& graph, std::span<const std::uint8_t> start,
                                                   const TriangleSoup& reference,
                                                   const ShapeSearchOptions& options);

}  // namespace hpdsmt
