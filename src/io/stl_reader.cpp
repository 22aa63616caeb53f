// SPDX-License-Identifier: GPL-3.0-or-later
// STL, ASCII and binary. STL stores every facet with its own three corners; coincident
// corners are welded into shared vertices.
#include <cmath>
#include <string>

#include "io/readers.h"

namespace hpdsmt::io_detail {

namespace {

// Welds points with exactly equal coordinates (-0 equals +0), numbering vertices in order of
// first occurrence. Open addressing on the point list itself, so no iteration order of a
// hash container can leak into the result.
class PointWelder {
 public:
  explicit PointWelder(std::vector<Vec3>& points) : points_(points) { slots_.assign(1024, empty_vertex); }

  // The index of p, appending it when new; false when there is no room for another index.
  bool index_of(const Vec3& p, std::uint32_t& index) {
    if (2 * (points_.size() + 1) > slots_.size()) grow();
    std::size_t slot = hash(p) & (slots_.size() - 1);
    for (;;) {
      const std::uint32_t s = slots_[slot];
      if (s == empty_vertex) {
        if (points_.size() >= max_vertices) return false;
        index = static_cast<std::uint32_t>(points_.size());
        slots_[slot] = index;
        points_.push_back(p);
        return true;
      }
      if (points_[s] == p) {
        index = s;
        return true;
      }
      slot = (slot + 1) & (slots_.size() - 1);
    }
  }

 private:
  static constexpr std::uint32_t empty_vertex = 0xFFFFFFFFu;

  static std::uint64_t bits(double v) {
    v += 0.0;  // -0.0 becomes +0.0, so both hash alike
    std::uint64_t b;
    std::memcpy(&b, &v, sizeof b);
    return b;
  }
  static std::size_t hash(const Vec3& p) {
    std::uint64_t h = bits(p.x) * 0x9E3779B97F4A7C15ull;
    h ^= bits(p.y) + 0x7F4A7C159E3779B9ull + (h << 6) + (h >> 2);
    h ^= bits(p.z) + 0x94D049BB133111EBull + (h << 6) + (h >> 2);
    h ^= h >> 31;
    h *= 0xBF58476D1CE4E5B9ull;
    h ^= h >> 29;
    return static_cast<std::size_t>(h);
  }
  void grow() {
    slots_.assign(slots_.size() * 2, empty_vertex);
    const std::size_t mask = slots_.size() - 1;
    for (std::uint32_t i = 0; i < points_.size(); ++i) {
      std::size_t slot = hash(points_[i]) & mask;
      while (slots_[slot] != empty_vertex) slot = (slot + 1) & mask;
      slots_[slot] = i;
    }
  }

