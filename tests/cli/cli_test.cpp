// SPDX-License-Identifier: GPL-3.0-or-later
// The hpdsmt executable end to end: help, reports on real meshes, errors on broken files.
#include <gtest/gtest.h>

#include <unistd.h>

#include <array>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "hpdsmt/io/mesh_io.h"
#include "hpdsmt/mesh/validation.h"
#include "hpdsmt/mt/build_mt.h"
#include "hpdsmt/sampling/poisson_disk.h"
#include "test_paths.h"

namespace {

struct RunResult {
  int exit_code = -1;
  std::string out, err;
};

using hpdsmt::test::read_file;

// `env`: variable assignments put before the command ("NAME=value ").
RunResult run(const std::string& args, const std::string& env = "") {
  static int counter = 0;
  const std::filesystem::path dir = std::filesystem::path(HPDSMT_TEST_TMP_DIR) / "cli_runs";
  std::filesystem::create_directories(dir);
  // ctest runs tests as parallel processes: the pid keeps their files apart.
  const std::string stem =
      (dir / ("run" + std::to_string(getpid()) + "_" + std::to_string(++counter))).string();
  const std::string cmd =
      env + "\"" + HPDSMT_CLI_PATH + "\" " + args + " >\"" + stem + ".out\" 2>\"" + stem + ".err\"";
  const int status = std::system(cmd.c_str());
  RunResult r;
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  r.out = read_file(stem + ".out");
  r.err = read_file(stem + ".err");
  return r;
}

std::string quoted(const std::filesystem::path& p) {
  std::string q(1, '"');  // appended piecewise: GCC 12 warns (-Wrestrict) on "\"" + s + "\""
  q += p.string();
  q += '"';
  return q;
}

using hpdsmt::test::write_file;

const std::filesystem::path default_mesh = std::filesystem::path(HPDSMT_SOURCE_DIR) / "data" / "trefoil.off";

}  // namespace

TEST(Cli, HelpForEveryCommand) {
  for (const char* cmd : {"--help", "info --help", "stats --help", "sample --help", "build --help", "extract --help"}) {
    const RunResult r = run(cmd);
    EXPECT_EQ(r.exit_code, 0) << cmd;
    EXPECT_NE(r.out.find("Usage"), std::string::npos) << cmd << ": " << r.out;
  }
  const RunResult none = run("");
  EXPECT_NE(none.exit_code, 0);
  const RunResult bad = run("info --no-such-flag x");
  EXPECT_EQ(bad.exit_code, 2);
}

TEST(Cli, InfoOnTheDefaultMesh) {
  const RunResult r = run("info --json " + quoted(default_mesh));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  // The trefoil tube of scripts/make_trefoil.py: 160 x 12 grid of quads, genus 1.
  EXPECT_EQ(j["vertices"], 1920);
  EXPECT_EQ(j["triangles"], 3840);
  EXPECT_EQ(j["genus"], 1);
  EXPECT_EQ(j["euler_characteristic"], 0);
  EXPECT_EQ(j["closed"], true);
  EXPECT_EQ(j["manifold"], true);
  EXPECT_EQ(j["components"], 1);
  EXPECT_EQ(j["boundary_edges"], 0);
  EXPECT_EQ(j["hpdsmt_input_ok"], true);
  EXPECT_EQ(j["input_hash_fnv1a64"].get<std::string>().size(), 16u);

  const RunResult text = run("info " + quoted(default_mesh));
  ASSERT_EQ(text.exit_code, 0);
  EXPECT_NE(text.out.find("genus                  1"), std::string::npos) << text.out;
}

// The known properties of every shared mesh, as listed in ../shared/data/README.md.
struct KnownMesh {
  const char* file;
  long long vertices;
  long long triangles;  // -1: do not check (polygonal file)
  int genus;            // -1: open, no genus
  bool closed;
  long long boundary_edges;
};

class CliSharedMeshes : public ::testing::TestWithParam<KnownMesh> {};

TEST_P(CliSharedMeshes, InfoMatchesTheDataReadme) {
  const KnownMesh& k = GetParam();
  HPDSMT_REQUIRE_DATA(path, k.file);
  const RunResult r = run("info --json " + quoted(path));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["vertices"], k.vertices);
  if (k.triangles >= 0) {
    EXPECT_EQ(j["triangles"], k.triangles);
  }
  EXPECT_EQ(j["closed"], k.closed);
  EXPECT_EQ(j["boundary_edges"], k.boundary_edges);
  EXPECT_EQ(j["components"], 1);
  EXPECT_EQ(j["manifold"], true);
  if (k.genus >= 0) {
    EXPECT_EQ(j["genus"], k.genus);
    EXPECT_EQ(j["euler_characteristic"], 2 - 2 * k.genus);
    EXPECT_EQ(j["hpdsmt_input_ok"], true);
  } else {
    EXPECT_TRUE(j["genus"].is_null());
    EXPECT_EQ(j["hpdsmt_input_ok"], false);
    EXPECT_FALSE(j["contract_violations"].empty());
  }
}

