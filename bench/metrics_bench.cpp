// SPDX-License-Identifier: GPL-3.0-or-later
// Metrics and geometry-query benchmarks: Hausdorff distance of a 75k-triangle mesh against
// a 1k-triangle one, AABB tree construction, and closest-point queries per second.
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Surface_mesh.h>
#include <benchmark/benchmark.h>

#include <algorithm>
#include <filesystem>
#include <random>
#include <vector>

#include "../tests/geometry/procedural_shapes.h"
#include "hpdsmt/geometry/aabb_tree.h"
#include "hpdsmt/metrics/hausdorff.h"
#include "hpdsmt/metrics/triangle_quality.h"

namespace {

using namespace hpdsmt;

// 250 x 150 x 2 = 75,000 triangles, with a ripple so it is not a surface of revolution.
const TriangleSoup& fine_mesh() {
  static const TriangleSoup s = test::torus(250, 150, 1.0, 0.35, 0.2);
  return s;
}
// 25 x 20 x 2 = 1,000 triangles, no ripple.
const TriangleSoup& coarse_mesh() {
  static const TriangleSoup s = test::torus(25, 20, 1.0, 0.35, 0.0);
  return s;
}

// Area samples of `s` moved by up to +-noise along each axis, generated triangle by
// triangle (the access pattern of the Hausdorff sampler), optionally shuffled. For the
// torus, noise 0.02 is about one edge length of the 75k mesh.
std::vector<Vec3> near_surface_queries(const TriangleSoup& s, std::size_t n, bool shuffled,
                                       double noise_amplitude) {
  std::mt19937_64 rng(1);
  std::uniform_real_distribution<double> unit(0.0, 1.0), noise(-noise_amplitude, noise_amplitude);
  std::vector<Vec3> q;
  q.reserve(n);
  for (std::size_t k = 0; k < n; ++k) {
    const Triangle& t = s.triangles[(k * s.triangles.size()) / n];
    const double r1 = std::sqrt(unit(rng)), r2 = unit(rng);
    q.push_back(s.points[t[0]] * (1 - r1) + s.points[t[1]] * (r1 * (1 - r2)) + s.points[t[2]] * (r1 * r2) +
                Vec3{noise(rng), noise(rng), noise(rng)});
  }
  if (shuffled) std::shuffle(q.begin(), q.end(), rng);
  return q;
}

// Uniform in the bounding box: many queries far from the surface (the hard case).
std::vector<Vec3> box_queries(const Aabb& box, std::size_t n) {
  std::mt19937_64 rng(2);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::vector<Vec3> q(n);
  for (Vec3& p : q) {
    const Vec3 e = box.extent();
    p = box.min + Vec3{e.x * unit(rng), e.y * unit(rng), e.z * unit(rng)};
  }
  return q;
}

void run_queries(benchmark::State& state, const TriangleAabbTree& tree, const std::vector<Vec3>& queries) {
  for (auto _ : state) {
    double sum = 0.0;
    for (const Vec3& q : queries) sum += tree.closest_point(q).squared_distance;
    benchmark::DoNotOptimize(sum);
  }
  state.counters["queries/s"] = benchmark::Counter(static_cast<double>(queries.size() * state.iterations()),
                                                   benchmark::Counter::kIsRate);
  state.counters["triangles"] = static_cast<double>(tree.size());
}

void BM_HausdorffFine75kVsCoarse1k(benchmark::State& state) {
  const TriangleSoup& a = fine_mesh();
  const TriangleSoup& b = coarse_mesh();
  HausdorffResult r;
  for (auto _ : state) {
    r = hausdorff_distance(a, b);
    benchmark::DoNotOptimize(r);
  }
  state.counters["max_percent"] = 100.0 * r.max / r.reference_diagonal;
  state.counters["mean_percent"] = 100.0 * r.mean / r.reference_diagonal;
  state.counters["samples"] =
      static_cast<double>(r.a_to_b.samples + r.a_to_b.vertex_samples + r.a_to_b.edge_samples +
                          r.b_to_a.samples + r.b_to_a.vertex_samples + r.b_to_a.edge_samples);
}
BENCHMARK(BM_HausdorffFine75kVsCoarse1k)->Unit(benchmark::kMillisecond);

void BM_TreeBuild75k(benchmark::State& state) {
  const AabbSplit split = state.range(0) == 0 ? AabbSplit::sah : AabbSplit::median;
  for (auto _ : state) {
    const TriangleAabbTree tree(fine_mesh(), {.split = split});
    benchmark::DoNotOptimize(tree.node_count());
  }
}
BENCHMARK(BM_TreeBuild75k)->Arg(0)->Arg(1)->ArgName("median")->Unit(benchmark::kMillisecond);

void BM_ClosestPointNearSurfaceCoherent(benchmark::State& state) {
  const TriangleAabbTree tree(fine_mesh());
  run_queries(state, tree, near_surface_queries(fine_mesh(), 1000000, false, 0.02));
}
BENCHMARK(BM_ClosestPointNearSurfaceCoherent)->Unit(benchmark::kMillisecond);

void BM_ClosestPointNearSurfaceShuffled(benchmark::State& state) {
  const TriangleAabbTree tree(fine_mesh());
  run_queries(state, tree, near_surface_queries(fine_mesh(), 1000000, true, 0.02));
}
BENCHMARK(BM_ClosestPointNearSurfaceShuffled)->Unit(benchmark::kMillisecond);

void BM_ClosestPointInBoundingBox(benchmark::State& state) {
  const TriangleAabbTree tree(fine_mesh());
  run_queries(state, tree, box_queries(tree.bounds(), 200000));
}
BENCHMARK(BM_ClosestPointInBoundingBox)->Unit(benchmark::kMillisecond);

void BM_BallQueryNearSurface(benchmark::State& state) {
  const TriangleAabbTree tree(fine_mesh());
  const std::vector<Vec3> queries = near_surface_queries(fine_mesh(), 200000, false, 0.02);
  std::size_t found = 0;
  for (auto _ : state) {
    for (const Vec3& q : queries) tree.for_each_triangle_in_ball(q, 0.03, [&](std::uint32_t) { ++found; });
  }
  benchmark::DoNotOptimize(found);
  state.counters["queries/s"] = benchmark::Counter(static_cast<double>(queries.size() * state.iterations()),
                                                   benchmark::Counter::kIsRate);
  state.counters["hits/query"] =
      static_cast<double>(found) / static_cast<double>(queries.size() * state.iterations());
}
BENCHMARK(BM_BallQueryNearSurface)->Unit(benchmark::kMillisecond);

void BM_TriangleQuality75k(benchmark::State& state) {
  for (auto _ : state) {
    const QualityStats q = triangle_quality(fine_mesh(), {.histograms = true});
    benchmark::DoNotOptimize(q.aspect_ratio.mean);
  }
}
BENCHMARK(BM_TriangleQuality75k)->Unit(benchmark::kMillisecond);

// The Stanford bunny (75,408 triangles) from the shared data, read with CGAL's reader.
void BM_ClosestPointBunny(benchmark::State& state) {
  const std::filesystem::path path = std::filesystem::path(HPDSMT_DATA_DIR) / "bunny00.off";
  CGAL::Surface_mesh<CGAL::Exact_predicates_inexact_constructions_kernel::Point_3> mesh;
  if (!std::filesystem::exists(path) || !CGAL::IO::read_polygon_mesh(path.string(), mesh)) {
    state.SkipWithError("bunny00.off not found in HPDSMT_DATA_DIR");
    return;
  }
  TriangleSoup s;
  for (const auto v : mesh.vertices()) {
    const auto& p = mesh.point(v);
    s.points.push_back({p.x(), p.y(), p.z()});
  }
  for (const auto f : mesh.faces()) {
    Triangle t{};
    unsigned i = 0;
    for (const auto v : CGAL::vertices_around_face(mesh.halfedge(f), mesh))
      t[i++] = static_cast<std::uint32_t>(v.idx());
    s.triangles.push_back(t);
  }
  const TriangleAabbTree tree(s);
  // Noise of about one edge length, as for the torus: diagonal / 3.4 * 0.02 scales the torus's.
  const std::vector<Vec3> queries =
      near_surface_queries(s, 1000000, false, 0.02 * bounding_box_diagonal(s) / 3.4);
  run_queries(state, tree, queries);
}
BENCHMARK(BM_ClosestPointBunny)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
