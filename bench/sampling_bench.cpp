// SPDX-License-Identifier: GPL-3.0-or-later
// HLR-PDS hierarchy speed (sample_hierarchy, default options) on the shared meshes, against a
// classical single-level Euclidean dart-throwing baseline (bench/euclidean_dart_throwing.h)
// at the hierarchy's finest radius. Data folder: HPDSMT_DATA_DIR. Run it through
// bench/run_sampling_bench.sh; results in bench/results/sampling.md.
//
// Peak memory: before each benchmark (after loading its mesh) the peak resident set size is
// reset (malloc_trim, then "5" into /proc/self/clear_refs); peak_rss_mb is VmHWM read after
// the timed runs, so it counts the loaded mesh plus the largest run. rss_start_mb is the
// resident size at the reset.
#include <benchmark/benchmark.h>

#if defined(__GLIBC__)
#include <malloc.h>
#endif

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "euclidean_dart_throwing.h"
#include "hpdsmt/util/memory.h"
#include "hpdsmt/io/load_surface.h"
#include "hpdsmt/sampling/local_feature_size.h"
#include "hpdsmt/sampling/poisson_disk.h"

namespace {

namespace fs = std::filesystem;
using namespace hpdsmt;

constexpr std::size_t kMaxConsecutiveFailures = 1000;
constexpr std::size_t kCoverageProbes = 100000;

struct MeshCase {
  const char* file;
  /// 0: the default finest radius (smallest lfs at the vertices, §6.2). Otherwise the finest
  /// radius is set to sqrt(0.74 A / target_samples), i.e. about that many finest samples.
  std::size_t target_samples;
};

// igea's default finest radius is within the sample budget, but gives about 620k samples
// and some 75 s per hierarchy on the 2-core benchmark machine: too slow for repeated runs,
// so it is benchmarked at an explicit radius for about 200k samples.
constexpr MeshCase kBunny{"bunny00.off", 0};
constexpr MeshCase kIgea{"igea.ply", 200000};

fs::path data_file(const char* name) {
  return fs::path(HPDSMT_DATA_DIR) / name;
}

// Resident sizes through the library's readings (util/memory.h), in MB.
double status_mb(const char* field) {
  const std::size_t bytes = std::string(field) == "VmHWM" ? hpdsmt::peak_rss_bytes() : hpdsmt::current_rss_bytes();
  return static_cast<double>(bytes) / (1024.0 * 1024.0);
}

// Returns the heap's free pages to the system first, so the peak starts from what is in use.
void reset_peak_rss() {
#if defined(__GLIBC__)
  malloc_trim(0);
#endif
  (void)hpdsmt::reset_peak_rss();
}

double surface_area(const TriangleMesh& mesh) {
  double a = 0.0;
  for (Face f : mesh.faces()) a += face_area(mesh, f);
  return a;
}

/// The finest radius the hierarchy uses for this case (and the baseline's radius).
double finest_radius_for(const TriangleMesh& mesh, const MeshCase& c) {
  if (c.target_samples == 0) return estimate_local_feature_size(mesh).min;
  return std::sqrt(0.74 * surface_area(mesh) / static_cast<double>(c.target_samples));
}

bool load(benchmark::State& state, const MeshCase& c, TriangleMesh& mesh) {
  const fs::path file = data_file(c.file);
  if (!fs::exists(file)) {
    state.SkipWithError((std::string("test data missing: ") + file.string()).c_str());
    return false;
  }
  try {
    mesh = load_closed_surface(file).mesh;
  } catch (const std::exception& e) {
    state.SkipWithError((std::string("cannot load ") + file.string() + ": " + e.what()).c_str());
    return false;
  }
  return true;
}

// No single-level HLR-PDS benchmark (coarsest radius = finest radius): sample_hierarchy
// grades level 1 with beta = +inf, i.e. over all pairs of its samples, which took 157 s and
// 1.1 GB for 7.8k samples on bunny00 (r = 4 r_h) and ran out of memory at 2 r_h. The finest
// level's own time (finest_level_s) is reported instead.
// `misplaced_pairs`: count them per level, a diagnostic of `hpdsmt sample` (on by default);
// `hpdsmt build` samples without it, the same samples.
void BM_Hierarchy(benchmark::State& state, MeshCase c, VoidFilling filling, bool misplaced_pairs) {
  TriangleMesh mesh;
  if (!load(state, c, mesh)) return;
  SamplingOptions options;  // ratio 0.95, seed 1, budget 20 x vertices
  options.void_filling = filling;
  options.count_misplaced_pairs = misplaced_pairs;
  if (c.target_samples != 0) options.finest_radius = finest_radius_for(mesh, c);
  reset_peak_rss();
  const double rss_start = status_mb("VmRSS");

  std::size_t samples = 0, levels = 0, finest_blocked = 0, unresolved = 0;
  std::size_t finest_added = 0;
  double finest = 0.0, finest_covering = 0.0, finest_level_s = 0.0, lfs_s = 0.0, sampling_s = 0.0, grading_s = 0.0;
  std::vector<Vec3> last_positions;
  benchmark::IterationCount iteration = 0;
  for (auto _ : state) {
    SamplingResult result;
    try {
      result = sample_hierarchy(mesh, options);
    } catch (const std::exception& e) {
      state.SkipWithError((std::string("sample_hierarchy: ") + e.what()).c_str());
      return;
    }
    samples = result.samples.size();
    levels = result.levels.size();
    finest = result.finest_radius;
    lfs_s += result.seconds_lfs;
    sampling_s += result.seconds_sampling;
    grading_s += result.seconds_grading;
    unresolved = 0;
    for (const SamplingLevel& l : result.levels) unresolved += l.unresolved_fragments;
    finest_blocked = result.levels.back().blocked_fragments;
    finest_covering = result.levels.back().covering_radius;
    finest_added = result.levels.back().added;
    finest_level_s += result.levels.back().seconds;
    if (++iteration == state.max_iterations) {
      state.PauseTiming();
      last_positions.reserve(samples);
      for (const Sample& s : result.samples) last_positions.push_back(s.position);
      state.ResumeTiming();
    }
    benchmark::DoNotOptimize(result.samples.data());
  }
  const double peak = status_mb("VmHWM");
  const auto n = static_cast<double>(state.iterations());

  // Off the clock: Euclidean coverage of the finest level, with the baseline's probe.
  const bench::SurfaceDartBoard board(mesh);
  const double gap = bench::euclidean_coverage_gap(board, last_positions, finest, kCoverageProbes);

  state.counters["samples"] = static_cast<double>(samples);
  state.counters["levels"] = static_cast<double>(levels);
  state.counters["samples_per_second"] =
      benchmark::Counter(static_cast<double>(samples) * n, benchmark::Counter::kIsRate);
  state.counters["finest_radius"] = finest;
  state.counters["lfs_s"] = lfs_s / n;
  state.counters["sampling_s"] = sampling_s / n;
  state.counters["grading_s"] = grading_s / n;
  state.counters["coverage_gap"] = gap;
  // Finest level: fragments no sample can take, and certified covering radius / r_h.
  state.counters["finest_level_added"] = static_cast<double>(finest_added);
  state.counters["finest_level_s"] = finest_level_s / n;
  state.counters["finest_blocked"] = static_cast<double>(finest_blocked);
  state.counters["finest_cover_ratio"] = finest > 0.0 ? finest_covering / finest : 0.0;
  state.counters["unresolved_fragments"] = static_cast<double>(unresolved);  // all levels
  state.counters["peak_rss_mb"] = peak;
  state.counters["rss_start_mb"] = rss_start;
}

void BM_EuclideanDartThrowing(benchmark::State& state, MeshCase c) {
  TriangleMesh mesh;
  if (!load(state, c, mesh)) return;
  const double r = finest_radius_for(mesh, c);  // untimed: the hierarchy's finest radius
  reset_peak_rss();
  const double rss_start = status_mb("VmRSS");

  std::size_t samples = 0, darts = 0;
  std::vector<Vec3> last_samples;
  benchmark::IterationCount iteration = 0;
  for (auto _ : state) {
    // Building the area CDF is part of the baseline's work, as the face geometry is part
    // of sample_hierarchy's.
    const bench::SurfaceDartBoard board(mesh);
    bench::EuclideanDartThrowingResult result = bench::euclidean_dart_throwing(board, r, kMaxConsecutiveFailures, 1);
    samples = result.samples.size();
    darts = result.darts;
    if (++iteration == state.max_iterations) last_samples = std::move(result.samples);
    benchmark::DoNotOptimize(last_samples.data());
  }
  const double peak = status_mb("VmHWM");
  const auto n = static_cast<double>(state.iterations());

  const bench::SurfaceDartBoard board(mesh);
  const double gap = bench::euclidean_coverage_gap(board, last_samples, r, kCoverageProbes);

  state.counters["samples"] = static_cast<double>(samples);
  state.counters["darts"] = static_cast<double>(darts);
  state.counters["samples_per_second"] =
      benchmark::Counter(static_cast<double>(samples) * n, benchmark::Counter::kIsRate);
  state.counters["finest_radius"] = r;
  state.counters["coverage_gap"] = gap;
  state.counters["peak_rss_mb"] = peak;
  state.counters["rss_start_mb"] = rss_start;
}

BENCHMARK_CAPTURE(BM_Hierarchy, bunny00, kBunny, VoidFilling::exact, true)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(3)
    ->UseRealTime();
BENCHMARK_CAPTURE(BM_Hierarchy, bunny00_as_built, kBunny, VoidFilling::exact, false)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(3)
    ->UseRealTime();
BENCHMARK_CAPTURE(BM_Hierarchy, bunny00_fragments, kBunny, VoidFilling::fragments, true)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(3)
    ->UseRealTime();
BENCHMARK_CAPTURE(BM_Hierarchy, igea, kIgea, VoidFilling::exact, true)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(2)
    ->UseRealTime();
BENCHMARK_CAPTURE(BM_Hierarchy, igea_fragments, kIgea, VoidFilling::fragments, true)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(2)
    ->UseRealTime();
BENCHMARK_CAPTURE(BM_EuclideanDartThrowing, bunny00, kBunny)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(5)
    ->UseRealTime();
BENCHMARK_CAPTURE(BM_EuclideanDartThrowing, igea, kIgea)->Unit(benchmark::kMillisecond)->Iterations(5)->UseRealTime();

}  // namespace

int main(int argc, char** argv) {
  hpdsmt::use_huge_pages(argv);  // as `hpdsmt` does
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  const char* tunables = std::getenv("GLIBC_TUNABLES");
  benchmark::AddCustomContext("glibc_tunables", tunables != nullptr ? tunables : "");
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
