// SPDX-License-Identifier: GPL-3.0-or-later
// Wavefront OBJ: only the geometry ('v' and 'f'); every other statement is skipped.
#include <cmath>
#include <string>

#include "io/readers.h"

namespace hpdsmt::io_detail {

namespace {

bool is_identifier(std::string_view word) {
  const auto letter = [](char c) { return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || c == '_'; };
  if (word.empty() || !letter(word.front())) return false;
  for (char c : word) {
    if (!letter(c) && !(c >= '0' && c <= '9')) return false;
  }
  return true;
}

}  // namespace

TriangleSoup read_obj_file(InputFile& in, ReadReport* report) {
  TriangleSoup mesh;
  // Faces may name vertices defined further down, so polygons wait for the last vertex.
  FaceBuilder faces(mesh, false);
  std::vector<std::uint32_t> face;
  std::string joined;
  std::uint64_t largest_index = 0;  // largest 0-based index met, checked at the end
  std::uint64_t largest_index_line = 0;
  bool any_face = false;

  std::string_view raw;
  while (in.next_line(raw)) {
    const std::uint64_t line_number = in.line_number();
    std::string_view line = raw;
    if (!line.empty() && line.back() == '\\') {
      // A trailing backslash continues the statement on the next line.
      joined.assign(line.substr(0, line.size() - 1));
      joined.push_back(' ');
      std::string_view more;
      while (in.next_line(more)) {
        if (!more.empty() && more.back() == '\\') {
          joined.append(more.substr(0, more.size() - 1));
          joined.push_back(' ');
        } else {
          joined.append(more);
          break;
        }
      }
      line = joined;
    }
    Tokens tokens(strip_comment(line));
    std::string_view keyword;
    if (!tokens.next(keyword)) continue;
    std::string_view token;

    if (keyword == "v") {
      double c[3];
      for (int k = 0; k < 3; ++k) {
        if (!tokens.next(token)) {
          in.fail_line(line_number,
                       str_cat("vertex ", mesh.points.size(), ": expected 3 coordinates, found ", k));
        }
        if (!parse_double(token, c[k])) {
          in.fail_line(line_number, str_cat("vertex ", mesh.points.size(), ": coordinate ",
                                            quoted_text(token), " is not a number"));
        }
        if (!std::isfinite(c[k])) {
          in.fail_line(line_number, str_cat("vertex ", mesh.points.size(), ": coordinate ",
                                            quoted_text(token), " is not a finite number"));
        }
      }
      // An optional w and vertex colours may follow; they do not change the position.
      if (mesh.points.size() >= max_vertices)
        in.fail_line(line_number, "too many vertices for 32-bit indices");
      mesh.points.push_back({c[0], c[1], c[2]});
    } else if (keyword == "f") {
      face.clear();
      while (tokens.next(token)) {
        // "v", "v/vt", "v/vt/vn" or "v//vn": only the vertex index matters.
        const std::string_view vertex = token.substr(0, token.find('/'));
        std::int64_t index = 0;
        if (!parse_int(vertex, index)) {
          in.fail_line(line_number, str_cat("face: vertex index ", quoted_text(token), " is not an integer"));
        }
        std::uint64_t resolved = 0;
        if (index == 0) {
          in.fail_line(line_number, "face: vertex index 0 is invalid (OBJ indices start at 1)");
        } else if (index < 0) {
          // Relative: -1 is the last vertex defined so far.
          const std::uint64_t back = 0 - static_cast<std::uint64_t>(index);
          if (back > mesh.points.size()) {
            in.fail_line(line_number,
                         str_cat("face: relative vertex index ", index, " points before the first vertex (",
                                 mesh.points.size(), " vertices defined so far)"));
          }
          resolved = mesh.points.size() - back;
        } else {
          resolved = static_cast<std::uint64_t>(index) - 1;
          if (resolved >= max_vertices) {
            in.fail_line(line_number, str_cat("face: vertex index ", index, " out of range"));
          }
          if (resolved >= largest_index) {
            largest_index = resolved;
            largest_index_line = line_number;
          }
        }
        face.push_back(static_cast<std::uint32_t>(resolved));
      }
      if (face.size() < 3) {
        in.fail_line(line_number, str_cat("face has ", face.size(), " vertices (at least 3 needed)"));
      }
      any_face = true;
      faces.add(face);
    } else if (!is_identifier(keyword)) {
      // vt, vn, g, o, s, l, p, usemtl, mtllib, ... are skipped, but text that cannot be an
      // OBJ statement means this is not an OBJ file (or a damaged one).
      in.fail_line(line_number, str_cat("unexpected ", quoted_text(keyword), " (not an OBJ statement)"));
    }
  }
  if (mesh.points.empty()) in.fail("no vertices ('v' lines) in the file");
  if (any_face && largest_index >= mesh.points.size()) {
    in.fail_line(largest_index_line,
                 str_cat("face: vertex index ", largest_index + 1, " out of range (the file has ",
                         mesh.points.size(), " vertices)"));
  }
  faces.finish();
  if (report != nullptr) {
    *report = {};
    report->format = "obj";
    report->polygons = faces.polygons();
    report->polygons_triangulated = faces.polygons_triangulated();
  }
  return mesh;
}

}  // namespace hpdsmt::io_detail
