// SPDX-License-Identifier: GPL-3.0-or-later
// hpdsmt_peers: the peers of the evaluation (issue 6, bench/evaluate.sh). Simplifies a closed
// input mesh to N triangles with one of
//   ems     CGAL 5.5 Surface_mesh_simplification::edge_collapse, Edge_length_cost +
//           Midpoint_placement (the seed's EMS, as in bench/mt_bench.cpp);
//   lt      the same edge collapse with LindstromTurk_cost + LindstromTurk_placement;
//   remesh  CGAL Polygon_mesh_processing::isotropic_remeshing of the input at a target edge
//           length searched until the face count is within --tolerance of N (below);
// writes the result (OFF, OBJ or PLY, by extension) and prints a JSON report on stdout:
// method, target and obtained triangle counts, wall and CPU seconds of the simplification,
// the process's peak resident set size, and for remesh the search.
//
// Triangle counts. CGAL 5.5's Count_stop_predicate counts EDGES and stops once fewer than the
// threshold are left; on a closed triangle mesh E = 3F/2 and a collapse removes 3 edges and 2
// faces, so the threshold 3N/2 + 1 stops at F = N for even N (every closed triangle mesh has
// an even face count). When collapses run out (edges that would break the link condition),
// the count obtained is larger; it is always reported.
//
// remesh. Isotropic remeshing has no face-count target. The count falls roughly as 1/L² with
// the target edge length L, so the search starts from the area estimate of an equilateral
// tessellation, L0 = sqrt(4A / (sqrt(3) N)), and updates L <- L * sqrt(F(L) / N) (the secant
// step of F ~ 1/L² in log space) kept inside the bracket of the lengths tried so far (the
// geometric mean of the bracket when the step leaves it), until |F - N| <= tolerance * N or
// --max-steps remeshings. Every step remeshes the original input, never the previous result.
// The mesh written is the closest step's; `seconds` is that step's remeshing time (what one
// run at the found length costs) and `search_seconds` the whole search.
//
// Exit codes: 0 success, 1 bad input or failed run (message on stderr), 2 usage error.
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_mesh_processing/remesh.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/Surface_mesh_simplification/Policies/Edge_collapse/Count_stop_predicate.h>
#include <CGAL/Surface_mesh_simplification/Policies/Edge_collapse/Edge_length_cost.h>
#include <CGAL/Surface_mesh_simplification/Policies/Edge_collapse/LindstromTurk_cost.h>
#include <CGAL/Surface_mesh_simplification/Policies/Edge_collapse/LindstromTurk_placement.h>
#include <CGAL/Surface_mesh_simplification/Policies/Edge_collapse/Midpoint_placement.h>
#include <CGAL/Surface_mesh_simplification/edge_collapse.h>
#include <sys/resource.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <exception>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "hpdsmt/io/load_surface.h"
#include "hpdsmt/io/mesh_io.h"
#include "hpdsmt/mesh/exceptions.h"

namespace {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using CgalMesh = CGAL::Surface_mesh<Kernel::Point_3>;
namespace SMS = CGAL::Surface_mesh_simplification;
namespace PMP = CGAL::Polygon_mesh_processing;
using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

double cpu_seconds() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return static_cast<double>(u.ru_utime.tv_sec + u.ru_stime.tv_sec) +
         1e-6 * static_cast<double>(u.ru_utime.tv_usec + u.ru_stime.tv_usec);
}

double peak_rss_mb() {
  std::ifstream in("/proc/self/status");
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("VmHWM:", 0) == 0) return std::stod(line.substr(6)) / 1024.0;
  }
  return 0.0;
}

