// SPDX-License-Identifier: GPL-3.0-or-later
// Static and dynamic extraction on the MTs of a sphere and a torus: uniform fronts at every
// level, hundreds of random valid fronts, dynamic updates against static extractions, lens,
// triangle budget, view-dependent and field-driven fronts.
#include "hpdsmt/extract/extractor.h"

#include <gtest/gtest.h>

#include <cmath>
#include <set>

#include "extract_test_support.h"
#include "hpdsmt/extract/scalar_field.h"
#include "hpdsmt/mesh/exceptions.h"
#include "hpdsmt/metrics/hausdorff.h"
#include "hpdsmt/util/random.h"

using namespace hpdsmt;
using hpdsmt::test::MtFixture;
using hpdsmt::test::sorted;

namespace {

std::vector<const MtFixture*> fixtures() {
  return {&hpdsmt::test::sphere_mt(), &hpdsmt::test::torus_mt()};
}

// Mean edge length of the front's triangles whose centroid satisfies `where`.
template <class Where>
double mean_edge_length(const MultiTriangulation& mt, std::span<const std::uint32_t> triangles, Where where) {
  double sum = 0.0;
  std::size_t n = 0;
  for (std::uint32_t t : triangles) {
    const auto& v = mt.triangles[t].vertices;
    const Vec3 &a = mt.samples[v[0]].position, &b = mt.samples[v[1]].position, &c = mt.samples[v[2]].position;
    if (!where((a + b + c) / 3.0)) continue;
    sum += distance(a, b) + distance(b, c) + distance(c, a);
    n += 3;
  }
  return n == 0 ? std::nan("") : sum / static_cast<double>(n);
}

// Every node that stays un-applied is needed or descends from a needed node (nothing finer
// than asked), and no needed node is applied (everything asked for is there).
void expect_coarsest_front_keeping_needed(const MtGraph& g, const ExtractionFilter& filter,
                                          const std::vector<std::uint8_t>& applied) {
  std::vector<std::uint8_t> blocked(g.n_nodes(), 0);  // needed or with a needed ancestor
  for (std::uint32_t j = 1; j < g.drain(); ++j) {
    blocked[j] = is_needed(filter, g, j) ? 1 : 0;
    for (std::uint32_t p : g.predecessors(j)) blocked[j] = blocked[j] | blocked[p];
    ASSERT_EQ(applied[j], blocked[j] == 0 ? 1 : 0) << "node " << j;
  }
}

}  // namespace

TEST(Extract, UniformFrontsAtEveryLevel) {
  for (const MtFixture* f : fixtures()) {
    const MtGraph& g = *f->graph;
    const std::vector<UniformFront> fronts = uniform_fronts(g);
    ASSERT_EQ(fronts.size(), f->sampling.levels.size() + 1) << f->name;
    std::size_t previous = 0;
    double previous_bound = std::numeric_limits<double>::infinity();
    for (const UniformFront& u : fronts) {
      const ExtractionFilter filter{.uniform_radius = u.radius};
      const Extraction a = extract_static(g, filter, {.start = WalkStart::root});
      const Extraction b = extract_static(g, filter, {.start = WalkStart::drain});
      const std::string what = "level " + std::to_string(u.level);
      EXPECT_EQ(check_front(g, a.applied), "") << what;
      EXPECT_EQ(a.applied, b.applied) << f->name << " " << what << ": the two walks disagree";
      EXPECT_EQ(sorted(a.triangles), hpdsmt::test::front_by_definition(f->mt, a.applied)) << what;
      EXPECT_EQ(a.triangles.size(), u.triangles) << what;
      expect_coarsest_front_keeping_needed(g, filter, a.applied);
      hpdsmt::test::expect_good_front(*f, a.triangles, what);
      // Every sample of radius >= r_W is a vertex.
      const FrontMesh m = front_mesh(f->mt, a.triangles);
      const std::set<std::uint32_t> present(m.vertex_sample.begin(), m.vertex_sample.end());
      for (std::uint32_t s = 0; s < f->mt.samples.size(); ++s) {
        if (f->mt.samples[s].radius >= u.radius * (1.0 - 1e-9)) {
          ASSERT_TRUE(present.count(s)) << what << " sample " << s;
        }
      }
      // Finer levels: more triangles and a bound no larger.
      EXPECT_GE(u.triangles, previous) << what;
      previous = u.triangles;
      const double bound = front_hausdorff_bound(g, a.applied);
      EXPECT_LE(bound, previous_bound) << what;
      previous_bound = bound;
    }
    // The finest level keeps every sample: the root mesh; level 0 is the drain mesh.
    EXPECT_EQ(fronts.back().triangles, g.created(0).size());
    EXPECT_EQ(fronts.front().triangles, g.floor(g.drain()).size());
  }
}

