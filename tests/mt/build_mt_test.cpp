// SPDX-License-Identifier: GPL-3.0-or-later
// Algorithm 1 end to end on procedural shapes and the real meshes of the data folder: DAG
// invariants, the root, the drain and fronts in between are closed manifolds of the input's
// genus, every MT triangle within the shape bounds of the ratio (Proposition 4), the
// Hausdorff bound of Proposition 6 on those fronts, a small drain, determinism, and the
// .hmt file round trip.
#include "hpdsmt/mt/build_mt.h"

#include <gtest/gtest.h>
#include <tbb/task_arena.h>

#include <cmath>
#include <limits>

#include "hpdsmt/io/load_surface.h"
#include "hpdsmt/mesh/procedural.h"
#include "hpdsmt/mesh/validation.h"
#include "hpdsmt/metrics/hausdorff.h"
#include "hpdsmt/metrics/quality_bounds.h"
#include "hpdsmt/metrics/triangle_quality.h"
#include "hpdsmt/mesh/exceptions.h"
#include "hpdsmt/mt/hmt_file.h"
#include "hpdsmt/mt/restricted_delaunay.h"
#include "test_paths.h"

using namespace hpdsmt;

namespace {

struct Expect {
  long long genus = 0;
  std::size_t max_drain = 0;  ///< the drain must have at most this many triangles
  /// Root (T_0) triangles allowed outside the shape bounds: 0 except for a documented gap
  /// (docs/build-mt.md, "Where the root breaks the bounds"). Triangles made by Algorithm 1
  /// are always checked against zero.
  std::size_t root_violations_allowed = 0;
};

// The Hausdorff bound of the prefix front after applying nodes [0, k): Proposition 6 with z
// the largest complete graded prefix, recorded per node (see multi_triangulation.h).
double front_bound(const MultiTriangulation& mt, std::uint32_t applied) {
  double bound = 0.0;
  for (std::uint32_t j = 0; j < applied; ++j) bound = std::max(bound, mt.nodes[j].hausdorff_bound);
  return bound;
}

// The same MT: the same triangles (vertices, creator, destroyer) and nodes, in the same order.
::testing::AssertionResult same_mt(const MultiTriangulation& a, const MultiTriangulation& b) {
  if (a.triangles.size() != b.triangles.size()) {
    return ::testing::AssertionFailure() << a.triangles.size() << " vs " << b.triangles.size() << " triangles";
  }
  for (std::size_t i = 0; i < a.triangles.size(); ++i) {
    const MtTriangle& x = a.triangles[i];
    const MtTriangle& y = b.triangles[i];
    if (x.vertices != y.vertices || x.creator != y.creator || x.destroyer != y.destroyer) {
      return ::testing::AssertionFailure() << "triangle " << i << " differs";
    }
  }
  if (a.nodes.size() != b.nodes.size()) {
    return ::testing::AssertionFailure() << a.nodes.size() << " vs " << b.nodes.size() << " nodes";
  }
  for (std::size_t j = 0; j < a.nodes.size(); ++j) {
    if (a.nodes[j].sample != b.nodes[j].sample) return ::testing::AssertionFailure() << "node " << j << " differs";
  }
  return ::testing::AssertionSuccess();
}

BuildResult check_build(const TriangleMesh& mesh, const SamplingResult& sampling, const Expect& expect,
                        const char* name) {
  BuildResult b = build_mt(mesh, sampling);
  const MultiTriangulation& mt = b.mt;
  EXPECT_EQ(check_mt(mt), "") << name;
  EXPECT_GT(b.stats.removed, 0u) << name;
  const auto n_nodes = static_cast<std::uint32_t>(mt.nodes.size());
  const TriangleSoup input = mesh.to_soup();
  HausdorffOptions hopt;
  hopt.min_samples = 20000;
  // The root mesh, the drain mesh and fronts in between: closed manifolds of the genus,
  // within the Hausdorff bound of Proposition 6 where it is finite (it is +inf while only
  // level-1 samples are complete: level 1 has no covering radius of a coarser level).
  for (const std::uint32_t applied : {1U, n_nodes / 4, n_nodes / 2, 3 * n_nodes / 4, n_nodes - 1}) {
    TriangleSoup front = mt_front_mesh(mt, applied);
    remove_isolated_vertices(front);
    const TopologyReport t = analyze_topology(front);
    EXPECT_TRUE(t.is_closed_connected_oriented_manifold()) << name << " after " << applied << " nodes";
    EXPECT_EQ(t.genus, expect.genus) << name << " after " << applied << " nodes";
    const double bound = front_bound(mt, applied);
    if (std::isfinite(bound)) {
      const OneSidedDistance d = one_sided_hausdorff_distance(input, front, hopt);
      EXPECT_LE(d.max, bound) << name << " after " << applied << " nodes: H(S, front) above beta_z";
      std::printf("%s after %u nodes: %zu triangles, H(S, front) = %.4g <= beta_z = %.4g\n", name, applied,
                  front.triangles.size(), d.max, bound);
    }
  }
  // Every triangle of the MT keeps the shape bounds of the ratio (Proposition 4): those of
  // the root, and those Algorithm 1 creates.
  TriangleSoup all;
  TriangleSoup root;
  TriangleSoup created;
  for (const MtSample& s : mt.samples) all.points.push_back(s.position);
  root.points = created.points = all.points;
  for (const MtTriangle& t : mt.triangles) {
    all.triangles.push_back(t.vertices);
    (t.creator == 0 ? root : created).triangles.push_back(t.vertices);
  }
  const BoundViolations v = count_bound_violations(created, sampling.ratio);
  EXPECT_EQ(v.above_aspect_ratio_bound, 0u) << name;
  EXPECT_EQ(v.below_min_angle_bound, 0u) << name;
  EXPECT_EQ(v.above_max_angle_bound, 0u) << name;
  const BoundViolations vr = count_bound_violations(root, sampling.ratio);
  EXPECT_LE(vr.violating_triangles, expect.root_violations_allowed) << name << ": root triangles outside the bounds";
  if (vr.violating_triangles > 0) {
    std::printf("%s: %zu of %zu root triangles outside the bounds (allowed here: %zu)\n", name,
                vr.violating_triangles, root.triangles.size(), expect.root_violations_allowed);
  }
  const QualityStats quality = triangle_quality(all);
  const TriangleSoup drain = mt_front_mesh(mt, n_nodes - 1);
  EXPECT_EQ(drain.triangles.size(), b.stats.drain_triangles) << name;
  EXPECT_LE(drain.triangles.size(), expect.max_drain) << name << ": the drain is not small";
  std::printf("%s: %zu samples, %zu removed, kept %zu mismatch / %zu not disk / %zu topology / %zu shape, "
              "%zu refinement steps (%zu removals rescued), %zu MT triangles (%.2f%% with min angle < 30 deg), "
              "root %zu, drain %zu, min angle over the MT %.2f deg\n",
              name, b.stats.samples, b.stats.removed, b.stats.kept_mismatch, b.stats.kept_not_disk,
              b.stats.kept_topology, b.stats.kept_shape, b.stats.refinements, b.stats.rescued_by_refinement,
              mt.triangles.size(), 100.0 * quality.share_min_angle_below_30, b.stats.root_triangles,
              drain.triangles.size(), quality.min_angle.min);
  // Round trip through the file format.
  const auto file = hpdsmt::test::scratch_dir(std::string("mt_") + name) / "model.hmt";
  write_hmt(mt, file);
  const MultiTriangulation back = read_hmt(file);
  EXPECT_EQ(back.triangles.size(), mt.triangles.size());
  EXPECT_EQ(back.nodes.size(), mt.nodes.size());
  EXPECT_EQ(check_mt(back), "");
  return b;
}

}  // namespace

