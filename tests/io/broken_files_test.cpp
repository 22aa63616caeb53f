// SPDX-License-Identifier: GPL-3.0-or-later
// A corpus of broken files, made at test time: each must be refused with an IoError whose
// message names the file and the place.
#include <gtest/gtest.h>

#include <random>
#include <string>

#include "hpdsmt/io/mesh_io.h"
#include "hpdsmt/mesh/exceptions.h"
#include "io_test_support.h"

using namespace hpdsmt;
using namespace hpdsmt::io_test;

namespace {

struct BrokenCase {
  std::string name;  // file name, its extension picks the reader for read_mesh
  std::string content;
  std::vector<std::string> expected;  // substrings of the message besides the file name
};

void PrintTo(const BrokenCase& c, std::ostream* os) {
  *os << c.name;
}

std::string random_bytes(std::size_t n, unsigned seed) {
  std::mt19937 rng(seed);
  std::string s(n, '\0');
  for (char& c : s) c = static_cast<char>(rng() & 0xFFu);
  return s;
}

std::string pad_comment(std::size_t n) {
  std::string s(n + 2, '-');
  s.front() = '#';
  s.back() = '\n';
  return s;
}

std::string ply_binary_header(const std::string& elements) {
  return "ply\nformat binary_little_endian 1.0\n" + elements + "end_header\n";
}

const std::string kPlyTriangleHeader =
    "element vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
    "element face 1\nproperty list uchar int vertex_indices\n";

std::string three_le_vertices(float bad = 0.0f) {
  std::string s;
  const float v[9] = {0, 0, 0, 1, 0, bad, 0, 1, 0};
  for (float f : v) put_le_float(s, f);
  return s;
}

std::string le_face(std::initializer_list<std::int32_t> indices) {
  std::string s(1, static_cast<char>(indices.size()));
  for (std::int32_t i : indices) put_le32(s, static_cast<std::uint32_t>(i));
  return s;
}

std::string off_binary(std::int32_t nv, std::int32_t nf, const std::vector<float>& coords,
                       const std::vector<std::int32_t>& face_words) {
  std::string s = "OFF BINARY\n";
  put_be_int(s, nv);
  put_be_int(s, nf);
  put_be_int(s, 0);
  for (float f : coords) put_be_float(s, f);
  for (std::int32_t w : face_words) put_be_int(s, w);
  return s;
}

const std::vector<float> kTetraCoords = {0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1};

std::string stl_binary(std::uint32_t count, std::size_t records, float bad = 0.0f) {
  std::string s = "solid binary header that looks like ASCII";
  s.resize(80, ' ');
  put_le32(s, count);
  for (std::size_t r = 0; r < records; ++r) {
    const float values[12] = {0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1, bad};
    for (float f : values) put_le_float(s, f);
    s += std::string(2, '\0');
  }
  return s;
}

const std::string kGoodAsciiStl =
    "solid t\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 0 1 "
    "0\nendloop\nendfacet\nendsolid t\n";

std::vector<BrokenCase> corpus() {
  const std::string off_tetra_vertices = "0 0 0\n1 0 0\n0 1 0\n0 0 1\n";
  std::vector<BrokenCase> c = {
      // OFF, ASCII
      {"empty.off", "", {"empty"}},
      {"header_only.off", "OFF\n", {":1:", "counts"}},
      {"no_keyword.off", "4 1 0\n" + off_tetra_vertices + "3 0 1 2\n", {":1:", "OFF header keyword"}},
      {"bad_counts.off", "OFF\n4 x 0\n", {":2:", "counts"}},
      {"truncated_vertices.off",
       "OFF\n4 1 0\n0 0 0\n1 0 0\n" + pad_comment(40),
       {"file ends after 2 of 4 vertices"}},
      {"truncated_vertices_unpadded.off", "OFF\n4 1 0\n0 0 0\n1 0 0\n", {":2:", "bytes left"}},
      {"truncated_faces.off",
       "OFF\n4 2 0\n" + off_tetra_vertices + "3 0 1 2\n" + pad_comment(20),
       {"file ends after 1 of 2 faces"}},
      {"truncated_face_line.off",
       "OFF\n4 1 0\n" + off_tetra_vertices + "3 0 1\n" + pad_comment(8),
       {":7:", "face 0: expected 3 vertex indices, found 2"}},
      {"nan.off",
       "OFF\n4 1 0\n0 0 0\nnan 0 0\n0 1 0\n0 0 1\n3 0 1 2\n",
       {":4:", "vertex 1", "'nan' is not a finite number"}},
      {"inf.off",
       "OFF\n4 1 0\n0 0 0\n1 0 0\n0 -inf 0\n0 0 1\n3 0 1 2\n",
       {":5:", "vertex 2", "not a finite number"}},
      {"overflow.off",
       "OFF\n4 1 0\n0 0 0\n1 0 0\n0 1e999 0\n0 0 1\n3 0 1 2\n",
       {":5:", "not a finite number"}},
      {"not_a_number.off",
       "OFF\n4 1 0\n0 0 0\n1 0 0\n0 1,5 0\n0 0 1\n3 0 1 2\n",
       {":5:", "'1,5' is not a number"}},
      {"index_out_of_range.off",
       "OFF\n4 1 0\n" + off_tetra_vertices + "3 0 1 4\n",
       {":7:", "face 0: vertex index 4 out of range"}},
      {"negative_index.off", "OFF\n4 1 0\n" + off_tetra_vertices + "3 0 -1 2\n", {":7:", "negative"}},
      {"two_vertex_face.off",
       "OFF\n4 1 0\n" + off_tetra_vertices + "2 0 1\n" + pad_comment(4),
       {":7:", "has 2 vertices (at least 3 needed)"}},
      {"huge_counts.off", "OFF\n1000000000000 1 0\n", {":2:", "1000000000000"}},
      {"huge_face_size.off",
       "OFF\n4 1 0\n" + off_tetra_vertices + "2000000000 0 1 2\n",
       {":7:", "2000000000"}},
      {"trailing_garbage.off",
       "OFF\n4 1 0\n" + off_tetra_vertices + "3 0 1 2\nbanana\n",
       {":8:", "unexpected content after the last face"}},
      {"random_after_header.off", "OFF\n8 12 0\n" + random_bytes(4000, 1), {"off:"}},
      {"random.off", random_bytes(3000, 2), {}},
      // OFF, binary
      {"binary_header_only.off", "OFF BINARY\n", {"byte 11", "counts"}},
      {"binary_negative_count.off", off_binary(-4, 1, {}, {}), {"byte 11", "negative"}},
      {"binary_huge_count.off", off_binary(2000000000, 2000000000, {}, {}), {"byte 11", "2000000000"}},
      {"binary_truncated_vertices.off", off_binary(4, 1, {0, 0, 0, 1, 0, 0}, {}), {"byte 11"}},
      {"binary_truncated_faces.off",
       off_binary(4, 2, kTetraCoords, {3, 0, 1, 2, 0, 5, 0, 1}),
       {"byte 91", "file ends inside face 1 of 2"}},
      {"binary_truncated_in_face.off",
       off_binary(4, 1, kTetraCoords, {3, 0, 1, 2, 0}).substr(0, 78),
       {"byte 11", "need at least 64 bytes"}},
      {"binary_nan.off",
       off_binary(4, 1, {0, 0, 0, 1, 0, 0, 0, NAN, 0, 0, 0, 1}, {3, 0, 1, 2, 0}),
       {"byte 51", "vertex 2", "not a finite number"}},
      {"binary_index_out_of_range.off",
       off_binary(4, 1, kTetraCoords, {3, 0, 1, 7, 0}),
       {": byte ", "vertex index 7 out of range"}},
      {"binary_negative_index.off",
       off_binary(4, 1, kTetraCoords, {3, 0, -2, 1, 0}),
       {"vertex index -2 out of range"}},
      {"binary_two_vertex_face.off",
       off_binary(4, 2, kTetraCoords, {3, 0, 1, 2, 0, 2, 0, 1, 0}),
       {"face 1: has 2 vertices"}},
      {"binary_bad_color_count.off",
       off_binary(4, 2, kTetraCoords, {3, 0, 1, 2, 0, 3, 0, 1, 3, 9}),
       {"byte 107", "face 1: colour count 9"}},
      {"binary_trailing.off",
       off_binary(4, 1, kTetraCoords, {3, 0, 1, 2, 0, 77}),
       {"unexpected data after the last face"}},
      {"binary_random_after_header.off", "OFF BINARY\n" + random_bytes(3000, 3), {"byte "}},
      // OBJ
      {"empty.obj", "", {"no vertices"}},
      {"comments_only.obj", "# nothing\n\n", {"no vertices"}},
      {"short_vertex.obj", "v 0 0\n", {":1:", "expected 3 coordinates, found 2"}},
      {"nan.obj", "v 0 0 0\nv 1 0 0\nv 0 NaN 0\nf 1 2 3\n", {":3:", "not a finite number"}},
      {"inf.obj", "v 0 0 0\nv 1 0 inf\nv 0 1 0\nf 1 2 3\n", {":2:", "not a finite number"}},
      {"index_out_of_range.obj",
       "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\nf 1 2 9\n",
       {":5:", "vertex index 9 out of range (the file has 3 vertices)"}},
      {"relative_before_first.obj",
       "v 0 0 0\nv 1 0 0\nv 0 1 0\nf -1 -2 -4\n",
       {":4:", "before the first vertex"}},
      {"zero_index.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 0 1 2\n", {":4:", "index 0"}},
      {"bad_index.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 x/3\n", {":4:", "'x/3' is not an integer"}},
      {"two_vertex_face.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2\n", {":4:", "at least 3"}},
      {"truncated_face.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\nf 3 2", {":5:", "at least 3"}},
      {"garbage_statement.obj", "v 0 0 0\n\x01\x02 3\n", {":2:", "not an OBJ statement"}},
      {"random.obj", random_bytes(3000, 4), {}},
      // PLY
      {"empty.ply", "", {"empty"}},
      {"not_ply.ply", "plyx\n", {":1:", "expected 'ply'"}},
      {"header_only.ply", "ply\nformat ascii 1.0\nelement vertex 3\n", {":3:", "no 'end_header'"}},
      {"unknown_format.ply",
       "ply\nformat binary_middle_endian 1.0\nend_header\n",
       {":2:", "unknown PLY format"}},
      {"float_list_count.ply",
       ply_binary_header("element vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
                         "element face 1\nproperty list float int vertex_indices\n"),
       {":8:", "count type 'float' must be an integer type"}},
      {"float_indices.ply",
       ply_binary_header("element vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
                         "element face 1\nproperty list uchar float vertex_indices\n") +
           three_le_vertices(),
       {":7:", "integer type"}},
      {"unknown_type.ply",
       ply_binary_header("element vertex 1\nproperty float128 x\n"),
       {":4:", "unknown property type"}},
      {"missing_z.ply",
       ply_binary_header("element vertex 1\nproperty float x\nproperty float y\n"),
       {":3:", "'z'"}},
      {"no_vertex_element.ply",
       ply_binary_header("element face 0\nproperty list uchar int vertex_indices\n"),
       {"no 'vertex' element"}},
      {"property_first.ply",
       "ply\nformat ascii 1.0\nproperty float x\nend_header\n",
       {":3:", "before any 'element'"}},
      {"huge_vertex_count.ply",
       ply_binary_header(
           "element vertex 1000000000000\nproperty float x\nproperty float y\nproperty float z\n"),
       {":3:", "1000000000000"}},
      {"huge_ascii_count.ply",
       "ply\nformat ascii 1.0\nelement vertex 4000000000\nproperty float x\nproperty float y\nproperty float "
       "z\n"
       "end_header\n0 0 0\n",
       {":3:", "4000000000"}},
      {"truncated_vertices.ply",
       ply_binary_header(kPlyTriangleHeader) + three_le_vertices().substr(0, 30),
       {":3:", "element 'vertex' claims 3 records"}},
      {"truncated_faces.ply",
       ply_binary_header(kPlyTriangleHeader) + three_le_vertices() + le_face({0, 1, 2}).substr(0, 9),
       {"byte 205", "file ends inside element 'face' (record 0 of 1)"}},
      {"truncated_vertices_ascii.ply",
       "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
       "element face 1\nproperty list uchar int vertex_indices\nend_header\n"
       "0.00000000 0.00000000 0.00000000\n1.00000000 0.00000000 0.00000000\n",
       {":11:", "file ends inside element 'vertex' (record 2 of 3)"}},
      {"truncated_faces_ascii.ply",
       "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
       "element face 2\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n3 "
       "2 1",
       {":14:", "file ends inside element 'face' (record 1 of 2)"}},
      {"nan.ply",
       ply_binary_header(kPlyTriangleHeader) + three_le_vertices(NAN) + le_face({0, 1, 2}),
       {"byte 189", "coordinate z", "not a finite number"}},
      {"inf_ascii.ply",
       "ply\nformat ascii 1.0\nelement vertex 3\nproperty double x\nproperty double y\nproperty double z\n"
       "element face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 inf 0\n3 0 1 2\n",
       {":12:", "'inf' is not a finite number"}},
      {"index_out_of_range.ply",
       ply_binary_header(kPlyTriangleHeader) + three_le_vertices() + le_face({0, 1, 3}),
       {"byte 214", "vertex index 3 out of range (the file has 3 vertices)"}},
      {"negative_index.ply",
       ply_binary_header(kPlyTriangleHeader) + three_le_vertices() + le_face({0, -1, 2}),
       {"byte 210", "vertex index -1 out of range"}},
      {"two_vertex_face.ply",
       ply_binary_header(kPlyTriangleHeader) + three_le_vertices() + le_face({0, 1}),
       {"byte 205", "face has 2 vertices"}},
      {"trailing.ply",
       ply_binary_header(kPlyTriangleHeader) + three_le_vertices() + le_face({0, 1, 2}) + "xyz",
       {"byte 218", "unexpected data after the last element (3 bytes)"}},
      {"trailing_ascii.ply",
       "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
       "end_header\n0 0 0\n1 0 0\n0 1 0\n0 0 0\n",
       {":11:", "unexpected content after the last element"}},
      {"strip_out_of_range.ply",
       ply_binary_header("element vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
                         "element tristrips 1\nproperty list int int vertex_indices\n") +
           three_le_vertices() +
           [] {
             std::string s;
             for (std::uint32_t v : {4u, 0u, 1u, 2u, 5u}) put_le32(s, v);
             return s;
           }(),
       {"element 'tristrips' record 0: vertex index 5 out of range"}},
      {"random_after_header.ply", ply_binary_header(kPlyTriangleHeader) + random_bytes(500, 5), {"byte "}},
      {"random.ply", random_bytes(3000, 6), {}},
      // STL
      {"empty.stl", "", {"empty"}},
      {"short.stl", "abc", {"too short"}},
      {"huge_count.stl", stl_binary(4000000000u, 1), {"byte 80", "4000000000 triangles"}},
      {"binary_nan.stl", stl_binary(2, 2, NAN), {"byte 128", "triangle 0", "not a finite number"}},
      {"missing_endloop.stl",
       "solid t\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 0 1 "
       "0\nendfacet\nendsolid t\n",
       {":7:", "expected 'endloop', found 'endfacet'"}},
      {"four_vertices.stl",
       "solid t\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 0 1 0\nvertex 1 1 "
       "0\nendloop\n"
       "endfacet\nendsolid t\n",
       {":7:", "expected 'endloop', found 'vertex'"}},
      {"no_endsolid.stl", kGoodAsciiStl.substr(0, kGoodAsciiStl.find("endsolid")), {":8:", "no 'endsolid'"}},
      {"truncated.stl", kGoodAsciiStl.substr(0, 60), {"file ends inside facet 0"}},
      {"nan.stl",
       "solid t\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 nan 0\nvertex 0 1 0\n",
       {":5:", "finite"}},
      {"trailing.stl", kGoodAsciiStl + "garbage\n", {":10:", "after 'endsolid'"}},
      {"random.stl", random_bytes(3001, 7), {}},
  };
  return c;
}

class BrokenFiles : public ::testing::TestWithParam<BrokenCase> {};

TEST_P(BrokenFiles, ThrowIoErrorNamingFileAndPlace) {
  const BrokenCase& c = GetParam();
  const fs::path dir = scratch_dir("broken_" + c.name);
  const fs::path file = dir / c.name;
  write_file(file, c.content);
  EXPECT_THROW(read_mesh(file), IoError);
  try {
    read_mesh(file);
  } catch (const IoError& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find(file.string()), std::string::npos) << message;
    for (const std::string& part : c.expected) {
      EXPECT_NE(message.find(part), std::string::npos)
          << "message \"" << message << "\" lacks \"" << part << "\"";
    }
  } catch (const std::exception& e) {
    ADD_FAILURE() << "not an IoError: " << e.what();
  }
}

