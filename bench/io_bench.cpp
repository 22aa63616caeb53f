// SPDX-License-Identifier: GPL-3.0-or-later
// Mesh reading and writing speed on the shared meshes (data folder: HPDSMT_DATA_DIR).
#include <benchmark/benchmark.h>

#include <filesystem>
#include <string>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/IO/polygon_soup_io.h>

#include <array>
#include <vector>

#include "hpdsmt/io/mesh_io.h"

namespace {

namespace fs = std::filesystem;

fs::path data_file(const char* name) {
  return fs::path(HPDSMT_DATA_DIR) / name;
}

void read_bench(benchmark::State& state, const char* name) {
  const fs::path file = data_file(name);
  if (!fs::exists(file)) {
    state.SkipWithError((std::string("test data missing: ") + file.string()).c_str());
    return;
  }
  std::size_t triangles = 0;
  for (auto _ : state) {
    hpdsmt::TriangleSoup mesh = hpdsmt::read_mesh(file);
    triangles = mesh.triangles.size();
    benchmark::DoNotOptimize(mesh.triangles.data());
  }
  state.counters["triangles"] = static_cast<double>(triangles);
  state.counters["triangles/s"] = benchmark::Counter(
      static_cast<double>(triangles) * static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
  state.SetBytesProcessed(static_cast<std::int64_t>(fs::file_size(file)) * state.iterations());
}

// The peer: CGAL 5.5's polygon soup reader on the same file, in the same run.
void cgal_read_bench(benchmark::State& state, const char* name) {
  const fs::path file = data_file(name);
  if (!fs::exists(file)) {
    state.SkipWithError((std::string("test data missing: ") + file.string()).c_str());
    return;
  }
  using Point = CGAL::Exact_predicates_inexact_constructions_kernel::Point_3;
  std::size_t polygons = 0;
  for (auto _ : state) {
    std::vector<Point> points;
    std::vector<std::vector<std::size_t>> faces;
    if (!CGAL::IO::read_polygon_soup(file.string(), points, faces)) {
      state.SkipWithError("CGAL could not read the file");
      return;
    }
    polygons = faces.size();
    benchmark::DoNotOptimize(faces.data());
  }
  state.counters["polygons"] = static_cast<double>(polygons);
  state.SetBytesProcessed(static_cast<std::int64_t>(fs::file_size(file)) * state.iterations());
}

void write_bench(benchmark::State& state, const char* extension) {
  const fs::path file = data_file("bunny00.off");
  if (!fs::exists(file)) {
    state.SkipWithError((std::string("test data missing: ") + file.string()).c_str());
    return;
  }
  const hpdsmt::TriangleSoup mesh = hpdsmt::read_mesh(file);
  const fs::path out = fs::temp_directory_path() / (std::string("hpdsmt_io_bench.") + extension);
  for (auto _ : state) hpdsmt::write_mesh(mesh, out);
  state.counters["triangles/s"] =
      benchmark::Counter(static_cast<double>(mesh.triangles.size()) * static_cast<double>(state.iterations()),
                         benchmark::Counter::kIsRate);
  std::error_code ec;
  fs::remove(out, ec);
}

BENCHMARK_CAPTURE(read_bench, igea_ply, "igea.ply")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(read_bench, bunny00_off, "bunny00.off")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(read_bench, fertility_dual_polygons_off, "fertility-dual-polygons.off")
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(read_bench, spot_obj, "spot.obj")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(cgal_read_bench, bunny00_off, "bunny00.off")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(cgal_read_bench, spot_obj, "spot.obj")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(cgal_read_bench, igea_ply, "igea.ply")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(write_bench, bunny00_ply, "ply")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(write_bench, bunny00_off, "off")->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
