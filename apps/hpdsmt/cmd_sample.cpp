// SPDX-License-Identifier: GPL-3.0-or-later
// `hpdsmt sample MESH -o SAMPLES.ply`: the hierarchical localized restricted Poisson disk
// sampling (issue 3, §4.1-§6.3 of the paper).
#include <cmath>
#include <cstdio>
#include <memory>

#include "commands.h"
#include "hpdsmt/io/load_surface.h"
#include "hpdsmt/io/mesh_io.h"
#include "hpdsmt/sampling/blue_noise.h"
#include "hpdsmt/sampling/poisson_disk.h"
#include "progress_bar.h"

namespace hpdsmt::cli {

namespace {

struct SampleArgs {
  std::string input;
  std::string output;
  SamplingOptions options;
  bool fill_holes = false;
  bool json = false;
  bool quiet = false;
};

nlohmann::json finite_or_null(double x) { return std::isfinite(x) ? nlohmann::json(x) : nlohmann::json(nullptr); }

int run_sample(SampleArgs& args) {
  const LoadedSurface surface = load_closed_surface(args.input, args.fill_holes);
  const TriangleMesh& mesh = surface.mesh;
  ProgressBar bar(!args.quiet);
  args.options.progress = bar.callback();
  const SamplingResult r = naming_input(args.input, [&] { return sample_hierarchy(mesh, args.options); });
  bar.finish();

  // One PLY vertex per sample, graded order, coarse to fine.
  TriangleSoup cloud;
  cloud.points.reserve(r.samples.size());
  WriteOptions props;
  const auto property = [&](const char* name, bool as_int) -> std::vector<double>& {
    props.vertex_properties.push_back({name, {}, as_int});
    props.vertex_properties.back().values.reserve(r.samples.size());
    return props.vertex_properties.back().values;
  };
  props.vertex_properties.reserve(7);
  auto& level = property("level", true);
  auto& radius = property("radius", false);
  auto& alpha = property("alpha", false);
  auto& beta = property("beta", false);
  auto& face = property("face", true);
  auto& u = property("u", false);
  auto& v = property("v", false);
  for (const Sample& s : r.samples) {
    cloud.points.push_back(s.position);
    level.push_back(s.level);
    radius.push_back(s.radius);
    alpha.push_back(s.alpha);
    beta.push_back(s.beta);
    face.push_back(s.where.face);
    u.push_back(s.where.u);
    v.push_back(s.where.v);
  }
  write_ply(cloud, args.output, props);

  double area = 0.0;
  for (Face f : mesh.faces()) area += face_area(mesh, f);
  std::vector<Vec3> finest;
  finest.reserve(r.samples.size());
  for (const Sample& s : r.samples) finest.push_back(s.position);
  const BlueNoiseStats noise = blue_noise_stats(finest, r.finest_radius, area);

  if (args.json) {
    nlohmann::json j = report_header("sample", args.input);
    j["output"] = args.output;
    j["options"] = {{"ratio", args.options.ratio},
                    {"finest_radius", args.options.finest_radius},
                    {"coarsest_radius", args.options.coarsest_radius},
                    {"coarsest_samples", args.options.coarsest_samples},
                    {"seed", args.options.seed},
                    {"sample_budget", args.options.sample_budget},
                    {"force", args.options.force},
                    {"void_filling", void_filling_name(args.options.void_filling)},
                    {"fill_holes", args.fill_holes}};
    if (args.fill_holes) j["hole_filling"] = hole_filling_json(surface.holes);
    j["samples"] = r.samples.size();
    j["levels"] = r.levels.size();
    j["finest_radius"] = r.finest_radius;
    j["coarsest_radius"] = r.coarsest_radius;
    j["lfs"] = {{"min", r.lfs_min}, {"median", r.lfs_median}};
    nlohmann::json levels = nlohmann::json::array();
    for (const SamplingLevel& l : r.levels) {
      levels.push_back({{"level", l.level},
                        {"radius", l.radius},
                        {"covering_radius", l.covering_radius},
                        {"samples", l.total},
                        {"added", l.added},
                        {"darts", l.darts},
                        {"rejected_darts", l.rejected_darts},
                        {"blocked_fragments", l.blocked_fragments},
                        {"unresolved_fragments", l.unresolved_fragments},
                        {"ungraded", l.ungraded},
                        {"close_pairs", l.close_pairs},
                        {"misplaced_pairs", l.misplaced_pairs},
                        {"seconds", l.seconds}});
    }
    j["per_level"] = levels;
    j["blue_noise_finest_level"] = {{"radius", noise.radius},
                                    {"min_nn_over_r", noise.min_nn},
                                    {"mean_nn_over_r", noise.mean_nn},
                                    {"bin_width_over_r", noise.bin_width},
                                    {"nn_histogram", noise.nn_histogram},
                                    {"radial_distribution", noise.radial_distribution},
                                    {"euclidean_pairs_closer_than_r", noise.pairs_closer_than_r}};
    j["timings"] = {{"lfs", r.seconds_lfs}, {"sampling", r.seconds_sampling}, {"grading", r.seconds_grading}};
    j["first_sample_beta"] = finite_or_null(r.samples.empty() ? 0.0 : r.samples.front().beta);
    print_json(j);
    return 0;
  }
  print_hole_filling(surface.holes);
  std::printf("%zu samples in %zu levels, radii %.6g (level 1) .. %.6g (level %zu), ratio %.3g\n",
              r.samples.size(), r.levels.size(), r.coarsest_radius, r.finest_radius, r.levels.size(), r.ratio);
  if (r.lfs_min > 0.0) std::printf("local feature size at the vertices: min %.6g, median %.6g\n", r.lfs_min, r.lfs_median);
  std::size_t blocked = 0;
  std::size_t unresolved = 0;
  std::size_t misplaced = 0;
  std::size_t misplaced_levels = 0;
  for (const SamplingLevel& l : r.levels) {
    blocked += l.blocked_fragments;
    unresolved += l.unresolved_fragments;
    misplaced += l.misplaced_pairs;
    misplaced_levels += l.misplaced_pairs > 0 ? 1 : 0;
  }
  std::printf("misplaced pairs %zu over %zu of %zu levels (finest level: %zu)\n", misplaced, misplaced_levels,
              r.levels.size(), r.levels.empty() ? std::size_t{0} : r.levels.back().misplaced_pairs);
  std::printf("blocked fragments %zu, unresolved fragments %zu; nearest neighbour / r: min %.3f, mean %.3f\n",
              blocked, unresolved, noise.min_nn, noise.mean_nn);
  std::printf("time: lfs %.3f s, sampling %.3f s, grading %.3f s\nwrote %s\n", r.seconds_lfs, r.seconds_sampling,
              r.seconds_grading, args.output.c_str());
  return 0;
}

}  // namespace

Runner add_sample_command(CLI::App& app) {
  auto args = std::make_shared<SampleArgs>();
  CLI::App* sub = app.add_subcommand(
      "sample", "Hierarchical localized restricted Poisson disk sampling of a closed mesh (graded, coarse to fine)");
  sub->add_option("mesh", args->input, "Input closed mesh")->required()->check(CLI::ExistingFile);
  sub->add_option("-o,--output", args->output, "Output PLY: x y z level radius alpha beta face u v")->required();
  sub->add_option("--ratio", args->options.ratio, "Radius ratio c between levels")
      ->default_val(SamplingOptions{}.ratio)
      ->check(CLI::Range(0.5, 0.99));
  sub->add_option("--finest-radius", args->options.finest_radius,
                  "Finest radius r_h (0: smallest local feature size at the vertices)")
      ->default_val(0.0)
      ->check(non_negative_number());
  sub->add_option("--coarsest-radius", args->options.coarsest_radius,
                  "Coarsest radius r_1 (0: from --coarsest-samples)")
      ->default_val(0.0)
      ->check(non_negative_number());
  sub->add_option("--coarsest-samples", args->options.coarsest_samples,
                  "About how many samples the coarsest level has")
      ->default_val(SamplingOptions{}.coarsest_samples)
      ->check(positive_number());
  sub->add_option("--seed", args->options.seed, "Random seed")->default_val(SamplingOptions{}.seed);
  sub->add_option("--budget", args->options.sample_budget,
                  "Refuse a finest level of more than BUDGET x input vertices samples")
      ->default_val(SamplingOptions{}.sample_budget)
      ->check(positive_number());
  sub->add_flag("--force", args->options.force, "Sample even over the budget");
  add_void_filling_option(*sub, args->options.void_filling);
  add_fill_holes_flag(*sub, args->fill_holes);
  sub->add_flag("--json", args->json, "Print a JSON report on stdout");
  sub->add_flag("-q,--quiet", args->quiet, "No progress bar");
  return [args] { return run_sample(*args); };
}

}  // namespace hpdsmt::cli