TEST(BuildMt, Sphere) {
  const TriangleMesh mesh = TriangleMesh::from_soup(icosphere(4));
  SamplingOptions opt;
  opt.finest_radius = 0.12;
  (void)check_build(mesh, sample_hierarchy(mesh, opt), {0, 60}, "sphere");
}

TEST(BuildMt, Torus) {
  const TriangleMesh mesh = TriangleMesh::from_soup(torus(2.0, 0.7, 64, 32));
  SamplingOptions opt;
  opt.finest_radius = 0.15;
  (void)check_build(mesh, sample_hierarchy(mesh, opt), {1, 200}, "torus");
}

TEST(BuildMt, GenusTwo) {
  const TriangleMesh mesh = TriangleMesh::from_soup(double_torus(4, 30));
  SamplingOptions opt;
  (void)check_build(mesh, sample_hierarchy(mesh, opt), {2, 400}, "double torus");
}

TEST(BuildMt, Deterministic) {
  const TriangleMesh mesh = TriangleMesh::from_soup(torus(2.0, 0.7, 48, 24));
  SamplingOptions opt;
  opt.finest_radius = 0.2;
  opt.seed = 7;
  const BuildResult a = build_mt(mesh, sample_hierarchy(mesh, opt));
  const BuildResult b = build_mt(mesh, sample_hierarchy(mesh, opt));
  ASSERT_TRUE(same_mt(a.mt, b.mt));
  // Another seed gives another MT (the seed reaches every random step).
  opt.seed = 8;
  const BuildResult c = build_mt(mesh, sample_hierarchy(mesh, opt));
  EXPECT_FALSE(c.mt.samples.size() == a.mt.samples.size() &&
               c.mt.samples.front().position == a.mt.samples.front().position);
}