INSTANTIATE_TEST_SUITE_P(DataReadme, CliSharedMeshes,
                         ::testing::Values(KnownMesh{"bunny00.off", 37706, 75408, 0, true, 0},
                                           KnownMesh{"kitten.off", 2500, 5000, 1, true, 0},
                                           KnownMesh{"fertility.off", 4494, 9000, 4, true, 0},
                                           KnownMesh{"fertility-dual-polygons.off", 3730, -1, 4, true, 0},
                                           KnownMesh{"ChineseDragon-10kv.off", 10000, 19994, -1, false, 6},
                                           KnownMesh{"elephant.off", 2775, 5558, 3, true, 0},
                                           KnownMesh{"armadillo.off", 26002, 52000, 0, true, 0},
                                           KnownMesh{"spot.obj", 2930, 5856, 0, true, 0},
                                           KnownMesh{"igea.ply", 134345, 268686, 0, true, 0}),
                         [](const auto& param_info) {
                           std::string n = param_info.param.file;
                           for (char& c : n) {
                             if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
                           }
                           return n;
                         });

TEST(Cli, FertilityDualIsTriangulatedPolygons) {
  HPDSMT_REQUIRE_DATA(path, "fertility-dual-polygons.off");
  const RunResult r = run("info --json " + quoted(path));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  // The file holds 2048 polygons: 7 triangles, 187 quads and the rest of 5 to 9 sides
  // (counted from its bytes), 7472 triangles once triangulated (sum of n - 2).
  EXPECT_EQ(j["polygons"], 2048);
  EXPECT_EQ(j["polygons_triangulated"], 2048 - 7);
  EXPECT_EQ(j["triangles"], 7472);
  EXPECT_EQ(j["format"], "off-binary");
  // Euler: V - E + F is invariant under triangulating polygons, so genus 4 gives -6.
  EXPECT_EQ(j["euler_characteristic"], -6);
}

TEST(Cli, StatsOnTheDefaultMesh) {
  const RunResult r = run("stats --json " + quoted(default_mesh) + " --reference " + quoted(default_mesh));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["triangles"], 3840);
  for (const char* key : {"min_angle", "max_angle", "aspect_ratio", "valence"}) {
    ASSERT_TRUE(j.contains(key)) << key;
    for (const char* f : {"min", "max", "mean", "sd"}) ASSERT_TRUE(j[key].contains(f)) << key << '.' << f;
    EXPECT_LE(j[key]["min"].get<double>(), j[key]["mean"].get<double>());
    EXPECT_LE(j[key]["mean"].get<double>(), j[key]["max"].get<double>());
  }
  // A quad grid split into triangles: every vertex has valence 6.
  EXPECT_EQ(j["valence"]["min"], 6);
  EXPECT_EQ(j["valence"]["max"], 6);
  EXPECT_GT(j["min_angle"]["min"].get<double>(), 0.0);
  EXPECT_LE(j["min_angle"]["max"].get<double>(), 60.0 + 1e-9);
  EXPECT_GE(j["max_angle"]["min"].get<double>(), 60.0 - 1e-9);
  // A mesh against itself: zero distance up to rounding.
  EXPECT_LT(j["hausdorff"]["max"].get<double>(), 1e-9);
  EXPECT_NEAR(j["bounds"]["min_angle"].get<double>(), 28.36, 0.01);
  EXPECT_NEAR(j["bounds"]["max_angle"].get<double>(), 123.28, 0.01);
}

TEST(Cli, BrokenFilesGiveCleanErrors) {
  const auto dir = hpdsmt::test::scratch_dir("cli_broken");
  const auto missing = dir / "missing.off";
  RunResult r = run("info " + quoted(missing));
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.err.find("missing.off"), std::string::npos) << r.err;

  const auto truncated = dir / "truncated.off";
  write_file(truncated, "OFF\n4 4 0\n0 0 0\n1 0 0\n0 1 0\n");
  r = run("info --json " + quoted(truncated));
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_TRUE(r.out.empty()) << r.out;
  EXPECT_NE(r.err.find("truncated.off"), std::string::npos) << r.err;
  EXPECT_EQ(r.err.rfind("hpdsmt: error: ", 0), 0u) << r.err;

  const auto nan = dir / "nan.off";
  write_file(nan, "OFF\n3 1 0\n0 0 0\n1 nan 0\n0 1 0\n3 0 1 2\n");
  r = run("stats " + quoted(nan));
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("nan.off"), std::string::npos) << r.err;

  const auto garbage = dir / "garbage.ply";
  write_file(garbage, std::string("\x7f\x45\x4c\x46\x02\x01\x01\x00garbage", 15));
  r = run("info " + quoted(garbage));
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("garbage.ply"), std::string::npos) << r.err;
}

