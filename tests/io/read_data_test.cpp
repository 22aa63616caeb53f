// SPDX-License-Identifier: GPL-3.0-or-later
// The shared meshes in ../shared/data read with the counts and topology of its README.
#include <gtest/gtest.h>

#include <cctype>
#include <chrono>
#include <cstring>
#include <string>

#include "hpdsmt/io/mesh_io.h"
#include "io_test_support.h"

using namespace hpdsmt;
using namespace hpdsmt::io_test;

namespace {

struct DataCase {
  const char* file;
  const char* format;
  std::size_t vertices;
  std::size_t triangles;
  int genus;  // -1: open
  std::size_t border_edges;
};

void PrintTo(const DataCase& c, std::ostream* os) {
  *os << c.file;
}

class SharedData : public ::testing::TestWithParam<DataCase> {};

TEST_P(SharedData, ReadsWithReadmeCounts) {
  const DataCase& c = GetParam();
  const fs::path file = data_dir() / c.file;
  if (!fs::exists(file)) GTEST_SKIP() << "test data missing: " << file << " (set HPDSMT_DATA_DIR)";
  ReadReport report;
  const TriangleSoup mesh = read_mesh(file, &report);
  EXPECT_EQ(report.format, c.format);
  EXPECT_EQ(mesh.points.size(), c.vertices);
  EXPECT_EQ(mesh.triangles.size(), c.triangles);
  const EdgeStats stats = edge_stats(mesh);
  EXPECT_EQ(stats.degenerate_triangles, 0u);
  EXPECT_EQ(stats.repeated_directed, 0u) << "inconsistent orientation or non-manifold edges";
  EXPECT_EQ(stats.border_edges, c.border_edges);
  if (c.genus >= 0) {
    EXPECT_TRUE(stats.closed());
    const auto euler = static_cast<long long>(mesh.points.size()) -
                       static_cast<long long>(stats.undirected_edges) +
                       static_cast<long long>(mesh.triangles.size());
    EXPECT_EQ(euler, 2 - 2 * c.genus);
  }
}

INSTANTIATE_TEST_SUITE_P(Io, SharedData,
                         ::testing::Values(DataCase{"bunny00.off", "off", 37706, 75408, 0, 0},
                                           DataCase{"kitten.off", "off", 2500, 5000, 1, 0},
                                           DataCase{"fertility.off", "off", 4494, 9000, 4, 0},
                                           DataCase{"fertility-dual-polygons.off", "off-binary", 3730, 7472,
                                                    4, 0},
                                           DataCase{"ChineseDragon-10kv.off", "off", 10000, 19994, -1, 6},
                                           DataCase{"elephant.off", "off", 2775, 5558, 3, 0},
                                           DataCase{"armadillo.off", "off", 26002, 52000, 0, 0},
                                           DataCase{"spot.obj", "obj", 2930, 5856, 0, 0},
                                           DataCase{"igea.ply", "ply-binary-le", 134345, 268686, 0, 0}),
                         [](const ::testing::TestParamInfo<DataCase>& param_info) {
                           std::string name = param_info.param.file;
                           for (char& ch : name) {
                             if (!std::isalnum(static_cast<unsigned char>(ch))) ch = '_';
                           }
                           return name;
                         });

TEST(SharedDataDetails, FertilityDualPolygonsTriangulatesEveryPolygon) {
  const fs::path file = data_dir() / "fertility-dual-polygons.off";
  if (!fs::exists(file)) GTEST_SKIP() << "test data missing: " << file << " (set HPDSMT_DATA_DIR)";
  // Independent decoding of the face sizes: "OFF BINARY\n", 3 big-endian counts, the
  // vertices, then per face n and n indices.
  const std::string bytes = read_file(file);
  const auto be32 = [&](std::size_t at) {
    std::uint32_t v = 0;
    for (std::size_t k = 0; k < 4; ++k) v = (v << 8) | static_cast<unsigned char>(bytes.at(at + k));
    return v;
  };
  const std::size_t start = std::strlen("OFF BINARY\n");
  const std::uint32_t nv = be32(start);
  const std::uint32_t nf = be32(start + 4);
  std::size_t at = start + 12 + std::size_t{nv} * 12;
  std::uint64_t expected_triangles = 0;
  std::uint64_t larger = 0;
  for (std::uint32_t f = 0; f < nf; ++f) {
    const std::uint32_t n = be32(at);
    expected_triangles += n - 2;
    if (n > 3) ++larger;
    at += 4 + 4 * std::size_t{n};
  }
  ASSERT_EQ(at, bytes.size());

  ReadReport report;
  const TriangleSoup mesh = read_off(file, &report);
  EXPECT_EQ(nv, 3730u);
  EXPECT_EQ(nf, 2048u);
  EXPECT_EQ(mesh.points.size(), 3730u);
  EXPECT_EQ(report.polygons, 2048u);
  EXPECT_EQ(report.polygons_triangulated, larger);
  EXPECT_EQ(mesh.triangles.size(), expected_triangles);
  EXPECT_TRUE(edge_stats(mesh).closed());
}

TEST(SharedDataDetails, IgeaStripsDecodeToAClosedOutwardMesh) {
  const fs::path file = data_dir() / "igea.ply";
  if (!fs::exists(file)) GTEST_SKIP() << "test data missing: " << file << " (set HPDSMT_DATA_DIR)";
  ReadReport report;
  const auto start = std::chrono::steady_clock::now();
  const TriangleSoup mesh = read_ply(file, &report);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  EXPECT_EQ(mesh.triangles.size(), 268686u);
  EXPECT_EQ(report.polygons, 268686u);
  EXPECT_TRUE(edge_stats(mesh).closed());
  // Positive signed volume: the PLY strip convention gives outward-facing triangles.
  double volume = 0.0;
  for (const Triangle& t : mesh.triangles) {
    volume += dot(mesh.points[t[0]], cross(mesh.points[t[1]], mesh.points[t[2]])) / 6.0;
  }
  EXPECT_GT(volume, 0.0);
  // Generous for sanitizer and debug builds; a release build takes a few milliseconds.
  EXPECT_LT(seconds, 5.0);
}

TEST(SharedDataDetails, SpotIgnoresTextureAndNormalIndices) {
  const fs::path file = data_dir() / "spot.obj";
  if (!fs::exists(file)) GTEST_SKIP() << "test data missing: " << file << " (set HPDSMT_DATA_DIR)";
  ReadReport report;
  const TriangleSoup mesh = read_obj(file, &report);
  EXPECT_EQ(report.polygons, 5856u);
  EXPECT_EQ(report.polygons_triangulated, 0u);
  EXPECT_EQ(mesh.points.size(), 2930u);
}

}  // namespace
