// SPDX-License-Identifier: GPL-3.0-or-later
// MT construction speed (issue 4): the full hpdsmt pipeline (sample_hierarchy + build_mt,
// split by phase) against CGAL 5.5's edge-collapse simplification (Surface_mesh_simplification
// with Edge_length_cost + Midpoint_placement) of the same input down to the size of the MT's
// drain, measured in the same run. Meshes: bunny00, igea, and igea subdivided 1-to-4 at edge
// midpoints at benchmark time (1.07M triangles, same surface). Data folder: the environment
// variable HPDSMT_DATA_DIR, else the HPDSMT_DATA_DIR compile definition. Run it through
// bench/run_mt_bench.sh; results in bench/results/mt.md.
//
// Every case runs in its own forked child process (the parent never touches TBB, CGAL or a
// mesh), so each case starts from a fresh heap and one case cannot inflate the peak of the
// next. The child loads (and subdivides) the mesh, converts it for CGAL where needed, then
// resets its peak resident set size (malloc_trim, then "5" into /proc/self/clear_refs) and
// reads rss_start_mb = VmRSS; peak_rss_mb = VmHWM read right after the timed region, so it
// counts the input mesh plus the largest footprint of the run; peak_delta_mb = peak - start is
// what the algorithm itself added. The child reports through a pipe; a child that throws
// (e.g. TopologyError, the sample budget) is reported as "refused: <message>", a child killed
// by a signal (e.g. out of memory) as "crashed", one over --mt_timeout as "timed out".
//
// Two EMS cases per mesh: to_drain (the comparison) needs the drain size of the
// hpdsmt case of the same mesh, so it must run after it in the same process (registration
// order; do not filter out BM_Hpdsmt); to_400 goes down to 400 triangles, the size of the
// seed's coarsest meshes, and runs without it (no ratio then).
//
// Extra flags (anywhere on the command line; removed before Google Benchmark parses the rest):
//   --mt_max_finest_samples=N  cap on the finest level (default 200000, as bench/sampling_bench.cpp
//       uses for igea; 0: no cap). Where the default finest radius (smallest lfs at the
//       vertices, §6.2) would give more than about N finest samples (expected_sample_count),
//       the finest radius is set to give about N (counter capped = 1). The default-radius
//       check is untimed; a capped run then gets an explicit radius, so sample_hierarchy skips
//       its own lfs estimate (lfs_s = 0), exactly as `hpdsmt build --finest-radius R` would.
//   --mt_timeout=S  wall-clock limit per child in seconds (default 1800).
//   --mt_void_filling=fragments|exact  the sampler's void filling (SamplingOptions::void_filling,
//       default fragments).
#include <benchmark/benchmark.h>

#if defined(__GLIBC__)
#include <malloc.h>
#endif
#include <poll.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/Surface_mesh_simplification/Policies/Edge_collapse/Count_stop_predicate.h>
#include <CGAL/Surface_mesh_simplification/Policies/Edge_collapse/Edge_length_cost.h>
#include <CGAL/Surface_mesh_simplification/Policies/Edge_collapse/Midpoint_placement.h>
#include <CGAL/Surface_mesh_simplification/edge_collapse.h>

#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <sstream>
#include <string>
#include <unordered_map>
#include <vector>

#include "hpdsmt/util/memory.h"
#include "hpdsmt/io/load_surface.h"
#include "hpdsmt/metrics/triangle_quality.h"
#include "hpdsmt/mt/build_mt.h"
#include "hpdsmt/sampling/local_feature_size.h"
#include "hpdsmt/sampling/poisson_disk.h"

