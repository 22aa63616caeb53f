// SPDX-License-Identifier: GPL-3.0-or-later
// `hpdsmt param MODEL.hmt --input MESH [--triangles N] -o OUT_PREFIX [--h 1] [--remesh K] [--json]`:
// the base domain and the dense-to-coarse parametrization of §8 (issue 7). See
// docs/parametrization.md.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "commands.h"
#include "hpdsmt/extract/extractor.h"
#include "hpdsmt/io/load_surface.h"
#include "hpdsmt/io/mesh_io.h"
#include "hpdsmt/mesh/exceptions.h"
#include "hpdsmt/mt/hmt_file.h"
#include "hpdsmt/param/base_domain.h"
#include "hpdsmt/param/map_check.h"
#include "hpdsmt/param/map_outputs.h"
#include "hpdsmt/util/hash.h"

namespace hpdsmt::cli {

namespace {

struct ParamArgs {
  std::string model;
  std::string input;
  std::string output;
  std::optional<std::size_t> triangles;
  double h = 1.0;
  std::string angles = "geometric";
  std::string initial = "closest-point";
  int untangle_passes = 10;
  std::string keep = "on";
  std::optional<int> remesh;
  bool json = false;
};

// Polylines as OBJ `v` and `l` lines, written to a temporary file then renamed.
void write_polylines(const TracedEdges& edges, const std::filesystem::path& file) {
  const std::filesystem::path tmp = file.string() + ".tmp-param";
  {
    std::ofstream out(tmp, std::ios::trunc);
    if (!out) throw IoError(file.string() + ": cannot write");
    out << "# hpdsmt param: base edges traced on the input mesh\n";
    char line[128];
    for (const Vec3& p : edges.points) {
      std::snprintf(line, sizeof line, "v %.17g %.17g %.17g\n", p.x, p.y, p.z);
      out << line;
    }
    for (const auto& l : edges.polylines) {
      out << 'l';
      for (std::uint32_t i : l) out << ' ' << (i + 1);
      out << '\n';
    }
    if (!out.good()) throw IoError(file.string() + ": write failed");
  }
  std::filesystem::rename(tmp, file);
}

// A colour per base face, spread around the hue circle (deterministic).
std::array<double, 3> chart_colour(std::uint32_t face) {
  const double hue = std::fmod(face * 0.618033988749895, 1.0) * 6.0;
  const double x = 1.0 - std::abs(std::fmod(hue, 2.0) - 1.0);
  const int sector = static_cast<int>(hue);
  std::array<double, 3> c{};
  switch (sector) {
    case 0: c = {1, x, 0}; break;
    case 1: c = {x, 1, 0}; break;
    case 2: c = {0, 1, x}; break;
    case 3: c = {0, x, 1}; break;
    case 4: c = {x, 0, 1}; break;
    default: c = {1, 0, x}; break;
  }
  for (double& v : c) v = std::round(55.0 + 200.0 * v);
  return c;
}

int run_param(const ParamArgs& args) {
  const auto t0 = std::chrono::steady_clock::now();
  const MultiTriangulation mt = read_hmt(args.model);
  const nlohmann::json meta = nlohmann::json::parse(mt.metadata_json, nullptr, false);
  if (meta.is_object() && meta.contains("input_hash_fnv1a64") && meta["input_hash_fnv1a64"].is_string()) {
    const std::string recorded = meta["input_hash_fnv1a64"].get<std::string>();
    const std::string actual = file_hash_hex(args.input);
    if (actual != recorded) {
      throw InvalidArgument(args.input + " is not the mesh " + args.model + " was built from (its hash " + actual +
                            " differs from the recorded " + recorded + ")");
    }
  }
  // An MT built with --fill-holes maps the filled input: the same (deterministic) filling.
  const bool fill_holes = meta.is_object() && meta.contains("options") && meta["options"].is_object() &&
                          meta["options"].value("fill_holes", false);
  const TriangleMesh input = load_closed_surface(args.input, fill_holes).mesh;
  const MtGraph graph(mt);
  std::vector<std::uint8_t> applied = drain_front(graph);
  nlohmann::json front_json = {{"front", "drain"}};
  if (args.triangles) {
    const UniformFront budget = uniform_front_for_budget(graph, *args.triangles);
    applied = extract_static(graph, {.uniform_radius = budget.radius}).applied;
    front_json = {{"front", "triangle_budget"},
                  {"requested", *args.triangles},
                  {"level", budget.level},
                  {"uniform_triangles", budget.triangles}};
  }
  ParamOptions options;
  options.h = args.h;
  options.angles = args.angles == "uniform" ? StarAngles::uniform : StarAngles::geometric;
  options.initial = args.initial == "normal-line" ? InitialLocation::normal_line : InitialLocation::closest_point;
  options.untangle_passes = args.untangle_passes;
  options.keep_folding_vertices = args.keep == "on";
  const std::size_t requested_triangles = front_triangles(graph, applied).size();
  const Parametrization p = parametrize(graph, input, applied, options);
  if (p.stats.unmapped_vertices > 0) {
    throw InvalidArgument(std::to_string(p.stats.unmapped_vertices) + " input vertices could not be located on T_0");
  }
  const BijectivityReport b = check_bijectivity(p, input);
  const DistortionReport d = map_distortion(p, input);
  const TracedEdges edges = trace_base_edges(p, input);
  const std::vector<std::uint32_t> charts = face_charts(p, input);
  std::optional<Remesh> remesh;
  if (args.remesh) remesh = semi_regular_remesh(p, input, *args.remesh);

  // Everything is computed: write.
  const std::string prefix = args.output;
  write_off(p.base.mesh, prefix + ".base.off");
  {
    WriteOptions w;
    std::vector<double> face, u, v;
    for (const BaseLocation& l : p.vertex_location) {
      face.push_back(l.face);
      u.push_back(l.u);
      v.push_back(l.v);
    }
    w.vertex_properties = {{"base_face", face, true}, {"u", u, false}, {"v", v, false}};
    write_ply(input.to_soup(), prefix + ".map.ply", w);
  }
  write_polylines(edges, prefix + ".edges.obj");
  {
    WriteOptions w;
    std::vector<double> face, red, green, blue;
    for (std::uint32_t c : charts) {
      face.push_back(c == BaseLocation::none ? -1.0 : static_cast<double>(c));
      const auto col = chart_colour(c == BaseLocation::none ? 0 : c);
      red.push_back(col[0]);
      green.push_back(col[1]);
      blue.push_back(col[2]);
    }
    w.face_properties = {{"base_face", face, true}, {"red", red, true}, {"green", green, true}, {"blue", blue, true}};
    write_ply(input.to_soup(), prefix + ".charts.ply", w);
  }
  if (remesh) write_off(remesh->mesh, prefix + ".remesh.off");
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  const ParamStats& s = p.stats;
  if (args.json) {
    nlohmann::json j = report_header("param", args.model);
    j["input_mesh"] = args.input;
    j["output_prefix"] = prefix;
    j["front"] = front_json;
    j["options"] = {{"h", args.h}, {"angles", args.angles}, {"initial", args.initial},
                    {"untangle_passes", args.untangle_passes}, {"keep_vertices", args.keep}};
    j["base"] = {{"vertices", p.base.mesh.points.size()},
                 {"triangles", p.base.mesh.triangles.size()},
                 {"requested_front_triangles", requested_triangles}};
    j["input_vertices"] = input.n_vertices();
    j["removals"] = s.nodes_applied;
    j["failure_cases"] = {{"unit_disk_flattenings", s.unit_disk_flattenings},
                          {"flipped_star_flattenings", s.flipped_star_flattenings},
                          {"points_outside", s.points_outside},
                          {"worst_outside", s.worst_outside}};
    j["initial_location"] = {{"max_distance", s.initial_max_distance},
                             {"mean_distance", s.initial_mean_distance},
                             {"back_facing", s.initial_back_facing},
                             {"back_facing_fixed", s.initial_back_facing_fixed},
                             {"normal_line", s.initial_normal_line}};
    j["root"] = {{"folded", s.folded_at_root}, {"no_chart", s.no_chart_at_root}};
    j["remedies"] = {{"folding_removals", s.folding_removals},
                     {"local_fixes", s.local_fixes},
                     {"reflattenings", s.reflattenings},
                     {"kept_vertices", s.kept_vertices},
                     {"kept_above", s.kept_above},
                     {"kept_nodes", s.kept_vertices + s.kept_above},
                     {"untangle_moves", s.untangle_moves},
                     {"bad_before_final_fix", s.folded_before_final_fix}};
    j["bijectivity"] = {{"bijective", b.bijective()},     {"triangles", b.triangles},
                        {"inside_one_face", b.inside_one_face}, {"straddling", b.straddling},
                        {"folded", b.folded},             {"degenerate", b.degenerate},
                        {"no_common_vertex", b.no_common_vertex}, {"coverage", b.coverage}};
    j["distortion"] = {{"area", d.area_distortion},
                       {"angle", d.angle_distortion},
                       {"measured_triangles", d.measured_triangles},
                       {"measured_area_fraction", d.measured_area_fraction}};
    j["traced_edges"] = {{"base_edges", edges.base_edges}, {"complete", edges.complete}, {"incomplete", edges.incomplete}};
    if (remesh) {
      j["remesh"] = {{"k", *args.remesh},
                     {"vertices", remesh->mesh.points.size()},
                     {"triangles", remesh->mesh.triangles.size()},
                     {"unlocated", remesh->unlocated},
                     {"worst_outside", remesh->worst_outside}};
    }
    j["seconds"] = {{"parametrize", s.seconds}, {"total", seconds}};
    print_json(j);
    return 0;
  }
  std::printf("base domain: %zu triangles, %zu vertices; %zu removals replayed for %u input vertices\n",
              p.base.mesh.triangles.size(), p.base.mesh.points.size(), s.nodes_applied, input.n_vertices());
  std::printf("failure cases: %zu unit-disk flattenings, %zu flipped-star flattenings, %zu points outside\n",
              s.unit_disk_flattenings, s.flipped_star_flattenings, s.points_outside);
  std::printf("folding removals: %zu (local fix %zu, re-flattened %zu, vertex kept %zu); %zu nodes above kept "
              "vertices; front of %zu triangles requested\n",
              s.folding_removals, s.local_fixes, s.reflattenings, s.kept_vertices, s.kept_above, requested_triangles);
  std::printf("bijective: %s (%zu folded, %zu degenerate, %zu without chart of %zu; coverage %.4f)\n",
              b.bijective() ? "yes" : "no", b.folded, b.degenerate, b.no_common_vertex, b.triangles, b.coverage);
  std::printf("distortion (AIP): area %.4f, angle %.4f over %.1f%% of the area\n", d.area_distortion,
              d.angle_distortion, 100.0 * d.measured_area_fraction);
  std::printf("traced base edges: %zu of %zu complete\n", edges.complete, edges.base_edges);
  if (remesh)
    std::printf("remesh k=%d: %zu triangles, %zu parameter points unlocated\n", *args.remesh,
                remesh->mesh.triangles.size(), remesh->unlocated);
  std::printf("wrote %s.{base.off,map.ply,edges.obj,charts.ply%s}\n", prefix.c_str(), remesh ? ",remesh.off" : "");
  return 0;
}

}  // namespace

Runner add_param_command(CLI::App& app) {
  auto args = std::make_shared<ParamArgs>();
  CLI::App* sub = app.add_subcommand("param", "Base domain and dense-to-coarse parametrization (MAPS-like) from an MT");
  sub->add_option("model", args->model, "Input .hmt file (from hpdsmt build)")->required()->check(CLI::ExistingFile);
  sub->add_option("--input", args->input, "The mesh the MT was built from (checked by hash)")
      ->required()
      ->check(CLI::ExistingFile);
  sub->add_option("-o,--output", args->output, "Output prefix: PREFIX.base.off, .map.ply, .edges.obj, .charts.ply")
      ->required();
  sub->add_option("--triangles", args->triangles, "Base domain: the uniform front closest to N triangles (default: the drain)")
      ->check(positive_number());
  sub->add_option("--h", args->h, "Exponent of the re-scaled polar map (1: keep distances, 0: MAPS' z^a)")
      ->default_val(1.0)
      ->check(CLI::Range(0.0, 1.0));
  sub->add_option("--angles", args->angles, "Star angles: geometric (a = 2pi/total angle) or uniform (a = 6/n)")
      ->default_val("geometric")
      ->check(CLI::IsMember({"geometric", "uniform"}));
  sub->add_option("--initial", args->initial, "Location of the input vertices on T_0")
      ->default_val("closest-point")
      ->check(CLI::IsMember({"closest-point", "normal-line"}));
  sub->add_option("--untangle-passes", args->untangle_passes, "Passes of the local fix of folded triangles (0: off)")
      ->default_val(10)
      ->check(CLI::Range(0, 1000));
  sub->add_option("--keep-vertices", args->keep,
                  "Leave removals that fold input triangles (and the nodes above them) out of the front")
      ->default_val("on")
      ->check(CLI::IsMember({"on", "off"}));
  sub->add_option("--remesh", args->remesh, "Also write PREFIX.remesh.off: each base triangle split K times per edge")
      ->check(CLI::Range(1, 256));
  sub->add_flag("--json", args->json, "Print a JSON report on stdout");
  return [args] { return run_param(*args); };
}

}  // namespace hpdsmt::cli
