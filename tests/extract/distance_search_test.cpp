// SPDX-License-Identifier: GPL-3.0-or-later
// Distance search near a triangle budget (extract/distance_search.h): the front it returns is
// valid, a closed manifold of the input's genus within the bounds, within the tolerance of the
// budget, no worse shaped than the uniform front of the budget (or than the shape asked for) and
// no farther from the reference; the measures it reports are those of the front, recomputed
// here; the same call (also on one thread) gives the same front; bad options are refused.
#include "hpdsmt/extract/distance_search.h"

#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <cmath>
#include <iostream>
#include <string>
#include <utility>
#include <vector>

#include "extract_test_support.h"
#include "hpdsmt/extract/extractor.h"
#include "hpdsmt/extract/filter.h"
#include "hpdsmt/mesh/exceptions.h"
#include "test_paths.h"

using namespace hpdsmt;

namespace {

std::vector<std::uint8_t> uniform_front(const MtGraph& g, std::size_t n) {
  return extract_static(g, {.uniform_radius = uniform_front_for_budget(g, n).radius}).applied;
}

// Searches at each budget; returns how many found a front closer than the uniform one.
int check_searches(const test::MtFixture& f, const std::vector<std::size_t>& budgets, double min_angle = NAN,
                   bool again = true) {
  const MtGraph& g = *f.graph;
  const TriangleSoup root = front_mesh(f.mt, g.created(f.mt.root())).mesh;
  int closer = 0;
  for (const std::size_t n : budgets) {
    const std::string what = f.name + " budget " + std::to_string(n);
    DistanceSearchOptions options;
    options.triangles = n;
    options.min_angle = min_angle;
    // (The other starts, when a floor is not met from the first: OtherStartsOnlyWhen... below.)
    if (!std::isnan(min_angle)) options.other_start_factors.clear();
    options.hausdorff.min_samples = 4000;  // fewer than the default 20,000: test time
    const DistanceSearchResult r = search_front_distance(g, root, options);
    const std::string invalid = check_front(g, r.applied);
    EXPECT_EQ(invalid, "") << what;
    if (!invalid.empty()) continue;
    test::expect_good_front(f, test::front_by_definition(f.mt, r.applied), what);

    const std::vector<std::uint8_t> uniform = uniform_front(g, n);
    const ShapeSearchMeasures u = test::measure(g, uniform, root, options.hausdorff);
    const ShapeSearchMeasures after = test::measure(g, r.applied, root, options.hausdorff);
    EXPECT_EQ(r.uniform.triangles, u.triangles) << what;
    EXPECT_DOUBLE_EQ(r.uniform.min_angle_deg, u.min_angle_deg) << what;
    EXPECT_DOUBLE_EQ(r.uniform.max_aspect, u.max_aspect) << what;
    EXPECT_EQ(r.end.triangles, after.triangles) << what;
    EXPECT_DOUBLE_EQ(r.end.min_angle_deg, after.min_angle_deg) << what;
    EXPECT_DOUBLE_EQ(r.end.max_aspect, after.max_aspect) << what;
    // The search's distance has fixed samples of its own (as the shape search's): an estimate
    // of the library's sampled distance, within 20 % at 4,000 samples a side.
    EXPECT_NEAR(r.end.hausdorff, after.hausdorff, 0.2 * after.hausdorff) << what;
    EXPECT_NEAR(r.uniform.hausdorff, u.hausdorff, 0.2 * u.hausdorff) << what;

    // The shape kept: the uniform front's, or the minimum angle asked for.
    EXPECT_DOUBLE_EQ(r.min_angle, std::isnan(min_angle) ? u.min_angle_deg : min_angle) << what;
    EXPECT_DOUBLE_EQ(r.max_aspect, u.max_aspect) << what;
    const auto lo = static_cast<std::size_t>(std::ceil(0.85 * static_cast<double>(n) - 1e-9));
    const auto hi = static_cast<std::size_t>(std::floor(1.15 * static_cast<double>(n) + 1e-9));
    const bool uniform_ok = u.triangles >= lo && u.triangles <= hi && u.min_angle_deg >= r.min_angle;
    if (r.in_range) {
      EXPECT_GE(after.triangles, lo) << what;
      EXPECT_LE(after.triangles, hi) << what;
      EXPECT_GE(after.min_angle_deg, r.min_angle) << what;
      EXPECT_LE(after.max_aspect, r.max_aspect) << what;
      if (uniform_ok) {
        EXPECT_LE(r.end.hausdorff, r.uniform.hausdorff) << what;
      }
    } else {
      EXPECT_FALSE(uniform_ok) << what;
      EXPECT_EQ(r.applied, uniform) << what;
    }
    if (r.end.hausdorff < r.uniform.hausdorff) ++closer;
    std::cout << "[ distance ] " << what << ": uniform " << u.triangles << " triangles, " << u.min_angle_deg
              << " deg, aspect " << u.max_aspect << ", distance " << r.uniform.hausdorff << " -> "
              << after.triangles << " triangles, " << after.min_angle_deg << " deg, aspect "
              << after.max_aspect << ", distance " << r.end.hausdorff << " (library's " << u.hausdorff
              << " -> " << after.hausdorff << "), " << r.steps << " steps from " << r.start.triangles
              << (r.in_range ? "" : ", none in range") << "\n";

    if (again && n == budgets.front()) {  // the same call, the same front, also on one thread
      EXPECT_EQ(search_front_distance(g, root, options).applied, r.applied) << what;
      {
        const tbb::global_control one(tbb::global_control::max_allowed_parallelism, 1);
        EXPECT_EQ(search_front_distance(g, root, options).applied, r.applied) << what;
      }
      // The polish only ever lowers the distance, in range and with the shape kept.
      DistanceSearchOptions unpolished = options;
      unpolished.polish_tries = 0;
      const DistanceSearchResult r0 = search_front_distance(g, root, unpolished);
      EXPECT_EQ(r0.polish_steps, 0u) << what;
      EXPECT_EQ(r0.in_range, r.in_range) << what;
      EXPECT_LE(r.end.hausdorff, r0.end.hausdorff) << what;
      if (r.polish_steps == 0) {
        EXPECT_EQ(r0.applied, r.applied) << what;
      } else {
        EXPECT_LT(r.end.hausdorff, r0.end.hausdorff) << what;
      }
      std::cout << "[ distance ] " << what << ": polish " << r.polish_steps << " steps, " << r0.end.triangles
                << " -> " << r.end.triangles << " triangles, distance " << r0.end.hausdorff << " -> "
                << r.end.hausdorff << "\n";
    }
  }
  return closer;
}

}  // namespace