namespace {

namespace fs = std::filesystem;
using namespace hpdsmt;

// -- options ------------------------------------------------------------------------------

std::size_t g_max_finest_samples = 200000;
VoidFilling g_void_filling = VoidFilling::exact;
double g_timeout_s = 1800.0;

// -- cases --------------------------------------------------------------------------------

struct MeshCase {
  const char* name;
  const char* file;
  int midpoint_steps;  ///< 1-to-4 midpoint subdivisions applied after loading
};

constexpr MeshCase kBunny{"bunny00", "bunny00.off", 0};
constexpr MeshCase kIgea{"igea", "igea.ply", 0};
constexpr MeshCase kIgeaX4{"igea_x4", "igea.ply", 1};

fs::path data_dir() {
  if (const char* env = std::getenv("HPDSMT_DATA_DIR"); env != nullptr && *env != '\0') return env;
  return HPDSMT_DATA_DIR;
}

/// Drain sizes of the hpdsmt cases run so far in this process (the EMS target).
std::map<std::string, std::size_t>& drain_sizes() {
  static std::map<std::string, std::size_t> sizes;
  return sizes;
}
/// Mean hpdsmt pipeline time per mesh (for the ratio on the EMS line).
std::map<std::string, double>& hpdsmt_seconds() {
  static std::map<std::string, double> seconds;
  return seconds;
}

/// Child CPU time (user + system, all threads) of the last hpdsmt run per mesh.
std::map<std::string, double>& hpdsmt_cpu() {
  static std::map<std::string, double> seconds;
  return seconds;
}

// -- memory -------------------------------------------------------------------------------

// Resident sizes through the library's readings (util/memory.h), in MB.
double status_mb(const char* field) {
  const std::size_t bytes = std::string(field) == "VmHWM" ? hpdsmt::peak_rss_bytes() : hpdsmt::current_rss_bytes();
  return static_cast<double>(bytes) / (1024.0 * 1024.0);
}

// Returns the heap's free pages to the system first, so the peak starts from what is in use.
bool reset_peak_rss() {
#if defined(__GLIBC__)
  malloc_trim(0);
#endif
  return hpdsmt::reset_peak_rss();
}

double cpu_seconds() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return static_cast<double>(u.ru_utime.tv_sec + u.ru_stime.tv_sec) +
         1e-6 * static_cast<double>(u.ru_utime.tv_usec + u.ru_stime.tv_usec);
}

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

// -- input --------------------------------------------------------------------------------

/// One 1-to-4 split of every triangle at its edge midpoints: the surface is unchanged.
TriangleSoup midpoint_subdivide(const TriangleSoup& in) {
  TriangleSoup out;
  out.points = in.points;
  out.triangles.reserve(4 * in.triangles.size());
  std::unordered_map<std::uint64_t, std::uint32_t> midpoint;
  midpoint.reserve(2 * in.triangles.size());
  auto mid = [&](std::uint32_t a, std::uint32_t b) {
    const std::uint64_t key = (static_cast<std::uint64_t>(std::min(a, b)) << 32) | std::max(a, b);
    auto [it, inserted] = midpoint.try_emplace(key, static_cast<std::uint32_t>(out.points.size()));
    if (inserted) out.points.push_back(0.5 * (in.points[a] + in.points[b]));
    return it->second;
  };
  for (const Triangle& t : in.triangles) {
    const std::uint32_t ab = mid(t[0], t[1]), bc = mid(t[1], t[2]), ca = mid(t[2], t[0]);
    out.triangles.push_back({t[0], ab, ca});
    out.triangles.push_back({ab, t[1], bc});
    out.triangles.push_back({ca, bc, t[2]});
    out.triangles.push_back({ab, bc, ca});
  }
  return out;
}

/// Throws (IoError, TopologyError) like load_closed_surface.
TriangleMesh load_case(const MeshCase& c) {
  TriangleMesh mesh = load_closed_surface(data_dir() / c.file).mesh;
  for (int i = 0; i < c.midpoint_steps; ++i) {
    mesh = TriangleMesh::from_soup(midpoint_subdivide(mesh.to_soup()));
  }
  return mesh;
}

std::string fixed(double v, int digits = 2) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", digits, v);
  return buf;
}

double surface_area(const TriangleMesh& mesh) {
  double a = 0.0;
  for (Face f : mesh.faces()) a += face_area(mesh, f);
  return a;
}

