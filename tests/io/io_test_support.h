// SPDX-License-Identifier: GPL-3.0-or-later
// Helpers shared by the io tests: paths, file writing, procedural meshes and a closedness check.
#pragma once

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>
#include <vector>

#include "hpdsmt/mesh/triangle_soup.h"
#include "test_paths.h"

namespace hpdsmt::io_test {

namespace fs = std::filesystem;

inline fs::path data_dir() {
  return ::hpdsmt::test::data_dir();
}

/// A fresh folder for one test's files, under the build tree.
inline fs::path scratch_dir(const std::string& name) {
  return ::hpdsmt::test::scratch_dir("io/" + name);
}

using ::hpdsmt::test::read_file;
using ::hpdsmt::test::write_file;

/// Big-endian int32 / float32 bytes, for hand-made binary OFF files.
inline void put_be32(std::string& out, std::uint32_t v) {
  for (int shift = 24; shift >= 0; shift -= 8) out.push_back(static_cast<char>((v >> shift) & 0xFFu));
}
inline void put_be_int(std::string& out, std::int32_t v) {
  put_be32(out, static_cast<std::uint32_t>(v));
}
inline void put_be_float(std::string& out, float f) {
  std::uint32_t v;
  std::memcpy(&v, &f, 4);
  put_be32(out, v);
}
inline void put_le32(std::string& out, std::uint32_t v) {
  for (int shift = 0; shift < 32; shift += 8) out.push_back(static_cast<char>((v >> shift) & 0xFFu));
}
inline void put_le_float(std::string& out, float f) {
  std::uint32_t v;
  std::memcpy(&v, &f, 4);
  put_le32(out, v);
}

/// A regular octahedron, outward oriented.
inline TriangleSoup octahedron() {
  TriangleSoup m;
  m.points = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
  m.triangles = {{0, 2, 4}, {2, 1, 4}, {1, 3, 4}, {3, 0, 4}, {2, 0, 5}, {1, 2, 5}, {3, 1, 5}, {0, 3, 5}};
  return m;
}

/// The surface of the cube [0, 1]^3 with each face split into n x n quads (two triangles
/// each), shared vertices welded, outward oriented; coordinates are perturbed irrational
/// numbers so that a round trip must keep all 17 significant digits.
inline TriangleSoup subdivided_cube(int n) {
  TriangleSoup m;
  std::vector<std::array<int, 3>> keys;
  const auto vertex = [&](std::array<int, 3> k) -> std::uint32_t {
    const auto it = std::find(keys.begin(), keys.end(), k);
    if (it != keys.end()) return static_cast<std::uint32_t>(it - keys.begin());
    keys.push_back(k);
    const double s = 1.0 / n;
    m.points.push_back({k[0] * s + 1e-3 * std::sin(k[1] + 0.1 * k[2]), k[1] * s + 1e-3 * std::cos(k[0] * 1.7),
                        k[2] * s - 1e-3 * std::sin(0.3 * k[0] + k[1])});
    return static_cast<std::uint32_t>(keys.size() - 1);
  };
  for (int axis = 0; axis < 3; ++axis) {
    for (int side = 0; side < 2; ++side) {
      const int u_axis = (axis + 1) % 3;
      const int v_axis = (axis + 2) % 3;
      for (int i = 0; i < n; ++i) {
        for (int j = 0; j < n; ++j) {
          std::uint32_t c[4];
          const int du[4] = {0, 1, 1, 0};
          const int dv[4] = {0, 0, 1, 1};
          for (int k = 0; k < 4; ++k) {
            std::array<int, 3> key{};
            key[static_cast<std::size_t>(axis)] = side * n;
            key[static_cast<std::size_t>(u_axis)] = i + du[k];
            key[static_cast<std::size_t>(v_axis)] = j + dv[k];
            c[k] = vertex(key);
          }
          // (u, v, axis) is right-handed, so counter-clockwise in (u, v) faces +axis.
          if (side == 1) {
            m.triangles.push_back({c[0], c[1], c[2]});
            m.triangles.push_back({c[0], c[2], c[3]});
          } else {
            m.triangles.push_back({c[0], c[2], c[1]});
            m.triangles.push_back({c[0], c[3], c[2]});
          }
        }
      }
    }
  }
  return m;
}

struct EdgeStats {
  std::size_t border_edges = 0;       // directed edges whose opposite is missing
  std::size_t repeated_directed = 0;  // directed edges used twice (inconsistent orientation or non-manifold)
  std::size_t degenerate_triangles = 0;
  std::size_t undirected_edges = 0;
  bool closed() const { return border_edges == 0 && repeated_directed == 0 && degenerate_triangles == 0; }
};

/// Every undirected edge used by exactly two triangles in opposite directions <=> closed().
inline EdgeStats edge_stats(const TriangleSoup& mesh) {
  EdgeStats stats;
  std::vector<std::uint64_t> directed;
  directed.reserve(mesh.triangles.size() * 3);
  for (const Triangle& t : mesh.triangles) {
    if (t[0] == t[1] || t[1] == t[2] || t[0] == t[2]) ++stats.degenerate_triangles;
    for (int k = 0; k < 3; ++k) {
      directed.push_back((std::uint64_t{t[static_cast<std::size_t>(k)]} << 32) |
                         t[static_cast<std::size_t>((k + 1) % 3)]);
    }
  }
  std::sort(directed.begin(), directed.end());
  for (std::size_t i = 0; i + 1 < directed.size(); ++i) {
    if (directed[i] == directed[i + 1]) ++stats.repeated_directed;
  }
  directed.erase(std::unique(directed.begin(), directed.end()), directed.end());
  std::size_t paired = 0;
  for (const std::uint64_t e : directed) {
    const std::uint64_t reverse = (e << 32) | (e >> 32);
    if (std::binary_search(directed.begin(), directed.end(), reverse)) {
      ++paired;
    } else {
      ++stats.border_edges;
    }
  }
  stats.undirected_edges = paired / 2 + stats.border_edges;
  return stats;
}

}  // namespace hpdsmt::io_test