TEST(Extract, HundredsOfRandomValidFronts) {
  for (const MtFixture* f : fixtures()) {
    const MtGraph& g = *f->graph;
    Random rng(42, f->mt.nodes.size());
    // Start at the root front: every sample demanded.
    std::vector<std::uint8_t> applied = extract_static(g, {.uniform_radius = 1e-300}).applied;
    ASSERT_EQ(std::count(applied.begin(), applied.end(), 1), 1);
    std::size_t checked = 0, moves = 0;
    // Random refinements and coarsenings of single nodes, each allowed only when it keeps the
    // front valid; phases drift coarse then fine so that the walk covers the whole range.
    for (int step = 0; step < 60000 && checked < 200; ++step) {
      const double coarsen_bias = (step / 6000) % 2 == 0 ? 0.8 : 0.2;
      const auto j = static_cast<std::uint32_t>(1 + rng.below(g.n_nodes() - 2));
      const bool coarsen = rng.uniform() < coarsen_bias;
      if (coarsen && applied[j] == 0) {
        const auto preds = g.predecessors(j);
        if (std::all_of(preds.begin(), preds.end(), [&](std::uint32_t p) { return applied[p] != 0; })) {
          applied[j] = 1;
          ++moves;
        }
      } else if (!coarsen && applied[j] != 0) {
        const auto succs = g.successors(j);
        if (std::all_of(succs.begin(), succs.end(), [&](std::uint32_t k) { return applied[k] == 0; })) {
          applied[j] = 0;
          ++moves;
        }
      }
      if (step % 300 == 299) {
        ASSERT_EQ(check_front(g, applied), "");
        const std::vector<std::uint32_t> tris = front_triangles(g, applied);
        ASSERT_EQ(sorted(tris), hpdsmt::test::front_by_definition(f->mt, applied));
        hpdsmt::test::expect_good_front(*f, tris, "random front " + std::to_string(checked));
        ++checked;
      }
    }
    EXPECT_EQ(checked, 200u) << f->name;
    EXPECT_GT(moves, 5000u) << f->name;
  }
}