// -- child processes ----------------------------------------------------------------------

/// What a child reports: numbers by name, and an error message when it failed.
struct ChildReport {
  std::map<std::string, double> values;
  std::string error;  ///< empty: success
};

class Reporter {
 public:
  explicit Reporter(int fd) : fd_(fd) {}
  void set(const std::string& key, double value) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.17g", value);
    text_ += key + "=" + buf + "\n";
  }
  void fail(const std::string& message) {
    std::string one_line = message;
    for (char& ch : one_line) {
      if (ch == '\n') ch = ' ';
    }
    text_ += "error=" + one_line + "\n";
  }
  void send() {
    const char* p = text_.data();
    std::size_t left = text_.size();
    while (left > 0) {
      const ssize_t n = ::write(fd_, p, left);
      if (n < 0 && errno == EINTR) continue;
      if (n <= 0) return;
      p += n;
      left -= static_cast<std::size_t>(n);
    }
  }

 private:
  int fd_;
  std::string text_;
};

/// Runs `body` in a forked child and collects its report. The parent waits at most
/// g_timeout_s seconds, then kills the child (by its pid).
ChildReport run_in_child(const std::function<void(Reporter&)>& body) {
  ChildReport report;
  int fds[2];
  if (::pipe(fds) != 0) {
    report.error = std::string("pipe: ") + std::strerror(errno);
    return report;
  }
  std::fflush(stdout);
  std::fflush(stderr);
  const pid_t pid = ::fork();
  if (pid < 0) {
    report.error = std::string("fork: ") + std::strerror(errno);
    ::close(fds[0]);
    ::close(fds[1]);
    return report;
  }
  if (pid == 0) {
    ::close(fds[0]);
    Reporter out(fds[1]);
    try {
      body(out);
    } catch (const std::exception& e) {
      out.fail(std::string("refused: ") + e.what());
    }
    out.send();
    ::close(fds[1]);
    std::fflush(stdout);
    ::_exit(0);
  }
  ::close(fds[1]);
  std::string text;
  const auto t0 = Clock::now();
  bool timed_out = false;
  char buf[4096];
  for (;;) {
    const double left = g_timeout_s - seconds_since(t0);
    if (left <= 0.0) {
      timed_out = true;
      break;
    }
    pollfd p{fds[0], POLLIN, 0};
    const int ready = ::poll(&p, 1, static_cast<int>(std::min(left, 60.0) * 1000.0) + 1);
    if (ready < 0 && errno == EINTR) continue;
    if (ready == 0) continue;
    const ssize_t n = ::read(fds[0], buf, sizeof buf);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) break;  // EOF: the child closed its end (done or died)
    text.append(buf, static_cast<std::size_t>(n));
  }
  ::close(fds[0]);
  if (timed_out) ::kill(pid, SIGKILL);
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  std::istringstream lines(text);
  std::string line;
  while (std::getline(lines, line)) {
    const auto eq = line.find('=');
    if (eq == std::string::npos) continue;
    const std::string key = line.substr(0, eq);
    if (key == "error") {
      report.error = line.substr(eq + 1);
    } else {
      report.values[key] = std::strtod(line.c_str() + eq + 1, nullptr);
    }
  }
  if (timed_out) {
    report.error = "timed out after " + std::to_string(static_cast<long>(g_timeout_s)) + " s (--mt_timeout)";
  } else if (WIFSIGNALED(status)) {
    report.error = std::string("crashed: signal ") + std::to_string(WTERMSIG(status)) + " (" +
                   strsignal(WTERMSIG(status)) + "; SIGKILL usually means out of memory)";
  } else if (report.error.empty() && report.values.empty()) {
    report.error = "the child reported nothing (exit status " + std::to_string(WEXITSTATUS(status)) + ")";
  }
  return report;
}

bool data_present(benchmark::State& state, const MeshCase& c) {
  const fs::path file = data_dir() / c.file;
  if (fs::exists(file)) return true;
  state.SkipWithError(("test data missing: " + file.string() + " (set HPDSMT_DATA_DIR)").c_str());
  return false;
}

