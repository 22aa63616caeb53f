// SPDX-License-Identifier: GPL-3.0-or-later
// Algorithm 1 end to end on procedural shapes and a real mesh: DAG invariants, the root
// and drain are closed manifolds of the input's genus, every MT triangle within the shape
// bounds of the ratio, and the .hmt file round trip.
#include "hpdsmt/mt/build_mt.h"

#include <gtest/gtest.h>

#include "hpdsmt/io/load_surface.h"
#include "hpdsmt/mesh/procedural.h"
#include "hpdsmt/mesh/validation.h"
#include "hpdsmt/metrics/quality_bounds.h"
#include "hpdsmt/metrics/triangle_quality.h"
#include "hpdsmt/mt/hmt_file.h"
#include "test_paths.h"

using namespace hpdsmt;

namespace {

void check_build(const TriangleMesh& mesh, const SamplingResult& sampling, long long genus, const char* name) {
  const BuildResult b = build_mt(mesh, sampling);
  const MultiTriangulation& mt = b.mt;
  EXPECT_EQ(check_mt(mt), "") << name;
  EXPECT_GT(b.stats.removed, 0u) << name;
  const auto n_nodes = static_cast<std::uint32_t>(mt.nodes.size());
  // The root mesh, the drain mesh and the fronts in between are closed manifolds of the genus.
  for (const std::uint32_t applied : {1U, n_nodes / 4, n_nodes / 2, n_nodes - 1}) {
    TriangleSoup front = mt_front_mesh(mt, applied);
    remove_isolated_vertices(front);
    const TopologyReport t = analyze_topology(front);
    EXPECT_TRUE(t.is_closed_connected_oriented_manifold()) << name << " after " << applied << " nodes";
    EXPECT_EQ(t.genus, genus) << name << " after " << applied << " nodes";
  }
  // Every triangle of the MT keeps the shape bounds of the ratio (Proposition 4).
  TriangleSoup all;
  for (const MtSample& s : mt.samples) all.points.push_back(s.position);
  for (const MtTriangle& t : mt.triangles) all.triangles.push_back(t.vertices);
  const BoundViolations v = count_bound_violations(all, sampling.ratio);
  EXPECT_EQ(v.above_aspect_ratio_bound, 0u) << name;
  EXPECT_EQ(v.below_min_angle_bound, 0u) << name;
  EXPECT_EQ(v.above_max_angle_bound, 0u) << name;
  const TriangleSoup drain = mt_front_mesh(mt, n_nodes - 1);
  std::printf("%s: %zu samples, %zu removed, kept %zu mismatch / %zu not disk / %zu topology / %zu shape, "
              "%zu MT triangles, root %zu, drain %zu, min angle over the MT %.2f deg\n",
              name, b.stats.samples, b.stats.removed, b.stats.kept_mismatch, b.stats.kept_not_disk,
              b.stats.kept_topology, b.stats.kept_shape, mt.triangles.size(), b.stats.root_triangles,
              drain.triangles.size(), triangle_quality(all).min_angle.min);
  // Round trip through the file format.
  const auto file = hpdsmt::test::scratch_dir(std::string("mt_") + name) / "model.hmt";
  write_hmt(mt, file);
  const MultiTriangulation back = read_hmt(file);
  EXPECT_EQ(back.triangles.size(), mt.triangles.size());
  EXPECT_EQ(back.nodes.size(), mt.nodes.size());
  EXPECT_EQ(check_mt(back), "");
}

}  // namespace

TEST(BuildMt, Sphere) {
  const TriangleMesh mesh = TriangleMesh::from_soup(icosphere(4));
  SamplingOptions opt;
  opt.finest_radius = 0.12;
  check_build(mesh, sample_hierarchy(mesh, opt), 0, "sphere");
}

TEST(BuildMt, Torus) {
  const TriangleMesh mesh = TriangleMesh::from_soup(torus(2.0, 0.7, 64, 32));
  SamplingOptions opt;
  opt.finest_radius = 0.15;
  check_build(mesh, sample_hierarchy(mesh, opt), 1, "torus");
}

TEST(BuildMt, Kitten) {
  HPDSMT_REQUIRE_DATA(path, "kitten.off");
  const LoadedSurface s = load_closed_surface(path);
  check_build(s.mesh, sample_hierarchy(s.mesh, {}), 1, "kitten");
}