TEST(Extract, DynamicUpdatesMatchStaticExtraction) {
  for (const MtFixture* f : fixtures()) {
    const MtGraph& g = *f->graph;
    const std::vector<UniformFront> levels = uniform_fronts(g);
    Random rng(7);
    Vec3 lo = f->mt.samples[0].position, hi = lo;
    for (const MtSample& s : f->mt.samples) {
      lo = component_min(lo, s.position);
      hi = component_max(hi, s.position);
    }
    const auto random_point = [&] {
      return Vec3{lo.x + rng.uniform() * (hi.x - lo.x), lo.y + rng.uniform() * (hi.y - lo.y),
                  lo.z + rng.uniform() * (hi.z - lo.z)};
    };
    const double size = distance(lo, hi);
    auto field = std::make_shared<std::vector<double>>();
    for (const MtSample& s : f->mt.samples)
      field->push_back(levels[1].radius * (0.3 + 0.7 * std::abs(s.position.x) / hi.x));

    ExtractionFilter filter{.uniform_radius = levels[2].radius};
    DynamicExtractor dyn(g, filter);
    EXPECT_EQ(dyn.sorted_triangles(), sorted(extract_static(g, filter).triangles));
    Lens lens{.shape = Lens::Shape::box};
    std::size_t lens_moves = 0, lens_tested = 0;
    for (int step = 0; step < 120; ++step) {
      const std::vector<std::uint32_t> before = dyn.sorted_triangles();
      const auto kind = rng.below(6);
      if (kind == 0) {
        filter.uniform_radius = levels[rng.below(levels.size())].radius;
      } else if (kind <= 2 || !filter.lens) {
        // Move (or create) a box lens a small step: the incremental case.
        const Vec3 c = filter.lens
                           ? (lens.box_min + lens.box_max) / 2.0 + (random_point() - (lo + hi) / 2.0) * 0.1
                           : random_point();
        const double half = size * (0.05 + 0.1 * rng.uniform());
        lens.shape = Lens::Shape::box;
        lens.box_min = c - Vec3{half, half, half};
        lens.box_max = c + Vec3{half, half, half};
        lens.radius = levels[levels.size() - 1 - rng.below(4)].radius;
        filter.lens = lens;
      } else if (kind == 3) {
        Lens sphere{.shape = Lens::Shape::sphere,
                    .center = random_point(),
                    .sphere_radius = size * 0.2 * rng.uniform(),
                    .radius = levels.back().radius};
        lens = sphere;
        filter.lens = sphere;
      } else if (kind == 4) {
        filter.view =
            rng.uniform() < 0.5
                ? std::nullopt
                : std::optional<ViewFilter>(ViewFilter{.camera = random_point() * 2.0,
                                                       .radius_per_distance = 0.05 + 0.1 * rng.uniform()});
      } else {
        filter.sample_radius = filter.sample_radius ? nullptr : field;
      }
      const bool lens_only = kind != 0 && kind != 4 && kind != 5;
      const DynamicExtractor::Update& u = dyn.update(filter);
      if (lens_only) {
        EXPECT_FALSE(u.full_scan);
        ++lens_moves;
        lens_tested += u.nodes_tested;
      }
      const std::string what = f->name + " step " + std::to_string(step);
      ASSERT_EQ(check_front(g, dyn.applied()), "") << what;
      const Extraction s = extract_static(g, filter);
      ASSERT_EQ(std::vector<std::uint8_t>(dyn.applied().begin(), dyn.applied().end()), s.applied) << what;
      const std::vector<std::uint32_t> after = dyn.sorted_triangles();
      ASSERT_EQ(after, sorted(s.triangles)) << what;
      // old - removed + added = new, with removed in the old mesh and added not.
      std::set<std::uint32_t> rebuilt(before.begin(), before.end());
      for (std::uint32_t t : u.removed) ASSERT_EQ(rebuilt.erase(t), 1u) << what;
      for (std::uint32_t t : u.added) ASSERT_TRUE(rebuilt.insert(t).second) << what;
      ASSERT_EQ(std::vector<std::uint32_t>(rebuilt.begin(), rebuilt.end()), after) << what;
      if (step % 10 == 0) hpdsmt::test::expect_good_front(*f, dyn.triangles(), what);
    }
    // Lens moves test only the nodes near the lenses.
    ASSERT_GT(lens_moves, 0u);
    const double tested = static_cast<double>(lens_tested) / static_cast<double>(lens_moves);
    std::printf("%s: %.0f of %u nodes tested per lens move\n", f->name.c_str(), tested, g.n_nodes() - 2);
    // On a small MT (the sphere's 570 nodes) the lens and the coarse nodes reach most of it.
    if (g.n_nodes() > 1000) {
      EXPECT_LT(tested, 0.8 * (g.n_nodes() - 2)) << f->name;
    }
  }
}

