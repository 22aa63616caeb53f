// SPDX-License-Identifier: GPL-3.0-or-later
// Extraction on the MT of a real mesh (kitten, genus 1, default radius): every uniform front,
// a lens moved in small steps by the dynamic extractor, hundreds of small random lens moves
// and a moving camera, checked against static extraction and for the manifold and shape
// guarantees.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <set>

#include "extract_test_support.h"
#include "hpdsmt/extract/extractor.h"
#include "hpdsmt/io/load_surface.h"
#include "hpdsmt/util/random.h"
#include "test_paths.h"

using namespace hpdsmt;

namespace {

// After an update: the front is extract_static's for the filter (flags and triangles), and
// old - removed + added = new, with removed in the old mesh and added not.
void expect_update_matches_static(const MtGraph& g, const DynamicExtractor& dyn,
                                  const ExtractionFilter& filter, const std::vector<std::uint32_t>& before,
                                  const DynamicExtractor::Update& u, const std::string& what) {
  ASSERT_EQ(check_front(g, dyn.applied()), "") << what;
  const Extraction s = extract_static(g, filter);
  ASSERT_EQ(std::vector<std::uint8_t>(dyn.applied().begin(), dyn.applied().end()), s.applied) << what;
  const std::vector<std::uint32_t> after = dyn.sorted_triangles();
  ASSERT_EQ(after, hpdsmt::test::sorted(s.triangles)) << what;
  std::set<std::uint32_t> rebuilt(before.begin(), before.end());
  for (std::uint32_t t : u.removed) ASSERT_EQ(rebuilt.erase(t), 1u) << what;
  for (std::uint32_t t : u.added) ASSERT_TRUE(rebuilt.insert(t).second) << what;
  ASSERT_EQ(std::vector<std::uint32_t>(rebuilt.begin(), rebuilt.end()), after) << what;
}

struct Bounds {
  Vec3 lo, hi;
};
Bounds sample_bounds(const MultiTriangulation& mt) {
  Bounds b{mt.samples[0].position, mt.samples[0].position};
  for (const MtSample& s : mt.samples) {
    b.lo = component_min(b.lo, s.position);
    b.hi = component_max(b.hi, s.position);
  }
  return b;
}

}  // namespace

TEST(ExtractKitten, UniformFrontsAndAMovingLens) {
  HPDSMT_REQUIRE_DATA(path, "kitten.off");
  const hpdsmt::test::MtFixture& f = hpdsmt::test::kitten_mt(path);
  const MtGraph& g = *f.graph;

  const std::vector<UniformFront> levels = uniform_fronts(g);
  std::size_t previous = 0;
  for (const UniformFront& u : levels) {
    const Extraction e = extract_static(g, {.uniform_radius = u.radius});
    EXPECT_EQ(e.triangles.size(), u.triangles);
    EXPECT_GE(u.triangles, previous);
    previous = u.triangles;
    if (u.level % 8 == 0 || u.level + 1 == levels.size()) {
      hpdsmt::test::expect_good_front(f, e.triangles, "level " + std::to_string(u.level));
    }
  }

  Vec3 lo = f.mt.samples[0].position, hi = lo;
  for (const MtSample& s : f.mt.samples) {
    lo = component_min(lo, s.position);
    hi = component_max(hi, s.position);
  }
  const double half = 0.08 * distance(lo, hi);
  const auto lens_at = [&](double s) {
    const Vec3 c = lo + (hi - lo) * (0.2 + 0.6 * s);
    ExtractionFilter filter{.uniform_radius = levels[levels.size() / 2].radius};
    filter.lens = Lens{.shape = Lens::Shape::box,
                       .box_min = c - Vec3{half, half, half},
                       .box_max = c + Vec3{half, half, half},
                       .radius = levels.back().radius};
    return filter;
  };
  DynamicExtractor dyn(g, lens_at(0.0));
  std::size_t changed = 0;
  for (int step = 1; step <= 40; ++step) {
    const std::vector<std::uint32_t> before = dyn.sorted_triangles();
    const ExtractionFilter filter = lens_at(step / 40.0);
    const DynamicExtractor::Update& u = dyn.update(filter);
    EXPECT_FALSE(u.full_scan);
    EXPECT_LT(u.nodes_tested, g.n_nodes() / 2);
    changed += u.added.size() + u.removed.size();
    const std::vector<std::uint32_t> after = dyn.sorted_triangles();
    ASSERT_EQ(after, hpdsmt::test::sorted(extract_static(g, filter).triangles)) << "step " << step;
    std::set<std::uint32_t> rebuilt(before.begin(), before.end());
    for (std::uint32_t t : u.removed) ASSERT_EQ(rebuilt.erase(t), 1u);
    for (std::uint32_t t : u.added) ASSERT_TRUE(rebuilt.insert(t).second);
    ASSERT_EQ(std::vector<std::uint32_t>(rebuilt.begin(), rebuilt.end()), after);
    if (step % 10 == 0)
      hpdsmt::test::expect_good_front(f, dyn.triangles(), "lens step " + std::to_string(step));
  }
  EXPECT_GT(changed, 0u);  // the lens did move the front
}