CgalMesh to_cgal(const hpdsmt::TriangleMesh& mesh) {
  CgalMesh sm;
  sm.reserve(mesh.n_vertices(), mesh.n_edges(), mesh.n_faces());
  for (hpdsmt::Vertex v : mesh.vertices()) {
    const hpdsmt::Vec3& p = mesh.position(v);
    sm.add_vertex(Kernel::Point_3(p.x, p.y, p.z));
  }
  for (hpdsmt::Face f : mesh.faces()) {
    const auto vs = mesh.vertices(f);
    if (sm.add_face(CgalMesh::Vertex_index(vs[0].idx), CgalMesh::Vertex_index(vs[1].idx),
                    CgalMesh::Vertex_index(vs[2].idx)) == CgalMesh::null_face()) {
      throw hpdsmt::InvalidArgument("CGAL Surface_mesh refused face " + std::to_string(f.idx));
    }
  }
  return sm;
}

hpdsmt::TriangleSoup to_soup(CgalMesh sm) {
  sm.collect_garbage();
  hpdsmt::TriangleSoup soup;
  soup.points.reserve(sm.number_of_vertices());
  for (CgalMesh::Vertex_index v : sm.vertices()) {
    const Kernel::Point_3& p = sm.point(v);
    soup.points.push_back({p.x(), p.y(), p.z()});
  }
  soup.triangles.reserve(sm.number_of_faces());
  for (CgalMesh::Face_index f : sm.faces()) {
    hpdsmt::Triangle t{};
    int i = 0;
    for (CgalMesh::Vertex_index v : CGAL::vertices_around_face(sm.halfedge(f), sm)) {
      if (i < 3) t[i] = static_cast<std::uint32_t>(v.idx());
      ++i;
    }
    if (i != 3) throw std::runtime_error("non-triangular face in the CGAL output");
    soup.triangles.push_back(t);
  }
  return soup;
}

double area(const CgalMesh& sm) {
  double a = 0.0;
  for (CgalMesh::Face_index f : sm.faces()) {
    const auto h = sm.halfedge(f);
    a += std::sqrt(CGAL::squared_area(sm.point(sm.source(h)), sm.point(sm.target(h)),
                                      sm.point(sm.target(sm.next(h)))));
  }
  return a;
}

struct Args {
  std::string method;
  std::string input;
  std::string output;
  std::size_t triangles = 0;
  double tolerance = 0.02;
  int max_steps = 14;
  unsigned iterations = 5;
  bool fill_holes = false;
};