// The decimation runs the steps of a window side by side where their touch sets are disjoint
// and defers the others (docs/build-mt.md, "Side-by-side removals"): the MT must be the one
// of the steps taken one by one, whatever the number of threads.
TEST(BuildMt, ParallelTriesGiveTheSequentialMt) {
  // Some 5,000 samples: windows of up to 19 steps, cluster refinements and deferred steps.
  const TriangleMesh mesh = TriangleMesh::from_soup(double_torus());
  SamplingOptions opt;
  opt.finest_radius = 0.08;
  const SamplingResult sampling = sample_hierarchy(mesh, opt);
  ASSERT_GT(sampling.samples.size(), 2000u);
  const auto build_in = [&](int threads) {
    tbb::task_arena arena(threads);
    return arena.execute([&] { return build_mt(mesh, sampling); });
  };
  const BuildResult one = build_in(1);
  EXPECT_EQ(one.stats.steps_side_by_side, 0u);
  for (const int threads : {2, 4}) {
    const BuildResult many = build_in(threads);
    EXPECT_GT(many.stats.steps_side_by_side, sampling.samples.size() / 2) << threads << " threads";
    EXPECT_GT(many.stats.steps_deferred, 0u) << threads << " threads";
    EXPECT_GT(many.stats.refinements, 0u);
    EXPECT_EQ(many.stats.removed, one.stats.removed);
    EXPECT_EQ(many.stats.refinements, one.stats.refinements);
    EXPECT_EQ(many.stats.dense_vertices_final, one.stats.dense_vertices_final);
    ASSERT_TRUE(same_mt(many.mt, one.mt)) << threads << " threads";
    EXPECT_EQ(check_mt(many.mt), "");
  }
}

// check_mt finds each kind of broken MT (the CLI runs it on every build before writing).
TEST(BuildMt, CheckFindsBrokenMts) {
  const TriangleMesh mesh = TriangleMesh::from_soup(icosphere(3));
  SamplingOptions opt;
  opt.finest_radius = 0.2;
  const BuildResult built = build_mt(mesh, sample_hierarchy(mesh, opt));
  ASSERT_EQ(check_mt(built.mt), "");
  const MultiTriangulation& good = built.mt;
  // A node created after the root, with some triangles in its floor and its modification.
  const std::uint32_t j = 1;
  std::uint32_t made_by_j = MultiTriangulation::invalid;
  for (std::uint32_t i = 0; i < good.triangles.size(); ++i) {
    if (good.triangles[i].creator == j && made_by_j == MultiTriangulation::invalid) made_by_j = i;
  }
  ASSERT_NE(made_by_j, MultiTriangulation::invalid);
  const auto expect_problem = [&](MultiTriangulation mt, const char* what, const std::string& needle) {
    const std::string problem = check_mt(mt);
    EXPECT_NE(problem.find(needle), std::string::npos) << what << ": got \"" << problem << "\"";
  };
  {
    MultiTriangulation mt = good;  // a triangle destroyed before it is created
    std::swap(mt.triangles[made_by_j].creator, mt.triangles[made_by_j].destroyer);
    expect_problem(mt, "reversed triangle", "triangle " + std::to_string(made_by_j) + " has creator");
  }
  {
    MultiTriangulation mt = good;  // the same triangle twice (rotated), as if created again later
    MtTriangle copy = mt.triangles[made_by_j];
    copy.vertices = {copy.vertices[1], copy.vertices[2], copy.vertices[0]};
    mt.triangles.push_back(copy);
    expect_problem(mt, "duplicate", "triangle " + std::to_string(mt.triangles.size() - 1) + " duplicates triangle " +
                                        std::to_string(made_by_j));
  }
  {
    MultiTriangulation mt = good;  // an arc against the node order
    std::swap(mt.arcs[0].from, mt.arcs[0].to);
    expect_problem(mt, "arc order", "arc 0 goes from node");
  }
  {
    MultiTriangulation mt = good;  // an arc labelled by a triangle of another arc
    ASSERT_GT(mt.arcs.size(), 1u);
    std::swap(mt.arc_triangles[mt.arcs[0].first_triangle], mt.arc_triangles[mt.arcs[1].first_triangle]);
    expect_problem(mt, "arc label", "is labelled by a triangle it does not carry");
  }
  {
    MultiTriangulation mt = good;  // a triangle on no arc
    mt.arcs.back().triangle_count -= 1;
    expect_problem(mt, "unlabelled", "some triangles label no arc");
  }
  {
    MultiTriangulation mt = good;  // node j's modification no longer fits its floor
    auto& t = mt.triangles[made_by_j].vertices;
    std::swap(t[1], t[2]);
    expect_problem(mt, "LM1", "node " + std::to_string(j) + ": the floor and the modification have different "
                                                             "boundaries (LM1)");
  }
}

