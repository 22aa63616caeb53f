// SPDX-License-Identifier: GPL-3.0-or-later
// Writers: bit-exact round trips, PLY properties, argument checks and atomic replacement.
#include <gtest/gtest.h>

#include <cstring>
#include <string>

#include "hpdsmt/io/mesh_io.h"
#include "hpdsmt/mesh/exceptions.h"
#include "hpdsmt/mesh/procedural.h"
#include "io_test_support.h"

using namespace hpdsmt;
using namespace hpdsmt::io_test;

namespace {

bool same_bits(double a, double b) {
  return std::memcmp(&a, &b, sizeof a) == 0;
}

void expect_identical(const TriangleSoup& written, const TriangleSoup& read) {
  ASSERT_EQ(read.points.size(), written.points.size());
  ASSERT_EQ(read.triangles.size(), written.triangles.size());
  for (std::size_t i = 0; i < written.points.size(); ++i) {
    for (std::size_t k = 0; k < 3; ++k) {
      ASSERT_TRUE(same_bits(read.points[i][k], written.points[i][k]))
          << "point " << i << " axis " << k << ": " << read.points[i][k] << " != " << written.points[i][k];
    }
  }
  EXPECT_EQ(read.triangles, written.triangles);
}

std::vector<fs::path> leftover_temporaries(const fs::path& dir) {
  std::vector<fs::path> out;
  for (const auto& entry : fs::directory_iterator(dir)) {
    if (entry.path().filename().string().find(".tmp") != std::string::npos) out.push_back(entry.path());
  }
  return out;
}

TriangleSoup awkward_mesh() {
  // Coordinates that need all 17 digits, signed zeros, tiny and huge magnitudes.
  TriangleSoup m = subdivided_cube(3);
  m.points[0] = {-0.0, 1e-310, 1.7976931348623157e308};
  m.points[1] = {0.1 + 0.2, -1.0 / 3.0, 6.02214076e23};
  m.points[2] = {5e-324, -2.2250738585072014e-308, 123456789.12345678};
  return m;
}

class RoundTrip : public ::testing::TestWithParam<std::string> {};

TEST_P(RoundTrip, CoordinatesAreBitIdentical) {
  const fs::path dir = scratch_dir("round_trip_" + GetParam());
  for (const TriangleSoup& mesh : {octahedron(), awkward_mesh(), icosphere(2), torus(1.0, 0.3, 24, 12)}) {
    const fs::path file = dir / ("mesh." + GetParam());
    write_mesh(mesh, file);
    ReadReport report;
    const TriangleSoup back = read_mesh(file, &report);
    expect_identical(mesh, back);
    EXPECT_EQ(report.polygons, mesh.triangles.size());
    EXPECT_EQ(report.polygons_triangulated, 0u);
  }
  EXPECT_TRUE(leftover_temporaries(dir).empty());
}

INSTANTIATE_TEST_SUITE_P(Io, RoundTrip, ::testing::Values("off", "obj", "ply"));

TEST(Writers, FormatSpecificFunctionsAndUpperCaseExtensions) {
  const fs::path dir = scratch_dir("writers_specific");
  const TriangleSoup mesh = subdivided_cube(2);
  write_off(mesh, dir / "a.off");
  write_obj(mesh, dir / "a.obj");
  write_ply(mesh, dir / "a.ply");
  write_mesh(mesh, dir / "b.OFF");
  expect_identical(mesh, read_off(dir / "a.off"));
  expect_identical(mesh, read_obj(dir / "a.obj"));
  expect_identical(mesh, read_ply(dir / "a.ply"));
  expect_identical(mesh, read_mesh(dir / "b.OFF"));
  ReadReport report;
  read_mesh(dir / "a.ply", &report);
  EXPECT_EQ(report.format, "ply-binary-le");
  EXPECT_TRUE(read_file(dir / "a.off").starts_with("OFF\n"));
  EXPECT_EQ(edge_stats(read_mesh(dir / "a.obj")).closed(), true);
}

TEST(Writers, EmptyMesh) {
  const fs::path dir = scratch_dir("writers_empty");
  for (const char* ext : {"off", "ply"}) {
    const fs::path file = dir / (std::string("empty.") + ext);
    write_mesh(TriangleSoup{}, file);
    const TriangleSoup back = read_mesh(file);
    EXPECT_TRUE(back.points.empty());
    EXPECT_TRUE(back.triangles.empty());
  }
}

TEST(Writers, PlyPropertiesAreWrittenAndParseBack) {
  const fs::path dir = scratch_dir("ply_properties");
  const TriangleSoup mesh = octahedron();
  WriteOptions options;
  ScalarProperty quality{"quality", {}, false};
  ScalarProperty label{"label", {}, true};
  for (std::size_t i = 0; i < mesh.points.size(); ++i) {
    quality.values.push_back(0.1 * static_cast<double>(i) + 1.0 / 3.0);
    label.values.push_back(-static_cast<double>(i) * 1000.0);
  }
  ScalarProperty region{"region", {}, true};
  ScalarProperty area{"area", {}, false};
  for (std::size_t f = 0; f < mesh.triangles.size(); ++f) {
    region.values.push_back(static_cast<double>(f % 3));
    area.values.push_back(std::sqrt(3.0) / 2.0 + static_cast<double>(f));
  }
  options.vertex_properties = {quality, label};
  options.face_properties = {region, area};
  const fs::path file = dir / "props.ply";
  write_mesh(mesh, file, options);

  const std::string bytes = read_file(file);
  const std::string end = "end_header\n";
  const std::size_t header_end = bytes.find(end);
  ASSERT_NE(header_end, std::string::npos);
  const std::string header = bytes.substr(0, header_end + end.size());
  EXPECT_EQ(header,
            "ply\nformat binary_little_endian 1.0\ncomment written by hpdsmt\n"
            "element vertex 6\nproperty double x\nproperty double y\nproperty double z\n"
            "property double quality\nproperty int label\n"
            "element face 8\nproperty list uchar int vertex_indices\n"
            "property int region\nproperty double area\nend_header\n");

  // Decode the body by hand: vertex = 3 doubles + double + int32, face = uchar + 3 int32 + int32 + double.
  const auto le = [&](std::size_t at, std::size_t n) {
    std::uint64_t v = 0;
    for (std::size_t k = 0; k < n; ++k)
      v |= std::uint64_t{static_cast<unsigned char>(bytes.at(at + k))} << (8 * k);
    return v;
  };
  const auto as_double = [&](std::size_t at) {
    const std::uint64_t v = le(at, 8);
    double d;
    std::memcpy(&d, &v, 8);
    return d;
  };
  const auto as_int = [&](std::size_t at) {
    return static_cast<std::int32_t>(static_cast<std::uint32_t>(le(at, 4)));
  };
  std::size_t at = header.size();
  for (std::size_t i = 0; i < mesh.points.size(); ++i) {
    for (std::size_t k = 0; k < 3; ++k) EXPECT_TRUE(same_bits(as_double(at + 8 * k), mesh.points[i][k]));
    EXPECT_TRUE(same_bits(as_double(at + 24), quality.values[i]));
    EXPECT_EQ(as_int(at + 32), static_cast<std::int32_t>(label.values[i]));
    at += 36;
  }
  for (std::size_t f = 0; f < mesh.triangles.size(); ++f) {
    EXPECT_EQ(bytes.at(at), 3);
    for (std::size_t k = 0; k < 3; ++k)
      EXPECT_EQ(as_int(at + 1 + 4 * k), static_cast<std::int32_t>(mesh.triangles[f][k]));
    EXPECT_EQ(as_int(at + 13), static_cast<std::int32_t>(region.values[f]));
    EXPECT_TRUE(same_bits(as_double(at + 17), area.values[f]));
    at += 25;
  }
  EXPECT_EQ(at, bytes.size());
  // The reader skips the extra properties.
  expect_identical(mesh, read_mesh(file));
}

TEST(Writers, RejectBadArgumentsWithoutTouchingTheFileSystem) {
  const fs::path dir = scratch_dir("writers_bad_arguments");
  const TriangleSoup mesh = octahedron();
  WriteOptions with_vertex_property;
  with_vertex_property.vertex_properties = {{"q", std::vector<double>(mesh.points.size(), 1.0), false}};
  EXPECT_THROW(write_mesh(mesh, dir / "p.off", with_vertex_property), InvalidArgument);
  EXPECT_THROW(write_mesh(mesh, dir / "p.obj", with_vertex_property), InvalidArgument);
  EXPECT_THROW(write_mesh(mesh, dir / "p.stl"), InvalidArgument);
  EXPECT_THROW(write_mesh(mesh, dir / "p"), InvalidArgument);

  const auto bad = [&](const WriteOptions& options) {
    EXPECT_THROW(write_mesh(mesh, dir / "bad.ply", options), InvalidArgument);
  };
  WriteOptions o;
  o.vertex_properties = {{"q", {1.0, 2.0}, false}};  // wrong size
  bad(o);
  o.vertex_properties = {{"q", std::vector<double>(6, 1.5), true}};  // not an integer
  bad(o);
  o.vertex_properties = {{"q", std::vector<double>(6, 3e9), true}};  // beyond int32
  bad(o);
  o.vertex_properties = {{"has space", std::vector<double>(6, 1.0), false}};
  bad(o);
  o.vertex_properties = {{"", std::vector<double>(6, 1.0), false}};
  bad(o);
  o.vertex_properties = {{"x", std::vector<double>(6, 1.0), false}};
  bad(o);
  o.vertex_properties = {{"q", std::vector<double>(6, 1.0), false},
                         {"q", std::vector<double>(6, 1.0), false}};
  bad(o);
  o.vertex_properties.clear();
  o.face_properties = {{"vertex_indices", std::vector<double>(8, 1.0), true}};
  bad(o);

  TriangleSoup broken = mesh;
  broken.triangles.push_back({0, 1, 6});
  EXPECT_THROW(write_mesh(broken, dir / "broken.off"), InvalidArgument);
  broken = mesh;
  broken.points[3].y = std::nan("");
  EXPECT_THROW(write_mesh(broken, dir / "broken.ply"), InvalidArgument);
  EXPECT_TRUE(fs::is_empty(dir));
}

TEST(AtomicWriting, MissingDirectoryThrowsAndLeavesNothing) {
  const fs::path dir = scratch_dir("atomic_missing_dir");
  const fs::path file = dir / "no" / "such" / "folder" / "mesh.off";
  try {
    write_mesh(octahedron(), file);
    ADD_FAILURE() << "no IoError";
  } catch (const IoError& e) {
    EXPECT_NE(std::string(e.what()).find(file.string()), std::string::npos) << e.what();
  }
  EXPECT_FALSE(fs::exists(file));
  EXPECT_FALSE(fs::exists(dir / "no"));
  EXPECT_TRUE(fs::is_empty(dir));
}

TEST(AtomicWriting, FailedRenameLeavesNoTemporary) {
  const fs::path dir = scratch_dir("atomic_failed_rename");
  // A folder where the file should go: writing the temporary works, the rename fails.
  const fs::path target = dir / "mesh.ply";
  fs::create_directories(target / "occupied");
  for (const char* ext : {"ply", "off", "obj"}) {
    const fs::path file = dir / (std::string("mesh.") + ext);
    fs::create_directories(file / "occupied");
    EXPECT_THROW(write_mesh(subdivided_cube(4), file), IoError);
    EXPECT_TRUE(fs::is_directory(file));
  }
  EXPECT_TRUE(leftover_temporaries(dir).empty());
}

TEST(AtomicWriting, ReplacesAnExistingFileCompletely) {
  const fs::path dir = scratch_dir("atomic_replace");
  const fs::path file = dir / "mesh.off";
  write_mesh(subdivided_cube(5), file);
  write_mesh(octahedron(), file);
  expect_identical(octahedron(), read_mesh(file));
  EXPECT_TRUE(leftover_temporaries(dir).empty());
}

}  // namespace
