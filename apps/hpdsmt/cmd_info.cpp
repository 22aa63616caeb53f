// SPDX-License-Identifier: GPL-3.0-or-later
// `hpdsmt info MESH [--json]`: topology and size of a mesh file.
#include <cstdio>
#include <iostream>
#include <memory>

#include "commands.h"
#include "hpdsmt/io/mesh_io.h"
#include "hpdsmt/mesh/validation.h"

namespace hpdsmt::cli {

namespace {

struct InfoArgs {
  std::string input;
  bool json = false;
};

nlohmann::json vec_json(const Vec3& v) { return nlohmann::json::array({v.x, v.y, v.z}); }

int run_info(const InfoArgs& args) {
  ReadReport read;
  const TriangleSoup soup = read_mesh(args.input, &read);
  const TopologyReport t = analyze_topology(soup);
  const std::vector<std::string> violations = t.contract_violations();

  if (args.json) {
    nlohmann::json j = report_header("info", args.input);
    j["format"] = read.format;
    j["polygons"] = read.polygons;
    j["polygons_triangulated"] = read.polygons_triangulated;
    j["welded_vertices"] = read.welded_vertices;
    j["vertices"] = t.vertices;
    j["used_vertices"] = t.used_vertices;
    j["isolated_vertices"] = t.isolated_vertices;
    j["triangles"] = t.triangles;
    j["edges"] = t.edges;
    j["components"] = t.components;
    j["boundary_edges"] = t.boundary_edges;
    j["boundary_loops"] = t.boundary_loops;
    j["non_manifold_edges"] = t.non_manifold_edges;
    j["non_manifold_vertices"] = t.non_manifold_vertices;
    j["degenerate_triangles"] = t.degenerate_triangles;
    j["duplicate_triangles"] = t.duplicate_triangles;
    j["inconsistent_edges"] = t.inconsistent_edges;
    j["consistently_oriented"] = t.consistently_oriented;
    j["euler_characteristic"] = t.euler_characteristic;
    j["genus"] = t.genus ? nlohmann::json(*t.genus) : nlohmann::json(nullptr);
    j["closed"] = t.closed;
    j["manifold"] = t.manifold;
    j["bbox"] = {{"min", vec_json(t.bbox_min)}, {"max", vec_json(t.bbox_max)}, {"diagonal", t.bbox_diagonal}};
    j["mean_edge_length"] = t.mean_edge_length;
    j["hpdsmt_input_ok"] = t.is_closed_connected_oriented_manifold();
    j["contract_violations"] = violations;
    print_json(j);
    return 0;
  }

  std::printf("file                   %s (%s)\n", args.input.c_str(), read.format.c_str());
  std::printf("vertices               %zu (%zu isolated)\n", t.vertices, t.isolated_vertices);
  std::printf("triangles              %zu", t.triangles);
  if (read.polygons_triangulated > 0) {
    std::printf(" (from %llu polygons, %llu triangulated)", static_cast<unsigned long long>(read.polygons),
                static_cast<unsigned long long>(read.polygons_triangulated));
  }
  std::printf("\n");
  std::printf("edges                  %zu\n", t.edges);
  std::printf("components             %zu\n", t.components);
  std::printf("boundary edges         %zu in %zu loops\n", t.boundary_edges, t.boundary_loops);
  std::printf("non-manifold edges     %zu\n", t.non_manifold_edges);
  std::printf("non-manifold vertices  %zu\n", t.non_manifold_vertices);
  std::printf("degenerate triangles   %zu\n", t.degenerate_triangles);
  std::printf("duplicate triangles    %zu\n", t.duplicate_triangles);
  std::printf("oriented consistently  %s\n", t.consistently_oriented ? "yes" : "no");
  std::printf("euler characteristic   %lld\n", t.euler_characteristic);
  if (t.genus) {
    std::printf("genus                  %lld\n", *t.genus);
  } else {
    std::printf("genus                  - (needs a closed connected oriented manifold)\n");
  }
  std::printf("closed                 %s\n", t.closed ? "yes" : "no");
  std::printf("manifold               %s\n", t.manifold ? "yes" : "no");
  std::printf("bounding box           [%g %g %g] - [%g %g %g], diagonal %g\n", t.bbox_min.x, t.bbox_min.y,
              t.bbox_min.z, t.bbox_max.x, t.bbox_max.y, t.bbox_max.z, t.bbox_diagonal);
  std::printf("mean edge length       %g\n", t.mean_edge_length);
  if (violations.empty()) {
    std::printf("hpdsmt input           ok (closed, connected, oriented 2-manifold)\n");
  } else {
    std::printf("hpdsmt input           refused by build:\n");
    for (const auto& v : violations) std::printf("  - %s\n", v.c_str());
    if (t.only_holes_violate()) {
      std::printf("  (build and sample take it with --fill-holes)\n");
    }
  }
  return 0;
}

}  // namespace

Runner add_info_command(CLI::App& app) {
  auto args = std::make_shared<InfoArgs>();
  CLI::App* sub = app.add_subcommand("info", "Report the size and topology of a mesh (OFF, OBJ, PLY, STL)");
  sub->add_option("mesh", args->input, "Input mesh file")->required()->check(CLI::ExistingFile);
  sub->add_flag("--json", args->json, "Print a JSON report on stdout");
  return [args] { return run_info(*args); };
}

}  // namespace hpdsmt::cli