// Cluster refinement (§6.4.1) is what turns the shape failures of the dense mesh's coarse
// Voronoi cells into removals: without it far more vertices stay.
TEST(BuildMt, ClusterRefinementRescuesRemovals) {
  const TriangleMesh mesh = TriangleMesh::from_soup(torus(2.0, 0.7, 64, 32));
  SamplingOptions opt;
  opt.finest_radius = 0.15;
  const SamplingResult sampling = sample_hierarchy(mesh, opt);
  BuildOptions none;
  none.refinement_levels = 0;
  const BuildResult plain = build_mt(mesh, sampling, none);
  const BuildResult refined = build_mt(mesh, sampling);
  EXPECT_EQ(plain.stats.refinements, 0u);
  EXPECT_GT(refined.stats.rescued_by_refinement, 0u);
  EXPECT_GT(refined.stats.removed, plain.stats.removed);
  EXPECT_LT(refined.stats.drain_triangles, plain.stats.drain_triangles);
  EXPECT_EQ(check_mt(plain.mt), "");
  EXPECT_EQ(check_mt(refined.mt), "");
}

// The paper's literal reading (conflicts leave the clustering) also keeps every guarantee.
TEST(BuildMt, ConflictsLeaveClustering) {
  const TriangleMesh mesh = TriangleMesh::from_soup(double_torus(4, 30));
  const SamplingResult sampling = sample_hierarchy(mesh, {});
  BuildOptions literal;
  literal.conflicts_stay_in_clustering = false;
  const BuildResult b = build_mt(mesh, sampling, literal);
  EXPECT_EQ(check_mt(b.mt), "");
  const TriangleSoup drain = mt_front_mesh(b.mt, static_cast<std::uint32_t>(b.mt.nodes.size() - 1));
  EXPECT_EQ(analyze_topology(drain).genus, 2);
  TriangleSoup all;
  for (const MtSample& s : b.mt.samples) all.points.push_back(s.position);
  for (const MtTriangle& t : b.mt.triangles) all.triangles.push_back(t.vertices);
  EXPECT_EQ(count_bound_violations(all, sampling.ratio).violating_triangles, 0u);
}

// Every closed mesh of the data folder (the list), at the default radius.
class BuildMtData : public ::testing::TestWithParam<std::pair<const char*, Expect>> {};

TEST_P(BuildMtData, DefaultRadius) {
  const auto& [file, expect] = GetParam();
  HPDSMT_REQUIRE_DATA(path, file);
  const LoadedSurface s = load_closed_surface(path);
  (void)check_build(s.mesh, sample_hierarchy(s.mesh, {}), expect, file);
}