INSTANTIATE_TEST_SUITE_P(Io, BrokenFiles, ::testing::ValuesIn(corpus()),
                         [](const ::testing::TestParamInfo<BrokenCase>& param_info) {
                           std::string name = param_info.param.name;
                           for (char& ch : name) {
                             if (!std::isalnum(static_cast<unsigned char>(ch))) ch = '_';
                           }
                           return name;
                         });

TEST(BrokenFilesMisc, EachReaderRefusesTheOtherFormats) {
  const fs::path dir = scratch_dir("broken_misc");
  const fs::path stl = dir / "mesh.stl";
  write_file(stl, kGoodAsciiStl);
  EXPECT_THROW(read_off(stl), IoError);
  EXPECT_THROW(read_ply(stl), IoError);
  EXPECT_THROW(read_obj(stl), IoError);
  EXPECT_NO_THROW(read_stl(stl));
  const fs::path missing = dir / "missing.off";
  try {
    read_mesh(missing);
    ADD_FAILURE() << "no IoError";
  } catch (const IoError& e) {
    EXPECT_NE(std::string(e.what()).find("missing.off"), std::string::npos) << e.what();
  }
  EXPECT_THROW(read_mesh(dir), IoError);  // a folder
  const fs::path unknown = dir / "mesh.xyz";
  write_file(unknown, "hello world\n");
  EXPECT_THROW(read_mesh(unknown), IoError);
}

}  // namespace
