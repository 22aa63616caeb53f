// SPDX-License-Identifier: GPL-3.0-or-later
// The subcommands of the hpdsmt tool. Each registers its flags (mapping one-to-one onto a
// library Options struct) and returns the callback that runs it; main() turns exceptions
// into exit codes.
#pragma once

#include <CLI/CLI.hpp>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <utility>

#include "hpdsmt/mesh/exceptions.h"

namespace hpdsmt::cli {

using Runner = std::function<int()>;

Runner add_info_command(CLI::App& app);
Runner add_stats_command(CLI::App& app);
Runner add_sample_command(CLI::App& app);
Runner add_build_command(CLI::App& app);
Runner add_extract_command(CLI::App& app);
Runner add_param_command(CLI::App& app);

/// Fields every --json report carries: tool version and the input's hash.
nlohmann::json report_header(const std::string& command, const std::string& input_file);

/// Runs f(); a TopologyError or InvalidArgument it throws (an input the algorithm refuses)
/// comes out with the input file named first.
template <class F>
auto naming_input(const std::string& file, F&& f) -> decltype(std::forward<F>(f)()) {
  try {
    return std::forward<F>(f)();
  } catch (const TopologyError& e) {
    throw TopologyError(file + ": " + e.what());
  } catch (const InvalidArgument& e) {
    throw InvalidArgument(file + ": " + e.what());
  }
}

/// Number checks whose messages say what is wanted ("must be a positive number, not 0"),
/// where CLI11's PositiveNumber prints the whole double range.
CLI::Validator positive_number();
CLI::Validator non_negative_number();

/// Prints JSON to stdout with a trailing newline.
void print_json(const nlohmann::json& j);

}  // namespace hpdsmt::cli

namespace hpdsmt {
struct HoleFillingReport;
enum class VoidFilling;
}

namespace hpdsmt::cli {

/// `--void-filling fragments|exact` for the commands that sample.
void add_void_filling_option(CLI::App& command, VoidFilling& value);
/// `--fill-holes` for the commands that read a closed surface.
void add_fill_holes_flag(CLI::App& command, bool& flag);
/// The holes filled, for --json reports and the .hmt metadata.
nlohmann::json hole_filling_json(const HoleFillingReport& report);
/// One line on stdout when holes were filled.
void print_hole_filling(const HoleFillingReport& report);

}  // namespace hpdsmt::cli