INSTANTIATE_TEST_SUITE_P(Meshes, BuildMtData,
                         ::testing::Values(std::pair{"kitten.off", Expect{1, 400}},
                                           std::pair{"fertility.off", Expect{4, 600}},
                                           std::pair{"elephant.off", Expect{3, 600}},
                                           std::pair{"spot.obj", Expect{0, 400}},
                                           std::pair{"bunny00.off", Expect{0, 400}},
                                           std::pair{"armadillo.off", Expect{0, 1000}},
                                           std::pair{"igea.ply", Expect{0, 1000}}),
                         [](const auto& param_info) {
                           std::string n = param_info.param.first;
                           for (char& ch : n) {
                             if (!std::isalnum(static_cast<unsigned char>(ch))) ch = '_';
                           }
                           return n;
                         });

// The open ChineseDragon (two holes of 3 edges) with its holes filled (--fill-holes): the same
// checks as the closed meshes, on the closed genus-0 surface. The restricted Delaunay
// triangulation of its finest level has 3 triangles below the angle bound at one sample on a
// sharp crease (docs/build-mt.md, "Where the root breaks the bounds"); root repair drops that
// sample, and then no triangle of the MT, root included, is outside the bounds.
TEST(BuildMtDataFilled, ChineseDragonWithItsHolesFilled) {
  HPDSMT_REQUIRE_DATA(path, "ChineseDragon-10kv.off");
  const LoadedSurface s = load_closed_surface(path, /*fill_holes=*/true);
  ASSERT_EQ(s.holes.holes.size(), 2u);
  // The fragments' samples: at seed 1 the exact voids' finest level is not a surface there (the
  // creases are outside the method's assumptions, and which samplings give a surface is luck;
  // docs/sampling.md), and this test is about the repair.
  SamplingOptions fragments;
  fragments.void_filling = VoidFilling::fragments;
  const SamplingResult sampling = sample_hierarchy(s.mesh, fragments);
  // Without the repair the finest level's RDT has triangles outside the bounds ...
  std::vector<Vec3> points;
  for (const Sample& x : sampling.samples) points.push_back(x.position);
  const RestrictedDelaunayResult plain = restricted_delaunay(s.mesh, points);
  ASSERT_TRUE(plain.homeomorphic_candidate);
  const std::size_t plain_bad = count_bound_violations(plain.triangulation, sampling.ratio).violating_triangles;
  EXPECT_GT(plain_bad, 0u);
  // ... and with it (the default) the whole MT is inside them.
  const BuildResult b = check_build(s.mesh, sampling, Expect{0, 400, 0}, "ChineseDragon-10kv.off");
  EXPECT_EQ(b.stats.root_outside_bounds_before, plain_bad);
  EXPECT_EQ(b.stats.root_outside_bounds_after, 0u);
  EXPECT_GT(b.stats.root_dropped_samples, 0u);
  // The MT's samples are the sampling's in graded order, less the dropped ones, which are all
  // finest-level samples.
  ASSERT_EQ(b.mt.samples.size() + b.stats.root_dropped_samples, sampling.samples.size());
  const std::uint32_t finest = sampling.levels.back().level;
  std::size_t k = 0;
  std::size_t dropped_finest = 0;
  for (const Sample& x : sampling.samples) {
    if (k < b.mt.samples.size() && b.mt.samples[k].position == x.position) {
      ++k;
    } else if (x.level == finest) {
      ++dropped_finest;
    }
  }
  EXPECT_EQ(k, b.mt.samples.size());
  EXPECT_EQ(dropped_finest, b.stats.root_dropped_samples);
}

// Topology recovery (§6.2): at a finest radius well above the local feature size the RDT of
// kitten (genus 1) and fertility (genus 4) has non-manifold edges; without recovery the build
// refuses, with it a few points in finer levels repair it and every guarantee holds.
class BuildMtRecovery : public ::testing::TestWithParam<std::tuple<const char*, double, long long>> {};