TEST(DistanceSearch, ValidFrontsNoWorseShapedAndNoFarther) {
  int closer = 0;
  for (const test::MtFixture* f : {&test::sphere_mt(), &test::torus_mt()}) {
    closer += check_searches(*f, test::budgets_between_drain_and_root(*f->graph, 3, 1.0 / 3.0));
  }
  EXPECT_GE(closer, 2);
}

TEST(DistanceSearch, KittenFrontsNearBudgets) {
  HPDSMT_REQUIRE_DATA(path, "kitten.off");
  const test::MtFixture& f = test::kitten_mt(path);
  EXPECT_GE(check_searches(f, {100, 300, 800}), 2);
}

// A minimum angle asked for is kept, or no front is returned but the uniform one.
TEST(DistanceSearch, KeepsTheMinimumAngleAskedFor) {
  const test::MtFixture& f = test::torus_mt();
  const std::vector<std::size_t> budgets = test::budgets_between_drain_and_root(*f.graph, 2, 1.0 / 3.0);
  for (const double angle : {30.0, 36.0}) (void)check_searches(f, {budgets.back()}, angle, false);
}

// The other start fronts run only when the first finds no front in range, or only fronts
// farther than the uniform one, in their order, until one finds a front in range no farther than
// the uniform one; the result is the closest front in range that any of them found (the uniform
// front, out of range, when none did). On the torus at its smallest budget: what each start finds
// alone for a few floors, then a search from a start that does not do as well as the uniform
// front, with the others after it.
TEST(DistanceSearch, OtherStartsOnlyWhenTheFirstFindsNothingAsClose) {
  const test::MtFixture& f = test::torus_mt();
  const MtGraph& g = *f.graph;
  const TriangleSoup root = front_mesh(f.mt, g.created(f.mt.root())).mesh;
  const std::size_t n = test::budgets_between_drain_and_root(*f.graph, 3, 1.0 / 3.0).front();
  const auto search = [&](double start, double angle, std::vector<double> others) {
    DistanceSearchOptions options;
    options.triangles = n;
    options.start_factor = start;
    options.other_start_factors = std::move(others);
    options.min_angle = angle;
    options.hausdorff.min_samples = 4000;
    return search_front_distance(g, root, options);
  };
  const auto good = [](const DistanceSearchResult& r) {
    return r.in_range && r.end.hausdorff <= r.uniform.hausdorff;
  };
  const std::vector<double> factors{1.5, 2.0, 2.5, 3.0, 4.0};
  bool tested = false;
  for (const double floor : {33.5, 34.0, 35.0, 36.0}) {
    std::vector<DistanceSearchResult> single;
    for (const double s : factors) {
      single.push_back(search(s, floor, {}));
      EXPECT_EQ(single.back().start_tries, 0u);
      EXPECT_EQ(single.back().start_factor, s);
    }
    // A start that does not do as well as the uniform front, followed by all the others.
    for (std::size_t k = 0; k < factors.size(); ++k) {
      if (good(single[k])) continue;
      std::vector<double> others;
      for (std::size_t i = 0; i < factors.size(); ++i) {
        if (i != k) others.push_back(factors[i]);
      }
      const DistanceSearchResult r = search(factors[k], floor, others);
      std::size_t tries = 0;
      std::size_t best = single[k].in_range ? k : factors.size();
      for (std::size_t i = 0; i < factors.size(); ++i) {
        if (i == k) continue;
        ++tries;
        if (single[i].in_range &&
            (best == factors.size() || single[i].end.hausdorff < single[best].end.hausdorff)) {
          best = i;
        }
        if (good(single[i])) break;
      }
      const std::string what =
          "floor " + std::to_string(floor) + ", first start " + std::to_string(factors[k]);
      EXPECT_EQ(r.start_tries, tries) << what;
      EXPECT_EQ(r.in_range, best != factors.size()) << what;
      if (best != factors.size()) {
        EXPECT_EQ(r.start_factor, factors[best]) << what;
        EXPECT_EQ(r.applied, single[best].applied) << what;
        EXPECT_GE(test::measure(g, r.applied, root, {.min_samples = 4000}).min_angle_deg, floor) << what;
        if (best != k) tested = true;
        std::cout << "[ distance ] torus budget " << n << ", " << what << ": "
                  << (single[k].in_range ? "farther than the uniform front" : "nothing in range")
                  << "; the front of " << factors[best] << " N after " << r.start_tries
                  << " other start(s)\n";
      } else {
        EXPECT_EQ(r.applied, single[k].applied) << what;  // the uniform front
      }
      break;  // one such start per floor
    }
    if (tested) break;
  }
  EXPECT_TRUE(tested)
      << "no floor where one start does worse than the uniform front and another finds a front: the case "
         "tests nothing";
}

TEST(DistanceSearch, RefusesBadOptions) {
  const test::MtFixture& f = test::sphere_mt();
  const MtGraph& g = *f.graph;
  const TriangleSoup root = front_mesh(f.mt, g.created(f.mt.root())).mesh;
  EXPECT_NO_THROW(
      (void)search_front_distance(g, root, {.triangles = 100, .hausdorff = {.min_samples = 1000}}));
  for (const auto& bad :
       {DistanceSearchOptions{.triangles = 0}, DistanceSearchOptions{.triangles = 100, .tolerance = 1.0},
        DistanceSearchOptions{.triangles = 100, .tolerance = -0.1},
        DistanceSearchOptions{.triangles = 100, .start_factor = 0.5},
        DistanceSearchOptions{.triangles = 100, .start_factor = NAN},
        DistanceSearchOptions{.triangles = 100, .other_start_factors = {0.5}},
        DistanceSearchOptions{.triangles = 100, .min_angle = 61.0},
        DistanceSearchOptions{.triangles = 100, .max_aspect = 0.5},
        DistanceSearchOptions{.triangles = 100, .hausdorff = {.min_samples = 0}}}) {
    EXPECT_THROW((void)search_front_distance(g, root, bad), InvalidArgument);
  }
}