void add_quality(Reporter& out, const std::string& prefix, const TriangleSoup& soup, double ratio) {
  const QualityStats q = triangle_quality(soup);
  const BoundViolations v = count_bound_violations(soup, ratio);
  out.set(prefix + "min_angle_deg", q.min_angle.min);
  out.set(prefix + "max_aspect", q.aspect_ratio.max);
  out.set(prefix + "share_below_30", q.share_min_angle_below_30);
  out.set(prefix + "bound_violations", static_cast<double>(v.violating_triangles));
}

// -- hpdsmt -------------------------------------------------------------------------------

void hpdsmt_child(const MeshCase& c, Reporter& out) {
  const TriangleMesh mesh = load_case(c);
  out.set("input_triangles", mesh.n_faces());
  SamplingOptions sampling_options;  // ratio 0.95, seed 1, budget 20 x vertices
  sampling_options.void_filling = g_void_filling;
  sampling_options.count_misplaced_pairs = false;  // as `hpdsmt build`: a diagnostic the MT does not read
  BuildOptions build_options;  // shape bound on, two sqrt3 steps
  if (g_max_finest_samples > 0) {
    // Untimed: would the default finest radius exceed the cap?
    const double lfs_min = estimate_local_feature_size(mesh).min;
    const double area = surface_area(mesh);
    const double expected = expected_sample_count(area, lfs_min);
    out.set("default_finest_radius", lfs_min);
    out.set("default_expected_finest_samples", expected);
    if (expected > static_cast<double>(g_max_finest_samples)) {
      // expected_sample_count is proportional to 1 / r^2.
      sampling_options.finest_radius =
          lfs_min * std::sqrt(expected / static_cast<double>(g_max_finest_samples));
      out.set("capped", 1.0);
    } else {
      out.set("capped", 0.0);
    }
  }
  const bool reset = reset_peak_rss();
  out.set("rss_start_mb", status_mb("VmRSS"));
  const double cpu0 = cpu_seconds();
  const auto t0 = Clock::now();
  SamplingResult sampling;
  try {
    sampling = sample_hierarchy(mesh, sampling_options);
  } catch (const std::exception& e) {
    throw std::runtime_error(std::string(e.what()) + " [sample_hierarchy, after " + fixed(seconds_since(t0)) +
                             " s, peak RSS " + fixed(status_mb("VmHWM")) + " MB]");
  }
  const double t_sampling = seconds_since(t0);
  const auto t1 = Clock::now();
  BuildResult built;
  try {
    built = build_mt(mesh, sampling, build_options);
  } catch (const std::exception& e) {
    // Say how far it got: the result line is all that is left of a refused case.
    throw std::runtime_error(std::string(e.what()) + " [build_mt, after sampling " + fixed(t_sampling) + " s (" +
                             std::to_string(sampling.samples.size()) + " samples, " +
                             std::to_string(sampling.levels.size()) + " levels, r_h " +
                             fixed(sampling.finest_radius, 6) + ") and " + fixed(seconds_since(t1)) +
                             " s in build_mt, peak RSS " + fixed(status_mb("VmHWM")) + " MB]");
  }
  const double t_build = seconds_since(t1);
  const double total = seconds_since(t0);
  const double cpu = cpu_seconds() - cpu0;
  const double peak = status_mb("VmHWM");

  const BuildStats& s = built.stats;
  out.set("peak_reset", reset ? 1.0 : 0.0);
  out.set("peak_rss_mb", peak);
  out.set("seconds", total);
  out.set("cpu_s", cpu);
  out.set("sampling_s", t_sampling);  // wall time of sample_hierarchy
  out.set("lfs_s", sampling.seconds_lfs);
  out.set("dart_s", sampling.seconds_sampling);
  out.set("grading_s", sampling.seconds_grading);
  out.set("build_s", t_build);  // wall time of build_mt
  out.set("initial_s", s.seconds_initial);
  out.set("dense_s", s.seconds_dense);
  out.set("decimation_s", s.seconds_decimation);
  out.set("finest_radius", sampling.finest_radius);
  out.set("levels", static_cast<double>(sampling.levels.size()));
  out.set("samples", static_cast<double>(s.samples));
  out.set("removed", static_cast<double>(s.removed));
  out.set("dense_triangles", static_cast<double>(s.dense_triangles));
  out.set("root_triangles", static_cast<double>(s.root_triangles));
  out.set("drain_triangles", static_cast<double>(s.drain_triangles));
  out.set("mt_nodes", static_cast<double>(built.mt.nodes.size()));
  out.set("mt_triangles", static_cast<double>(built.mt.triangles.size()));
  // Untimed: the shape of the drain mesh (all nodes but the drain applied).
  add_quality(out, "drain_", mt_front_mesh(built.mt, built.mt.drain()), sampling.ratio);
}

