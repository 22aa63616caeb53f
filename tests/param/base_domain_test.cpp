// SPDX-License-Identifier: GPL-3.0-or-later
// The dense-to-coarse parametrization (§8, MAPS-like): every input vertex and sample mapped
// with valid barycentric coordinates, the map bijective (and the check able to fail), the
// failure cases counted, the semi-regular remesh of a sphere close to the sphere.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <optional>

#include "../extract/extract_test_support.h"
#include "hpdsmt/extract/extractor.h"
#include "hpdsmt/io/load_surface.h"
#include "hpdsmt/mesh/exceptions.h"
#include "hpdsmt/mesh/procedural.h"
#include "hpdsmt/mesh/sqrt3_subdivision.h"
#include "hpdsmt/param/base_domain.h"
#include "hpdsmt/param/map_check.h"
#include "hpdsmt/param/map_outputs.h"
#include "test_paths.h"

using namespace hpdsmt;

namespace {

void expect_valid_locations(const std::vector<BaseLocation>& loc, std::size_t faces, const std::string& what) {
  std::size_t bad = 0;
  for (const BaseLocation& l : loc) {
    const bool ok = l.valid() && l.face < faces && l.u >= -1e-12 && l.v >= -1e-12 && l.u + l.v <= 1.0 + 1e-12 &&
                    std::isfinite(l.u) && std::isfinite(l.v);
    bad += ok ? 0 : 1;
  }
  EXPECT_EQ(bad, 0u) << what;
}

void print(const std::string& name, const Parametrization& p, const BijectivityReport& b, const DistortionReport& d) {
  std::printf(
      "[param] %s: %zu base faces, %zu removals; unit-disk %zu, flipped-star %zu, outside %zu (worst %.2e); "
      "back-facing %zu (fixed %zu), max dist to T0 %.4g; folded %zu, degenerate %zu, no chart %zu, "
      "coverage %.6f; area distortion %.4f, angle distortion %.4f over %.1f%% of the area\n",
      name.c_str(), p.base.mesh.triangles.size(), p.stats.nodes_applied, p.stats.unit_disk_flattenings,
      p.stats.flipped_star_flattenings, p.stats.points_outside, p.stats.worst_outside, p.stats.initial_back_facing,
      p.stats.initial_back_facing_fixed, p.stats.initial_max_distance, b.folded, b.degenerate, b.no_common_vertex,
      b.coverage, d.area_distortion, d.angle_distortion, 100.0 * d.measured_area_fraction);
}

// Parametrizes, checks every invariant, returns the result for further checks.
// expect_bijective false: the map is only checked to fold at most `max_bad_fraction` of the input triangles.
Parametrization check_param(const test::MtFixture& f, std::span<const std::uint8_t> applied, const ParamOptions& o,
                            const std::string& what, bool expect_bijective = true, double max_bad_fraction = 0.0,
                            BijectivityReport* report = nullptr) {
  Parametrization p = parametrize(*f.graph, f.mesh, applied, o);
  EXPECT_EQ(p.vertex_location.size(), f.mesh.n_vertices());
  EXPECT_EQ(p.sample_location.size(), f.mt.samples.size());
  EXPECT_EQ(p.stats.unmapped_vertices, 0u);
  EXPECT_EQ(p.stats.unmapped_samples, 0u);
  expect_valid_locations(p.vertex_location, p.base.mesh.triangles.size(), what + " vertices");
  expect_valid_locations(p.sample_location, p.base.mesh.triangles.size(), what + " samples");
  // A sample kept by the front sits on its own corner of its base face.
  std::vector<std::uint32_t> base_vertex(f.mt.samples.size(), BaseLocation::none);
  for (std::uint32_t i = 0; i < p.base.vertex_sample.size(); ++i) base_vertex[p.base.vertex_sample[i]] = i;
  std::size_t off_corner = 0;
  for (std::uint32_t s = 0; s < f.mt.samples.size(); ++s) {
    if (base_vertex[s] == BaseLocation::none) continue;
    const BaseLocation& l = p.sample_location[s];
    const Triangle& t = p.base.mesh.triangles[l.face];
    const std::array<double, 3> b{1.0 - l.u - l.v, l.u, l.v};
    bool at_corner = false;
    for (int k = 0; k < 3; ++k) at_corner = at_corner || (t[k] == base_vertex[s] && b[k] > 1.0 - 1e-9);
    off_corner += at_corner ? 0 : 1;
  }
  EXPECT_EQ(off_corner, 0u) << what;
  const BijectivityReport b = check_bijectivity(p, f.mesh);
  const DistortionReport d = map_distortion(p, f.mesh);
  print(what, p, b, d);
  if (report != nullptr) *report = b;
  if (expect_bijective) {
    EXPECT_TRUE(b.bijective()) << what << ": folded " << b.folded << ", degenerate " << b.degenerate
                               << ", no chart " << b.no_common_vertex << ", coverage " << b.coverage;
  } else {
    EXPECT_LE(static_cast<double>(b.folded + b.degenerate + b.no_common_vertex),
              max_bad_fraction * static_cast<double>(b.triangles))
        << what;
    EXPECT_GT(b.coverage, 0.9) << what;
    EXPECT_LT(b.coverage, 1.1) << what;
  }
  EXPECT_EQ(b.triangles, f.mesh.n_faces());
  EXPECT_GE(d.area_distortion, 0.0);
  EXPECT_GE(d.angle_distortion, 0.0);
  EXPECT_GT(d.measured_triangles, 0u);
  return p;
}

}  // namespace