TEST(Extract, LensIsFinerInsideThanOutside) {
  for (const MtFixture* f : fixtures()) {
    const MtGraph& g = *f->graph;
    const std::vector<UniformFront> levels = uniform_fronts(g);
    // A box around the +x end of the shape.
    Vec3 lo = f->mt.samples[0].position, hi = lo;
    for (const MtSample& s : f->mt.samples) {
      lo = component_min(lo, s.position);
      hi = component_max(hi, s.position);
    }
    const Vec3 extent = hi - lo;
    const Lens lens{.shape = Lens::Shape::box,
                    .box_min = {hi.x - 0.3 * extent.x, lo.y, lo.z},
                    .box_max = hi,
                    .radius = levels.back().radius};
    // Outside: a middle level, fine enough that the lens's influence (the DAG ancestors of
    // the nodes it keeps) stays near the lens.
    const ExtractionFilter outside_only{.uniform_radius = levels[levels.size() / 2].radius};
    ExtractionFilter with_lens = outside_only;
    with_lens.lens = lens;
    const Extraction e = extract_static(g, with_lens);
    const Extraction plain = extract_static(g, outside_only);
    hpdsmt::test::expect_good_front(*f, e.triangles, "lens");
    EXPECT_GT(e.triangles.size(), plain.triangles.size());
    // Inside at the root's resolution, clearly finer than outside and than the same region
    // without the lens.
    const auto inside = [&](const Vec3& p) { return lens.distance(p) == 0.0; };
    const auto far_outside = [&](const Vec3& p) { return p.x < lo.x + 0.5 * extent.x; };
    const double fine = mean_edge_length(f->mt, e.triangles, inside);
    const double coarse = mean_edge_length(f->mt, e.triangles, far_outside);
    const double root_inside = mean_edge_length(f->mt, f->graph->created(0), inside);
    const double plain_inside = mean_edge_length(f->mt, plain.triangles, inside);
    std::printf("%s lens: mean edge inside %.4f (root %.4f, without lens %.4f), outside %.4f\n",
                f->name.c_str(), fine, root_inside, plain_inside, coarse);
    EXPECT_LT(fine, 0.85 * coarse) << f->name;
    EXPECT_LT(fine, 0.85 * plain_inside) << f->name;
    EXPECT_LT(fine, 1.05 * root_inside) << f->name;
    // Far from the lens the mesh is at most as coarse as the plain uniform one: it is finer
    // where the DAG ancestors of the kept nodes reach (a transition zone that grows with
    // the depth of the hierarchy, docs/extraction.md).
    EXPECT_LE(coarse, 1.0001 * mean_edge_length(f->mt, plain.triangles, far_outside)) << f->name;
    // A sphere lens of the same resolution refines around its centre.
    ExtractionFilter sphere = outside_only;
    sphere.lens = Lens{.shape = Lens::Shape::sphere,
                       .center = {hi.x, 0.0, 0.0},
                       .sphere_radius = 0.3 * extent.x,
                       .radius = levels.back().radius};
    const Extraction s = extract_static(g, sphere);
    hpdsmt::test::expect_good_front(*f, s.triangles, "sphere lens");
    EXPECT_LT(
        mean_edge_length(f->mt, s.triangles, [&](const Vec3& p) { return sphere.lens->distance(p) == 0.0; }),
        0.85 * mean_edge_length(f->mt, s.triangles, far_outside));
  }
}

TEST(Extract, TriangleBudgetPicksTheClosestUniformFront) {
  for (const MtFixture* f : fixtures()) {
    const MtGraph& g = *f->graph;
    const std::vector<UniformFront> levels = uniform_fronts(g);
    const std::size_t coarsest = levels.front().triangles, finest = levels.back().triangles;
    for (double t = 0.0; t <= 1.0; t += 0.05) {
      const auto budget = static_cast<std::size_t>(coarsest + t * (finest - coarsest));
      const UniformFront u = uniform_front_for_budget(g, budget);
      const Extraction e = extract_static(g, {.uniform_radius = u.radius});
      EXPECT_EQ(e.triangles.size(), u.triangles);
      // No uniform front is closer (counted by extraction, not by uniform_fronts).
      const auto gap = [&](std::size_t n) { return n > budget ? n - budget : budget - n; };
      for (const UniformFront& other : levels) {
        EXPECT_LE(gap(u.triangles),
                  gap(extract_static(g, {.uniform_radius = other.radius}).triangles.size()));
      }
      // Reported with the coarsest level that gives this front.
      if (u.level > 0) {
        EXPECT_LT(levels[u.level - 1].triangles, u.triangles);
      }
      // Levels are close enough (ratio 0.95) for 15% inside the range.
      EXPECT_LE(static_cast<double>(gap(u.triangles)), 0.15 * budget) << f->name << " budget " << budget;
    }
  }
}