TEST(Cli, NonManifoldMeshIsReportedNotRefused) {
  const auto dir = hpdsmt::test::scratch_dir("cli_bowtie");
  const auto bowtie = dir / "bowtie.off";
  write_file(bowtie, "OFF\n5 2 0\n0 0 0\n1 0 0\n1 1 0\n-1 0 0\n-1 -1 0\n3 0 1 2\n3 0 3 4\n");
  const RunResult r = run("info --json " + quoted(bowtie));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["non_manifold_vertices"], 1);
  EXPECT_EQ(j["manifold"], false);
  EXPECT_EQ(j["closed"], false);
  EXPECT_EQ(j["boundary_edges"], 6);
  EXPECT_EQ(j["hpdsmt_input_ok"], false);
}

TEST(Cli, SampleWritesADeterministicGradedPly) {
  const auto dir = hpdsmt::test::scratch_dir("cli_sample");
  const auto a = dir / "a.ply";
  const auto b = dir / "b.ply";
  RunResult r = run("sample " + quoted(default_mesh) + " -o " + quoted(a) + " --seed 7 --json -q");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  ASSERT_TRUE(std::filesystem::exists(a));
  r = run("sample " + quoted(default_mesh) + " -o " + quoted(b) + " --seed 7 -q");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(read_file(a), read_file(b)) << "same input, options and seed must give the same file";
  const std::string ply = read_file(a);
  const std::string header = ply.substr(0, ply.find("end_header"));
  for (const char* prop : {"x", "y", "z", "level", "radius", "alpha", "beta", "face", "u", "v"}) {
    EXPECT_NE(header.find(std::string(" ") + prop + "\n"), std::string::npos) << prop << " missing in\n" << header;
  }
  EXPECT_NE(header.find("element vertex " + std::to_string(j["samples"].get<std::size_t>()) + "\n"),
            std::string::npos);
  // Radii of the levels: a geometric progression of ratio 0.95 ending at the finest radius.
  const auto& levels = j["per_level"];
  ASSERT_GE(levels.size(), 2u);
  for (std::size_t w = 1; w < levels.size(); ++w) {
    EXPECT_NEAR(levels[w]["radius"].get<double>() / levels[w - 1]["radius"].get<double>(), 0.95, 1e-9);
  }
  EXPECT_NEAR(levels.back()["radius"].get<double>(), j["finest_radius"].get<double>(), 1e-12);
  r = run("sample " + quoted(default_mesh) + " -o " + quoted(b) + " --seed 8 -q");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(read_file(a), read_file(b));
}

TEST(Cli, SampleRefusesOpenMeshesAndWritesNothing) {
  const auto dir = hpdsmt::test::scratch_dir("cli_sample_open");
  const auto open = dir / "open.off";
  write_file(open, "OFF\n4 3 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 2 1\n3 0 1 3\n3 1 2 3\n");
  const auto out = dir / "out.ply";
  RunResult r = run("sample " + quoted(open) + " -o " + quoted(out));
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("open.off"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("3 boundary edges in 1 loop"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(out));
  // A radius far below the budget is refused with the way out in the message.
  r = run("sample " + quoted(default_mesh) + " -o " + quoted(out) + " --finest-radius 0.001");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("--finest-radius"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(out));
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    EXPECT_EQ(entry.path().filename().string().find(".tmp"), std::string::npos) << entry.path();
  }
}