TEST(Parametrization, SphereDrainIsBijective) {
  const test::MtFixture& f = test::sphere_mt();
  const Parametrization p = check_param(f, drain_front(*f.graph), {}, "sphere drain h=1");
  EXPECT_EQ(p.stats.nodes_applied, f.graph->n_nodes() - 2u);
  EXPECT_LT(p.stats.initial_max_distance, 0.05);
}

TEST(Parametrization, ExponentialMapAndUniformAnglesAreBijectiveToo) {
  const test::MtFixture& f = test::sphere_mt();
  (void)check_param(f, drain_front(*f.graph), {.h = 0.0}, "sphere drain h=0");
  // The paper's a = 6/n ignores the real angles: measured, it folds a few triangles where the
  // geometric angles fold none.
  BijectivityReport geometric, uniform;
  (void)check_param(f, drain_front(*f.graph), {}, "sphere drain geometric", true, 0.0, &geometric);
  (void)check_param(f, drain_front(*f.graph), {.angles = StarAngles::uniform}, "sphere drain uniform angles", false,
                    0.01, &uniform);
  EXPECT_LE(geometric.folded, uniform.folded);
  // Without the local fix the closest-point start still gives a bijective map on the sphere.
  (void)check_param(f, drain_front(*f.graph), {.untangle_passes = 0}, "sphere drain no untangling");
}

TEST(Parametrization, TorusAtATriangleBudget) {
  const test::MtFixture& f = test::torus_mt();
  const UniformFront u = uniform_front_for_budget(*f.graph, 300);
  const Extraction e = extract_static(*f.graph, {.uniform_radius = u.radius});
  const Parametrization p = check_param(f, e.applied, {}, "torus budget 300");
  EXPECT_EQ(p.base.mesh.triangles.size(), e.triangles.size());
  (void)check_param(f, drain_front(*f.graph), {}, "torus drain");
}

TEST(Parametrization, TheCheckCatchesScrambledMaps) {
  const test::MtFixture& f = test::sphere_mt();
  const Parametrization good = parametrize(*f.graph, f.mesh, drain_front(*f.graph));
  ASSERT_TRUE(check_bijectivity(good, f.mesh).bijective());
  // Mirror every location inside its base face: every image is reflected.
  Parametrization mirrored = good;
  for (BaseLocation& l : mirrored.vertex_location) std::swap(l.u, l.v);
  const BijectivityReport m = check_bijectivity(mirrored, f.mesh);
  EXPECT_FALSE(m.bijective());
  EXPECT_GT(m.folded, f.mesh.n_faces() / 2);
  // Swap the locations of two far-apart vertices: only their triangles break.
  Parametrization swapped = good;
  std::uint32_t far = 0;
  for (Vertex v : f.mesh.vertices()) {
    if (distance(f.mesh.position(v), f.mesh.position(Vertex(0))) >
        distance(f.mesh.position(Vertex(far)), f.mesh.position(Vertex(0))))
      far = v.idx;
  }
  std::swap(swapped.vertex_location[0], swapped.vertex_location[far]);
  const BijectivityReport s = check_bijectivity(swapped, f.mesh);
  EXPECT_FALSE(s.bijective());
  EXPECT_GT(s.folded + s.no_common_vertex, 0u);
  EXPECT_LE(s.folded + s.no_common_vertex, 2u * 8u);  // the two vertices' triangles only
  // Collapse one vertex's triangles onto a neighbour's location: degenerate images.
  Parametrization collapsed = good;
  const Halfedge h = f.mesh.halfedge(Vertex(0));
  collapsed.vertex_location[0] = collapsed.vertex_location[f.mesh.to_vertex(h).idx];
  EXPECT_FALSE(check_bijectivity(collapsed, f.mesh).bijective());
  // An unmapped vertex.
  Parametrization missing = good;
  missing.vertex_location[3] = BaseLocation{};
  EXPECT_EQ(check_bijectivity(missing, f.mesh).unmapped, f.mesh.valence(Vertex(3)));
}