TEST(Extract, ViewDependentFrontIsFinerNearTheCamera) {
  const MtFixture& f = hpdsmt::test::torus_mt();
  const MtGraph& g = *f.graph;
  const std::vector<UniformFront> levels = uniform_fronts(g);
  // The finest radius up to distance 2.7 (the whole x > 2 side), growing with the distance.
  const ExtractionFilter filter{
      .view = ViewFilter{.camera = {4.0, 0.0, 0.0}, .radius_per_distance = levels.back().radius / 2.7}};
  const Extraction e = extract_static(g, filter);
  hpdsmt::test::expect_good_front(f, e.triangles, "view");
  const double near = mean_edge_length(f.mt, e.triangles, [](const Vec3& p) { return p.x > 2.0; });
  const double far = mean_edge_length(f.mt, e.triangles, [](const Vec3& p) { return p.x < -2.0; });
  const double root_near = mean_edge_length(f.mt, g.created(0), [](const Vec3& p) { return p.x > 2.0; });
  const double drain_far =
      mean_edge_length(f.mt, g.floor(g.drain()), [](const Vec3& p) { return p.x < -2.0; });
  std::printf("view: mean edge near %.4f (root %.4f), far %.4f (drain %.4f)\n", near, root_near, far,
              drain_far);
  EXPECT_LT(near, 0.85 * far);
  EXPECT_LT(near, 1.05 * root_near);
  // Far away the demanded radius is about 2.2 times the finest: coarser than near the camera,
  // not as coarse as the drain.
  EXPECT_LT(far, drain_far);
  EXPECT_GT(far, 1.5 * near);
}

TEST(Extract, MeanCurvatureFieldRefinesTheCurvedSide) {
  // Torus R = 2, r = 0.7: |H| = (R + 2 r cos v) / (2 r (R + r cos v)) is about 0.90 on the
  // outer equator and 0.33 on the inner one.
  const MtFixture& f = hpdsmt::test::torus_mt();
  const std::vector<double> h = mean_curvature(f.mesh);
  for (Vertex v : f.mesh.vertices()) {
    const Vec3& p = f.mesh.position(v);
    const double rho = std::hypot(p.x, p.y);
    const double cos_v = (rho - 2.0) / 0.7;
    const double exact = (2.0 + 2.0 * 0.7 * cos_v) / (2.0 * 0.7 * (2.0 + 0.7 * cos_v));
    ASSERT_NEAR(h[v.idx], exact, 0.03 * exact) << "vertex " << v.idx;
  }
  const MtGraph& g = *f.graph;
  const std::vector<UniformFront> levels = uniform_fronts(g);
  auto radii = std::make_shared<const std::vector<double>>(
      radii_from_values(values_at_samples(f.mt, f.mesh, h),
                        {.min_radius = levels.back().radius, .max_radius = levels[1].radius}));
  const Extraction e = extract_static(g, {.sample_radius = radii});
  hpdsmt::test::expect_good_front(f, e.triangles, "mean curvature");
  const double outer =
      mean_edge_length(f.mt, e.triangles, [](const Vec3& p) { return std::hypot(p.x, p.y) > 2.4; });
  const double inner =
      mean_edge_length(f.mt, e.triangles, [](const Vec3& p) { return std::hypot(p.x, p.y) < 1.6; });
  EXPECT_LT(outer * 1.3, inner) << "outer " << outer << ", inner " << inner;
}

