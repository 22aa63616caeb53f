// SPDX-License-Identifier: GPL-3.0-or-later
// The format readers behind read_mesh, working on an already opened InputFile so that
// read_mesh can look at the content before choosing one.
#pragma once

#include <cstdint>
#include <span>
#include <string_view>
#include <vector>

#include "hpdsmt/io/mesh_io.h"
#include "io/io_util.h"

namespace hpdsmt::io_detail {

/// Vertex indices are 32-bit and the all-ones value is reserved as "invalid" by the mesh
/// handles, so a file may have at most this many vertices.
inline constexpr std::uint64_t max_vertices = 0xFFFFFFFEu;

TriangleSoup read_off_file(InputFile& in, ReadReport* report);
TriangleSoup read_obj_file(InputFile& in, ReadReport* report);
TriangleSoup read_ply_file(InputFile& in, ReadReport* report);
TriangleSoup read_stl_file(InputFile& in, ReadReport* report);

/// OFF header keywords: [ST][C][N][4][n]OFF.
struct OffKeyword {
  bool texture = false;      // ST: two texture coordinates per vertex
  bool color = false;        // C: a colour per vertex
  bool normal = false;       // N: a normal per vertex
  bool homogeneous = false;  // 4: x y z w
  bool dimension = false;    // n: the dimension follows the keyword
};
bool parse_off_keyword(std::string_view token, OffKeyword& keyword);

/// Collects the faces of a file in order, triangulating polygons. When the points are not
/// all known yet (OBJ may refer forward, PLY may put faces before vertices) polygons are
/// kept aside, their triangles reserved in place, and triangulated by finish().
class FaceBuilder {
 public:
  FaceBuilder(TriangleSoup& mesh, bool points_final) : mesh_(mesh), points_final_(points_final) {}

  /// `face` has at least 3 indices, all valid for the finished point list.
  void add(std::span<const std::uint32_t> face);
  /// Triangulates the polygons kept aside; call once all points are read.
  void finish();

  [[nodiscard]] std::uint64_t polygons() const { return polygons_; }
  [[nodiscard]] std::uint64_t polygons_triangulated() const { return polygons_triangulated_; }

 private:
  struct Pending {
    std::size_t first_triangle;
    std::size_t first_index;
    std::size_t size;
  };
  TriangleSoup& mesh_;
  bool points_final_;
  std::vector<std::uint32_t> pending_indices_;
  std::vector<Pending> pending_;
  std::vector<Triangle> scratch_;
  std::uint64_t polygons_ = 0;
  std::uint64_t polygons_triangulated_ = 0;
};

}  // namespace hpdsmt::io_detail