// Input triangles across small base faces: the radial map of an icosphere (slightly rotated)
// onto the same icosphere with its faces above z = 0.5 split 1-to-3 is a bijection, and many
// of its triangles over the split faces span base faces that share no vertex. The check draws
// those in a chart of a vertex of theirs with faces unfolded up to two out of its star
// (param_internal.h, image_chart): 3 of the 320 triangles are left without a chart, against 63
// with one face out only (measured by setting BaseCharts::unfold_depth to 1), and none of the
// charted ones folds. Mirrored, the same map folds.
TEST(Parametrization, TheCheckDrawsTrianglesAcrossSmallBaseFaces) {
  // The base: icosphere(2) with its faces whose centroid is above z = 0.5 split 1-to-3 (sqrt3).
  TriangleMesh refined = TriangleMesh::from_soup(icosphere(2));
  std::vector<Face> top;
  for (Face f : refined.faces()) {
    const auto [a, b, c] = refined.vertices(f);
    if (refined.position(a).z + refined.position(b).z + refined.position(c).z > 1.5) top.push_back(f);
  }
  (void)sqrt3_refine(refined, top);
  const TriangleSoup base = refined.to_soup();
  TriangleSoup coarse = icosphere(2);
  const double angle = 0.3;
  const Vec3 k = normalized(Vec3{1.0, 2.0, 3.0});
  for (Vec3& p : coarse.points) {  // about the axis k, by Rodrigues' formula
    p = p * std::cos(angle) + cross(k, p) * std::sin(angle) + k * (dot(k, p) * (1.0 - std::cos(angle)));
  }
  const TriangleMesh input = TriangleMesh::from_soup(coarse);
  Parametrization radial;
  radial.base.mesh = base;
  for (Vertex v : input.vertices()) {
    const Vec3 x = input.position(v);
    BaseLocation found;
    for (std::uint32_t f = 0; f < base.triangles.size() && !found.valid(); ++f) {
      // x = s (a + u (b - a) + v (c - a)), s > 0: Cramer's rule on the columns (b - a, c - a, -x).
      const Vec3 a = base.points[base.triangles[f][0]];
      const Vec3 e1 = base.points[base.triangles[f][1]] - a;
      const Vec3 e2 = base.points[base.triangles[f][2]] - a;
      const double det = dot(e1, cross(e2, -x));
      if (std::abs(det) < 1e-15) continue;
      const double u = dot(-a, cross(e2, -x)) / det;
      const double w = dot(e1, cross(-a, -x)) / det;
      const double scale = dot(e1, cross(e2, -a)) / det;  // s
      if (scale > 0.0 && u >= 0.0 && w >= 0.0 && u + w <= 1.0) found = {f, u, w};
    }
    ASSERT_TRUE(found.valid()) << "vertex " << v.idx;
    radial.vertex_location.push_back(found);
  }
  const BijectivityReport r = check_bijectivity(radial, input);
  std::printf("[param] radial icosphere(2) -> icosphere(2) split above z = 0.5: %zu triangles, %zu in one "
              "face, %zu straddling, %zu folded, %zu without a chart, coverage %.4f\n",
              r.triangles, r.inside_one_face, r.straddling, r.folded, r.no_common_vertex, r.coverage);
  EXPECT_EQ(r.folded, 0u);
  EXPECT_EQ(r.degenerate, 0u);
  EXPECT_LE(r.no_common_vertex, 5u) << "of " << r.triangles;
  EXPECT_GT(r.coverage, 0.9);
  EXPECT_LT(r.coverage, 1.1);
  Parametrization mirrored = radial;
  for (BaseLocation& l : mirrored.vertex_location) std::swap(l.u, l.v);
  EXPECT_FALSE(check_bijectivity(mirrored, input).bijective());
}

