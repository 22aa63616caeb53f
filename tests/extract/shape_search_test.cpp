// SPDX-License-Identifier: GPL-3.0-or-later
// Shape search over the fronts near a triangle budget (extract/shape_search.h): the front it
// returns is valid, a closed manifold of the input's genus within the bounds, within the
// tolerance of the budget, with a minimum angle at least the start's and no larger distance;
// the measures it reports are those of the front, recomputed here; the same call gives the same
// front; bad starts and options are refused.
#include "hpdsmt/extract/shape_search.h"

#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <string>
#include <vector>

#include "extract_test_support.h"
#include "hpdsmt/extract/extractor.h"
#include "hpdsmt/geometry/aabb_tree.h"
#include "hpdsmt/mesh/exceptions.h"
#include "test_paths.h"

using namespace hpdsmt;

namespace {

using test::measure;

// Searches from the uniform front of each budget; returns how many searches improved the
// minimum angle.
int check_searches(const test::MtFixture& f, const std::vector<std::size_t>& budgets) {
  const MtGraph& g = *f.graph;
  const TriangleSoup root = front_mesh(f.mt, g.created(f.mt.root())).mesh;
  int improved = 0;
  double worst_gap = 0.0;
  for (const std::size_t n : budgets) {
    const std::string what = f.name + " budget " + std::to_string(n);
    const UniformFront u = uniform_front_for_budget(g, n);
    const std::vector<std::uint8_t> start = extract_static(g, {.uniform_radius = u.radius}).applied;
    ShapeSearchOptions options;
    options.triangles = n;
    options.hausdorff.min_samples = 4000;  // fewer samples than the default 20,000: test time
    const ShapeSearchResult r = search_front_shape(g, start, root, options);
    const std::string invalid = check_front(g, r.applied);
    EXPECT_EQ(invalid, "") << what;
    if (!invalid.empty()) continue;
    const std::vector<std::uint32_t> triangles = test::front_by_definition(f.mt, r.applied);
    test::expect_good_front(f, triangles, what);

    const ShapeSearchMeasures before = measure(g, start, root, options.hausdorff);
    const ShapeSearchMeasures after = measure(g, r.applied, root, options.hausdorff);
    EXPECT_EQ(r.start.triangles, before.triangles) << what;
    EXPECT_DOUBLE_EQ(r.start.min_angle_deg, before.min_angle_deg) << what;
    EXPECT_DOUBLE_EQ(r.start.max_aspect, before.max_aspect) << what;
    // The search's distance has its own fixed samples (per MT triangle and on the reference):
    // an estimate of the same distance as the library's sampled one (with 4,000 area samples
    // a side both estimates of the largest distance are coarse: measured gaps up to 16 %).
    EXPECT_NEAR(r.start.hausdorff, before.hausdorff, 0.2 * before.hausdorff) << what;
    worst_gap = std::max(worst_gap, std::abs(r.start.hausdorff - before.hausdorff) / before.hausdorff);
    EXPECT_EQ(r.end.triangles, after.triangles) << what;
    EXPECT_DOUBLE_EQ(r.end.min_angle_deg, after.min_angle_deg) << what;
    EXPECT_DOUBLE_EQ(r.end.max_aspect, after.max_aspect) << what;
    EXPECT_NEAR(r.end.hausdorff, after.hausdorff, 0.2 * after.hausdorff) << what;
    worst_gap = std::max(worst_gap, std::abs(r.end.hausdorff - after.hausdorff) / after.hausdorff);

    if (r.rounds > 0) {  // a moved front is within the tolerance of the budget
      EXPECT_GE(static_cast<double>(after.triangles), std::ceil(0.85 * static_cast<double>(n))) << what;
      EXPECT_LE(static_cast<double>(after.triangles), std::floor(1.15 * static_cast<double>(n))) << what;
    } else {
      EXPECT_EQ(r.applied, start) << what;
    }
    // Never a worse minimum angle, never a larger distance (no goal given), and a worse
    // aspect ratio only with a larger minimum angle.
    EXPECT_GE(after.min_angle_deg, before.min_angle_deg) << what;
    EXPECT_LE(r.end.hausdorff, r.start.hausdorff) << what;
    if (after.min_angle_deg == before.min_angle_deg) {
      EXPECT_LE(after.max_aspect, before.max_aspect) << what;
    }
    if (after.min_angle_deg > before.min_angle_deg) ++improved;
    std::cout << "[ shape    ] " << what << ": " << before.triangles << " -> " << after.triangles
              << " triangles, min angle " << before.min_angle_deg << " -> " << after.min_angle_deg
              << ", aspect " << before.max_aspect << " -> " << after.max_aspect << ", distance "
              << r.start.hausdorff << " -> " << r.end.hausdorff << " (library's " << before.hausdorff
              << " -> " << after.hausdorff << ")\n";

    // The same call, the same front.
    if (n == budgets.front()) {
      EXPECT_EQ(search_front_shape(g, start, root, options).applied, r.applied) << what;
    }
  }
  std::cout << "[ shape    ] " << f.name << ": search's distance against the library's, largest relative gap "
            << worst_gap << "\n";
  return improved;
}


}  // namespace

TEST(ShapeSearch, ValidFrontsWithBetterShapeAndNoLargerDistance) {
  int improved = 0;
  for (const test::MtFixture* f : {&test::sphere_mt(), &test::torus_mt()}) {
    improved += check_searches(*f, test::budgets_between_drain_and_root(*f->graph, 4, 0.5));
  }
  // On these MTs the uniform front is often not the best-shaped one (measured: the minimum angle
  // rose in 7 of the 8 searches, the distance fell in all 8).
  EXPECT_GE(improved, 4);
}

