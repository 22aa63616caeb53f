// SPDX-License-Identifier: GPL-3.0-or-later
// OFF, as read by Geomview, CGAL and MeshLab: ASCII with [ST][C][N][4][n]OFF keywords and
// '#' comments, and "OFF BINARY" with big-endian 32-bit numbers.
#include <cmath>
#include <string>

#include "io/readers.h"

namespace hpdsmt::io_detail {

bool parse_off_keyword(std::string_view token, OffKeyword& keyword) {
  keyword = {};
  if (token.starts_with("ST")) {
    keyword.texture = true;
    token.remove_prefix(2);
  }
  const auto take = [&](char c, bool& flag) {
    if (!token.empty() && token.front() == c) {
      flag = true;
      token.remove_prefix(1);
    }
  };
  take('C', keyword.color);
  take('N', keyword.normal);
  take('4', keyword.homogeneous);
  take('n', keyword.dimension);
  return token == "OFF";
}

namespace {

// The next line with content, without its comment; false at the end of the file.
bool next_data_line(InputFile& in, std::string_view& line) {
  std::string_view raw;
  while (in.next_line(raw)) {
    line = strip_comment(raw);
    if (!is_blank(line)) return true;
  }
  return false;
}

struct Counts {
  std::uint64_t vertices = 0;
  std::uint64_t faces = 0;
};

Counts parse_counts(InputFile& in, std::string_view text, std::uint64_t line) {
  Tokens tokens(text);
  std::string_view token;
  std::int64_t values[3] = {0, 0, 0};
  int found = 0;
  while (tokens.next(token)) {
    if (found == 3)
      in.fail_line(line, str_cat("expected the counts 'V F E', found extra text ", quoted_text(token)));
    if (!parse_int(token, values[found]) || values[found] < 0) {
      in.fail_line(line, str_cat("expected the counts 'V F E', found ", quoted_text(token)));
    }
    ++found;
  }
  if (found < 2) in.fail_line(line, "expected the counts 'V F E' (at least the vertex and face counts)");
  return {static_cast<std::uint64_t>(values[0]), static_cast<std::uint64_t>(values[1])};
}

void check_vertex_count(InputFile& in, std::uint64_t vertices, std::uint64_t line_or_byte, bool binary) {
  if (vertices > max_vertices) {
    const std::string what = str_cat("vertex count ", vertices, " exceeds the limit of ", max_vertices);
    binary ? in.fail_byte(line_or_byte, what) : in.fail_line(line_or_byte, what);
  }
}

TriangleSoup read_ascii(InputFile& in, const OffKeyword& keyword, std::string_view counts_text,
                        std::uint64_t counts_line, ReadReport* report) {
  std::string_view line;
  if (counts_text.empty()) {
    if (!next_data_line(in, line)) in.fail_line(in.line_number(), "file ends before the 'V F E' counts");
    counts_text = line;
    counts_line = in.line_number();
  }
  const Counts counts = parse_counts(in, counts_text, counts_line);
  check_vertex_count(in, counts.vertices, counts_line, false);
  // The shortest vertex line is "0 0 0\n" (6 bytes), the shortest face "3 0 1 2\n" (8); the
  // last newline may be missing.
  const std::uint64_t available = in.remaining() + 1;
  if (counts.vertices > available / 6 || counts.faces > available / 8 ||
      6 * counts.vertices + 8 * counts.faces > available) {
    in.fail_line(counts_line,
                 str_cat("the counts claim ", counts.vertices, " vertices and ", counts.faces,
                         " faces, which need more than the ", in.remaining(), " bytes left in the file"));
  }
  const int coordinates = keyword.homogeneous ? 4 : 3;

  TriangleSoup mesh;
  mesh.points.reserve(counts.vertices);
  for (std::uint64_t i = 0; i < counts.vertices; ++i) {
    if (!next_data_line(in, line)) {
      in.fail_line(in.line_number(), str_cat("file ends after ", i, " of ", counts.vertices, " vertices"));
    }
    Tokens tokens(line);
    std::string_view token;
    double c[4] = {0.0, 0.0, 0.0, 1.0};
    for (int k = 0; k < coordinates; ++k) {
      if (!tokens.next(token)) {
        in.fail_line(in.line_number(),
                     str_cat("vertex ", i, ": expected ", coordinates, " coordinates, found ", k));
      }
      if (!parse_double(token, c[k])) {
        in.fail_line(in.line_number(),
                     str_cat("vertex ", i, ": coordinate ", quoted_text(token), " is not a number"));
      }
      if (!std::isfinite(c[k])) {
        in.fail_line(in.line_number(),
                     str_cat("vertex ", i, ": coordinate ", quoted_text(token), " is not a finite number"));
      }
    }
    // Whatever follows (normal, colour, texture coordinates) is not needed.
    Vec3 p{c[0], c[1], c[2]};
    if (keyword.homogeneous) {
      if (c[3] == 0.0)
        in.fail_line(in.line_number(), str_cat("vertex ", i, ": homogeneous coordinate w is zero"));
      p /= c[3];
      if (!is_finite(p))
        in.fail_line(in.line_number(), str_cat("vertex ", i, ": x/w, y/w or z/w is not finite"));
    }
    mesh.points.push_back(p);
  }

  mesh.triangles.reserve(counts.faces);
  FaceBuilder faces(mesh, true);
  std::vector<std::uint32_t> face;
  for (std::uint64_t f = 0; f < counts.faces; ++f) {
    if (!next_data_line(in, line)) {
      in.fail_line(in.line_number(), str_cat("file ends after ", f, " of ", counts.faces, " faces"));
    }
    const std::uint64_t line_number = in.line_number();
    Tokens tokens(line);
    std::string_view token;
    tokens.next(token);
    std::int64_t n = 0;
    if (!parse_int(token, n)) {
      in.fail_line(line_number,
                   str_cat("face ", f, ": vertex count ", quoted_text(token), " is not an integer"));
    }
    if (n < 3) in.fail_line(line_number, str_cat("face ", f, ": has ", n, " vertices (at least 3 needed)"));
    if (static_cast<std::uint64_t>(n) > line.size()) {
      in.fail_line(line_number,
                   str_cat("face ", f, ": claims ", n, " vertices, more than the line can hold"));
    }
    face.clear();
    for (std::int64_t k = 0; k < n; ++k) {
      if (!tokens.next(token)) {
        in.fail_line(line_number, str_cat("face ", f, ": expected ", n, " vertex indices, found ", k));
      }
      std::int64_t index = 0;
      if (!parse_int(token, index)) {
        in.fail_line(line_number,
                     str_cat("face ", f, ": vertex index ", quoted_text(token), " is not an integer"));
      }
      if (index < 0) in.fail_line(line_number, str_cat("face ", f, ": vertex index ", index, " is negative"));
      if (static_cast<std::uint64_t>(index) >= counts.vertices) {
        in.fail_line(line_number, str_cat("face ", f, ": vertex index ", index,
                                          " out of range (the file has ", counts.vertices, " vertices)"));
      }
      face.push_back(static_cast<std::uint32_t>(index));
    }
    // A face colour may follow; it is not needed.
    faces.add(face);
  }
  faces.finish();

  while (next_data_line(in, line)) {
    Tokens tokens(line);
    std::string_view token;
    tokens.next(token);
    in.fail_line(in.line_number(), str_cat("unexpected content after the last face: ", quoted_text(token)));
  }
  if (report != nullptr) {
    *report = {};
    report->format = "off";
    report->polygons = faces.polygons();
    report->polygons_triangulated = faces.polygons_triangulated();
  }
  return mesh;
}

// Binary OFF faces are "n, n indices" and, after Geomview, "ncolor, ncolor floats"; some
// writers (e.g. the one of fertility-dual-polygons.off) leave out the colour count. Both
// layouts are tried on the face section: the one that uses up the file exactly wins.
struct LayoutScan {
  std::uint64_t faces = 0;  // faces that parsed
  bool exact = false;       // all faces parsed and the file ended right after them
};

LayoutScan scan_faces(InputFile& in, std::uint64_t face_count, bool with_colors) {
  LayoutScan scan;
  unsigned char word[4];
  for (; scan.faces < face_count; ++scan.faces) {
    if (!in.read(word, 4)) return scan;
    const auto n = load<std::int32_t>(word, true);
    if (n < 3 || static_cast<std::uint64_t>(n) * 4 > in.remaining()) return scan;
    if (!in.skip(static_cast<std::uint64_t>(n) * 4)) return scan;
    if (with_colors) {
      if (!in.read(word, 4)) return scan;
      const auto k = load<std::int32_t>(word, true);
      if (k < 0 || k > 4 || !in.skip(static_cast<std::uint64_t>(k) * 4)) return scan;
    }
  }
  scan.exact = in.at_end();
  return scan;
}

TriangleSoup read_binary(InputFile& in, const OffKeyword& keyword, ReadReport* report) {
  const std::uint64_t counts_offset = in.offset();
  unsigned char header[12];
  if (!in.read(header, 12)) {
    in.fail_byte(counts_offset, "file ends inside the counts (3 big-endian int32 expected after 'BINARY')");
  }
  const auto nv = load<std::int32_t>(header, true);
  const auto nf = load<std::int32_t>(header + 4, true);
  if (nv < 0 || nf < 0)
    in.fail_byte(counts_offset, str_cat("negative counts: ", nv, " vertices, ", nf, " faces"));
  const auto vertex_count = static_cast<std::uint64_t>(nv);
  const auto face_count = static_cast<std::uint64_t>(nf);
  const std::uint64_t floats_per_vertex = (keyword.homogeneous ? 4 : 3) + (keyword.normal ? 3 : 0) +
                                          (keyword.color ? 4 : 0) + (keyword.texture ? 2 : 0);
  const std::uint64_t vertex_bytes = 4 * floats_per_vertex;
  // The smallest face is a triangle without colour: 4 + 3 * 4 bytes.
  if (vertex_count * vertex_bytes + face_count * 16 > in.remaining()) {
    in.fail_byte(counts_offset,
                 str_cat("the counts claim ", vertex_count, " vertices and ", face_count,
                         " faces, which need at least ", vertex_count * vertex_bytes + face_count * 16,
                         " bytes, but only ", in.remaining(), " are left"));
  }

  TriangleSoup mesh;
  mesh.points.reserve(vertex_count);
  std::vector<unsigned char> record(vertex_bytes);
  for (std::uint64_t i = 0; i < vertex_count; ++i) {
    const std::uint64_t offset = in.offset();
    if (!in.read(record.data(), record.size())) {
      in.fail_byte(offset, str_cat("file ends inside vertex ", i, " of ", vertex_count));
    }
    double c[4] = {0.0, 0.0, 0.0, 1.0};
    for (int k = 0; k < (keyword.homogeneous ? 4 : 3); ++k) {
      c[k] = load<float>(record.data() + static_cast<std::ptrdiff_t>(4) * k, true);
      if (!std::isfinite(c[k])) {
        in.fail_byte(offset + 4 * static_cast<std::uint64_t>(k),
                     str_cat("vertex ", i, ": coordinate ", c[k], " is not a finite number"));
      }
    }
    Vec3 p{c[0], c[1], c[2]};
    if (keyword.homogeneous) {
      if (c[3] == 0.0) in.fail_byte(offset, str_cat("vertex ", i, ": homogeneous coordinate w is zero"));
      p /= c[3];
      if (!is_finite(p)) in.fail_byte(offset, str_cat("vertex ", i, ": x/w, y/w or z/w is not finite"));
    }
    mesh.points.push_back(p);
  }

  const std::uint64_t faces_offset = in.offset();
  bool with_colors = true;
  if (face_count > 0) {
    const LayoutScan geomview = scan_faces(in, face_count, true);
    if (!geomview.exact) {
      in.seek(faces_offset);
      const LayoutScan plain = scan_faces(in, face_count, false);
      // Neither fits: decode with the layout that got further, for the most useful error.
      with_colors = !plain.exact && geomview.faces >= plain.faces;
    }
    in.seek(faces_offset);
  }

  mesh.triangles.reserve(face_count);
  FaceBuilder faces(mesh, true);
  std::vector<unsigned char> bytes;
  std::vector<std::uint32_t> face;
  unsigned char word[4];
  for (std::uint64_t f = 0; f < face_count; ++f) {
    const std::uint64_t offset = in.offset();
    if (!in.read(word, 4)) in.fail_byte(offset, str_cat("file ends inside face ", f, " of ", face_count));
    const auto n = load<std::int32_t>(word, true);
    if (n < 3) in.fail_byte(offset, str_cat("face ", f, ": has ", n, " vertices (at least 3 needed)"));
    const auto size = static_cast<std::uint64_t>(n);
    if (size * 4 > in.remaining()) {
      in.fail_byte(offset, str_cat("file ends inside face ", f, " of ", face_count, " (it claims ", size,
                                   " vertices)"));
    }
    bytes.resize(size * 4);
    if (!in.read(bytes.data(), bytes.size())) {
      in.fail_byte(offset, str_cat("file ends inside face ", f, " of ", face_count));
    }
    face.clear();
    for (std::uint64_t k = 0; k < size; ++k) {
      const auto index = load<std::int32_t>(bytes.data() + 4 * k, true);
      if (index < 0 || static_cast<std::uint64_t>(index) >= vertex_count) {
        in.fail_byte(offset + 4 + 4 * k, str_cat("face ", f, ": vertex index ", index,
                                                 " out of range (the file has ", vertex_count, " vertices)"));
      }
      face.push_back(static_cast<std::uint32_t>(index));
    }
    if (with_colors) {
      const std::uint64_t color_offset = in.offset();
      if (!in.read(word, 4))
        in.fail_byte(color_offset, str_cat("file ends inside face ", f, " of ", face_count));
      const auto k = load<std::int32_t>(word, true);
      if (k < 0 || k > 4)
        in.fail_byte(color_offset, str_cat("face ", f, ": colour count ", k, " is not in [0, 4]"));
      if (!in.skip(static_cast<std::uint64_t>(k) * 4)) {
        in.fail_byte(color_offset, str_cat("file ends inside face ", f, " of ", face_count));
      }
    }
    faces.add(face);
  }
  faces.finish();
  if (!in.at_end()) {
    in.fail_byte(in.offset(), str_cat("unexpected data after the last face (", in.remaining(), " bytes)"));
  }
  if (report != nullptr) {
    *report = {};
    report->format = "off-binary";
    report->polygons = faces.polygons();
    report->polygons_triangulated = faces.polygons_triangulated();
  }
  return mesh;
}

}  // namespace

TriangleSoup read_off_file(InputFile& in, ReadReport* report) {
  std::string_view line;
  Tokens tokens{{}};
  std::string_view token;
  for (;;) {
    if (!in.next_line(line)) {
      in.fail(in.line_number() == 0 ? "empty file (expected an OFF header)"
                                    : "no OFF header keyword in the file");
    }
    line = strip_comment(line);
    tokens = Tokens(line);
    if (tokens.next(token)) break;
  }
  const std::uint64_t header_line = in.line_number();
  OffKeyword keyword;
  if (!parse_off_keyword(token, keyword)) {
    in.fail_line(header_line,
                 str_cat("expected the OFF header keyword (OFF, COFF, NOFF, CNOFF, STOFF, 4OFF, ...), found ",
                         quoted_text(token)));
  }
  const bool has_more = tokens.next(token);
  if (keyword.dimension) {
    std::int64_t dimension = 0;
    if (!has_more || !parse_int(token, dimension)) {
      in.fail_line(header_line, "the nOFF keyword must be followed by the dimension on the same line");
    }
    if (dimension != 3) in.fail_line(header_line, str_cat("only dimension 3 is supported, not ", dimension));
    if (!tokens.next(token)) token = {};
  } else if (!has_more) {
    token = {};
  }
  if (token == "BINARY") {
    if (tokens.next(token))
      in.fail_line(header_line, str_cat("unexpected ", quoted_text(token), " after 'BINARY'"));
    if (keyword.dimension) in.fail_line(header_line, "binary nOFF is not supported");
    return read_binary(in, keyword, report);
  }
  // Counts on the header line ("OFF 8 6 0") are allowed.
  const std::string_view counts_text =
      token.empty() ? std::string_view{}
                    : std::string_view(token.data(),
                                       static_cast<std::size_t>(line.data() + line.size() - token.data()));
  return read_ascii(in, keyword, counts_text, header_line, report);
}

}  // namespace hpdsmt::io_detail