TEST(Parametrization, RefusesAnInvalidFront) {
  const test::MtFixture& f = test::sphere_mt();
  std::vector<std::uint8_t> applied(f.graph->n_nodes(), 1);  // the drain applied
  EXPECT_THROW((void)parametrize(*f.graph, f.mesh, applied), InvalidArgument);
  applied.assign(f.graph->n_nodes(), 0);  // not even the root
  EXPECT_THROW((void)parametrize(*f.graph, f.mesh, applied), InvalidArgument);
  EXPECT_THROW((void)parametrize(*f.graph, f.mesh, drain_front(*f.graph), {.h = 2.0}), InvalidArgument);
}

TEST(Parametrization, SphereRemeshLiesOnTheSphere) {
  const test::MtFixture& f = test::sphere_mt();
  // A base of about 100 triangles (the drain is a tetrahedron, too coarse for a fair remesh).
  const UniformFront u = uniform_front_for_budget(*f.graph, 100);
  const Parametrization p = parametrize(*f.graph, f.mesh, extract_static(*f.graph, {.uniform_radius = u.radius}).applied);
  ASSERT_TRUE(check_bijectivity(p, f.mesh).bijective());
  ASSERT_GT(p.base.mesh.triangles.size(), 40u);
  const std::size_t faces = p.base.mesh.triangles.size();
  for (int k : {1, 4, 8}) {
    const Remesh r = semi_regular_remesh(p, f.mesh, k);
    EXPECT_EQ(r.mesh.triangles.size(), faces * k * k);
    // Closed: V - E + F = 2 with E = 3F/2; shared edge points make V = base V + E_b (k-1) + F_b (k-1)(k-2)/2.
    const std::size_t base_v = p.base.mesh.points.size(), base_e = faces * 3 / 2;
    EXPECT_EQ(r.mesh.points.size(), base_v + base_e * (k - 1) + faces * (k - 1) * (k - 2) / 2) << k;
    const TopologyReport t = analyze_topology(r.mesh);
    EXPECT_TRUE(t.is_closed_connected_oriented_manifold()) << k;
    EXPECT_EQ(t.genus, 0);
    // Measured: a few parameter points fall in the small gaps between images taken in
    // different charts (4 of 3,300 at k = 8); they are lifted through the nearest image.
    std::printf("[param] sphere remesh k=%d: %zu unlocated points (worst coordinate %.2e)\n", k, r.unlocated,
                r.worst_outside);
    EXPECT_LE(r.unlocated * 200, r.mesh.points.size()) << k;
    EXPECT_GT(r.worst_outside, -0.05) << k;
    double worst = 0.0;
    for (const Vec3& x : r.mesh.points) worst = std::max(worst, std::abs(norm(x) - 1.0));
    std::printf("[param] sphere remesh k=%d: %zu triangles, max | |x| - 1 | = %.3e\n", k, r.mesh.triangles.size(),
                worst);
    // icosphere(4) lies within 1 - cos(edge/2) ~ 1e-3 of the unit sphere.
    EXPECT_LT(worst, 2e-3) << k;
    // Every remesh triangle keeps the outward orientation of the sphere.
    std::size_t inward = 0;
    for (const Triangle& tri : r.mesh.triangles) {
      const Vec3 n = cross(r.mesh.points[tri[1]] - r.mesh.points[tri[0]], r.mesh.points[tri[2]] - r.mesh.points[tri[0]]);
      inward += dot(n, r.mesh.points[tri[0]]) <= 0.0 ? 1 : 0;
    }
    // Measured: a few small remesh triangles near chart seams come out inverted (4 of 1664 at
    // k = 4); bounded here, open in docs/parametrization.md.
    std::printf("[param] sphere remesh k=%d: %zu inverted triangles\n", k, inward);
    EXPECT_LE(inward * 200, r.mesh.triangles.size()) << k;
  }
  EXPECT_THROW((void)semi_regular_remesh(p, f.mesh, 0), InvalidArgument);
}

