// SPDX-License-Identifier: GPL-3.0-or-later
// Seeded random truncations and byte mutations of valid files: each must read or throw
// IoError, never crash (the sanitizer build checks for undefined behaviour too).
#include <gtest/gtest.h>

#include <random>
#include <string>

#include "hpdsmt/io/mesh_io.h"
#include "hpdsmt/mesh/exceptions.h"
#include "io_test_support.h"

using namespace hpdsmt;
using namespace hpdsmt::io_test;

namespace {

std::string mutate(const std::string& original, std::mt19937& rng) {
  std::string s = original;
  const auto pick = [&](std::size_t n) { return n == 0 ? 0 : static_cast<std::size_t>(rng() % n); };
  switch (rng() % 5) {
    case 0:  // truncate
      s.resize(pick(s.size()));
      break;
    case 1:  // flip a few bytes
      for (int k = 0, n = 1 + static_cast<int>(rng() % 8); k < n && !s.empty(); ++k) {
        s[pick(s.size())] = static_cast<char>(rng() & 0xFFu);
      }
      break;
    case 2: {  // overwrite a 32-bit word with an extreme value (counts, indices, sizes)
      static constexpr std::uint32_t kExtremes[] = {0u,          1u,          2u,    0x7FFFFFFFu,
                                                    0x80000000u, 0xFFFFFFFFu, 0xFFu, 0x7F800000u};
      if (s.size() >= 4) {
        const std::size_t at = pick(s.size() - 3);
        const std::uint32_t v = kExtremes[rng() % std::size(kExtremes)];
        std::memcpy(s.data() + at, &v, 4);
      }
      break;
    }
    case 3: {  // insert random bytes
      std::string junk(1 + rng() % 16, '\0');
      for (char& c : junk) c = static_cast<char>(rng() & 0xFFu);
      s.insert(pick(s.size() + 1), junk);
      break;
    }
    default:  // delete a range
      if (!s.empty()) {
        const std::size_t at = pick(s.size());
        s.erase(at, 1 + pick(std::min<std::size_t>(64, s.size() - at)));
      }
      break;
  }
  return s;
}

void read_or_io_error(const fs::path& file, const std::string& what) {
  try {
    const TriangleSoup mesh = read_mesh(file);
    for (const Vec3& p : mesh.points) ASSERT_TRUE(is_finite(p)) << what;
    for (const Triangle& t : mesh.triangles) {
      for (const std::uint32_t v : t) ASSERT_LT(v, mesh.points.size()) << what;
    }
  } catch (const IoError& e) {
    EXPECT_NE(std::string(e.what()).find(file.filename().string()), std::string::npos) << e.what();
  } catch (const std::exception& e) {
    ADD_FAILURE() << what << ": unexpected exception " << e.what();
  }
}

void fuzz(const std::string& name, const std::string& valid, unsigned seed, int rounds) {
  const fs::path dir = scratch_dir("fuzz_" + name);
  const fs::path file = dir / name;
  write_file(file, valid);
  ASSERT_NO_THROW(read_mesh(file)) << "the unmutated " << name << " must read";
  std::mt19937 rng(seed);
  for (int round = 0; round < rounds; ++round) {
    write_file(file, mutate(valid, rng));
    read_or_io_error(file, name + " round " + std::to_string(round));
  }
}

std::string binary_off_with_polygons(bool with_colors) {
  // A cube with quad faces: exercises triangulation under mutation.
  std::string s = "OFF BINARY\n";
  put_be_int(s, 8);
  put_be_int(s, 6);
  put_be_int(s, 0);
  for (int i = 0; i < 8; ++i) {
    put_be_float(s, static_cast<float>(i & 1));
    put_be_float(s, static_cast<float>((i >> 1) & 1));
    put_be_float(s, static_cast<float>((i >> 2) & 1));
  }
  const int quads[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4},
                           {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  for (const auto& q : quads) {
    put_be_int(s, 4);
    for (int v : q) put_be_int(s, v);
    if (with_colors) {
      put_be_int(s, 3);
      for (int k = 0; k < 3; ++k) put_be_float(s, 0.5f);
    }
  }
  return s;
}

std::string binary_ply_with_strips() {
  std::string s =
      "ply\nformat binary_little_endian 1.0\ncomment fuzz seed\nelement vertex 6\nproperty float x\n"
      "property float y\nproperty float z\nproperty uchar red\nelement tristrips 1\n"
      "property list int int vertex_indices\nelement face 2\nproperty list uchar uint vertex_indices\n"
      "property list uchar float texcoord\nend_header\n";
  for (int i = 0; i < 6; ++i) {
    put_le_float(s, static_cast<float>(i));
    put_le_float(s, static_cast<float>(i * i % 5));
    put_le_float(s, 0.25f * static_cast<float>(i));
    s.push_back(static_cast<char>(i * 40));
  }
  const std::int32_t strip[] = {0, 1, 2, 3, -1, 2, 3, 4, 5, 5, 4};
  put_le32(s, static_cast<std::uint32_t>(std::size(strip)));
  for (std::int32_t v : strip) put_le32(s, static_cast<std::uint32_t>(v));
  for (int f = 0; f < 2; ++f) {
    s.push_back(4);
    for (std::uint32_t v : {0u, 2u, 4u, 5u}) put_le32(s, v);
    s.push_back(2);
    put_le_float(s, 0.5f);
    put_le_float(s, 0.5f);
  }
  return s;
}

TEST(Fuzz, BinaryPlyMutations) {
  const fs::path dir = scratch_dir("fuzz_source");
  write_mesh(subdivided_cube(2), dir / "cube.ply");
  fuzz("cube.ply", read_file(dir / "cube.ply"), 1234u, 200);
}

TEST(Fuzz, BinaryPlyWithStripsAndListsMutations) {
  fuzz("strips.ply", binary_ply_with_strips(), 99u, 200);
}

TEST(Fuzz, BinaryOffMutations) {
  fuzz("quads.off", binary_off_with_polygons(true), 4321u, 200);
  fuzz("quads_plain.off", binary_off_with_polygons(false), 77u, 200);
}

TEST(Fuzz, TextFormatMutations) {
  const fs::path dir = scratch_dir("fuzz_text_source");
  write_mesh(subdivided_cube(2), dir / "cube.off");
  write_mesh(subdivided_cube(2), dir / "cube.obj");
  fuzz("cube.off", read_file(dir / "cube.off"), 5u, 200);
  fuzz("cube.obj", read_file(dir / "cube.obj"), 6u, 200);
  std::string ascii_ply =
      "ply\nformat ascii 1.0\nelement vertex 4\nproperty double x\nproperty double y\n"
      "property double z\nelement face 2\nproperty list uchar int vertex_indices\nend_header\n"
      "0 0 0\n1 0 0\n1 1 0\n0 1 0\n3 0 1 2\n4 0 1 2 3\n";
  fuzz("ascii.ply", ascii_ply, 7u, 200);
  const std::string stl =
      "solid s\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 0 1 0\nendloop\nendfacet\n"
      "facet normal 0 0 1\nouter loop\nvertex 1 0 0\nvertex 1 1 0\nvertex 0 1 0\nendloop\nendfacet\nendsolid "
      "s\n";
  fuzz("ascii.stl", stl, 8u, 200);
}

TEST(Fuzz, BinaryStlMutations) {
  std::string s(80, '\0');
  put_le32(s, 4);
  for (int t = 0; t < 4; ++t) {
    for (int k = 0; k < 12; ++k) put_le_float(s, static_cast<float>((t * 7 + k * 3) % 5));
    s += std::string(2, '\0');
  }
  fuzz("binary.stl", s, 9u, 200);
}

}  // namespace