// On a real mesh: kitten's MT from its drain to a few thousand triangles.
TEST(ShapeSearch, KittenFrontsNearBudgets) {
  HPDSMT_REQUIRE_DATA(path, "kitten.off");
  const test::MtFixture& f = test::kitten_mt(path);
  EXPECT_GE(check_searches(f, {100, 300, 800, 2000}), 3);  // measured: 4 of 4
}

// With a distance goal the distance steps may take a front worse in shape than the current one,
// never worse than the start's; the distance ends at most max(goal, start). The same front with
// one thread as with all.
TEST(ShapeSearch, WithAGoalNeverWorseThanTheStart) {
  const test::MtFixture& f = test::torus_mt();
  const MtGraph& g = *f.graph;
  const TriangleSoup root = front_mesh(f.mt, g.created(f.mt.root())).mesh;
  for (const std::size_t n : test::budgets_between_drain_and_root(g, 2, 0.5)) {
    const std::string what = f.name + " budget " + std::to_string(n);
    const UniformFront u = uniform_front_for_budget(g, n);
    const std::vector<std::uint8_t> start = extract_static(g, {.uniform_radius = u.radius}).applied;
    ShapeSearchOptions options;
    options.triangles = n;
    options.hausdorff.min_samples = 4000;
    ShapeSearchOptions measure_only = options;
    measure_only.max_rounds = 0;
    const double start_distance = search_front_shape(g, start, root, measure_only).start.hausdorff;
    options.hausdorff_goal = 0.5 * start_distance;  // out of reach: the distance steps run every round
    const ShapeSearchResult r = search_front_shape(g, start, root, options);
    EXPECT_EQ(check_front(g, r.applied), "") << what;
    test::expect_good_front(f, test::front_by_definition(f.mt, r.applied), what);
    const ShapeSearchMeasures after = measure(g, r.applied, root, options.hausdorff);
    EXPECT_DOUBLE_EQ(after.min_angle_deg, r.end.min_angle_deg) << what;
    EXPECT_GE(after.min_angle_deg, r.start.min_angle_deg) << what;
    if (after.min_angle_deg == r.start.min_angle_deg) {
      EXPECT_LE(after.max_aspect, r.start.max_aspect) << what;
    }
    EXPECT_LE(r.end.hausdorff, std::max(options.hausdorff_goal, r.start.hausdorff)) << what;
    if (r.rounds > 0) {
      EXPECT_GE(static_cast<double>(after.triangles), std::ceil(0.85 * static_cast<double>(n))) << what;
      EXPECT_LE(static_cast<double>(after.triangles), std::floor(1.15 * static_cast<double>(n))) << what;
    }
    std::vector<std::uint8_t> one_thread;
    {
      const tbb::global_control one(tbb::global_control::max_allowed_parallelism, 1);
      one_thread = search_front_shape(g, start, root, options).applied;
    }
    EXPECT_EQ(one_thread, r.applied) << what;
    std::cout << "[ shape    ] " << what << " with a goal: min angle " << r.start.min_angle_deg << " -> "
              << r.end.min_angle_deg << ", aspect " << r.start.max_aspect << " -> " << r.end.max_aspect
              << ", distance " << r.start.hausdorff << " -> " << r.end.hausdorff << ", " << r.rounds
              << " rounds\n";
  }
}

TEST(ShapeSearch, RefusesBadStartsAndOptions) {
  const test::MtFixture& f = test::sphere_mt();
  const MtGraph& g = *f.graph;
  const TriangleSoup root = front_mesh(f.mt, g.created(f.mt.root())).mesh;
  const std::vector<std::uint8_t> start = extract_static(g, {.uniform_radius = 1e-300}).applied;
  ShapeSearchOptions options;
  options.triangles = 100;
  EXPECT_NO_THROW((void)search_front_shape(g, start, root, options));
  std::vector<std::uint8_t> short_start(start.begin(), start.end() - 1);
  EXPECT_THROW((void)search_front_shape(g, short_start, root, options), InvalidArgument);
  std::vector<std::uint8_t> no_root = start;
  no_root[f.mt.root()] = 0;
  EXPECT_THROW((void)search_front_shape(g, no_root, root, options), InvalidArgument);
  std::vector<std::uint8_t> gap = start;  // a node applied without its predecessors
  gap.assign(gap.size(), 0);
  gap[f.mt.root()] = 1;
  gap[g.drain() - 1] = 1;
  ASSERT_NE(check_front(g, gap), "");
  EXPECT_THROW((void)search_front_shape(g, gap, root, options), InvalidArgument);
  for (const auto& bad :
       {ShapeSearchOptions{.triangles = 0}, ShapeSearchOptions{.triangles = 100, .tolerance = 1.0},
        ShapeSearchOptions{.triangles = 100, .tolerance = -0.1},
        ShapeSearchOptions{.triangles = 100, .depth = 0}, ShapeSearchOptions{.triangles = 100, .depth = 11},
        ShapeSearchOptions{.triangles = 100, .first_choices = 0},
        ShapeSearchOptions{.triangles = 100, .later_choices = 9},
        ShapeSearchOptions{.triangles = 100, .max_rounds = -1},
        ShapeSearchOptions{.triangles = 100, .measured_per_round = 0},
        ShapeSearchOptions{.triangles = 100, .hausdorff = {.min_samples = 0}},
        ShapeSearchOptions{.triangles = 100, .hausdorff_goal = -1.0}}) {
    EXPECT_THROW((void)search_front_shape(g, start, root, bad), InvalidArgument);
  }
}