TEST(Parametrization, BaseEdgesAreTracedAndChartsCoverEveryFace) {
  const test::MtFixture& f = test::sphere_mt();
  const Parametrization p = parametrize(*f.graph, f.mesh, drain_front(*f.graph));
  const TracedEdges e = trace_base_edges(p, f.mesh);
  std::printf("[param] sphere traced edges: %zu of %zu complete, %zu polylines\n", e.complete, e.base_edges,
              e.polylines.size());
  EXPECT_EQ(e.base_edges, p.base.mesh.triangles.size() * 3 / 2);
  EXPECT_EQ(e.complete, e.base_edges);
  EXPECT_EQ(e.polylines.size(), e.base_edges);
  // Every traced point lies on the input surface (here: near the unit sphere).
  for (const Vec3& x : e.points) EXPECT_LT(std::abs(norm(x) - 1.0), 2e-3);
  const std::vector<std::uint32_t> charts = face_charts(p, f.mesh);
  ASSERT_EQ(charts.size(), f.mesh.n_faces());
  std::vector<std::size_t> per_face(p.base.mesh.triangles.size(), 0);
  for (std::uint32_t c : charts) {
    ASSERT_LT(c, per_face.size());
    ++per_face[c];
  }
  for (std::size_t c : per_face) EXPECT_GT(c, 0u);
}

// The front a parametrization reached: valid, the requested one minus kept nodes (each kept
// removal puts back its n floor triangles for its n - 2 new ones), within the MT's shape bounds.
void expect_reached_front(const test::MtFixture& f, std::span<const std::uint8_t> requested, const Parametrization& p,
                          double ratio, const std::string& what) {
  ASSERT_EQ(p.applied.size(), requested.size());
  EXPECT_EQ(check_front(*f.graph, p.applied), "") << what;
  std::size_t left_out = 0;
  for (std::size_t j = 0; j < requested.size(); ++j) {
    EXPECT_LE(p.applied[j], requested[j]) << what << " node " << j;
    left_out += requested[j] != 0 && p.applied[j] == 0 ? 1 : 0;
  }
  EXPECT_EQ(left_out, p.stats.kept_vertices + p.stats.kept_above) << what;
  EXPECT_EQ(p.stats.folding_removals, p.stats.local_fixes + p.stats.reflattenings + p.stats.kept_vertices) << what;
  EXPECT_EQ(p.base.mesh.triangles.size(), front_triangles(*f.graph, requested).size() + 2 * left_out) << what;
  EXPECT_EQ(count_bound_violations(p.base.mesh, ratio).violating_triangles, 0u) << what;
}

// On the heap: the graph points into the fixture's MT.
std::unique_ptr<test::MtFixture> data_mt(const char* file, const std::string& path, std::optional<double> radius,
                                         long long genus, std::uint64_t seed = 1) {
  auto f = std::make_unique<test::MtFixture>();
  f->name = file;
  f->mesh = load_closed_surface(path).mesh;
  SamplingOptions opt;
  opt.seed = seed;
  if (radius) opt.finest_radius = *radius;
  f->sampling = sample_hierarchy(f->mesh, opt);
  f->mt = build_mt(f->mesh, f->sampling).mt;
  f->genus = genus;
  f->graph = std::make_unique<MtGraph>(f->mt);
  return f;
}

// Real meshes at coarse radii (fast; topology recovery is needed at these radii).
class ParamData : public ::testing::TestWithParam<std::tuple<const char*, double, long long>> {};

TEST_P(ParamData, DrainMapIsBijective) {
  const auto& [file, radius, genus] = GetParam();
  HPDSMT_REQUIRE_DATA(path, file);
  const auto fixture = data_mt(file, path, radius, genus);
  const test::MtFixture& f = *fixture;
  // T_0 is finer than the input: a few input triangles straddle T_0 triangles with no
  // common vertex (measured: kitten 4, fertility 98 of 9,000), none folds.
  std::vector<std::uint8_t> root_only(f.graph->n_nodes(), 0);
  root_only[0] = 1;
  (void)check_param(f, root_only, {}, std::string(file) + " root", false, 0.02);
  const std::vector<std::uint8_t> drain = drain_front(*f.graph);
  const Parametrization p = check_param(f, drain, {}, std::string(file) + " drain");
  expect_reached_front(f, drain, p, f.sampling.ratio, std::string(file) + " drain");
  EXPECT_EQ(analyze_topology(p.base.mesh).genus, genus);
  const TracedEdges e = trace_base_edges(p, f.mesh);
  std::printf("[param] %s traced edges: %zu of %zu complete\n", file, e.complete, e.base_edges);
  EXPECT_GE(e.complete * 10, e.base_edges * 8);  // measured: kitten 77/84, fertility 381/411
}

