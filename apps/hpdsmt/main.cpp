// SPDX-License-Identifier: GPL-3.0-or-later
// hpdsmt: build multi-triangulations with provably well-shaped triangles and extract
// adaptive meshes from them. This file only wires the subcommands and maps errors to
// exit codes: 0 success, 1 bad input or failed run, 2 usage error.
#include <cmath>
#include <cstdio>
#include <exception>
#include <iostream>
#include <map>
#include <string>
#include <vector>

#include "commands.h"
#include "hpdsmt/mesh/exceptions.h"
#include "hpdsmt/mesh/hole_filling.h"
#include "hpdsmt/sampling/poisson_disk.h"
#include "hpdsmt/util/hash.h"
#include "hpdsmt/util/memory.h"
#include "hpdsmt/version.h"

namespace hpdsmt::cli {

nlohmann::json report_header(const std::string& command, const std::string& input_file) {
  nlohmann::json j;
  j["tool"] = "hpdsmt";
  j["version"] = version_string;
  j["command"] = command;
  j["input"] = input_file;
  j["input_hash_fnv1a64"] = file_hash_hex(input_file);
  return j;
}

void print_json(const nlohmann::json& j) { std::cout << j.dump(2) << '\n'; }

namespace {
CLI::Validator number_check(bool zero_allowed) {
  return {[zero_allowed](std::string& text) -> std::string {
            double value = 0.0;
            std::size_t used = 0;
            try {
              value = std::stod(text, &used);
            } catch (const std::exception&) {
              used = 0;
            }
            const bool ok = used == text.size() && std::isfinite(value) && (zero_allowed ? value >= 0.0 : value > 0.0);
            if (ok) return {};
            return std::string("must be ") + (zero_allowed ? "a number >= 0" : "a positive number") + ", not " + text;
          },
          zero_allowed ? "NONNEGATIVE" : "POSITIVE", zero_allowed ? "NONNEGATIVE" : "POSITIVE"};
}
}  // namespace

CLI::Validator positive_number() { return number_check(false); }
CLI::Validator non_negative_number() { return number_check(true); }

void add_void_filling_option(CLI::App& command, VoidFilling& value) {
  std::map<std::string, VoidFilling> names;
  for (const VoidFilling v : {VoidFilling::fragments, VoidFilling::exact}) names.emplace(void_filling_name(v), v);
  command
      .add_option("--void-filling", value,
                  "How each level finds its uncovered area for the darts: exact (the exact uncovered pieces "
                  "of each face; the default) or fragments (split the uncovered faces 1-to-4: slower, "
                  "other samples with the same properties; docs/sampling.md)")
      ->transform(CLI::CheckedTransformer(names, CLI::ignore_case))
      ->default_str(void_filling_name(SamplingOptions{}.void_filling));
}

void add_fill_holes_flag(CLI::App& command, bool& flag) {
  command.add_flag(
      "--fill-holes", flag,
      "Fill the holes of an open input first (CGAL: minimal-area triangulation of each boundary loop, "
      "refined and faired; docs/hole-filling.md) instead of refusing it");
}

nlohmann::json hole_filling_json(const HoleFillingReport& report) {
  nlohmann::json holes = nlohmann::json::array();
  for (const FilledHole& h : report.holes) {
    holes.push_back({{"boundary_edges", h.boundary_edges},
                     {"first_vertex", h.first_vertex},
                     {"faces_added", h.faces_added},
                     {"vertices_added", h.vertices_added},
                     {"faired", h.faired}});
  }
  return {{"holes", report.holes.size()},
          {"faces_added", report.faces_added()},
          {"vertices_added", report.vertices_added()},
          {"per_hole", holes}};
}

void print_hole_filling(const HoleFillingReport& report) {
  if (report.holes.empty()) return;
  std::size_t edges = 0;
  for (const FilledHole& h : report.holes) edges += h.boundary_edges;
  std::printf("filled %zu holes (%zu boundary edges): %zu triangles and %zu vertices added\n",
              report.holes.size(), edges, report.faces_added(), report.vertices_added());
}

}  // namespace hpdsmt::cli

namespace {

int run(int argc, char** argv) {
  CLI::App app{"hpdsmt: hierarchical Poisson disk sampling multi-triangulations of closed surfaces.\n"
               "Adaptive meshes with provably well-shaped triangles and bounded Hausdorff distance."};
  app.set_version_flag("--version", std::string("hpdsmt ") + hpdsmt::version_string);
  app.require_subcommand(1);
  std::vector<std::pair<CLI::App*, hpdsmt::cli::Runner>> commands;
  const auto add = [&](hpdsmt::cli::Runner (*factory)(CLI::App&)) {
    const std::size_t before = app.get_subcommands({}).size();
    hpdsmt::cli::Runner run = factory(app);
    commands.emplace_back(app.get_subcommands({})[before], std::move(run));
  };
  add(&hpdsmt::cli::add_info_command);
  add(&hpdsmt::cli::add_stats_command);
  add(&hpdsmt::cli::add_sample_command);
  add(&hpdsmt::cli::add_build_command);
  add(&hpdsmt::cli::add_extract_command);
  add(&hpdsmt::cli::add_param_command);

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : 2;
  }
  try {
    for (auto& [sub, runner] : commands) {
      if (sub->parsed()) return runner();
    }
  } catch (const hpdsmt::Error& e) {
    std::cerr << "hpdsmt: error: " << e.what() << '\n';
    return 1;
  } catch (const std::bad_alloc&) {
    std::cerr << "hpdsmt: error: out of memory\n";
    return 1;
  } catch (const std::exception& e) {
    std::cerr << "hpdsmt: internal error: " << e.what() << '\n';
    return 1;
  }
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  hpdsmt::use_huge_pages(argv);  // may re-execute the program once, before anything else
  try {
    return run(argc, argv);
  } catch (...) {
    std::cerr << "hpdsmt: internal error\n";
    return 1;
  }
}