int run(const Args& args) {
  const hpdsmt::LoadedSurface loaded = hpdsmt::load_closed_surface(args.input, args.fill_holes);
  const std::size_t input_faces = loaded.mesh.n_faces();
  if (args.triangles >= input_faces) {
    throw hpdsmt::InvalidArgument("--triangles " + std::to_string(args.triangles) + ": the input " + args.input +
                                  " has only " + std::to_string(input_faces) + " triangles");
  }
  const CgalMesh input = to_cgal(loaded.mesh);

  nlohmann::json report;
  report["method"] = args.method;
  report["input"] = args.input;
  report["input_triangles"] = input_faces;
  report["target_triangles"] = args.triangles;
  report["output"] = args.output;

  CgalMesh result;
  double seconds = 0.0, cpu = 0.0;
  if (args.method == "ems" || args.method == "lt") {
    result = input;
    SMS::Count_stop_predicate<CgalMesh> stop(3 * args.triangles / 2 + 1);
    const double cpu0 = cpu_seconds();
    const auto t0 = Clock::now();
    int collapsed = 0;
    if (args.method == "ems") {
      collapsed = SMS::edge_collapse(result, stop,
                                     CGAL::parameters::get_cost(SMS::Edge_length_cost<CgalMesh>())
                                         .get_placement(SMS::Midpoint_placement<CgalMesh>()));
    } else {
      collapsed = SMS::edge_collapse(result, stop,
                                     CGAL::parameters::get_cost(SMS::LindstromTurk_cost<CgalMesh>())
                                         .get_placement(SMS::LindstromTurk_placement<CgalMesh>()));
    }
    seconds = seconds_since(t0);
    cpu = cpu_seconds() - cpu0;
    report["collapsed_edges"] = collapsed;
  } else {  // remesh
    const double a = area(input);
    const double n = static_cast<double>(args.triangles);
    double length = std::sqrt(4.0 * a / (std::sqrt(3.0) * n));
    report["area"] = a;
    report["initial_edge_length"] = length;
    double lo = 0.0, hi = std::numeric_limits<double>::infinity();  // F(lo) > N > F(hi)
    double best_error = std::numeric_limits<double>::infinity();
    double best_length = 0.0;
    nlohmann::json steps = nlohmann::json::array();
    const auto search0 = Clock::now();
    for (int step = 0; step < args.max_steps; ++step) {
      CgalMesh m = input;
      const double cpu0 = cpu_seconds();
      const auto t0 = Clock::now();
      PMP::isotropic_remeshing(faces(m), length, m, CGAL::parameters::number_of_iterations(args.iterations));
      const double s = seconds_since(t0);
      const double c = cpu_seconds() - cpu0;
      const double f = static_cast<double>(m.number_of_faces());
      steps.push_back({{"edge_length", length}, {"triangles", m.number_of_faces()}, {"seconds", s}});
      const double error = std::abs(f - n) / n;
      if (error < best_error) {
        best_error = error;
        best_length = length;
        result = m;
        seconds = s;
        cpu = c;
      }
      if (error <= args.tolerance) break;
      if (f > n) {
        lo = std::max(lo, length);
      } else {
        hi = std::min(hi, length);
      }
      double next = length * std::sqrt(f / n);
      if (!(next > lo && next < hi)) next = std::isfinite(hi) && lo > 0.0 ? std::sqrt(lo * hi) : next;
      if (!(next > lo && next < hi)) next = 0.5 * (lo + hi);
      length = next;
    }
    report["edge_length"] = best_length;
    report["iterations"] = args.iterations;
    report["tolerance"] = args.tolerance;
    report["search"] = steps;
    report["search_seconds"] = seconds_since(search0);
    report["within_tolerance"] = best_error <= args.tolerance;
  }

  const hpdsmt::TriangleSoup soup = to_soup(result);
  hpdsmt::write_mesh(soup, args.output);
  report["triangles"] = soup.triangles.size();
  report["vertices"] = soup.points.size();
  report["seconds"] = seconds;
  report["cpu_seconds"] = cpu;
  report["peak_rss_mb"] = peak_rss_mb();
  std::printf("%s\n", report.dump(2).c_str());
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  Args args;
  CLI::App app{"Peers of the hpdsmt evaluation: CGAL edge collapse (EMS, LT) and isotropic remeshing to N triangles"};
  app.add_option("method", args.method, "ems | lt | remesh")
      ->required()
      ->check(CLI::IsMember({"ems", "lt", "remesh"}));
  app.add_option("input", args.input, "Closed input mesh (OFF, OBJ, PLY, STL)")->required();
  app.add_option("-o,--output", args.output, "Output mesh (.off, .obj, .ply)")->required();
  app.add_option("-n,--triangles", args.triangles, "Target triangle count")->required()->check(CLI::Range(4, 1 << 30));
  app.add_option("--tolerance", args.tolerance, "remesh: accepted relative error of the count")
      ->default_val(0.02)
      ->check(CLI::Range(0.0, 1.0));
  app.add_option("--max-steps", args.max_steps, "remesh: most remeshings in the search")
      ->default_val(14)
      ->check(CLI::Range(1, 100));
  app.add_option("--iterations", args.iterations, "remesh: isotropic_remeshing iterations per step")
      ->default_val(5)
      ->check(CLI::Range(1, 100));
  app.add_flag(
      "--fill-holes", args.fill_holes,
      "Fill the holes of an open input first, exactly as hpdsmt build --fill-holes does (same input for "
      "every method)");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  }
  try {
    return run(args);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "hpdsmt_peers: error: %s\n", e.what());
    return 1;
  }
}