INSTANTIATE_TEST_SUITE_P(Meshes, ParamData,
                         ::testing::Values(std::tuple{"kitten.off", 6.0, 1LL}, std::tuple{"fertility.off", 8.0, 4LL}),
                         [](const auto& param_info) {
                           std::string n = std::get<0>(param_info.param);
                           return n.substr(0, n.find('.'));
                         });

// The meshes at the default radius (the MTs `hpdsmt build` writes): the drain map,
// with the vertices kept where a removal folds, is bijective: no input triangle folds or
// collapses in the base domain, every one has a chart, every input vertex is mapped, and the
// distortion is measured.
class ParamDrainData : public ::testing::TestWithParam<std::tuple<const char*, long long>> {};

TEST_P(ParamDrainData, DefaultRadiusDrainMapIsBijective) {
  const auto& [file, genus] = GetParam();
  HPDSMT_REQUIRE_DATA(path, file);
  const auto fixture = data_mt(file, path, std::nullopt, genus);
  const test::MtFixture& f = *fixture;
  const std::vector<std::uint8_t> drain = drain_front(*f.graph);
  BijectivityReport b;
  const Parametrization p = check_param(f, drain, {}, std::string(file) + " default drain", true, 0.0, &b);
  EXPECT_EQ(b.folded, 0u);
  EXPECT_EQ(b.degenerate, 0u);
  EXPECT_EQ(b.no_common_vertex, 0u);
  EXPECT_EQ(b.unmapped, 0u);
  expect_reached_front(f, drain, p, f.sampling.ratio, std::string(file) + " default drain");
  EXPECT_EQ(analyze_topology(p.base.mesh).genus, genus);
  std::printf("[param] %s default drain: %zu base faces (drain %zu); folding removals %zu: local fix %zu, "
              "re-flattened %zu, kept %zu (+%zu above)\n",
              file, p.base.mesh.triangles.size(), front_triangles(*f.graph, drain).size(), p.stats.folding_removals,
              p.stats.local_fixes, p.stats.reflattenings, p.stats.kept_vertices, p.stats.kept_above);
  // The remedy is what makes it bijective where a vertex was kept: replaying every removal
  // folds input triangles (measured: kitten 12, elephant 1).
  if (p.stats.kept_vertices > 0) {
    const BijectivityReport all = check_bijectivity(
        parametrize(*f.graph, f.mesh, drain, {.keep_folding_vertices = false}), f.mesh);
    std::printf("[param] %s default drain, every removal replayed: %zu folded\n", file, all.folded);
  }
}

INSTANTIATE_TEST_SUITE_P(Meshes, ParamDrainData,
                         ::testing::Values(std::tuple{"kitten.off", 1LL}, std::tuple{"bunny00.off", 0LL},
                                           std::tuple{"fertility.off", 4LL}, std::tuple{"elephant.off", 3LL}),
                         [](const auto& param_info) {
                           std::string n = std::get<0>(param_info.param);
                           return n.substr(0, n.find('.'));
                         });

// Kitten's MT with seed 4: after the replay and the MAPS fix, one input vertex's ring lies in
// front faces that share no vertex (no chart holds it), so the fix could not move it and one
// input triangle had no chart. The last fix now also tries such a vertex next to each
// neighbour's image, and the drain map is bijective (it was not before that move).
TEST(ParamDrainSeed, KittenWithSeed4IsBijectiveAfterTheLastFix) {
  HPDSMT_REQUIRE_DATA(path, "kitten.off");
  const auto fixture = data_mt("kitten.off", path, std::nullopt, 1, 4);
  const test::MtFixture& f = *fixture;
  const std::vector<std::uint8_t> drain = drain_front(*f.graph);
  BijectivityReport b;
  (void)check_param(f, drain, {}, "kitten.off seed 4 drain", true, 0.0, &b);
  EXPECT_EQ(b.no_common_vertex, 0u);
  EXPECT_EQ(b.folded, 0u);
}