const char* const kHpdsmtCounters[] = {
    "input_triangles", "samples",     "levels",       "finest_radius", "capped",          "sampling_s",
    "lfs_s",           "dart_s",      "grading_s",    "build_s",       "initial_s",       "dense_s",
    "decimation_s",    "cpu_s",       "removed",      "dense_triangles", "root_triangles", "drain_triangles",
    "mt_nodes",        "mt_triangles", "peak_rss_mb", "rss_start_mb",  "peak_delta_mb",   "peak_reset",
    "drain_min_angle_deg", "drain_max_aspect", "drain_share_below_30", "drain_bound_violations",
    "default_expected_finest_samples"};

void BM_Hpdsmt(benchmark::State& state, MeshCase c) {
  if (!data_present(state, c)) return;
  ChildReport last;
  double total = 0.0;
  for (auto _ : state) {
    last = run_in_child([&c](Reporter& out) { hpdsmt_child(c, out); });
    if (!last.error.empty()) {
      state.SkipWithError(last.error.c_str());
      return;
    }
    state.SetIterationTime(last.values["seconds"]);
    total += last.values["seconds"];
  }
  last.values["peak_delta_mb"] = last.values["peak_rss_mb"] - last.values["rss_start_mb"];
  for (const char* key : kHpdsmtCounters) {
    if (last.values.count(key) != 0) state.counters[key] = last.values[key];
  }
  drain_sizes()[c.name] = static_cast<std::size_t>(last.values["drain_triangles"]);
  hpdsmt_seconds()[c.name] = total / static_cast<double>(state.iterations());
  hpdsmt_cpu()[c.name] = last.values["cpu_s"];
}

// -- CGAL edge collapse -------------------------------------------------------------------

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using CgalMesh = CGAL::Surface_mesh<Kernel::Point_3>;
namespace SMS = CGAL::Surface_mesh_simplification;

