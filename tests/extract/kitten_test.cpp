// SPDX-License-Identifier: GPL-3.0-or-later
// Extraction on the MT of a real mesh (kitten, genus 1, default radius): every uniform front,
// and a lens moved in small steps by the dynamic extractor, checked against static
// extraction and for the manifold and shape guarantees.
#include <gtest/gtest.h>

#include <set>

#include "extract_test_support.h"
#include "hpdsmt/extract/extractor.h"
#include "hpdsmt/io/load_surface.h"
#include "test_paths.h"

using namespace hpdsmt;

TEST(ExtractKitten, UniformFrontsAndAMovingLens) {
  HPDSMT_REQUIRE_DATA(path, "kitten.off");
  hpdsmt::test::MtFixture f;
  f.name = "kitten";
  f.mesh = load_closed_surface(path).mesh;
  f.sampling = sample_hierarchy(f.mesh, {});
  f.mt = build_mt(f.mesh, f.sampling).mt;
  f.genus = 1;
  f.graph = std::make_unique<MtGraph>(f.mt);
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