TEST(Cli, BuildWritesAValidatedMtAndRefusesOpenMeshes) {
  const auto dir = hpdsmt::test::scratch_dir("cli_build");
  const auto model = dir / "trefoil.hmt";
  RunResult r = run("build " + quoted(default_mesh) + " -o " + quoted(model) + " --json -q");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_TRUE(std::filesystem::exists(model));
  EXPECT_GT(j["removed"].get<std::size_t>(), 0u);
  EXPECT_EQ(j["nodes"].get<std::size_t>(), j["removed"].get<std::size_t>() + 2);  // root + removals + drain
  EXPECT_LT(j["drain_triangles"].get<std::size_t>(), j["root_triangles"].get<std::size_t>());
  EXPECT_TRUE(j.contains("timings"));  // in the report, not in the file (below)
  // Without options the command builds with the library's defaults.
  const hpdsmt::SamplingOptions sampling_defaults;
  const hpdsmt::BuildOptions build_defaults;
  const nlohmann::json& used = j["options"];
  EXPECT_EQ(used["ratio"].get<double>(), sampling_defaults.ratio);
  EXPECT_EQ(used["seed"].get<std::uint64_t>(), sampling_defaults.seed);
  EXPECT_EQ(used["void_filling"].get<std::string>(), hpdsmt::void_filling_name(sampling_defaults.void_filling));
  EXPECT_EQ(used["dense_steps"].get<int>(), build_defaults.dense_subdivisions);
  EXPECT_EQ(used["refinement_levels"].get<int>(), build_defaults.refinement_levels);
  EXPECT_EQ(used["recovery_rounds"].get<int>(), build_defaults.topology_recovery_rounds);
  EXPECT_EQ(used["root_repair_rounds"].get<int>(), build_defaults.root_repair_rounds);
  EXPECT_EQ(used["retry_kept"].get<bool>(), build_defaults.retry_kept);
  EXPECT_EQ(used["conflicts_stay_in_clustering"].get<bool>(), build_defaults.conflicts_stay_in_clustering);
  // Same input, options and seed: the same bytes, whatever the thread count; another seed differs.
  const auto again = dir / "again.hmt";
  r = run("build " + quoted(default_mesh) + " -o " + quoted(again) + " --threads 1 -q");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(read_file(model), read_file(again)) << "two builds with the same input, options and seed differ";
  // ... and whatever the page size: without the re-execution for huge pages (util/memory.h).
  r = run("build " + quoted(default_mesh) + " -o " + quoted(again) + " -q", "HPDSMT_HUGE_PAGES=0 ");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(read_file(model), read_file(again)) << "the build depends on huge pages";
  r = run("build " + quoted(default_mesh) + " -o " + quoted(again) + " --seed 2 -q");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(read_file(model), read_file(again));
  const auto open = dir / "open.off";
  write_file(open, "OFF\n4 3 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 2 1\n3 0 1 3\n3 1 2 3\n");
  const auto out = dir / "open.hmt";
  r = run("build " + quoted(open) + " -o " + quoted(out));
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("boundary edges"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(out));
}

namespace {

// The MT of the default mesh, built once per test process for the extract and param tests
// (ctest runs the tests as parallel processes: the pid keeps their models apart).
const std::filesystem::path& trefoil_model() {
  static const std::filesystem::path model = [] {
    const auto dir = hpdsmt::test::scratch_dir("cli_extract_model_" + std::to_string(getpid()));
    const auto file = dir / "trefoil.hmt";
    const RunResult r = run("build " + quoted(default_mesh) + " -o " + quoted(file) + " -q");
    EXPECT_EQ(r.exit_code, 0) << r.err;
    return file;
  }();
  return model;
}

void expect_no_temporaries(const std::filesystem::path& dir) {
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    EXPECT_EQ(entry.path().filename().string().find(".tmp"), std::string::npos) << entry.path();
  }
}

}  // namespace