void ems_child(const MeshCase& c, std::size_t target_faces, Reporter& out) {
  CgalMesh sm;
  {
    const TriangleMesh mesh = load_case(c);
    out.set("input_triangles", mesh.n_faces());
    sm.reserve(mesh.n_vertices(), mesh.n_edges(), mesh.n_faces());
    for (Vertex v : mesh.vertices()) {
      const Vec3& p = mesh.position(v);
      sm.add_vertex(Kernel::Point_3(p.x, p.y, p.z));
    }
    for (Face f : mesh.faces()) {
      const auto vs = mesh.vertices(f);
      if (sm.add_face(CgalMesh::Vertex_index(vs[0].idx), CgalMesh::Vertex_index(vs[1].idx),
                      CgalMesh::Vertex_index(vs[2].idx)) == CgalMesh::null_face()) {
        throw std::runtime_error("CGAL Surface_mesh refused face " + std::to_string(f.idx));
      }
    }
  }  // the hpdsmt mesh is freed before the peak is reset
  const bool reset = reset_peak_rss();
  out.set("rss_start_mb", status_mb("VmRSS"));
  // A collapse of an interior edge of a closed mesh removes 3 edges and 2 faces, and
  // Count_stop_predicate (CGAL 5.5; Face_count_stop_predicate from 5.6 on) stops once fewer
  // than the threshold edges are left: E = 3F/2 + 1 lands exactly on F = target_faces.
  SMS::Count_stop_predicate<CgalMesh> stop(3 * target_faces / 2 + 1);
  const double cpu0 = cpu_seconds();
  const auto t0 = Clock::now();
  const int collapsed = SMS::edge_collapse(sm, stop,
                                           CGAL::parameters::get_cost(SMS::Edge_length_cost<CgalMesh>())
                                               .get_placement(SMS::Midpoint_placement<CgalMesh>()));
  const double seconds = seconds_since(t0);
  const double cpu = cpu_seconds() - cpu0;
  const double peak = status_mb("VmHWM");
  out.set("peak_reset", reset ? 1.0 : 0.0);
  out.set("peak_rss_mb", peak);
  out.set("seconds", seconds);
  out.set("cpu_s", cpu);
  out.set("collapsed_edges", collapsed);
  out.set("target_triangles", static_cast<double>(target_faces));
  out.set("output_triangles", static_cast<double>(sm.number_of_faces()));

  // Untimed: the shape of the simplified mesh.
  sm.collect_garbage();
  TriangleSoup soup;
  soup.points.reserve(sm.number_of_vertices());
  for (CgalMesh::Vertex_index v : sm.vertices()) {
    const Kernel::Point_3& p = sm.point(v);
    soup.points.push_back(Vec3{p.x(), p.y(), p.z()});
  }
  for (CgalMesh::Face_index f : sm.faces()) {
    Triangle t{};
    int i = 0;
    for (CgalMesh::Vertex_index v : CGAL::vertices_around_face(sm.halfedge(f), sm)) {
      if (i < 3) t[static_cast<std::size_t>(i)] = static_cast<std::uint32_t>(v.idx());
      ++i;
    }
    soup.triangles.push_back(t);
  }
  add_quality(out, "out_", soup, SamplingOptions{}.ratio);
}

const char* const kEmsCounters[] = {"input_triangles",  "target_triangles",  "output_triangles", "collapsed_edges",
                                    "cpu_s",            "peak_rss_mb",       "rss_start_mb",     "peak_delta_mb",
                                    "peak_reset",       "out_min_angle_deg", "out_max_aspect",   "out_share_below_30",
                                    "out_bound_violations", "hpdsmt_over_ems", "hpdsmt_over_ems_cpu"};

/// fixed_target 0: down to the drain size of BM_Hpdsmt on the same mesh (the issue's
/// comparison); otherwise down to that many triangles (a reference that does not depend on
/// how far build_mt decimates).
void BM_CgalEms(benchmark::State& state, MeshCase c, std::size_t fixed_target) {
  if (!data_present(state, c)) return;
  const auto it = drain_sizes().find(c.name);
  const bool have_hpdsmt = it != drain_sizes().end();
  if (!have_hpdsmt && fixed_target == 0) {
    state.SkipWithError((std::string("no drain size: BM_Hpdsmt/") + c.name +
                         " must succeed earlier in the same run (it gives the target face count)")
                            .c_str());
    return;
  }
  const std::size_t target = fixed_target != 0 ? fixed_target : it->second;
  ChildReport last;
  double total = 0.0;
  double total_cpu = 0.0;
  for (auto _ : state) {
    last = run_in_child([&c, target](Reporter& out) { ems_child(c, target, out); });
    if (!last.error.empty()) {
      state.SkipWithError(last.error.c_str());
      return;
    }
    state.SetIterationTime(last.values["seconds"]);
    total += last.values["seconds"];
    total_cpu += last.values["cpu_s"];
  }
  const double mean = total / static_cast<double>(state.iterations());
  last.values["cpu_s"] = total_cpu / static_cast<double>(state.iterations());  // mean, like the time
  if (have_hpdsmt) last.values["hpdsmt_over_ems_cpu"] = hpdsmt_cpu()[c.name] / last.values["cpu_s"];
  last.values["peak_delta_mb"] = last.values["peak_rss_mb"] - last.values["rss_start_mb"];
  if (have_hpdsmt) last.values["hpdsmt_over_ems"] = hpdsmt_seconds()[c.name] / mean;  // else no ratio
  for (const char* key : kEmsCounters) {
    if (last.values.count(key) != 0) state.counters[key] = last.values[key];
  }
}

