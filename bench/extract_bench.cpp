// SPDX-License-Identifier: GPL-3.0-or-later
// Extraction speed (issue 5): static extraction of the full-resolution front and of a lens
// front, against dynamic updates for a lens moving in small steps. The MT is read from
// $HPDSMT_BENCH_HMT when set (e.g. one written by `hpdsmt build`), else built from kitten.off
// of the data folder at the default radius (a few seconds, not timed).
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>

#include "hpdsmt/extract/extractor.h"
#include "hpdsmt/extract/distance_search.h"
#include "hpdsmt/extract/shape_search.h"
#include "hpdsmt/io/load_surface.h"
#include "hpdsmt/metrics/hausdorff.h"
#include "hpdsmt/mt/build_mt.h"
#include "hpdsmt/mt/hmt_file.h"

namespace {

namespace fs = std::filesystem;

struct Model {
  hpdsmt::MultiTriangulation mt;
  std::unique_ptr<hpdsmt::MtGraph> graph;
  hpdsmt::Vec3 lo, hi;
  std::string error;
};

const Model& model() {
  static const std::unique_ptr<Model> m = [] {
    auto out = std::make_unique<Model>();
    if (const char* env = std::getenv("HPDSMT_BENCH_HMT"); env != nullptr && *env != '\0') {
      out->mt = hpdsmt::read_hmt(env);
    } else {
      const fs::path file = fs::path(HPDSMT_DATA_DIR) / "kitten.off";
      if (!fs::exists(file)) {
        out->error = "test data missing: " + file.string();
        return out;
      }
      const hpdsmt::LoadedSurface s = hpdsmt::load_closed_surface(file);
      out->mt = hpdsmt::build_mt(s.mesh, hpdsmt::sample_hierarchy(s.mesh, {})).mt;
    }
    out->graph = std::make_unique<hpdsmt::MtGraph>(out->mt);
    out->lo = out->hi = out->mt.samples.front().position;
    for (const hpdsmt::MtSample& p : out->mt.samples) {
      out->lo = hpdsmt::component_min(out->lo, p.position);
      out->hi = hpdsmt::component_max(out->hi, p.position);
    }
    return out;
  }();
  return *m;
}

// The model, or nullptr with the benchmark skipped (and why) when it could not be loaded.
const Model* loaded_model(benchmark::State& state) {
  const Model& m = model();
  if (m.error.empty()) return &m;
  state.SkipWithError(m.error.c_str());
  return nullptr;
}

// A box lens of a tenth of the diagonal at the finest resolution, centred at parameter s in
// [0, 1] along the bounding box diagonal; the rest at the drain's resolution.
hpdsmt::ExtractionFilter lens_filter(const Model& m, double s) {
  const hpdsmt::Vec3 c = m.lo + (m.hi - m.lo) * (0.2 + 0.6 * s);
  const double half = 0.05 * hpdsmt::distance(m.lo, m.hi);
  hpdsmt::ExtractionFilter f;
  f.lens = hpdsmt::Lens{.shape = hpdsmt::Lens::Shape::box,
                        .box_min = c - hpdsmt::Vec3{half, half, half},
                        .box_max = c + hpdsmt::Vec3{half, half, half},
                        .radius = 1e-12};
  return f;
}

void static_full_resolution(benchmark::State& state) {
  const Model* loaded = loaded_model(state);
  if (loaded == nullptr) return;
  const Model& m = *loaded;
  std::size_t triangles = 0;
  for (auto _ : state) {
    const hpdsmt::Extraction e = hpdsmt::extract_static(*m.graph, {.uniform_radius = 1e-12});
    triangles = e.triangles.size();
    benchmark::DoNotOptimize(e.triangles.data());
  }
  state.counters["triangles"] = static_cast<double>(triangles);
  state.counters["triangles/s"] = benchmark::Counter(
      static_cast<double>(triangles) * static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}

void static_lens(benchmark::State& state) {
  const Model* loaded = loaded_model(state);
  if (loaded == nullptr) return;
  const Model& m = *loaded;
  std::size_t triangles = 0;
  int step = 0;
  for (auto _ : state) {
    const hpdsmt::Extraction e = hpdsmt::extract_static(*m.graph, lens_filter(m, (step++ % 200) / 200.0));
    triangles = e.triangles.size();
    benchmark::DoNotOptimize(e.triangles.data());
  }
  state.counters["triangles"] = static_cast<double>(triangles);
}

// One update per iteration: the lens moves by 1/steps of its path (steps = the argument; 200
// is a fraction of the lens size, 5 jumps by more than its size).
void dynamic_lens_step(benchmark::State& state) {
  const Model* loaded = loaded_model(state);
  if (loaded == nullptr) return;
  const Model& m = *loaded;
  hpdsmt::DynamicExtractor dyn(*m.graph, lens_filter(m, 0.0));
  std::size_t changed = 0, tested = 0, flipped = 0;
  int step = 0;
  for (auto _ : state) {
    ++step;
    const int steps = static_cast<int>(state.range(0));
    const double s =
        (step % (2 * steps) < steps ? step % steps : steps - step % steps) / double(steps);  // back and forth
    const auto& u = dyn.update(lens_filter(m, s));
    changed += u.added.size() + u.removed.size();
    tested += u.nodes_tested;
    flipped += u.nodes_applied + u.nodes_unapplied;
  }
  const auto n = static_cast<double>(state.iterations());
  state.counters["front_triangles"] = static_cast<double>(dyn.triangles().size());
  state.counters["changed_triangles/step"] = static_cast<double>(changed) / n;
  state.counters["nodes_tested/step"] = static_cast<double>(tested) / n;
  state.counters["nodes_flipped/step"] = static_cast<double>(flipped) / n;
  // CPU time per changed triangle (the rate of changed triangles, inverted).
  state.counters["cpu_per_changed_triangle"] = benchmark::Counter(
      static_cast<double>(changed), benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
  state.counters["nodes"] = static_cast<double>(m.graph->n_nodes());
}

// The uniform front closest to a budget (what `hpdsmt extract --triangles N` extracts), beside
// the shape search from it (`--shape-search`, distance to the root front): the cost of the
// search against the plain extraction, and what it finds.
void static_budget(benchmark::State& state) {
  const Model* loaded = loaded_model(state);
  if (loaded == nullptr) return;
  const Model& m = *loaded;
  const auto n = static_cast<std::size_t>(state.range(0));
  std::size_t triangles = 0;
  for (auto _ : state) {
    const hpdsmt::UniformFront u = hpdsmt::uniform_front_for_budget(*m.graph, n);
    const hpdsmt::Extraction e = hpdsmt::extract_static(*m.graph, {.uniform_radius = u.radius});
    triangles = e.triangles.size();
    benchmark::DoNotOptimize(e.triangles.data());
  }
  state.counters["triangles"] = static_cast<double>(triangles);
}

void shape_search(benchmark::State& state) {
  const Model* loaded = loaded_model(state);
  if (loaded == nullptr) return;
  const Model& m = *loaded;
  const auto n = static_cast<std::size_t>(state.range(0));
  const hpdsmt::TriangleSoup root = hpdsmt::front_mesh(m.mt, m.graph->created(m.mt.root())).mesh;
  const hpdsmt::UniformFront u = hpdsmt::uniform_front_for_budget(*m.graph, n);
  const std::vector<std::uint8_t> start = hpdsmt::extract_static(*m.graph, {.uniform_radius = u.radius}).applied;
  hpdsmt::ShapeSearchResult r;
  for (auto _ : state) {
    r = hpdsmt::search_front_shape(*m.graph, start, root, {.triangles = n});
    benchmark::DoNotOptimize(r.applied.data());
  }
  const double diagonal = hpdsmt::bounding_box_diagonal(root);
  state.counters["start_triangles"] = static_cast<double>(r.start.triangles);
  state.counters["end_triangles"] = static_cast<double>(r.end.triangles);
  state.counters["start_min_angle"] = r.start.min_angle_deg;
  state.counters["end_min_angle"] = r.end.min_angle_deg;
  state.counters["start_hausdorff_pct"] = 100.0 * r.start.hausdorff / diagonal;
  state.counters["end_hausdorff_pct"] = 100.0 * r.end.hausdorff / diagonal;
  state.counters["rounds"] = r.rounds;
  state.counters["chains"] = static_cast<double>(r.chains_evaluated);
  state.counters["distances"] = static_cast<double>(r.distances_measured);
}

// The distance search for a budget (docs/extraction.md, "Distance search"): its time against
// the shape search's and the plain extraction's above, and what it finds.
void distance_search(benchmark::State& state) {
  const Model* loaded = loaded_model(state);
  if (loaded == nullptr) return;
  const Model& m = *loaded;
  const auto n = static_cast<std::size_t>(state.range(0));
  const hpdsmt::TriangleSoup root = hpdsmt::front_mesh(m.mt, m.graph->created(m.mt.root())).mesh;
  hpdsmt::DistanceSearchResult r;
  for (auto _ : state) {
    r = hpdsmt::search_front_distance(*m.graph, root, {.triangles = n});
    benchmark::DoNotOptimize(r.applied.data());
  }
  const double diagonal = hpdsmt::bounding_box_diagonal(root);
  state.counters["uniform_triangles"] = static_cast<double>(r.uniform.triangles);
  state.counters["end_triangles"] = static_cast<double>(r.end.triangles);
  state.counters["uniform_hausdorff_pct"] = 100.0 * r.uniform.hausdorff / diagonal;
  state.counters["end_hausdorff_pct"] = 100.0 * r.end.hausdorff / diagonal;
  state.counters["end_min_angle"] = r.end.min_angle_deg;
  state.counters["steps"] = static_cast<double>(r.steps);
  state.counters["moves"] = static_cast<double>(r.moves_evaluated);
}

}  // namespace

BENCHMARK(static_budget)->Arg(148)->Arg(388)->Arg(736)->Unit(benchmark::kMillisecond);
BENCHMARK(shape_search)->Arg(148)->Arg(388)->Arg(736)->Unit(benchmark::kMillisecond)->Iterations(3);
BENCHMARK(distance_search)->Arg(148)->Arg(388)->Arg(736)->Unit(benchmark::kMillisecond)->Iterations(1);
BENCHMARK(static_full_resolution)->Unit(benchmark::kMillisecond);
BENCHMARK(static_lens)->Unit(benchmark::kMillisecond);
BENCHMARK(dynamic_lens_step)->Arg(200)->Arg(20)->Arg(5)->Unit(benchmark::kMicrosecond);
BENCHMARK_MAIN();