TEST(Extract, FieldHelpers) {
  const TriangleMesh sphere = TriangleMesh::from_soup(icosphere(4, 2.0));
  for (double h : mean_curvature(sphere)) ASSERT_NEAR(h, 0.5, 0.01);
  // A linear field is interpolated exactly at the samples.
  const MtFixture& f = hpdsmt::test::sphere_mt();
  std::vector<double> x;
  for (Vertex v : f.mesh.vertices()) x.push_back(3.0 * f.mesh.position(v).x - 1.0);
  const std::vector<double> at = values_at_samples(f.mt, f.mesh, x);
  ASSERT_EQ(at.size(), f.mt.samples.size());
  for (std::size_t s = 0; s < at.size(); ++s)
    ASSERT_NEAR(at[s], 3.0 * f.mt.samples[s].position.x - 1.0, 1e-9);
  EXPECT_THROW((void)values_at_samples(f.mt, f.mesh, {1.0, 2.0}), InvalidArgument);
  // Mapping: largest value -> min radius, smallest -> max radius, linear in between, clamped.
  const std::vector<double> r =
      radii_from_values({0.0, 1.0, 2.0, 100.0}, {.min_radius = 1.0, .max_radius = 3.0});
  EXPECT_DOUBLE_EQ(r[0], 3.0);
  EXPECT_DOUBLE_EQ(r[3], 1.0);
  EXPECT_NEAR(r[1], 3.0 - 2.0 / 100.0, 1e-12);
  const std::vector<double> q = radii_from_values(
      {0.0, 1.0, 2.0, 3.0, 100.0}, {.min_radius = 1.0, .max_radius = 3.0, .clamp_quantile = 0.25});
  EXPECT_DOUBLE_EQ(q[0], 3.0);  // clamped to the 25% quantile (1.0)
  EXPECT_DOUBLE_EQ(q[2], 2.0);
  EXPECT_DOUBLE_EQ(q[4], 1.0);  // clamped to the 75% quantile (3.0)
  EXPECT_THROW((void)radii_from_values({1.0}, {.min_radius = 2.0, .max_radius = 1.0}), InvalidArgument);
  EXPECT_THROW((void)radii_from_values({std::nan("")}, {.min_radius = 1.0, .max_radius = 2.0}),
               InvalidArgument);
}

TEST(Extract, BadFiltersAreRefused) {
  const MtFixture& f = hpdsmt::test::sphere_mt();
  const MtGraph& g = *f.graph;
  EXPECT_THROW((void)extract_static(g, {.uniform_radius = 0.0}), InvalidArgument);
  EXPECT_THROW((void)extract_static(g, {.uniform_radius = std::nan("")}), InvalidArgument);
  ExtractionFilter bad_box{.lens = Lens{.box_min = {1, 1, 1}, .box_max = {0, 0, 0}, .radius = 0.1}};
  EXPECT_THROW((void)extract_static(g, bad_box), InvalidArgument);
  ExtractionFilter no_radius{.lens = Lens{.box_min = {0, 0, 0}, .box_max = {1, 1, 1}, .radius = 0.0}};
  EXPECT_THROW((void)extract_static(g, no_radius), InvalidArgument);
  ExtractionFilter short_field{.sample_radius = std::make_shared<const std::vector<double>>(3, 1.0)};
  EXPECT_THROW((void)extract_static(g, short_field), InvalidArgument);
  DynamicExtractor dyn(g, {});
  const std::vector<std::uint32_t> before = dyn.sorted_triangles();
  EXPECT_THROW((void)dyn.update(bad_box), InvalidArgument);
  EXPECT_EQ(dyn.sorted_triangles(), before);  // unchanged
  MultiTriangulation broken = f.mt;
  broken.arcs.push_back({5, 2, 0, 0});
  EXPECT_THROW(MtGraph{broken}, InvalidArgument);
}

