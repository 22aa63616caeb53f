// SPDX-License-Identifier: GPL-3.0-or-later
// `hpdsmt stats MESH [--reference REF] [--json]`: the measures of Table 1 and §5 of the paper.
#include <cstdio>
#include <memory>
#include <optional>

#include "commands.h"
#include "hpdsmt/io/mesh_io.h"
#include "hpdsmt/metrics/hausdorff.h"
#include "hpdsmt/metrics/quality_bounds.h"
#include "hpdsmt/metrics/triangle_quality.h"

namespace hpdsmt::cli {

namespace {

struct StatsArgs {
  std::string input;
  std::string reference;
  bool json = false;
  bool histograms = false;
  double ratio = 0.95;
  HausdorffOptions hausdorff;
};

nlohmann::json stats_json(const ScalarStats& s) {
  return {{"min", s.min}, {"max", s.max}, {"mean", s.mean}, {"sd", s.sd}, {"count", s.count}};
}

nlohmann::json histogram_json(const std::optional<Histogram>& h) {
  if (!h) return nullptr;
  return {{"lo", h->lo}, {"hi", h->hi}, {"counts", h->counts}};
}

nlohmann::json one_sided_json(const OneSidedDistance& d, double diagonal) {
  return {{"max", 100.0 * d.max / diagonal},
          {"mean", 100.0 * d.mean / diagonal},
          {"sd", 100.0 * d.sd / diagonal},
          {"samples", d.samples}};
}

int run_stats(const StatsArgs& args) {
  const TriangleSoup mesh = read_mesh(args.input);
  std::optional<TriangleSoup> reference;
  if (!args.reference.empty()) reference = read_mesh(args.reference);

  QualityOptions qopt;
  qopt.histograms = args.histograms;
  const QualityStats q = triangle_quality(mesh, qopt);
  const BoundViolations violations = count_bound_violations(mesh, args.ratio);
  std::optional<HausdorffResult> h;
  if (reference) h = hausdorff_distance(mesh, *reference, args.hausdorff);

  if (args.json) {
    nlohmann::json j = report_header("stats", args.input);
    j["triangles"] = q.triangles;
    j["degenerate_triangles"] = q.degenerate_triangles;
    j["min_angle"] = stats_json(q.min_angle);
    j["max_angle"] = stats_json(q.max_angle);
    j["aspect_ratio"] = stats_json(q.aspect_ratio);
    j["valence"] = stats_json(q.valence);
    j["share_min_angle_below_30"] = q.share_min_angle_below_30;
    if (args.histograms) {
      j["histograms"] = {{"min_angle", histogram_json(q.min_angle_histogram)},
                         {"max_angle", histogram_json(q.max_angle_histogram)},
                         {"aspect_ratio", histogram_json(q.aspect_ratio_histogram)}};
    }
    j["bounds"] = {{"ratio", args.ratio},
                   {"aspect_ratio_max", aspect_ratio_bound(args.ratio)},
                   {"min_angle", min_angle_bound_degrees(args.ratio)},
                   {"max_angle", max_angle_bound_degrees(args.ratio)},
                   {"paper_quoted_aspect_ratio", paper_quoted_aspect_ratio(args.ratio)},
                   {"violations",
                    {{"aspect_ratio", violations.above_aspect_ratio_bound},
                     {"min_angle", violations.below_min_angle_bound},
                     {"max_angle", violations.above_max_angle_bound}}}};
    if (h) {
      const double d = h->reference_diagonal;
      j["reference"] = args.reference;
      j["hausdorff"] = {{"max", 100.0 * h->max / d},
                        {"mean", 100.0 * h->mean / d},
                        {"sd", 100.0 * h->sd / d},
                        {"unit", "percent of the reference bounding-box diagonal"},
                        {"reference_diagonal", d},
                        {"absolute_max", h->max},
                        {"mesh_to_reference", one_sided_json(h->a_to_b, d)},
                        {"reference_to_mesh", one_sided_json(h->b_to_a, d)},
                        {"seed", args.hausdorff.seed}};
    }
    print_json(j);
    return 0;
  }

  std::printf("file               %s\n", args.input.c_str());
  std::printf("triangles          %zu (%zu degenerate)\n", q.triangles, q.degenerate_triangles);
  std::printf("                   %10s %10s %10s %10s\n", "min", "max", "mean", "sd");
  const auto row = [](const char* name, const ScalarStats& s) {
    std::printf("%-18s %10.4f %10.4f %10.4f %10.4f\n", name, s.min, s.max, s.mean, s.sd);
  };
  row("min angle (deg)", q.min_angle);
  row("max angle (deg)", q.max_angle);
  row("aspect ratio", q.aspect_ratio);
  row("valence", q.valence);
  std::printf("min angle < 30    %.4f %%\n", 100.0 * q.share_min_angle_below_30);
  std::printf("bounds (c = %.3g)  aspect <= %.4f, angles in [%.2f, %.2f] deg; violations: %zu aspect, %zu min "
              "angle, %zu max angle\n",
              args.ratio, aspect_ratio_bound(args.ratio), min_angle_bound_degrees(args.ratio),
              max_angle_bound_degrees(args.ratio), violations.above_aspect_ratio_bound, violations.below_min_angle_bound,
              violations.above_max_angle_bound);
  if (h) {
    const double d = h->reference_diagonal;
    std::printf("reference          %s (diagonal %g)\n", args.reference.c_str(), d);
    std::printf("hausdorff          max %.4f %%, mean %.4f %%, sd %.4f %% of the diagonal\n", 100.0 * h->max / d,
                100.0 * h->mean / d, 100.0 * h->sd / d);
    std::printf("  mesh -> ref      max %.4f %%, mean %.4f %%\n", 100.0 * h->a_to_b.max / d,
                100.0 * h->a_to_b.mean / d);
    std::printf("  ref -> mesh      max %.4f %%, mean %.4f %%\n", 100.0 * h->b_to_a.max / d,
                100.0 * h->b_to_a.mean / d);
  }
  return 0;
}

}  // namespace

Runner add_stats_command(CLI::App& app) {
  auto args = std::make_shared<StatsArgs>();
  CLI::App* sub = app.add_subcommand("stats", "Triangle quality, valence and (with --reference) Hausdorff distance");
  sub->add_option("mesh", args->input, "Mesh to measure")->required()->check(CLI::ExistingFile);
  sub->add_option("--reference", args->reference, "Reference mesh for the two-sided Hausdorff distance")
      ->check(CLI::ExistingFile);
  sub->add_option("--ratio", args->ratio, "Radius ratio c whose shape bounds are reported")
      ->default_val(0.95)
      ->check(CLI::Range(0.05, 1.0));
  sub->add_option("--seed", args->hausdorff.seed, "Seed of the Hausdorff surface sampling")->default_val(1);
  sub->add_option("--density", args->hausdorff.samples_per_unit_area,
                  "Hausdorff samples per unit area (0: automatic, at least --min-samples per mesh)")
      ->default_val(0.0)
      ->check(non_negative_number());
  sub->add_option("--min-samples", args->hausdorff.min_samples, "Minimum Hausdorff samples per mesh")
      ->default_val(200000);
  sub->add_flag("--histograms", args->histograms, "Include angle and aspect-ratio histograms (JSON)");
  sub->add_flag("--json", args->json, "Print a JSON report on stdout");
  return [args] { return run_stats(*args); };
}

}  // namespace hpdsmt::cli