// Hundreds of small random moves of a box or sphere lens (a random walk of its centre, its
// size and resolution changing now and then) over a uniform outside: after every step the
// dynamic front is the static one, and only nodes near the lenses were tested.
TEST(ExtractKitten, ManySmallRandomLensMovesMatchStaticExtraction) {
  HPDSMT_REQUIRE_DATA(path, "kitten.off");
  const hpdsmt::test::MtFixture& f = hpdsmt::test::kitten_mt(path);
  const MtGraph& g = *f.graph;
  const std::vector<UniformFront> levels = uniform_fronts(g);
  const Bounds b = sample_bounds(f.mt);
  const double diagonal = distance(b.lo, b.hi);
  Random rng(11);
  Vec3 centre = (b.lo + b.hi) / 2.0;
  double size = 0.08 * diagonal;
  bool sphere = false;
  double lens_radius = levels.back().radius;
  const auto make_filter = [&] {
    ExtractionFilter filter{.uniform_radius = levels[levels.size() / 3].radius};
    if (sphere) {
      filter.lens =
          Lens{.shape = Lens::Shape::sphere, .center = centre, .sphere_radius = size, .radius = lens_radius};
    } else {
      const Vec3 half{size, size, size};
      filter.lens = Lens{.shape = Lens::Shape::box,
                         .box_min = centre - half,
                         .box_max = centre + half,
                         .radius = lens_radius};
    }
    return filter;
  };
  DynamicExtractor dyn(g, make_filter());
  std::size_t changed = 0, tested = 0;
  constexpr int steps = 300;
  for (int step = 1; step <= steps; ++step) {
    const std::vector<std::uint32_t> before = dyn.sorted_triangles();
    // A step of up to 2% of the diagonal per axis, kept inside the bounding box.
    for (int a = 0; a < 3; ++a) {
      centre[a] = std::clamp(centre[a] + (rng.uniform() - 0.5) * 0.04 * diagonal, b.lo[a], b.hi[a]);
    }
    if (rng.below(10) == 0) size = diagonal * (0.02 + 0.1 * rng.uniform());
    if (rng.below(20) == 0) sphere = !sphere;
    if (rng.below(10) == 0) lens_radius = levels[levels.size() - 1 - rng.below(levels.size() / 2)].radius;
    const ExtractionFilter filter = make_filter();
    const DynamicExtractor::Update& u = dyn.update(filter);
    const std::string what = "random lens step " + std::to_string(step);
    EXPECT_FALSE(u.full_scan) << what;
    changed += u.added.size() + u.removed.size();
    tested += u.nodes_tested;
    ASSERT_NO_FATAL_FAILURE(expect_update_matches_static(g, dyn, filter, before, u, what));
    if (step % 50 == 0) hpdsmt::test::expect_good_front(f, dyn.triangles(), what);
  }
  EXPECT_GT(changed, 100u * steps);  // the lens did move the front, at every step on average
  EXPECT_LT(tested / steps, g.n_nodes() / 4);
}

// A view-dependent filter through the dynamic extractor: the camera circles the model (with
// and without a lens); each move is a full scan and gives the static front.
TEST(ExtractKitten, MovingCameraMatchesStaticExtraction) {
  HPDSMT_REQUIRE_DATA(path, "kitten.off");
  const hpdsmt::test::MtFixture& f = hpdsmt::test::kitten_mt(path);
  const MtGraph& g = *f.graph;
  const std::vector<UniformFront> levels = uniform_fronts(g);
  const Bounds b = sample_bounds(f.mt);
  const Vec3 centre = (b.lo + b.hi) / 2.0;
  const double diagonal = distance(b.lo, b.hi);
  const auto camera_at = [&](int step) {
    const double angle = 0.15 * step;
    ExtractionFilter filter;
    filter.view = ViewFilter{.camera = centre + Vec3{std::cos(angle), std::sin(angle), 0.3} * diagonal,
                             .radius_per_distance = 0.02,
                             .min_radius = levels.back().radius};
    if (step >= 20) {  // then a lens rides along, half way to the camera
      const Vec3 c = (centre + filter.view->camera) / 2.0,
                 half{0.1 * diagonal, 0.1 * diagonal, 0.1 * diagonal};
      filter.lens = Lens{.shape = Lens::Shape::box,
                         .box_min = c - half,
                         .box_max = c + half,
                         .radius = levels.back().radius};
    }
    return filter;
  };
  DynamicExtractor dyn(g, camera_at(0));
  std::size_t changed = 0;
  for (int step = 1; step <= 40; ++step) {
    const std::vector<std::uint32_t> before = dyn.sorted_triangles();
    const ExtractionFilter filter = camera_at(step);
    const DynamicExtractor::Update& u = dyn.update(filter);
    const std::string what = "camera step " + std::to_string(step);
    EXPECT_TRUE(u.full_scan) << what;
    changed += u.added.size() + u.removed.size();
    ASSERT_NO_FATAL_FAILURE(expect_update_matches_static(g, dyn, filter, before, u, what));
    if (step % 10 == 0) hpdsmt::test::expect_good_front(f, dyn.triangles(), what);
  }
  EXPECT_GT(changed, 0u);
}