TEST(Extract, MeasuredHausdorffDistanceIsWithinTheReportedBound) {
  // Proposition 6 on uniform fronts of both shapes: the sampled two-sided distance to the
  // input never exceeds the bound read from the MT (Hausdorff samples kept few: fast).
  for (const MtFixture* f : fixtures()) {
    const MtGraph& g = *f->graph;
    const TriangleSoup input = f->mesh.to_soup();
    const std::vector<UniformFront> levels = uniform_fronts(g);
    int checked = 0;
    const std::size_t step = std::max<std::size_t>(1, levels.size() / 6);
    for (std::size_t w = levels.size() - 1; w > 0; w = w > step ? w - step : 0) {
      const Extraction e = extract_static(g, {.uniform_radius = levels[w].radius});
      const double bound = front_hausdorff_bound(g, e.applied);
      // Infinite only when the largest complete graded prefix holds level-1 samples alone
      // (level 1 has no covering radius): then there is nothing to check.
      if (!std::isfinite(bound)) {
        EXPECT_LE(w, 3u) << f->name << ": no bound at a fine level";
        continue;
      }
      ++checked;
      const HausdorffResult h =
          hausdorff_distance(front_mesh(f->mt, e.triangles).mesh, input, {.min_samples = 20000});
      EXPECT_LE(h.max, bound) << f->name << " level " << w;
    }
    EXPECT_GE(checked, 3) << f->name;
  }
}

TEST(Extract, GridQueryListsEveryNodeInTheBox) {
  const MtFixture& f = hpdsmt::test::torus_mt();
  const MtGraph& g = *f.graph;
  Random rng(3);
  for (int i = 0; i < 200; ++i) {
    Vec3 a{rng.uniform() * 7 - 3.5, rng.uniform() * 7 - 3.5, rng.uniform() * 2 - 1};
    Vec3 b = a + Vec3{rng.uniform() * 2, rng.uniform() * 2, rng.uniform()};
    if (i % 10 == 0) b = a + Vec3{9, 9, 9};  // reaching past the grid
    std::vector<std::uint32_t> listed;
    g.nodes_near_box(a, b, listed);
    const std::set<std::uint32_t> got(listed.begin(), listed.end());
    EXPECT_EQ(got.size(), listed.size()) << "a node listed twice";
    for (std::uint32_t j = 1; j < g.drain(); ++j) {
      const Vec3& p = g.position(j);
      const bool inside = p.x >= a.x && p.x <= b.x && p.y >= a.y && p.y <= b.y && p.z >= a.z && p.z <= b.z;
      if (inside) {
        ASSERT_TRUE(got.count(j)) << "node " << j << " missing from query " << i;
      }
    }
  }
}

TEST(Extract, GridVisitListsEveryNodeReachingEitherBoxOnce) {
  for (const MtFixture* f : fixtures()) {
    const MtGraph& g = *f->graph;
    Random rng(5);
    const auto box_distance = [](const Vec3& p, const Vec3& lo, const Vec3& hi) {
      return distance(p, component_max(lo, component_min(p, hi)));
    };
    for (int i = 0; i < 100; ++i) {
      MtGraph::ReachBox a, b;
      a.lo = Vec3{rng.uniform() * 6 - 3, rng.uniform() * 6 - 3, rng.uniform() * 2 - 1};
      a.hi = a.lo + Vec3{rng.uniform(), rng.uniform(), rng.uniform()};
      // Overlapping, disjoint or far apart from the first.
      b.lo = a.lo + Vec3{rng.uniform() * 2 - 1, rng.uniform() * 2 - 1, rng.uniform() - 0.5} * (1.0 + i % 3);
      b.hi = b.lo + Vec3{rng.uniform(), rng.uniform(), rng.uniform()};
      const bool two = i % 4 != 0;
      std::vector<std::uint32_t> listed;
      g.visit_nodes_near(a, two ? &b : nullptr, [&](std::uint32_t j, const Vec3& p, double r) {
        EXPECT_EQ(p, g.position(j));
        EXPECT_EQ(r, g.radius(j));
        listed.push_back(j);
      });
      const std::set<std::uint32_t> got(listed.begin(), listed.end());
      EXPECT_EQ(got.size(), listed.size()) << f->name << ": a node listed twice in query " << i;
      for (std::uint32_t j = 1; j < g.drain(); ++j) {
        const bool reaches = box_distance(g.position(j), a.lo, a.hi) <= g.radius(j) ||
                             (two && box_distance(g.position(j), b.lo, b.hi) <= g.radius(j));
        if (reaches) {
          ASSERT_TRUE(got.count(j)) << f->name << ": node " << j << " missing from query " << i;
        }
      }
    }
  }
}