TEST_P(BuildMtRecovery, RepairsTheInitialTriangulation) {
  const auto& [file, radius, genus] = GetParam();
  HPDSMT_REQUIRE_DATA(path, file);
  const LoadedSurface s = load_closed_surface(path);
  SamplingOptions opt;
  opt.finest_radius = radius;
  const SamplingResult sampling = sample_hierarchy(s.mesh, opt);
  std::vector<Vec3> points;
  for (const Sample& x : sampling.samples) points.push_back(x.position);
  ASSERT_FALSE(restricted_delaunay(s.mesh, points).homeomorphic_candidate) << "the case no longer needs recovery";
  BuildOptions refuse;
  refuse.topology_recovery_rounds = 0;
  EXPECT_THROW((void)build_mt(s.mesh, sampling, refuse), TopologyError);

  const BuildResult b = check_build(s.mesh, sampling, {genus, 400}, file);
  EXPECT_GT(b.stats.recovery_rounds, 0u);
  EXPECT_GT(b.stats.recovery_inserted, 0u);
  EXPECT_EQ(b.mt.samples.size(), sampling.samples.size() + b.stats.recovery_inserted);
  // The inserted samples form finer levels, at least their radius from every other sample.
  for (std::size_t i = sampling.samples.size(); i < b.mt.samples.size(); ++i) {
    const MtSample& x = b.mt.samples[i];
    EXPECT_GT(x.level, sampling.samples.back().level);
    for (std::size_t j = 0; j < i; ++j) {
      EXPECT_GE(distance(x.position, b.mt.samples[j].position), x.radius * (1 - 1e-12)) << i << " " << j;
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Meshes, BuildMtRecovery,
                         ::testing::Values(std::tuple{"kitten.off", 6.0, 1LL}, std::tuple{"fertility.off", 8.0, 4LL}),
                         [](const auto& param_info) {
                           std::string n = std::get<0>(param_info.param);
                           return n.substr(0, n.find('.'));
                         });

// A refusal at a fine level, kept for good, makes its neighbours' new triangles meet a vertex
// finer than their level; many are refused in turn, and the drain grows. Trying the refused
// vertices again after each level (BuildOptions::retry_kept, the default) breaks that
// cascade: on spot the drain goes from 52 triangles to 4 (measured; asserted with margin),
// with every guarantee of the MT kept (checked for the default build by BuildMtData).
TEST(BuildMtRetry, RefusedVerticesTriedAgainAfterEachLevel) {
  HPDSMT_REQUIRE_DATA(path, "spot.obj");
  const LoadedSurface s = load_closed_surface(path);
  const SamplingResult sampling = sample_hierarchy(s.mesh, {});
  BuildOptions once;
  once.retry_kept = false;
  const BuildResult a = build_mt(s.mesh, sampling, once);
  const BuildResult b = build_mt(s.mesh, sampling);
  EXPECT_EQ(a.stats.removed_on_retry, 0u);
  EXPECT_GT(b.stats.removed_on_retry, 0u);
  // Every sample but the first is removed or kept, and the counts say which.
  EXPECT_EQ(a.stats.removed + a.stats.kept() + 1, a.stats.samples);
  EXPECT_EQ(b.stats.removed + b.stats.kept() + 1, b.stats.samples);
  EXPECT_LT(2 * b.stats.kept(), a.stats.kept());
  EXPECT_LT(4 * b.stats.drain_triangles, a.stats.drain_triangles);
  std::printf("spot: kept %zu -> %zu, drain %zu -> %zu triangles, %zu removed on a retry\n", a.stats.kept(),
              b.stats.kept(), a.stats.drain_triangles, b.stats.drain_triangles, b.stats.removed_on_retry);
  for (const BuildResult* r : {&a, &b}) {
    EXPECT_EQ(check_mt(r->mt), "");
    const TriangleSoup drain = mt_front_mesh(r->mt, static_cast<std::uint32_t>(r->mt.nodes.size() - 1));
    const TopologyReport t = analyze_topology(drain);
    EXPECT_TRUE(t.is_closed_connected_oriented_manifold());
    EXPECT_EQ(t.genus, 0);
  }
  // A node that removes a vertex refused before comes after the nodes that removed the finer
  // samples of its star: so some node removes a sample finer than an earlier node's.
  bool out_of_order = false;
  for (std::size_t j = 2; j + 1 < b.mt.nodes.size(); ++j) {
    out_of_order = out_of_order || b.mt.nodes[j].sample > b.mt.nodes[j - 1].sample;
  }
  EXPECT_TRUE(out_of_order);
  // The retries run between the windows of side-by-side steps: the MT is the one of the steps
  // taken one by one.
  tbb::task_arena one_thread(1);
  const BuildResult sequential = one_thread.execute([&] { return build_mt(s.mesh, sampling); });
  EXPECT_EQ(sequential.stats.steps_side_by_side, 0u);
  EXPECT_EQ(sequential.stats.removed_on_retry, b.stats.removed_on_retry);
  EXPECT_TRUE(same_mt(sequential.mt, b.mt));
}