// Registration order is run order: the EMS cases of a mesh right after its hpdsmt case.
// to_drain: the comparison. to_400: a fixed target at the size of the seed's coarsest
// meshes (~100-400 triangles), the most work EMS would do once the drain is that small.
constexpr std::size_t kReferenceFaces = 400;
#define HPDSMT_MT_CASES(mesh, mesh_case)                                                                  \
  BENCHMARK_CAPTURE(BM_Hpdsmt, mesh, mesh_case)->Unit(benchmark::kMillisecond)->Iterations(1)->UseManualTime(); \
  BENCHMARK_CAPTURE(BM_CgalEms, mesh##_to_drain, mesh_case, 0)                                             \
      ->Unit(benchmark::kMillisecond)                                                                      \
      ->Iterations(3)                                                                                      \
      ->UseManualTime();                                                                                   \
  BENCHMARK_CAPTURE(BM_CgalEms, mesh##_to_400, mesh_case, kReferenceFaces)                                 \
      ->Unit(benchmark::kMillisecond)                                                                      \
      ->Iterations(3)                                                                                      \
      ->UseManualTime()
HPDSMT_MT_CASES(bunny00, kBunny);
HPDSMT_MT_CASES(igea, kIgea);
HPDSMT_MT_CASES(igea_x4, kIgeaX4);
#undef HPDSMT_MT_CASES

/// Removes and applies the --mt_* flags; returns false on a malformed one.
bool parse_own_flags(int& argc, char** argv) {
  int kept = 1;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    auto value_of = [&](const char* flag) -> const char* {
      const std::string prefix = std::string(flag) + "=";
      return arg.rfind(prefix, 0) == 0 ? argv[i] + prefix.size() : nullptr;
    };
    if (const char* v = value_of("--mt_max_finest_samples")) {
      g_max_finest_samples = std::strtoull(v, nullptr, 10);
    } else if (const char* t = value_of("--mt_timeout")) {
      g_timeout_s = std::strtod(t, nullptr);
      if (!(g_timeout_s > 0.0)) {
        std::fprintf(stderr, "mt_bench: --mt_timeout must be > 0\n");
        return false;
      }
    } else if (const char* f = value_of("--mt_void_filling")) {
      const std::string name = f;
      if (name != "fragments" && name != "exact") {
        std::fprintf(stderr, "mt_bench: --mt_void_filling must be fragments or exact\n");
        return false;
      }
      g_void_filling = name == "exact" ? VoidFilling::exact : VoidFilling::fragments;
    } else if (arg.rfind("--mt_", 0) == 0) {
      std::fprintf(stderr, "mt_bench: unknown flag %s\n", argv[i]);
      return false;
    } else {
      argv[kept++] = argv[i];
    }
  }
  argc = kept;
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  hpdsmt::use_huge_pages(argv);  // as `hpdsmt` does (EMS's child runs with it too)
  if (!parse_own_flags(argc, argv)) return 1;
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::AddCustomContext("mt_max_finest_samples", std::to_string(g_max_finest_samples));
  benchmark::AddCustomContext("mt_timeout_s", std::to_string(g_timeout_s));
  benchmark::AddCustomContext("mt_void_filling", void_filling_name(g_void_filling));
  benchmark::AddCustomContext("data_dir", data_dir().string());
  const char* tunables = std::getenv("GLIBC_TUNABLES");
  benchmark::AddCustomContext("glibc_tunables", tunables != nullptr ? tunables : "");
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
