// SPDX-License-Identifier: GPL-3.0-or-later
// `hpdsmt build MESH -o MODEL.hmt`: sampling, initial mesh, dense mesh and Algorithm 1 (issue 4).
#include <tbb/global_control.h>
#include <tbb/parallel_invoke.h>

#include <cstdio>
#include <memory>

#include "commands.h"
#include "hpdsmt/io/load_surface.h"
#include "hpdsmt/mesh/exceptions.h"
#include "hpdsmt/mt/build_mt.h"
#include "hpdsmt/metrics/triangle_quality.h"
#include "hpdsmt/mt/hmt_file.h"
#include "hpdsmt/util/hash.h"
#include "hpdsmt/util/memory.h"
#include "hpdsmt/version.h"
#include "progress_bar.h"

namespace hpdsmt::cli {

namespace {

struct BuildArgs {
  std::string input;
  std::string output;
  SamplingOptions sampling;
  BuildOptions build;
  int threads = 0;
  bool fill_holes = false;
  bool json = false;
  bool quiet = false;
};

int run_build(BuildArgs& args) {
  // Refuse a bad input before any work (load_closed_surface names the problems).
  const LoadedSurface surface = load_closed_surface(args.input, args.fill_holes);
  std::unique_ptr<tbb::global_control> threads;
  if (args.threads > 0) {
    threads = std::make_unique<tbb::global_control>(tbb::global_control::max_allowed_parallelism,
                                                    static_cast<std::size_t>(args.threads));
  }
  ProgressBar bar(!args.quiet);
  args.sampling.progress = bar.callback();
  // The misplaced pairs are a diagnostic of `hpdsmt sample`; nothing of the MT reads them.
  args.sampling.count_misplaced_pairs = false;
  args.build.progress = bar.callback();
  (void)reset_peak_rss();
  const SamplingResult sampling =
      naming_input(args.input, [&] { return sample_hierarchy(surface.mesh, args.sampling); });
  const std::size_t peak_sampling = peak_rss_bytes();
  BuildResult built = naming_input(args.input, [&] { return build_mt(surface.mesh, sampling, args.build); });
  bar.finish();
  const std::string problem = check_mt(built.mt);
  if (!problem.empty()) throw hpdsmt::Error("the MT failed its own check: " + problem);

  const BuildStats& s = built.stats;
  nlohmann::json meta = report_header("build", args.input);
  meta["options"] = {{"ratio", args.sampling.ratio},
                     {"finest_radius", args.sampling.finest_radius},
                     {"seed", args.sampling.seed},
                     {"void_filling", void_filling_name(args.sampling.void_filling)},
                     {"enforce_shape_bound", args.build.enforce_shape_bound},
                     {"dense_steps", args.build.dense_subdivisions},
                     {"refinement_levels", args.build.refinement_levels},
                     {"recovery_rounds", args.build.topology_recovery_rounds},
                     {"root_repair_rounds", args.build.root_repair_rounds},
                     {"conflicts_stay_in_clustering", args.build.conflicts_stay_in_clustering},
                     {"retry_kept", args.build.retry_kept},
                     {"fill_holes", args.fill_holes}};
  if (args.fill_holes) meta["hole_filling"] = hole_filling_json(surface.holes);
  meta["initial_mesh"] = s.initial_from_clustering ? "LRDC of the dense clustering (D_h)" : "restricted Delaunay";
  meta["finest_radius"] = sampling.finest_radius;
  meta["coarsest_radius"] = sampling.coarsest_radius;
  meta["levels"] = sampling.levels.size();
  meta["samples"] = s.samples;
  meta["topology_recovery"] = {{"levels_added", s.recovery_rounds},
                               {"points_inserted", s.recovery_inserted},
                               {"reoriented_triangles", s.reoriented_triangles}};
  meta["root_repair"] = {{"outside_bounds_before", s.root_outside_bounds_before},
                         {"dropped_samples", s.root_dropped_samples},
                         {"outside_bounds_after", s.root_outside_bounds_after}};
  meta["removed"] = s.removed;
  meta["removed_on_retry"] = s.removed_on_retry;
  meta["kept"] = {{"mismatch", s.kept_mismatch},
                  {"not_disk", s.kept_not_disk},
                  {"topology", s.kept_topology},
                  {"shape", s.kept_shape}};
  {
    // Over every triangle the MT holds (each appears in some front).
    TriangleSoup all;
    for (const MtSample& x : built.mt.samples) all.points.push_back(x.position);
    for (const MtTriangle& t : built.mt.triangles) all.triangles.push_back(t.vertices);
    BoundViolations v;
    QualityStats quality;
    tbb::parallel_invoke([&] { v = count_bound_violations(all, args.sampling.ratio); },
                         [&] { quality = triangle_quality(all); });
    meta["mt_quality"] = {{"triangles", v.triangles},
                          {"violating_triangles", v.violating_triangles},
                          {"above_aspect_ratio_bound", v.above_aspect_ratio_bound},
                          {"below_min_angle_bound", v.below_min_angle_bound},
                          {"above_max_angle_bound", v.above_max_angle_bound},
                          {"share_min_angle_below_30", quality.share_min_angle_below_30}};
  }
  meta["nodes"] = built.mt.nodes.size();
  meta["arcs"] = built.mt.arcs.size();
  meta["triangles"] = built.mt.triangles.size();
  meta["root_triangles"] = s.root_triangles;
  meta["drain_triangles"] = s.drain_triangles;
  meta["dense"] = {{"vertices", s.dense_vertices},
                   {"triangles", s.dense_triangles},
                   {"vertices_after_refinement", s.dense_vertices_final},
                   {"triangles_after_refinement", s.dense_triangles_final}};
  meta["cluster_refinement"] = {{"steps", s.refinements},
                                {"removals_refined", s.refined_removals},
                                {"removals_rescued", s.rescued_by_refinement},
                                {"faces_refined", s.refined_faces}};
  // The file's metadata holds only what the input, options and seed determine, so that the same
  // build writes the same bytes; timings and memory go to the report alone.
  built.mt.metadata_json = meta.dump();
  // These depend on the threads (the MT does not), so they are not in the file.
  meta["decimation_side_by_side"] = {{"steps", s.steps_side_by_side}, {"deferred", s.steps_deferred}};
  meta["timings"] = {{"lfs", sampling.seconds_lfs},
                     {"sampling", sampling.seconds_sampling},
                     {"grading", sampling.seconds_grading},
                     {"initial_mesh", s.seconds_initial},
                     {"dense_mesh", s.seconds_dense},
                     {"decimation", s.seconds_decimation}};
  constexpr double mib = 1024.0 * 1024.0;
  meta["peak_memory_mib"] = {{"sampling", static_cast<double>(peak_sampling) / mib},
                             {"initial_mesh", static_cast<double>(s.peak_bytes_initial) / mib},
                             {"dense_mesh", static_cast<double>(s.peak_bytes_dense) / mib},
                             {"decimation", static_cast<double>(s.peak_bytes_decimation) / mib}};
  write_hmt(built.mt, args.output);

  if (args.json) {
    meta["output"] = args.output;
    print_json(meta);
    return 0;
  }
  print_hole_filling(surface.holes);
  // Algorithm 1 tries every sample but the first (w = h down to 2).
  std::printf("%zu samples in %zu levels (r %.6g .. %.6g); removed %zu (%zu on a retry), kept %zu besides "
              "the first sample (mismatch %zu, not a disk %zu, topology %zu, shape %zu)\n",
              s.samples, sampling.levels.size(), sampling.coarsest_radius, sampling.finest_radius, s.removed,
              s.removed_on_retry,
              s.kept(), s.kept_mismatch, s.kept_not_disk,
              s.kept_topology, s.kept_shape);
  if (s.root_outside_bounds_before > 0) {
    std::printf("root repair: RDT of the finest level had %zu triangles outside the shape bounds; %zu finest-level "
                "samples dropped, %zu left\n",
                s.root_outside_bounds_before, s.root_dropped_samples, s.root_outside_bounds_after);
  }
  std::printf("MT: %zu nodes, %zu arcs, %zu triangles; root %zu triangles, drain %zu triangles\n",
              built.mt.nodes.size(), built.mt.arcs.size(), built.mt.triangles.size(), s.root_triangles,
              s.drain_triangles);
  std::printf("cluster refinement: %zu steps, %zu of %zu refined removals rescued; dense mesh %zu -> %zu triangles\n",
              s.refinements, s.rescued_by_refinement, s.refined_removals, s.dense_triangles, s.dense_triangles_final);
  if (s.steps_side_by_side > 0) {
    std::printf("decimation: %zu of %zu steps side by side (%zu deferred)\n", s.steps_side_by_side,
                s.samples > 0 ? s.samples - 1 : 0, s.steps_deferred);
  }
  std::printf("time: sampling %.2f s, initial mesh %.2f s, dense mesh %.2f s, decimation %.2f s\n",
              sampling.seconds_lfs + sampling.seconds_sampling + sampling.seconds_grading, s.seconds_initial,
              s.seconds_dense, s.seconds_decimation);
  std::printf("peak memory: sampling %.0f MiB, initial mesh %.0f MiB, dense mesh %.0f MiB, decimation %.0f MiB\n",
              static_cast<double>(peak_sampling) / mib, static_cast<double>(s.peak_bytes_initial) / mib,
              static_cast<double>(s.peak_bytes_dense) / mib, static_cast<double>(s.peak_bytes_decimation) / mib);
  std::printf("wrote %s\n", args.output.c_str());
  return 0;
}

}  // namespace

Runner add_build_command(CLI::App& app) {
  auto args = std::make_shared<BuildArgs>();
  CLI::App* sub = app.add_subcommand("build", "Build the HPDS-MT of a closed mesh into an .hmt file");
  sub->add_option("mesh", args->input, "Input closed mesh")->required()->check(CLI::ExistingFile);
  sub->add_option("-o,--output", args->output, "Output .hmt file")->required();
  sub->add_option("--ratio", args->sampling.ratio, "Radius ratio c between levels")
      ->default_val(SamplingOptions{}.ratio)
      ->check(CLI::Range(0.5, 0.99));
  sub->add_option("--finest-radius", args->sampling.finest_radius,
                  "Finest radius r_h (0: smallest local feature size at the vertices)")
      ->default_val(0.0)
      ->check(non_negative_number());
  sub->add_option("--seed", args->sampling.seed, "Random seed")->default_val(SamplingOptions{}.seed);
  add_void_filling_option(*sub, args->sampling.void_filling);
  sub->add_option("--dense-steps", args->build.dense_subdivisions,
                  "sqrt3 steps from T_0 to the dense mesh (2 as in the paper; 4 resolves the Voronoi cells "
                  "better: smaller drain, about 10x slower)")
      ->default_val(BuildOptions{}.dense_subdivisions)
      ->check(CLI::Range(1, 6));
  sub->add_flag("!--no-shape-bound", args->build.enforce_shape_bound,
                "Accept removals whose new triangles break the bounds of Proposition 4 (for experiments)");
  sub->add_option("--recovery-rounds", args->build.topology_recovery_rounds,
                  "Finer levels topology recovery may add when the finest level's restricted Delaunay "
                  "triangulation is not homeomorphic to the input (0: refuse such an input)")
      ->default_val(BuildOptions{}.topology_recovery_rounds)
      ->check(CLI::Range(0, 32));
  sub->add_option("--root-repair-rounds", args->build.root_repair_rounds,
                  "Rounds of dropping finest-level samples at which the finest level's restricted Delaunay "
                  "triangulation breaks the shape bounds (sharp creases; 0: keep them all)")
      ->default_val(BuildOptions{}.root_repair_rounds)
      ->check(CLI::Range(0, 16));
  sub->add_option("--refinement-levels", args->build.refinement_levels,
                  "n_r: cluster refinement steps allowed per removal (§6.4.1; 0: none)")
      ->default_val(BuildOptions{}.refinement_levels)
      ->check(CLI::Range(0, 8));
  sub->add_flag("!--conflicts-leave-clustering", args->build.conflicts_stay_in_clustering,
                "The paper's literal Algorithm 1: a vertex that cannot be removed leaves the Voronoi clustering "
                "D anyway, so its neighbours fail cond_1 (a larger drain)");
  sub->add_flag("!--no-retry-kept", args->build.retry_kept,
                "Do not try the refused vertices again after each level (then a refusal at a fine level "
                "stays for good, and its neighbours are often refused in turn)");
  sub->add_option("--threads", args->threads, "Worker threads (0: all cores)")->default_val(0)->check(non_negative_number());
  add_fill_holes_flag(*sub, args->fill_holes);
  sub->add_flag("--json", args->json, "Print a JSON report on stdout");
  sub->add_flag("-q,--quiet", args->quiet, "No progress bar");
  return [args] { return run_build(*args); };
}

}  // namespace hpdsmt::cli