TEST(Cli, ExtractUniformLensAndFieldMeshes) {
  const auto& model = trefoil_model();
  const auto dir = hpdsmt::test::scratch_dir("cli_extract");
  // The range of uniform fronts: the drain (level 0 would be below level 1) and the root.
  RunResult r = run("extract " + quoted(model) + " -o " + quoted(dir / "coarse.off") + " --level 1 --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::size_t coarse = nlohmann::json::parse(r.out)["triangles"].get<std::size_t>();
  r = run("extract " + quoted(model) + " -o " + quoted(dir / "fine.off") + " --radius 1e-9 --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::size_t fine = nlohmann::json::parse(r.out)["triangles"].get<std::size_t>();
  ASSERT_LT(coarse, fine);

  const std::size_t budget = (coarse + fine) / 2;
  const auto ply = dir / "budget.ply";
  r = run("extract " + quoted(model) + " -o " + quoted(ply) + " --triangles " + std::to_string(budget) + " --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  const std::size_t n = j["triangles"].get<std::size_t>();
  EXPECT_LE(std::abs(static_cast<double>(n) - static_cast<double>(budget)), 0.15 * static_cast<double>(budget));
  EXPECT_EQ(j["closed_manifold"], true);
  EXPECT_EQ(j["genus"], 1);
  EXPECT_EQ(j["bounds"]["violating_triangles"], 0);
  EXPECT_GE(j["min_angle"].get<double>(), j["bounds"]["min_angle"].get<double>() - 1e-9);
  EXPECT_LE(j["max_aspect_ratio"].get<double>(), j["bounds"]["aspect_ratio_max"].get<double>() + 1e-9);
  EXPECT_GT(j["hausdorff_bound"].get<double>(), 0.0);
  EXPECT_FALSE(j["levels"].empty());
  // The file itself: the reported count, closed, genus 1, per-face level and node in the PLY.
  const hpdsmt::TriangleSoup mesh = hpdsmt::read_mesh(ply);
  EXPECT_EQ(mesh.triangles.size(), n);
  const hpdsmt::TopologyReport topo = hpdsmt::analyze_topology(mesh);
  EXPECT_TRUE(topo.is_closed_connected_oriented_manifold());
  EXPECT_EQ(topo.isolated_vertices, 0u);
  const std::string bytes = read_file(ply);
  const std::string header = bytes.substr(0, bytes.find("end_header"));
  EXPECT_NE(header.find("element face " + std::to_string(n) + "\nproperty list uchar int vertex_indices\n"
                        "property int level\nproperty int node\n"),
            std::string::npos)
      << header;
  // Same command, same bytes; the walk from the drain gives the same mesh.
  const auto again = dir / "again.ply";
  r = run("extract " + quoted(model) + " -o " + quoted(again) + " --triangles " + std::to_string(budget) +
          " --start drain");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(read_file(again), bytes);

  // The shape search from that uniform front: within 15 % of the budget, a minimum angle at
  // least the uniform front's, no larger distance, the same guarantees; the file is its front.
  const auto searched = dir / "searched.off";
  r = run("extract " + quoted(model) + " -o " + quoted(searched) + " --triangles " + std::to_string(budget) +
          " --shape-search --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto s = nlohmann::json::parse(r.out);
  const auto& search = s["shape_search"];
  EXPECT_EQ(search["reference"], "root front");
  EXPECT_EQ(search["start"]["triangles"].get<std::size_t>(), n);
  EXPECT_DOUBLE_EQ(search["start"]["min_angle"].get<double>(), j["min_angle"].get<double>());
  EXPECT_EQ(search["end"]["triangles"], s["triangles"]);
  EXPECT_DOUBLE_EQ(search["end"]["min_angle"].get<double>(), s["min_angle"].get<double>());
  EXPECT_GE(s["min_angle"].get<double>(), j["min_angle"].get<double>());
  EXPECT_LE(search["end"]["hausdorff"].get<double>(), search["start"]["hausdorff"].get<double>());
  EXPECT_LE(std::abs(s["triangles"].get<double>() - static_cast<double>(budget)),
            0.15 * static_cast<double>(budget));
  EXPECT_EQ(s["closed_manifold"], true);
  EXPECT_EQ(s["genus"], 1);
  EXPECT_EQ(s["bounds"]["violating_triangles"], 0);
  EXPECT_EQ(hpdsmt::read_mesh(searched).triangles.size(), s["triangles"].get<std::size_t>());

  // The distance search: within 15 % of the budget, no worse shaped than the uniform front and
  // no farther (the uniform front of this budget is in range), the same guarantees; then the
  // shape search from its front.
  for (const std::string& extra : {std::string(), std::string(" --shape-search")}) {
    const auto near = dir / "near.ply";
    r = run("extract " + quoted(model) + " -o " + quoted(near) + " --triangles " + std::to_string(budget) +
            " --distance-search" + extra + " --json");
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const auto d = nlohmann::json::parse(r.out);
    const auto& ds = d["distance_search"];
    EXPECT_EQ(ds["reference"], "root front");
    EXPECT_EQ(ds["uniform"]["triangles"].get<std::size_t>(), n);
    EXPECT_DOUBLE_EQ(ds["uniform"]["min_angle"].get<double>(), j["min_angle"].get<double>());
    EXPECT_EQ(ds["in_range"], true);
    EXPECT_GE(ds["end"]["min_angle"].get<double>(), ds["uniform"]["min_angle"].get<double>());
    EXPECT_LE(ds["end"]["max_aspect_ratio"].get<double>(), ds["uniform"]["max_aspect_ratio"].get<double>());
    EXPECT_LE(ds["end"]["hausdorff"].get<double>(), ds["uniform"]["hausdorff"].get<double>());
    if (extra.empty()) {
      EXPECT_EQ(ds["end"]["triangles"], d["triangles"]);
      EXPECT_DOUBLE_EQ(ds["end"]["min_angle"].get<double>(), d["min_angle"].get<double>());
    } else {
      EXPECT_EQ(d["shape_search"]["start"]["triangles"], ds["end"]["triangles"]);
      EXPECT_GE(d["min_angle"].get<double>(), ds["end"]["min_angle"].get<double>());
    }
    EXPECT_LE(std::abs(d["triangles"].get<double>() - static_cast<double>(budget)),
              0.15 * static_cast<double>(budget));
    EXPECT_EQ(d["closed_manifold"], true);
    EXPECT_EQ(d["genus"], 1);
    EXPECT_EQ(d["bounds"]["violating_triangles"], 0);
    EXPECT_EQ(hpdsmt::read_mesh(near).triangles.size(), d["triangles"].get<std::size_t>());
  }

  // A lens at the finest resolution adds triangles to the uniform front around it.
  const hpdsmt::TriangleSoup input = hpdsmt::read_mesh(default_mesh);
  const hpdsmt::Vec3 p = input.points[0];
  const std::string box = std::to_string(p.x - 1) + "," + std::to_string(p.y - 1) + "," + std::to_string(p.z - 1) +
                          "," + std::to_string(p.x + 1) + "," + std::to_string(p.y + 1) + "," + std::to_string(p.z + 1);
  r = run("extract " + quoted(model) + " -o " + quoted(dir / "lens.obj") + " --triangles " + std::to_string(budget) +
          " --lens-box " + box + " --lens-radius 1e-9 --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto lens = nlohmann::json::parse(r.out);
  EXPECT_GT(lens["triangles"].get<std::size_t>(), n);
  EXPECT_LT(lens["triangles"].get<std::size_t>(), fine);
  EXPECT_EQ(lens["bounds"]["violating_triangles"], 0);
  EXPECT_EQ(lens["genus"], 1);

  // Mean curvature: with the input given, and refused with another mesh.
  r = run("extract " + quoted(model) + " -o " + quoted(dir / "field.off") + " --field mean-curvature --mesh " +
          quoted(default_mesh) + " --min-radius 0.1 --max-radius 1 --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto field = nlohmann::json::parse(r.out);
  EXPECT_GT(field["triangles"].get<std::size_t>(), coarse);
  EXPECT_EQ(field["bounds"]["violating_triangles"], 0);
  const auto other = dir / "other.off";
  write_file(other, "OFF\n4 4 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n");
  r = run("extract " + quoted(model) + " -o " + quoted(dir / "wrong.off") + " --field mean-curvature --mesh " +
          quoted(other) + " --min-radius 0.1 --max-radius 1");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("is not the mesh"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(dir / "wrong.off"));
  expect_no_temporaries(dir);
}

TEST(Cli, ExtractRefusesBrokenModelsAndBadOptions) {
  const auto& model = trefoil_model();
  const auto dir = hpdsmt::test::scratch_dir("cli_extract_bad");
  const auto out = dir / "out.off";
  const std::string model_bytes = read_file(model);
  ASSERT_GT(model_bytes.size(), 1000u);
  const auto truncated = dir / "truncated.hmt";
  write_file(truncated, model_bytes.substr(0, model_bytes.size() / 2));
  RunResult r = run("extract " + quoted(truncated) + " -o " + quoted(out) + " --level 3");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_EQ(r.err.rfind("hpdsmt: error: ", 0), 0u) << r.err;
  EXPECT_NE(r.err.find("truncated.hmt"), std::string::npos) << r.err;
  std::string flipped = model_bytes;
  flipped[flipped.size() / 2] = static_cast<char>(flipped[flipped.size() / 2] ^ 0x5a);
  const auto corrupt = dir / "corrupt.hmt";
  write_file(corrupt, flipped);
  r = run("extract " + quoted(corrupt) + " -o " + quoted(out) + " --level 3");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("corrupt.hmt"), std::string::npos) << r.err;
  r = run("extract " + quoted(dir / "missing.hmt") + " -o " + quoted(out) + " --level 3");
  EXPECT_NE(r.exit_code, 0);
  const std::string m = quoted(model) + " -o " + quoted(out);
  for (const std::string& bad : {std::string("--level 0"), std::string("--level 100000"), std::string(""),
                                 std::string("--lens-box 1,2,3 --lens-radius 0.1"),
                                 std::string("--lens-box 0,0,0,1,1,x --lens-radius 0.1"),
                                 std::string("--lens-sphere 0,0,0,1"), std::string("--lens-radius 0.1 --level 2"),
                                 std::string("--field mean-curvature"), std::string("--shape-search"),
                                 std::string("--shape-search --level 2"),
                                 std::string("--shape-search --triangles 50 --camera 1,2,3"),
                                 std::string("--distance-search"), std::string("--distance-search --level 2"),
                                 std::string("--distance-search --triangles 50 --lens-sphere 0,0,0,1 --lens-radius 1"),
                                 std::string("--camera 1,2 --view-factor 0.1")}) {
    r = run("extract " + m + " " + bad);
    EXPECT_EQ(r.exit_code, 1) << bad << ": " << r.err;
    EXPECT_EQ(r.err.rfind("hpdsmt: error: ", 0), 0u) << bad << ": " << r.err;
  }
  for (const std::string& usage : {std::string("--level 2 --radius 0.5"), std::string("--triangles -4"),
                                   std::string("--triangles 50 --shape-search --tolerance 2"),
                                   std::string("--triangles 50 --shape-search --distance-goal -1"),
                                   std::string("--triangles 50 --tolerance 0.1"),
                                   std::string("--triangles 50 --start-factor 3"),
                                   std::string("--triangles 50 --min-angle 30"),
                                   std::string("--triangles 50 --distance-search --start-factor 0.5"),
                                   std::string("--triangles 50 --distance-search --min-angle 70"),
                                   std::string("--triangles 50 --distance-search --max-aspect 0.5"),
                                   std::string("--radius 0"), std::string("--start middle --level 2"),
                                   std::string("--lens-box 0,0,0,1,1,1 --lens-sphere 0,0,0,1 --lens-radius 1")}) {
    r = run("extract " + m + " " + usage);
    EXPECT_EQ(r.exit_code, 2) << usage << ": " << r.err;
  }
  // A number out of range is named with what is wanted, not with the whole double range.
  r = run("extract " + m + " --radius 0");
  EXPECT_NE(r.err.find("--radius: must be a positive number, not 0"), std::string::npos) << r.err;
  r = run("extract " + m + " --max-radius abc --min-radius 1 --field mean-curvature");
  EXPECT_NE(r.err.find("must be a positive number, not abc"), std::string::npos) << r.err;
  r = run("build " + quoted(default_mesh) + " -o " + quoted(dir / "x.hmt") + " --finest-radius -2");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--finest-radius: must be a number >= 0, not -2"), std::string::npos) << r.err;
  r = run("extract " + quoted(model) + " -o " + quoted(dir / "out.stl") + " --level 2");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find(".off, .obj or .ply"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(out));
  EXPECT_FALSE(std::filesystem::exists(dir / "out.stl"));
  expect_no_temporaries(dir);
}

TEST(Cli, ParamWritesEveryOutputAndRefusesAnotherInput) {
  const auto& model = trefoil_model();
  const auto dir = hpdsmt::test::scratch_dir("cli_param");
  const auto prefix = dir / "trefoil";
  RunResult r = run("param " + quoted(model) + " --input " + quoted(default_mesh) + " -o " + quoted(prefix) +
                    " --remesh 2 --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto report = nlohmann::json::parse(r.out);
  EXPECT_TRUE(report.is_object()) << r.out;
  for (const char* ext : {".base.off", ".map.ply", ".edges.obj", ".charts.ply", ".remesh.off"}) {
    EXPECT_TRUE(std::filesystem::exists(dir / (std::string("trefoil") + ext))) << ext;
  }
  r = run("info " + quoted(dir / "trefoil.base.off") + " --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(nlohmann::json::parse(r.out)["genus"].get<long long>(), 1);  // the trefoil is a torus

  // The MT of the trefoil with another mesh as --input: refused, nothing written.
  const auto other = dir / "tetra.off";
  write_file(other, "OFF\n4 4 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 2 1\n3 0 1 3\n3 1 2 3\n3 0 3 2\n");
  const auto bad = dir / "bad";
  r = run("param " + quoted(model) + " --input " + quoted(other) + " -o " + quoted(bad));
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("tetra.off"), std::string::npos) << r.err;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    EXPECT_EQ(entry.path().filename().string().rfind("bad", 0), std::string::npos) << entry.path();
  }
  expect_no_temporaries(dir);
}

// A closed prism whose cross-section is an equilateral triangle: three creases where the
// surface turns by 120 degrees. The restricted Delaunay triangulation of its samples is not
// a surface at any radius (nor after topology recovery); the refusal names the file and the
// creases, and nothing is written.
TEST(Cli, BuildNamesSharpCreasesWhenTheRootIsNotASurface) {
  const auto dir = hpdsmt::test::scratch_dir("cli_sharp");
  hpdsmt::TriangleSoup prism;
  const double pi = 3.14159265358979323846;
  const std::array<hpdsmt::Vec3, 3> corner = {
      hpdsmt::Vec3{0.0, 0.0, 0.0}, hpdsmt::Vec3{-std::sin(pi / 6), -std::cos(pi / 6), 0.0},
      hpdsmt::Vec3{std::sin(pi / 6), -std::cos(pi / 6), 0.0}};
  constexpr int n = 12;  // quads per unit length
  constexpr double length = 1.5;
  const int m = static_cast<int>(n * length);
  const auto at = [&](int side, int s, int t) {  // point s along side `side`, t along the axis
    const hpdsmt::Vec3& a = corner[static_cast<std::size_t>(side)];
    const hpdsmt::Vec3& b = corner[static_cast<std::size_t>((side + 1) % 3)];
    const hpdsmt::Vec3 p = a + (b - a) * (static_cast<double>(s) / n);
    return hpdsmt::Vec3{p.x, p.y, length * t / m};
  };
  // Points: the sides' grid points (s < n: side k's s = n is side k+1's s = 0), then the caps' centres.
  const auto index = [&](int side, int s, int t) {
    if (s == n) {
      side = (side + 1) % 3;
      s = 0;
    }
    return static_cast<std::uint32_t>((t * 3 + side) * n + s);
  };
  for (int t = 0; t <= m; ++t) {
    for (int side = 0; side < 3; ++side) {
      for (int s = 0; s < n; ++s) prism.points.push_back(at(side, s, t));
    }
  }
  const auto centre = [&](double z) { return hpdsmt::Vec3{0.0, -2.0 * std::cos(pi / 6) / 3.0, z}; };
  const auto bottom = static_cast<std::uint32_t>(prism.points.size());
  prism.points.push_back(centre(0.0));
  prism.points.push_back(centre(length));
  for (int side = 0; side < 3; ++side) {
    for (int s = 0; s < n; ++s) {
      for (int t = 0; t < m; ++t) {
        const std::uint32_t a = index(side, s, t), b = index(side, s + 1, t);
        const std::uint32_t c = index(side, s + 1, t + 1), d = index(side, s, t + 1);
        prism.triangles.push_back({a, b, c});
        prism.triangles.push_back({a, c, d});
      }
      prism.triangles.push_back({bottom, index(side, s + 1, 0), index(side, s, 0)});
      prism.triangles.push_back({bottom + 1, index(side, s, m), index(side, s + 1, m)});
    }
  }
  const auto file = dir / "prism.off";
  hpdsmt::write_off(prism, file);
  const hpdsmt::TopologyReport topo = hpdsmt::analyze_topology(prism);
  ASSERT_TRUE(topo.is_closed_connected_oriented_manifold());
  ASSERT_EQ(topo.genus, 0);
  const auto out = dir / "prism.hmt";
  const RunResult r = run("build " + quoted(file) + " -o " + quoted(out) + " --finest-radius 0.05 -q");
  EXPECT_EQ(r.exit_code, 1) << r.out;
  EXPECT_NE(r.err.find("prism.off: "), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("not homeomorphic"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("turns by more than 90 degrees across " + std::to_string(3 * m) + " edges"),
            std::string::npos)
      << r.err;
  EXPECT_FALSE(std::filesystem::exists(out));
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    EXPECT_EQ(entry.path().filename().string().find(".tmp"), std::string::npos) << entry.path();
  }
}

TEST(Cli, FillHolesOnRequestForBuildSampleAndParam) {
  const auto dir = hpdsmt::test::scratch_dir("cli_fill_holes");
  // The default mesh with two triangles taken out: two holes of 3 edges.
  hpdsmt::TriangleSoup soup = hpdsmt::read_mesh(default_mesh);
  soup.triangles.erase(soup.triangles.begin() + 2000);
  soup.triangles.erase(soup.triangles.begin() + 100);
  const auto open = dir / "holes.off";
  hpdsmt::write_off(soup, open);
  ASSERT_EQ(hpdsmt::analyze_topology(soup).boundary_loops, 2u);

  const auto model = dir / "holes.hmt";
  RunResult r = run("build " + quoted(open) + " -o " + quoted(model) + " -q");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("holes.off"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("6 boundary edges in 2 loops"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("--fill-holes"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(model));

  r = run("build " + quoted(open) + " -o " + quoted(model) + " --fill-holes --json -q");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["hole_filling"]["holes"].get<std::size_t>(), 2u);
  EXPECT_EQ(j["hole_filling"]["faces_added"].get<std::size_t>(), 2u);
  EXPECT_EQ(j["options"]["fill_holes"].get<bool>(), true);
  EXPECT_EQ(j["mt_quality"]["violating_triangles"].get<std::size_t>(), 0u);
  EXPECT_TRUE(std::filesystem::exists(model));

  const auto samples = dir / "holes.ply";
  r = run("sample " + quoted(open) + " -o " + quoted(samples) + " --fill-holes --json -q");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["hole_filling"]["holes"].get<std::size_t>(), 2u);
  EXPECT_GT(j["samples"].get<std::size_t>(), 0u);

  // param reads the option from the model and fills the input the same way.
  const auto prefix = dir / "holes";
  r = run("param " + quoted(model) + " --input " + quoted(open) + " -o " + quoted(prefix) + " --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  r = run("info " + quoted(dir / "holes.base.off") + " --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(nlohmann::json::parse(r.out)["genus"].get<long long>(), 1);
  expect_no_temporaries(dir);
}
