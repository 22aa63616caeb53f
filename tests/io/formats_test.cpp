// SPDX-License-Identifier: GPL-3.0-or-later
// What each reader accepts: the format variants MeshLab and CGAL read.
#include <gtest/gtest.h>

#include <string>

#include "hpdsmt/io/mesh_io.h"
#include "hpdsmt/mesh/exceptions.h"
#include "io_test_support.h"

using namespace hpdsmt;
using namespace hpdsmt::io_test;

namespace {

TriangleSoup read_text(const std::string& name, const std::string& content, ReadReport* report = nullptr) {
  const fs::path dir = scratch_dir("formats_" + name);
  write_file(dir / name, content);
  return read_mesh(dir / name, report);
}

const std::vector<Vec3> kTetraPoints = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
const std::vector<Triangle> kTetraTriangles = {{0, 2, 1}, {0, 1, 3}, {1, 2, 3}, {0, 3, 2}};

void expect_tetra(const TriangleSoup& m) {
  EXPECT_EQ(m.points, kTetraPoints);
  EXPECT_EQ(m.triangles, kTetraTriangles);
}

const std::string kTetraOffFaces = "3 0 2 1\n3 0 1 3\n3 1 2 3\n3 0 3 2\n";

// ---------------------------------------------------------------------------------------------
// OFF

TEST(OffFormat, PlainWithCommentsBlankLinesAndCrlf) {
  ReadReport report;
  expect_tetra(
      read_text("plain.off",
                "# leading comment\nOFF # keyword comment\n\n# counts follow\n4 4 6\n0 0 0 # v0\n"
                "1 0 0\n\n0 1 0\n0 0 1\n# faces\n3 0 2 1\n3 0 1 3   \n3 1 2 3\n3 0 3 2\n\n# the end\n",
                &report));
  EXPECT_EQ(report.format, "off");
  EXPECT_EQ(report.polygons, 4u);
  std::string crlf =
      "OFF\r\n4 4 0\r\n0 0 0\r\n1 0 0\r\n0 1 0\r\n0 0 1\r\n3 0 2 1\r\n3 0 1 3\r\n3 1 2 3\r\n3 0 3 2\r\n";
  expect_tetra(read_text("crlf.off", crlf));
  expect_tetra(
      read_text("counts_on_keyword_line.off", "OFF 4 4 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n" + kTetraOffFaces));
  expect_tetra(read_text("bom.off", "\xEF\xBB\xBFOFF\n4 4 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n" + kTetraOffFaces));
  expect_tetra(read_text("two_counts.off", "OFF\n4 4\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n" + kTetraOffFaces));
  expect_tetra(read_text("plus_and_exponent.off",
                         "OFF\n4 4 0\n0e0 +0 -0.0e+5\n1 0. .0\n0 1E0 0\n0 0 100e-2\n" + kTetraOffFaces));
}

TEST(OffFormat, KeywordVariantsWithExtraColumns) {
  expect_tetra(read_text("c.off",
                         "COFF\n4 4 0\n0 0 0 255 0 0 255\n1 0 0 0 255 0 255\n0 1 0 0 0 255 255\n"
                         "0 0 1 1 1 1 1\n" +
                             kTetraOffFaces));
  expect_tetra(read_text(
      "n.off", "NOFF\n4 4 0\n0 0 0 0 0 1\n1 0 0 0 0 1\n0 1 0 0 0 1\n0 0 1 0 0 1\n" + kTetraOffFaces));
  expect_tetra(read_text("cn.off",
                         "CNOFF\n4 4 0\n0 0 0 0 0 1 0.5 0.5 0.5 1\n1 0 0 0 0 1 1 0 0 1\n"
                         "0 1 0 0 0 1 0 1 0 1\n0 0 1 0 0 1 0 0 1 1\n" +
                             kTetraOffFaces));
  expect_tetra(
      read_text("st.off", "STOFF\n4 4 0\n0 0 0 0 0\n1 0 0 1 0\n0 1 0 0 1\n0 0 1 1 1\n" + kTetraOffFaces));
  expect_tetra(read_text("stcnoff.off",
                         "STCNOFF\n4 4 0\n0 0 0 0 0 1 1 1 1 1 0 0\n1 0 0 0 0 1 1 1 1 1 0 0\n"
                         "0 1 0 0 0 1 1 1 1 1 0 0\n0 0 1 0 0 1 1 1 1 1 0 0\n" +
                             kTetraOffFaces));
  expect_tetra(read_text("homogeneous.off",
                         "4OFF\n4 4 0\n0 0 0 2\n2 0 0 2\n0 0.5 0 0.5\n0 0 -3 -3\n" + kTetraOffFaces));
  expect_tetra(read_text("ndim.off", "nOFF 3\n4 4 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n" + kTetraOffFaces));
  // Face colours after the indices.
  expect_tetra(read_text("face_colors.off",
                         "OFF\n4 4 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 2 1 255 0 0\n"
                         "3 0 1 3 0.1 0.2 0.3 0.4\n3 1 2 3 7\n3 0 3 2\n"));
  EXPECT_THROW(read_text("dim4.off", "nOFF 4\n1 0 0\n0 0 0 0\n"), IoError);
  EXPECT_THROW(read_text("zero_w.off", "4OFF\n1 0 0\n1 2 3 0\n"), IoError);
}

TEST(OffFormat, PolygonsAreTriangulated) {
  ReadReport report;
  // A cube with quads, and a non-convex (L-shaped) hexagon.
  const TriangleSoup cube = read_text("cube.off",
                                      "OFF\n8 6 12\n0 0 0\n1 0 0\n0 1 0\n1 1 0\n0 0 1\n1 0 1\n0 1 1\n1 1 1\n"
                                      "4 0 2 3 1\n4 4 5 7 6\n4 0 1 5 4\n4 2 6 7 3\n4 0 4 6 2\n4 1 3 7 5\n",
                                      &report);
  EXPECT_EQ(cube.triangles.size(), 12u);
  EXPECT_EQ(report.polygons, 6u);
  EXPECT_EQ(report.polygons_triangulated, 6u);
  EXPECT_TRUE(edge_stats(cube).closed());
  const TriangleSoup l_shape =
      read_text("l.off", "OFF\n6 1 0\n0 0 0\n2 0 0\n2 1 0\n1 1 0\n1 2 0\n0 2 0\n6 0 1 2 3 4 5\n", &report);
  ASSERT_EQ(l_shape.triangles.size(), 4u);
  for (const Triangle& t : l_shape.triangles) {
    const Vec3 n =
        cross(l_shape.points[t[1]] - l_shape.points[t[0]], l_shape.points[t[2]] - l_shape.points[t[0]]);
    EXPECT_GT(n.z, 0.0) << "a triangle outside the L or flipped";
  }
}

TEST(OffFormat, BinaryWithAndWithoutColourCounts) {
  const auto make = [](bool colors, const std::string& keyword) {
    std::string s = keyword + " BINARY\n";
    put_be_int(s, 4);
    put_be_int(s, 4);
    put_be_int(s, 0);
    for (const Vec3& p : kTetraPoints) {
      put_be_float(s, static_cast<float>(p.x));
      put_be_float(s, static_cast<float>(p.y));
      put_be_float(s, static_cast<float>(p.z));
      if (keyword == "COFF") {
        for (int k = 0; k < 4; ++k) put_be_float(s, 0.5f);
      }
    }
    int f = 0;
    for (const Triangle& t : kTetraTriangles) {
      put_be_int(s, 3);
      for (std::uint32_t v : t) put_be_int(s, static_cast<std::int32_t>(v));
      if (colors) {
        put_be_int(s, f % 5);  // 0 to 4 colour components
        for (int k = 0; k < f % 5; ++k) put_be_float(s, 1.0f);
      }
      ++f;
    }
    return s;
  };
  ReadReport report;
  expect_tetra(read_text("geomview.off", make(true, "OFF"), &report));
  EXPECT_EQ(report.format, "off-binary");
  expect_tetra(read_text("binary_plain.off", make(false, "OFF"), &report));
  expect_tetra(read_text("coff.off", make(true, "COFF"), &report));
  expect_tetra(read_text("leading_comment.off", "# binary follows\n" + make(true, "OFF")));
}

// ---------------------------------------------------------------------------------------------
// OBJ

TEST(ObjFormat, FaceIndexFormsNegativeIndicesAndIgnoredStatements) {
  ReadReport report;
  const std::string obj =
      "# comment\nmtllib tetra.mtl\no tetra\ng group\ns 1\nusemtl red\n"
      "v 0 0 0\nv 1 0 0 1.0\nv 0 1 0 0.5 0.5 0.5\nv 0 0 1 1 0.2 0.3 0.4\n"
      "vt 0 0\nvt 1 0\nvt 0 1\nvn 0 0 1\nvp 0.5\n"
      "f 1 3 2\nf 1/1 2/2 4/3\nf 2/1/1 3/2/1 4/3/1\nf -4//1 -1//1 -2//1 # relative\n"
      "l 1 2\np 1\n";
  expect_tetra(read_text("tetra.obj", obj, &report));
  EXPECT_EQ(report.format, "obj");
  EXPECT_EQ(report.polygons, 4u);
}

TEST(ObjFormat, ContinuationsPolygonsAndForwardReferences) {
  ReadReport report;
  const TriangleSoup m =
      read_text("poly.obj", "f 1 2 3 \\\n  4 5\nv 0 0 0\nv 2 0 0\nv 2 2 \\\n 0\nv 1 3 0\nv 0 2 0\n", &report);
  EXPECT_EQ(m.points.size(), 5u);
  EXPECT_EQ(m.points[2], (Vec3{2, 2, 0}));
  EXPECT_EQ(m.triangles.size(), 3u);
  EXPECT_EQ(report.polygons, 1u);
  EXPECT_EQ(report.polygons_triangulated, 1u);
  for (const Triangle& t : m.triangles) {
    const Vec3 n = cross(m.points[t[1]] - m.points[t[0]], m.points[t[2]] - m.points[t[0]]);
    EXPECT_GT(n.z, 0.0);
  }
}

// ---------------------------------------------------------------------------------------------
// PLY

std::string ply_tetra_ascii(const std::string& type) {
  return "ply\nformat ascii 1.0\ncomment a comment\nobj_info some info\nelement vertex 4\nproperty " + type +
         " x\nproperty " + type + " y\nproperty " + type +
         " z\nelement face 4\nproperty list uchar int vertex_indices\n"
         "end_header\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n" +
         kTetraOffFaces;
}

TEST(PlyFormat, AsciiWithEveryScalarTypeName) {
  for (const char* type : {"char", "uchar", "short", "ushort", "int", "uint", "float", "double", "int8",
                           "uint8", "int16", "uint16", "int32", "uint32", "float32", "float64"}) {
    ReadReport report;
    expect_tetra(read_text(std::string("ascii_") + type + ".ply", ply_tetra_ascii(type), &report));
    EXPECT_EQ(report.format, "ply-ascii");
  }
}

template <class T>
void put_value(std::string& s, T value, bool big) {
  unsigned char bytes[sizeof(T)];
  std::memcpy(bytes, &value, sizeof(T));
  if (big) std::reverse(bytes, bytes + sizeof(T));
  s.append(reinterpret_cast<const char*>(bytes), sizeof(T));
}

// A tetrahedron with unknown scalar and list properties and an unknown element in between.
std::string ply_tetra_binary(bool big, const std::string& type) {
  std::string s =
      std::string("ply\nformat ") + (big ? "binary_big_endian" : "binary_little_endian") +
      " 1.0\ncomment binary\nelement vertex 4\nproperty uchar red\nproperty " + type + " x\nproperty " +
      type + " y\nproperty list ushort short unknown_list\nproperty " + type +
      " z\nproperty double confidence\nelement edge 2\nproperty int vertex1\nproperty list uint8 float32 "
      "weights\nelement face 4\nproperty list uint8 uint32 vertex_index\nproperty int flags\n"
      "element material 1\nproperty float shininess\nend_header\n";
  for (const Vec3& p : kTetraPoints) {
    put_value<std::uint8_t>(s, 200, big);
    const auto coord = [&](double v) {
      if (type == "float") put_value<float>(s, static_cast<float>(v), big);
      if (type == "double") put_value<double>(s, v, big);
      if (type == "short") put_value<std::int16_t>(s, static_cast<std::int16_t>(v), big);
      if (type == "uchar") put_value<std::uint8_t>(s, static_cast<std::uint8_t>(v), big);
      if (type == "int") put_value<std::int32_t>(s, static_cast<std::int32_t>(v), big);
    };
    coord(p.x);
    coord(p.y);
    put_value<std::uint16_t>(s, 2, big);
    put_value<std::int16_t>(s, -7, big);
    put_value<std::int16_t>(s, 7, big);
    coord(p.z);
    put_value<double>(s, 0.5, big);
  }
  for (int e = 0; e < 2; ++e) {
    put_value<std::int32_t>(s, e, big);
    put_value<std::uint8_t>(s, 1, big);
    put_value<float>(s, 1.5f, big);
  }
  for (const Triangle& t : kTetraTriangles) {
    put_value<std::uint8_t>(s, 3, big);
    for (std::uint32_t v : t) put_value<std::uint32_t>(s, v, big);
    put_value<std::int32_t>(s, -1, big);
  }
  put_value<float>(s, 3.0f, big);
  return s;
}

TEST(PlyFormat, BinaryBothByteOrdersSkippingUnknownPropertiesAndElements) {
  for (const bool big : {false, true}) {
    for (const char* type : {"float", "double", "short", "uchar", "int"}) {
      ReadReport report;
      expect_tetra(
          read_text(std::string(big ? "be_" : "le_") + type + ".ply", ply_tetra_binary(big, type), &report));
      EXPECT_EQ(report.format, big ? "ply-binary-be" : "ply-binary-le");
      EXPECT_EQ(report.polygons, 4u);
    }
  }
}

TEST(PlyFormat, FacesBeforeVerticesAndPolygons) {
  ReadReport report;
  const TriangleSoup m =
      read_text("faces_first.ply",
                "ply\nformat ascii 1.0\nelement face 2\nproperty list uchar int vertex_indices\n"
                "element vertex 5\nproperty float x\nproperty float y\nproperty float z\n"
                "end_header\n5 0 1 2 3 4\n3 0 2 1\n0 0 0\n2 0 0\n2 2 0\n1 3 0\n0 2 0\n",
                &report);
  ASSERT_EQ(m.triangles.size(), 4u);
  EXPECT_EQ(m.triangles[3], (Triangle{0, 2, 1}));  // file order kept
  EXPECT_EQ(report.polygons, 2u);
  EXPECT_EQ(report.polygons_triangulated, 1u);
}

TEST(PlyFormat, TriangleStripsWithRestartsAndDegenerateTriangles) {
  std::string s =
      "ply\nformat binary_little_endian 1.0\nelement vertex 7\nproperty float x\nproperty float y\n"
      "property float z\nelement tristrips 2\nproperty list int int vertex_indices\nend_header\n";
  for (int i = 0; i < 7; ++i) {
    put_le_float(s, static_cast<float>(i));
    put_le_float(s, static_cast<float>(i % 2));
    put_le_float(s, 0.0f);
  }
  // Strip 0,1,2,3 ; restart ; 4,5,5,6 (the repeated 5 gives two degenerate triangles).
  const std::vector<std::int32_t> first = {0, 1, 2, 3, -1, 4, 5, 5, 6};
  const std::vector<std::int32_t> second = {6, 5, 4};
  for (const auto* strip : {&first, &second}) {
    put_le32(s, static_cast<std::uint32_t>(strip->size()));
    for (std::int32_t v : *strip) put_le32(s, static_cast<std::uint32_t>(v));
  }
  ReadReport report;
  const TriangleSoup m = read_text("strips.ply", s, &report);
  const std::vector<Triangle> expected = {{0, 1, 2}, {1, 3, 2}, {6, 5, 4}};
  EXPECT_EQ(m.triangles, expected);
  EXPECT_EQ(report.polygons, 3u);

  const TriangleSoup ascii =
      read_text("strips_ascii.ply",
                "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\n"
                "property float z\nelement tristrips 1\nproperty list int int vertex_indices\n"
                "end_header\n0 0 0\n1 0 0\n0 1 0\n1 1 0\n4 0 1 2 3\n");
  EXPECT_EQ(ascii.triangles, (std::vector<Triangle>{{0, 1, 2}, {1, 3, 2}}));
}

// ---------------------------------------------------------------------------------------------
// STL

TEST(StlFormat, AsciiWeldsInFirstOccurrenceOrder) {
  ReadReport report;
  const TriangleSoup m =
      read_text("square.stl",
                "solid square\n  facet normal 0 0 1\n    outer loop\n      vertex 0 0 0\n"
                "      vertex 1 0 0\n      vertex 1 1 0\n    endloop\n  endfacet\n"
                "  FACET NORMAL nan nan nan\n    OUTER LOOP\n      VERTEX 0 0 -0\n"
                "      VERTEX 1 1 0\n      VERTEX 0 1 0\n    ENDLOOP\n  ENDFACET\nendsolid square\n"
                "solid second\nendsolid second\n",
                &report);
  EXPECT_EQ(report.format, "stl-ascii");
  EXPECT_EQ(m.points, (std::vector<Vec3>{{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}}));
  EXPECT_EQ(m.triangles, (std::vector<Triangle>{{0, 1, 2}, {0, 2, 3}}));
  EXPECT_EQ(report.polygons, 2u);
  EXPECT_EQ(report.welded_vertices, 2u);
}

TEST(StlFormat, BinaryIsRecognisedBySizeEvenWhenItStartsWithSolid) {
  std::string s = "solid this is really binary";
  s.resize(80, ' ');
  put_le32(s, 4);
  for (const Triangle& t : kTetraTriangles) {
    for (int k = 0; k < 3; ++k) put_le_float(s, 0.0f);
    for (std::uint32_t v : t) {
      put_le_float(s, static_cast<float>(kTetraPoints[v].x));
      put_le_float(s, static_cast<float>(kTetraPoints[v].y));
      put_le_float(s, static_cast<float>(kTetraPoints[v].z));
    }
    s += std::string(2, '\0');
  }
  ReadReport report;
  const TriangleSoup m = read_text("tetra.stl", s, &report);
  EXPECT_EQ(report.format, "stl-binary");
  EXPECT_EQ(report.welded_vertices, 8u);
  // First occurrence order: 0, 2, 1, then 3.
  EXPECT_EQ(m.points, (std::vector<Vec3>{{0, 0, 0}, {0, 1, 0}, {1, 0, 0}, {0, 0, 1}}));
  EXPECT_TRUE(edge_stats(m).closed());
  // Also without the "solid" prefix and under another extension.
  s.replace(0, 5, "abcde");
  EXPECT_EQ(read_text("tetra.bin", s).triangles.size(), 4u);
}

// ---------------------------------------------------------------------------------------------

TEST(Dispatch, ContentWinsOverExtension) {
  EXPECT_EQ(
      read_text("actually_off.ply", "OFF\n4 4 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n" + kTetraOffFaces).triangles,
      kTetraTriangles);
  EXPECT_EQ(read_text("actually_ply.obj", ply_tetra_ascii("float")).triangles, kTetraTriangles);
  EXPECT_EQ(read_text("no_extension", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n").triangles.size(), 1u);
}

}  // namespace