  std::vector<Vec3>& points_;
  std::vector<std::uint32_t> slots_;
};

TriangleSoup read_binary(InputFile& in, std::uint64_t count, ReadReport* report) {
  in.skip(84);
  TriangleSoup mesh;
  mesh.triangles.reserve(count);
  mesh.points.reserve(count / 2 + 3);  // closed meshes have about half as many vertices as triangles
  PointWelder welder(mesh.points);
  unsigned char record[50];
  for (std::uint64_t t = 0; t < count; ++t) {
    const std::uint64_t offset = in.offset();
    if (!in.read(record, sizeof record))
      in.fail_byte(offset, str_cat("file ends inside triangle ", t, " of ", count));
    Triangle triangle;
    for (int k = 0; k < 3; ++k) {
      Vec3 p;
      for (int axis = 0; axis < 3; ++axis) {
        const std::size_t at =
            std::size_t{12} + std::size_t{12} * static_cast<std::size_t>(k) + std::size_t{4} * static_cast<std::size_t>(axis);
        const double value = load<float>(record + at, false);
        if (!std::isfinite(value)) {
          in.fail_byte(offset + at, str_cat("triangle ", t, ": vertex ", k, ": coordinate ", "xyz"[axis],
                                            " = ", value, " is not a finite number"));
        }
        p[static_cast<std::size_t>(axis)] = value;
      }
      if (!welder.index_of(p, triangle[static_cast<std::size_t>(k)])) {
        in.fail_byte(offset, "too many distinct vertices for 32-bit indices");
      }
    }
    mesh.triangles.push_back(triangle);
  }
  if (report != nullptr) {
    *report = {};
    report->format = "stl-binary";
    report->polygons = count;
    report->welded_vertices = 3 * count - mesh.points.size();
  }
  return mesh;
}

TriangleSoup read_ascii(InputFile& in, ReadReport* report) {
  TokenReader tokens(in);
  std::string_view token;
  tokens.next(token);  // "solid", checked by the caller
  tokens.skip_line();  // the solid's name
  TriangleSoup mesh;
  PointWelder welder(mesh.points);
  std::uint64_t facet = 0;
  const auto expect = [&](std::string_view word) {
    if (!tokens.next(token)) {
      tokens.fail(str_cat("file ends inside facet ", facet, " (expected '", word, "')"));
    }
    if (!iequals(token, word))
      tokens.fail(str_cat("facet ", facet, ": expected '", word, "', found ", quoted_text(token)));
  };
  const auto number = [&](bool must_be_finite) {
    double value = 0.0;
    if (!tokens.next(token)) tokens.fail(str_cat("file ends inside facet ", facet, " (expected a number)"));
    if (!parse_double(token, value))
      tokens.fail(str_cat("facet ", facet, ": ", quoted_text(token), " is not a number"));
    if (must_be_finite && !std::isfinite(value)) {
      tokens.fail(str_cat("facet ", facet, ": coordinate ", quoted_text(token), " is not a finite number"));
    }
    return value;
  };

  for (;;) {
    if (!tokens.next(token)) tokens.fail("file ends inside 'solid' (no 'endsolid')");
    if (iequals(token, "endsolid")) {
      tokens.skip_line();
      if (!tokens.next(token)) break;
      // Several solids may follow each other; they form one mesh.
      if (!iequals(token, "solid"))
        tokens.fail(str_cat("unexpected ", quoted_text(token), " after 'endsolid'"));
      tokens.skip_line();
      continue;
    }
    if (!iequals(token, "facet"))
      tokens.fail(str_cat("expected 'facet' or 'endsolid', found ", quoted_text(token)));
    expect("normal");
    // Writers put nan into the normals of degenerate facets; the normal is not used.
    for (int k = 0; k < 3; ++k) number(false);
    expect("outer");
    expect("loop");
    Triangle triangle;
    for (std::size_t k = 0; k < 3; ++k) {
      expect("vertex");
      Vec3 p;
      p.x = number(true);
      p.y = number(true);
      p.z = number(true);
      if (!welder.index_of(p, triangle[k])) tokens.fail("too many distinct vertices for 32-bit indices");
    }
    expect("endloop");
    expect("endfacet");
    mesh.triangles.push_back(triangle);
    ++facet;
  }
  if (report != nullptr) {
    *report = {};
    report->format = "stl-ascii";
    report->polygons = facet;
    report->welded_vertices = 3 * facet - mesh.points.size();
  }
  return mesh;
}

}  // namespace

TriangleSoup read_stl_file(InputFile& in, ReadReport* report) {
  const std::uint64_t size = in.size();
  const std::string_view head = in.peek(84);
  std::uint64_t count = 0;
  // Binary files often start with "solid" too; only the size tells them apart reliably.
  if (head.size() == 84) {
    count = load<std::uint32_t>(reinterpret_cast<const unsigned char*>(head.data()) + 80, false);
    if (size == 84 + 50 * count) return read_binary(in, count, report);
  }
  std::size_t i = 0;
  while (i < head.size() && is_space(head[i])) ++i;
  const bool solid = head.size() - i >= 5 && iequals(head.substr(i, 5), "solid");
  // Control bytes cannot be in an ASCII STL: a "solid" file with them is a binary STL whose
  // size is wrong, and saying so helps more than an ASCII syntax error.
  bool control_bytes = false;
  for (char c : in.peek(512)) {
    const auto u = static_cast<unsigned char>(c);
    if (u < 0x20 && !is_space(c)) control_bytes = true;
  }
  if (solid && !control_bytes) return read_ascii(in, report);
  if (size == 0) in.fail("empty file (expected an STL file)");
  if (head.size() < 84) {
    in.fail(str_cat("not an STL file: ", size,
                    " bytes is too short for binary STL (84 at least) and it does not start ",
                    "with 'solid'"));
  }
  in.fail_byte(80, str_cat("not a valid STL file: as binary STL it claims ", count,
                           " triangles, which needs ", 84 + 50 * count, " bytes, but the file has ", size,
                           solid ? "; and it has binary bytes, so it is no ASCII STL either"
                                 : "; and it does not start with 'solid'"));
}

}  // namespace hpdsmt::io_detail
