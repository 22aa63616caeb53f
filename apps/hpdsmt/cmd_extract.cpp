// SPDX-License-Identifier: GPL-3.0-or-later
// `hpdsmt extract MODEL.hmt -o OUT.{off,obj,ply} [filter options]`: a static extraction from an
// MT (issue 5). The filter options map onto ExtractionFilter; see docs/extraction.md.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "commands.h"
#include "progress_bar.h"
#include "hpdsmt/extract/extractor.h"
#include "hpdsmt/extract/scalar_field.h"
#include "hpdsmt/extract/distance_search.h"
#include "hpdsmt/extract/shape_search.h"
#include "hpdsmt/metrics/hausdorff.h"
#include "hpdsmt/io/load_surface.h"
#include "hpdsmt/io/mesh_io.h"
#include "hpdsmt/mesh/exceptions.h"
#include "hpdsmt/mesh/validation.h"
#include "hpdsmt/metrics/quality_bounds.h"
#include "hpdsmt/metrics/triangle_quality.h"
#include "hpdsmt/mt/hmt_file.h"
#include "hpdsmt/util/hash.h"

namespace hpdsmt::cli {

namespace {

struct ExtractArgs {
  std::string model;
  std::string output;
  std::optional<std::uint32_t> level;
  std::optional<double> radius;
  std::optional<std::size_t> triangles;
  std::string lens_box;
  std::string lens_sphere;
  std::optional<double> lens_radius;
  std::string field;
  std::string mesh;
  std::optional<double> min_radius;
  std::optional<double> max_radius;
  double field_clamp = 0.05;
  std::string camera;
  double view_factor = 0.01;
  double view_min_radius = 0.0;
  std::string start = "root";
  bool shape_search = false;
  bool distance_search = false;
  double start_factor = 2.5;
  std::optional<double> keep_min_angle, keep_max_aspect;
  double tolerance = 0.15;
  double distance_goal = 0.0;
  bool json = false;
  bool quiet = false;
};

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

// "a,b,c" -> exactly n finite numbers, or InvalidArgument naming the option.
std::vector<double> parse_numbers(const std::string& text, std::size_t n, const char* option) {
  std::vector<double> out;
  std::stringstream in(text);
  std::string piece;
  while (std::getline(in, piece, ',')) {
    std::size_t used = 0;
    double x = 0.0;
    try {
      x = std::stod(piece, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    while (used < piece.size() && piece[used] == ' ') ++used;
    if (used == 0 || used != piece.size() || !std::isfinite(x)) {
      throw InvalidArgument(std::string(option) + ": '" + piece + "' is not a finite number");
    }
    out.push_back(x);
  }
  if (out.size() != n) {
    throw InvalidArgument(std::string(option) + " takes " + std::to_string(n) +
                          " comma-separated numbers, got '" + text + "'");
  }
  return out;
}

std::string lower_extension(const std::string& file) {
  std::string ext = std::filesystem::path(file).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext;
}

// The ratio c the MT was built with: recorded by `hpdsmt build`, else read off the levels.
double mt_ratio(const MultiTriangulation& mt, const MtGraph& graph) {
  const nlohmann::json meta = nlohmann::json::parse(mt.metadata_json, nullptr, false);
  if (meta.is_object() && meta.contains("options") && meta["options"].contains("ratio") &&
      meta["options"]["ratio"].is_number()) {
    return meta["options"]["ratio"].get<double>();
  }
  const auto& r = graph.level_radii();
  if (r.size() >= 3 && r[1] > 0.0 && r[2] > 0.0) return r[2] / r[1];
  return 1.0;
}

// The input mesh of the MT for a scalar field: --mesh, else the path recorded by `build`;
// refused when its hash is not the one recorded.
TriangleMesh input_mesh(const ExtractArgs& args, const MultiTriangulation& mt) {
  const nlohmann::json meta = nlohmann::json::parse(mt.metadata_json, nullptr, false);
  std::string recorded_hash, recorded_input;
  if (meta.is_object()) {
    if (meta.contains("input_hash_fnv1a64") && meta["input_hash_fnv1a64"].is_string()) {
      recorded_hash = meta["input_hash_fnv1a64"].get<std::string>();
    }
    if (meta.contains("input") && meta["input"].is_string())
      recorded_input = meta["input"].get<std::string>();
  }
  std::string file = args.mesh;
  if (file.empty()) {
    if (recorded_input.empty() || !std::filesystem::exists(recorded_input)) {
      throw InvalidArgument("--field needs the mesh the MT was built from: give --mesh INPUT");
    }
    file = recorded_input;
  }
  if (!recorded_hash.empty() && file_hash_hex(file) != recorded_hash) {
    throw InvalidArgument(file + " is not the mesh " + args.model + " was built from (its hash " +
                          file_hash_hex(file) + " differs from the recorded " + recorded_hash + ")");
  }
  return load_closed_surface(file).mesh;
}

int run_extract(const ExtractArgs& args) {
  const std::string ext = lower_extension(args.output);
  if (ext != ".off" && ext != ".obj" && ext != ".ply") {
    throw InvalidArgument("-o " + args.output + ": the output must end in .off, .obj or .ply");
  }
  const bool any_filter = args.level || args.radius || args.triangles || !args.lens_box.empty() ||
                          !args.lens_sphere.empty() || !args.field.empty() || !args.camera.empty();
  if (!any_filter) {
    throw InvalidArgument("no filter: give --level, --radius or --triangles, a lens, --field or --camera");
  }
  const bool lens = !args.lens_box.empty() || !args.lens_sphere.empty();
  if (lens != args.lens_radius.has_value()) {
    throw InvalidArgument(lens ? "a lens needs --lens-radius"
                               : "--lens-radius needs --lens-box or --lens-sphere");
  }
  if (!args.field.empty() && (!args.min_radius || !args.max_radius)) {
    throw InvalidArgument("--field needs --min-radius and --max-radius");
  }
  if (args.shape_search && (!args.triangles || lens || !args.field.empty() || !args.camera.empty())) {
    throw InvalidArgument("--shape-search needs --triangles and no lens, --field or --camera");
  }
  if (args.distance_search && (!args.triangles || lens || !args.field.empty() || !args.camera.empty())) {
    throw InvalidArgument("--distance-search needs --triangles and no lens, --field or --camera");
  }

  auto t0 = Clock::now();
  const MultiTriangulation mt = read_hmt(args.model);
  const MtGraph graph(mt);
  const double seconds_read = seconds_since(t0);

  ExtractionFilter filter;
  nlohmann::json filter_json = nlohmann::json::object();
  std::optional<UniformFront> budget;
  if (args.level) {
    if (*args.level < 1 || *args.level > graph.finest_level()) {
      throw InvalidArgument("--level " + std::to_string(*args.level) + ": the MT has levels 1 to " +
                            std::to_string(graph.finest_level()));
    }
    filter.uniform_radius = graph.level_radii()[*args.level];
    filter_json["level"] = *args.level;
  } else if (args.radius) {
    filter.uniform_radius = *args.radius;
  } else if (args.triangles) {
    budget = uniform_front_for_budget(graph, *args.triangles);
    filter.uniform_radius = budget->radius;
    filter_json["triangle_budget"] = {
        {"requested", *args.triangles}, {"level", budget->level}, {"uniform_triangles", budget->triangles}};
  }
  if (std::isfinite(filter.uniform_radius)) filter_json["uniform_radius"] = filter.uniform_radius;
  if (lens) {
    Lens l;
    if (!args.lens_box.empty()) {
      const std::vector<double> b = parse_numbers(args.lens_box, 6, "--lens-box");
      l.shape = Lens::Shape::box;
      l.box_min = {b[0], b[1], b[2]};
      l.box_max = {b[3], b[4], b[5]};
      filter_json["lens"] = {{"box", b}};
    } else {
      const std::vector<double> s = parse_numbers(args.lens_sphere, 4, "--lens-sphere");
      l.shape = Lens::Shape::sphere;
      l.center = {s[0], s[1], s[2]};
      l.sphere_radius = s[3];
      filter_json["lens"] = {{"sphere", s}};
    }
    l.radius = *args.lens_radius;
    filter_json["lens"]["radius"] = l.radius;
    filter.lens = l;
  }
  if (!args.field.empty()) {
    const TriangleMesh input = input_mesh(args, mt);
    std::vector<double> values;
    if (args.field == "mean-curvature") {
      values = mean_curvature(input);
    } else {
      values = read_scalar_values(args.field);
      if (values.size() != input.n_vertices()) {
        throw InvalidArgument(args.field + ": " + std::to_string(values.size()) + " values for the " +
                              std::to_string(input.n_vertices()) + " vertices of the input mesh");
      }
    }
    filter.sample_radius = std::make_shared<const std::vector<double>>(
        radii_from_values(values_at_samples(mt, input, values), {.min_radius = *args.min_radius,
                                                                 .max_radius = *args.max_radius,
                                                                 .clamp_quantile = args.field_clamp}));
    filter_json["field"] = {{"source", args.field},
                            {"min_radius", *args.min_radius},
                            {"max_radius", *args.max_radius},
                            {"clamp_quantile", args.field_clamp}};
  }
  if (!args.camera.empty()) {
    const std::vector<double> c = parse_numbers(args.camera, 3, "--camera");
    filter.view = ViewFilter{.camera = {c[0], c[1], c[2]},
                             .radius_per_distance = args.view_factor,
                             .min_radius = args.view_min_radius};
    filter_json["view"] = {
        {"camera", c}, {"radius_per_distance", args.view_factor}, {"min_radius", args.view_min_radius}};
  }

  t0 = Clock::now();
  Extraction e =
      extract_static(graph, filter, {.start = args.start == "drain" ? WalkStart::drain : WalkStart::root});
  const double seconds_extract = seconds_since(t0);

  // The searches measure the distance to the input mesh when --mesh gives it, else to the
  // root front (T_0).
  const bool to_input = !args.mesh.empty();
  TriangleSoup reference;
  double diagonal = 0.0;
  if (args.shape_search || args.distance_search) {
    reference = to_input ? input_mesh(args, mt).to_soup() : front_mesh(mt, graph.created(mt.root())).mesh;
    diagonal = bounding_box_diagonal(reference);
  }
  const auto measures = [&](const ShapeSearchMeasures& m) {
    return nlohmann::json{{"triangles", m.triangles},
                          {"min_angle", m.min_angle_deg},
                          {"max_aspect_ratio", m.max_aspect},
                          {"hausdorff", m.hausdorff},
                          {"hausdorff_percent_of_diagonal", 100.0 * m.hausdorff / diagonal}};
  };
  // A search's front becomes the extraction's.
  const auto take = [&](const std::vector<std::uint8_t>& applied) {
    e.applied = applied;
    e.triangles = front_triangles(graph, e.applied);
    e.applied_nodes =
        static_cast<std::size_t>(std::count(e.applied.begin(), e.applied.end(), std::uint8_t{1}));
  };
  // Distance search from a finer uniform front (docs/extraction.md, "Distance search").
  std::optional<DistanceSearchResult> dsearch;
  nlohmann::json dsearch_json;
  if (args.distance_search) {
    t0 = Clock::now();
    ProgressBar bar(!args.quiet);
    dsearch = search_front_distance(graph, reference,
                                    {.triangles = *args.triangles,
                                     .tolerance = args.tolerance,
                                     .start_factor = args.start_factor,
                                     .min_angle = args.keep_min_angle.value_or(std::nan("")),
                                     .max_aspect = args.keep_max_aspect.value_or(std::nan("")),
                                     // The shape search's distance steps do the polish's work,
                                     // and need the room in the count range that it would take.
                                     .polish_tries = args.shape_search ? 0U : 8U,
                                     .progress = bar.callback()});
    bar.finish();
    take(dsearch->applied);
    dsearch_json = {{"reference", to_input ? "input mesh" : "root front"},
                    {"tolerance", args.tolerance},
                    {"start_factor", dsearch->start_factor},
                    {"start_tries", dsearch->start_tries},
                    {"min_angle_kept", dsearch->min_angle},
                    {"max_aspect_ratio_kept", dsearch->max_aspect},
                    {"uniform", measures(dsearch->uniform)},
                    {"start", measures(dsearch->start)},
                    {"end", measures(dsearch->end)},
                    {"in_range", dsearch->in_range},
                    {"steps", dsearch->steps},
                    {"polish_steps", dsearch->polish_steps},
                    {"moves_evaluated", dsearch->moves_evaluated},
                    {"seconds", seconds_since(t0)}};
  }
  // Shape search from the budget's uniform front, or from the distance search's front
  // (docs/extraction.md, "Shape search").
  std::optional<ShapeSearchResult> search;
  nlohmann::json search_json;
  if (args.shape_search) {
    t0 = Clock::now();
    ProgressBar bar(!args.quiet);
    search = search_front_shape(graph, e.applied, reference,
                                {.triangles = *args.triangles,
                                 .tolerance = args.tolerance,
                                 .hausdorff_goal = args.distance_goal / 100.0 * diagonal,
                                 .progress = bar.callback()});
    bar.finish();
    take(search->applied);
    search_json = {{"reference", to_input ? "input mesh" : "root front"},
                   {"tolerance", args.tolerance},
                   {"distance_goal_percent", args.distance_goal},
                   {"start", measures(search->start)},
                   {"end", measures(search->end)},
                   {"rounds", search->rounds},
                   {"chains_evaluated", search->chains_evaluated},
                   {"distances_measured", search->distances_measured},
                   {"seconds", seconds_since(t0)}};
  }

  const FrontMesh front = front_mesh(mt, e.triangles);
  std::vector<double> face_level, face_node;
  face_level.reserve(e.triangles.size());
  face_node.reserve(e.triangles.size());
  for (std::uint32_t t : e.triangles) {
    const MtTriangle& tri = mt.triangles[t];
    std::uint32_t level = 0;
    for (std::uint32_t v : tri.vertices) level = std::max(level, mt.samples[v].level);
    face_level.push_back(level);
    face_node.push_back(tri.creator);
  }
  t0 = Clock::now();
  WriteOptions write_options;
  if (ext == ".ply") write_options.face_properties = {{"level", face_level, true}, {"node", face_node, true}};
  write_mesh(front.mesh, args.output, write_options);
  const double seconds_write = seconds_since(t0);

  const double ratio = mt_ratio(mt, graph);
  const QualityStats q = triangle_quality(front.mesh);
  const TopologyReport topo = analyze_topology(front.mesh);
  const bool ratio_ok = ratio > 0.0 && ratio <= 1.0;
  const BoundViolations v = ratio_ok ? count_bound_violations(front.mesh, ratio) : BoundViolations{};
  const double bound = front_hausdorff_bound(graph, e.applied);
  std::map<std::uint32_t, std::size_t> levels;
  for (std::uint32_t s : front.vertex_sample) ++levels[mt.samples[s].level];

  if (args.json) {
    nlohmann::json j = report_header("extract", args.model);
    j["output"] = args.output;
    j["filter"] = filter_json;
    j["walk_start"] = args.start;
    j["triangles"] = front.mesh.triangles.size();
    j["vertices"] = front.mesh.points.size();
    nlohmann::json per_level = nlohmann::json::array();
    for (const auto& [level, count] : levels) per_level.push_back({{"level", level}, {"vertices", count}});
    j["levels"] = per_level;
    j["min_angle"] = q.min_angle.min;
    j["max_angle"] = q.max_angle.max;
    j["max_aspect_ratio"] = q.aspect_ratio.max;
    j["mean_aspect_ratio"] = q.aspect_ratio.mean;
    j["closed_manifold"] = topo.is_closed_connected_oriented_manifold();
    j["genus"] = topo.genus ? nlohmann::json(*topo.genus) : nlohmann::json(nullptr);
    j["bounds"] = {{"ratio", ratio},
                   {"aspect_ratio_max", ratio_ok ? aspect_ratio_bound(ratio) : 0.0},
                   {"min_angle", ratio_ok ? min_angle_bound_degrees(ratio) : 0.0},
                   {"max_angle", ratio_ok ? max_angle_bound_degrees(ratio) : 0.0},
                   {"violating_triangles", v.violating_triangles}};
    // JSON has no infinity: null means the bound is not finite (a coarsest-level prefix).
    j["hausdorff_bound"] = std::isfinite(bound) ? nlohmann::json(bound) : nlohmann::json(nullptr);
    j["nodes"] = {{"total", graph.n_nodes()}, {"applied", e.applied_nodes}, {"needed", e.needed_nodes}};
    if (dsearch) j["distance_search"] = dsearch_json;
    if (search) j["shape_search"] = search_json;
    j["timings"] = {{"read", seconds_read}, {"extract", seconds_extract}, {"write", seconds_write}};
    print_json(j);
    return 0;
  }
  std::printf("%zu triangles, %zu vertices (levels %u .. %u); %zu of %u nodes applied\n",
              front.mesh.triangles.size(), front.mesh.points.size(),
              levels.empty() ? 0U : levels.begin()->first, levels.empty() ? 0U : levels.rbegin()->first,
              e.applied_nodes, graph.n_nodes());
  if (budget)
    std::printf("triangle budget %zu: uniform level %u (%zu triangles)\n", *args.triangles, budget->level,
                budget->triangles);
  if (dsearch) {
    if (dsearch->start_tries > 0) {
      std::printf(
          "distance search: no front in range as close as the uniform one from the start front of %g N; "
          "%zu other start(s) tried, the result from %g N\n",
          args.start_factor, dsearch->start_tries, dsearch->start_factor);
    }
    std::printf("distance search (%s, %zu steps from %zu triangles): uniform %zu triangles, Hausdorff %.3f%% -> "
                "%zu triangles, %.3f%% of the diagonal; min angle %.2f -> %.2f deg, max aspect %.3f -> %.3f%s\n",
                dsearch_json["reference"].get<std::string>().c_str(), dsearch->steps, dsearch->start.triangles,
                dsearch->uniform.triangles, dsearch_json["uniform"]["hausdorff_percent_of_diagonal"].get<double>(),
                dsearch->end.triangles, dsearch_json["end"]["hausdorff_percent_of_diagonal"].get<double>(),
                dsearch->uniform.min_angle_deg, dsearch->end.min_angle_deg, dsearch->uniform.max_aspect,
                dsearch->end.max_aspect, dsearch->in_range ? "" : " (no front in range found)");
  }
  if (search) {
    std::printf("shape search (%s, %d rounds): %zu -> %zu triangles, min angle %.2f -> %.2f deg, max aspect "
                "%.3f -> %.3f, Hausdorff %.3f%% -> %.3f%% of the diagonal\n",
                search_json["reference"].get<std::string>().c_str(), search->rounds, search->start.triangles,
                search->end.triangles, search->start.min_angle_deg, search->end.min_angle_deg,
                search->start.max_aspect, search->end.max_aspect,
                search_json["start"]["hausdorff_percent_of_diagonal"].get<double>(),
                search_json["end"]["hausdorff_percent_of_diagonal"].get<double>());
  }
  std::printf("min angle %.2f deg, max aspect ratio %.3f; %zu triangles outside the bounds of c = %.3g\n",
              q.min_angle.min, q.aspect_ratio.max, v.violating_triangles, ratio);
  std::printf("hausdorff bound (Prop. 6) %s\nwrote %s\n",
              std::isfinite(bound) ? std::to_string(bound).c_str() : "none", args.output.c_str());
  return 0;
}

}  // namespace

Runner add_extract_command(CLI::App& app) {
  auto args = std::make_shared<ExtractArgs>();
  CLI::App* sub = app.add_subcommand("extract", "Extract an adaptive mesh from an .hmt multi-triangulation");
  sub->add_option("model", args->model, "Input .hmt file (from hpdsmt build)")
      ->required()
      ->check(CLI::ExistingFile);
  sub->add_option("-o,--output", args->output,
                  "Output mesh (.off, .obj, or .ply with per-face level and node)")
      ->required();
  auto* level =
      sub->add_option("--level", args->level, "Uniform: keep every sample of level <= W (1 = coarsest)");
  auto* radius = sub->add_option("--radius", args->radius, "Uniform: keep every sample of radius >= R")
                     ->check(positive_number());
  auto* triangles = sub->add_option("--triangles", args->triangles,
                                    "Uniform: the level whose front has the triangle count closest to N")
                        ->check(positive_number());
  level->excludes(radius)->excludes(triangles);
  radius->excludes(triangles);
  auto* box = sub->add_option("--lens-box", args->lens_box, "Lens box xmin,ymin,zmin,xmax,ymax,zmax");
  auto* sphere = sub->add_option("--lens-sphere", args->lens_sphere, "Lens sphere cx,cy,cz,r");
  box->excludes(sphere);
  sub->add_option("--lens-radius", args->lens_radius,
                  "Resolution inside the lens: keep samples of radius >= R")
      ->check(positive_number());
  sub->add_option("--field", args->field,
                  "Scalar field driving the radius: mean-curvature, or a file of one value per input vertex");
  sub->add_option("--mesh", args->mesh,
                  "The input mesh the MT was built from (for --field, and the shape search's reference; "
                  "checked by hash)")
      ->check(CLI::ExistingFile);
  sub->add_option("--min-radius", args->min_radius, "Field: radius where the value is largest")
      ->check(positive_number());
  sub->add_option("--max-radius", args->max_radius, "Field: radius where the value is smallest")
      ->check(positive_number());
  sub->add_option("--field-clamp", args->field_clamp, "Field: clamp values to the [q, 1-q] quantiles first")
      ->default_val(0.05)
      ->check(CLI::Range(0.0, 0.49));
  sub->add_option("--camera", args->camera, "View-dependent: camera position x,y,z");
  sub->add_option("--view-factor", args->view_factor,
                  "View-dependent: radius per unit distance to the camera")
      ->default_val(0.01)
      ->check(positive_number());
  sub->add_option("--view-min-radius", args->view_min_radius, "View-dependent: smallest radius demanded")
      ->default_val(0.0)
      ->check(non_negative_number());
  sub->add_option("--start", args->start,
                  "Static walk from the root (coarsen) or the drain (refine); same result")
      ->default_val("root")
      ->check(CLI::IsMember({"root", "drain"}));
  auto* shape_search = sub->add_flag("--shape-search", args->shape_search,
                "With --triangles: search the fronts within the tolerance of N for a larger minimum angle "
                "and smaller aspect ratio, with no larger Hausdorff distance (to --mesh, else the root "
                "front)");
  auto* distance_search = sub->add_flag("--distance-search", args->distance_search,
                "With --triangles: coarsen a finer uniform front to the tolerance of N for a smaller Hausdorff "
                "distance (to --mesh, else the root front), keeping the shape of the uniform front of N; "
                "with --shape-search, the shape search starts from its front");
  sub->add_option("--start-factor", args->start_factor,
                  "Distance search: start from the uniform front closest to F N triangles (then from 2, 3, "
                  "1.5 and 4 N while no front in range keeps the shape as close as the uniform one)")
      ->default_val(2.5)
      ->check(CLI::Range(1.0, 1000.0))
      ->needs(distance_search);
  sub->add_option("--min-angle", args->keep_min_angle,
                  "Distance search: the result's smallest angle at least A degrees (default: the uniform "
                  "front's)")
      ->check(CLI::Range(0.0, 60.0))
      ->needs(distance_search);
  sub->add_option("--max-aspect", args->keep_max_aspect,
                  "Distance search: the result's largest aspect ratio at most Q (default: the uniform front's)")
      ->check(CLI::Range(1.0, 1e6))
      ->needs(distance_search);
  auto* tolerance = sub->add_option("--tolerance", args->tolerance,
                  "Shape and distance searches: triangle counts within N (1 +- T)")
      ->default_val(0.15)
      ->check(CLI::Range(0.0, 0.9));
  // (CLI11's needs() takes one option: either search will do.)
  sub->parse_complete_callback([args, tolerance] {
    if (tolerance->count() > 0 && !args->shape_search && !args->distance_search) {
      throw CLI::RequiresError("--tolerance", "--shape-search or --distance-search");
    }
  });
  sub->add_option("--distance-goal", args->distance_goal,
                  "Shape search: Hausdorff distance (% of the reference's diagonal) that shape steps may "
                  "reach and distance steps stop at; 0: never larger, reduced while the shape allows")
      ->default_val(0.0)
      ->check(non_negative_number())
      ->needs(shape_search);
  sub->add_flag("--json", args->json, "Print a JSON report on stdout");
  sub->add_flag("-q,--quiet", args->quiet, "No progress bar (the searches')");
  return [args] { return run_extract(*args); };
}

}  // namespace hpdsmt::cli
