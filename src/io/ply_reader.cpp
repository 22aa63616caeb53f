// SPDX-License-Identifier: GPL-3.0-or-later
// PLY (ascii, binary_little_endian, binary_big_endian) with the elements 'vertex', 'face' and
// 'tristrips'; every other element and property is parsed and skipped.
#include <cmath>
#include <limits>
#include <string>
#include <type_traits>

#include "io/readers.h"

namespace hpdsmt::io_detail {

namespace {

enum class PlyType : std::uint8_t { int8, uint8, int16, uint16, int32, uint32, float32, float64 };

bool parse_type(std::string_view name, PlyType& type) {
  struct Entry {
    std::string_view name;
    PlyType type;
  };
  static constexpr Entry ply_types[] = {
      {"char", PlyType::int8},      {"int8", PlyType::int8},       {"uchar", PlyType::uint8},
      {"uint8", PlyType::uint8},    {"short", PlyType::int16},     {"int16", PlyType::int16},
      {"ushort", PlyType::uint16},  {"uint16", PlyType::uint16},   {"int", PlyType::int32},
      {"int32", PlyType::int32},    {"uint", PlyType::uint32},     {"uint32", PlyType::uint32},
      {"float", PlyType::float32},  {"float32", PlyType::float32}, {"double", PlyType::float64},
      {"float64", PlyType::float64}};
  for (const Entry& e : ply_types) {
    if (e.name == name) {
      type = e.type;
      return true;
    }
  }
  return false;
}

std::uint64_t type_size(PlyType type) {
  switch (type) {
    case PlyType::int8:
    case PlyType::uint8:
      return 1;
    case PlyType::int16:
    case PlyType::uint16:
      return 2;
    case PlyType::int32:
    case PlyType::uint32:
    case PlyType::float32:
      return 4;
    case PlyType::float64:
      return 8;
  }
  return 0;
}

bool is_integer(PlyType type) {
  return type != PlyType::float32 && type != PlyType::float64;
}
bool is_unsigned(PlyType type) {
  return type == PlyType::uint8 || type == PlyType::uint16 || type == PlyType::uint32;
}
std::int64_t max_value(PlyType type) {
  switch (type) {
    case PlyType::int8:
      return 127;
    case PlyType::uint8:
      return 255;
    case PlyType::int16:
      return 32767;
    case PlyType::uint16:
      return 65535;
    case PlyType::int32:
      return 2147483647;
    case PlyType::uint32:
      return 4294967295;
    case PlyType::float32:
    case PlyType::float64:
      break;
  }
  return 0;
}

// One switch over the stored type for both readers of a scalar.
template <class Out>
Out decode_as(PlyType type, const unsigned char* p, bool big) {
  switch (type) {
    case PlyType::int8:
      return static_cast<Out>(load<std::int8_t>(p, big));
    case PlyType::uint8:
      return static_cast<Out>(load<std::uint8_t>(p, big));
    case PlyType::int16:
      return static_cast<Out>(load<std::int16_t>(p, big));
    case PlyType::uint16:
      return static_cast<Out>(load<std::uint16_t>(p, big));
    case PlyType::int32:
      return static_cast<Out>(load<std::int32_t>(p, big));
    case PlyType::uint32:
      return static_cast<Out>(load<std::uint32_t>(p, big));
    case PlyType::float32:
      if constexpr (std::is_floating_point_v<Out>) return static_cast<Out>(load<float>(p, big));
      break;
    case PlyType::float64:
      if constexpr (std::is_floating_point_v<Out>) return static_cast<Out>(load<double>(p, big));
      break;
  }
  return Out{0};
}

double decode_real(PlyType type, const unsigned char* p, bool big) { return decode_as<double>(type, p, big); }

// Only called for integer types (the header parser refuses real-valued counts and indices).
std::int64_t decode_integer(PlyType type, const unsigned char* p, bool big) {
  return decode_as<std::int64_t>(type, p, big);
}

struct Property {
  std::string name;
  bool is_list = false;
  PlyType type = PlyType::float32;  // the scalar type, or the type of the list items
  PlyType count_type = PlyType::uint8;
  int axis = -1;         // 0, 1, 2 for x, y, z of the vertex element
  bool indices = false;  // the vertex index list of a face or tristrips element
};

enum class Kind { vertex, face, tristrips, other };

struct Element {
  std::string name;
  std::uint64_t count = 0;
  std::vector<Property> properties;
  Kind kind = Kind::other;
  std::uint64_t line = 0;  // of the declaration, for messages
};

enum class Format { ascii, binary_le, binary_be };

struct Header {
  Format format = Format::ascii;
  std::vector<Element> elements;
};

Header parse_header(InputFile& in) {
  std::string_view line;
  if (!in.next_line(line)) in.fail("empty file (expected 'ply')");
  if (line != "ply") in.fail_line(1, str_cat("expected 'ply' as the first line, found ", quoted_text(line)));
  Header header;
  bool have_format = false;
  for (;;) {
    if (!in.next_line(line)) in.fail_line(in.line_number(), "file ends inside the header (no 'end_header')");
    const std::uint64_t n = in.line_number();
    Tokens tokens(line);
    std::string_view keyword;
    if (!tokens.next(keyword)) continue;
    if (keyword == "comment" || keyword == "obj_info") continue;
    std::string_view a, b, c, d, extra;
    if (keyword == "end_header") {
      if (tokens.next(extra))
        in.fail_line(n, str_cat("unexpected ", quoted_text(extra), " after 'end_header'"));
      break;
    }
    if (keyword == "format") {
      if (have_format) in.fail_line(n, "a second 'format' line");
      if (!tokens.next(a) || !tokens.next(b) || tokens.next(extra)) {
        in.fail_line(n, "expected 'format <ascii|binary_little_endian|binary_big_endian> 1.0'");
      }
      if (a == "ascii") {
        header.format = Format::ascii;
      } else if (a == "binary_little_endian") {
        header.format = Format::binary_le;
      } else if (a == "binary_big_endian") {
        header.format = Format::binary_be;
      } else {
        in.fail_line(n, str_cat("unknown PLY format ", quoted_text(a),
                                " (expected ascii, binary_little_endian or binary_big_endian)"));
      }
      if (!b.starts_with("1")) in.fail_line(n, str_cat("unsupported PLY version ", quoted_text(b)));
      have_format = true;
    } else if (keyword == "element") {
      std::int64_t count = 0;
      if (!tokens.next(a) || !tokens.next(b) || tokens.next(extra)) {
        in.fail_line(n, "expected 'element <name> <count>'");
      }
      if (!parse_int(b, count) || count < 0) {
        in.fail_line(n, str_cat("element ", quoted_text(a), ": count ", quoted_text(b),
                                " is not a non-negative integer"));
      }
      Element element;
      element.name = std::string(a);
      element.count = static_cast<std::uint64_t>(count);
      element.line = n;
      if (a == "vertex") element.kind = Kind::vertex;
      if (a == "face") element.kind = Kind::face;
      if (a == "tristrips") element.kind = Kind::tristrips;
      for (const Element& e : header.elements) {
        if (e.name == element.name) in.fail_line(n, str_cat("a second element ", quoted_text(a)));
      }
      header.elements.push_back(std::move(element));
    } else if (keyword == "property") {
      if (header.elements.empty()) in.fail_line(n, "'property' before any 'element'");
      Element& element = header.elements.back();
      Property property;
      if (!tokens.next(a)) in.fail_line(n, "expected 'property <type> <name>'");
      if (a == "list") {
        if (!tokens.next(b) || !tokens.next(c) || !tokens.next(d) || tokens.next(extra)) {
          in.fail_line(n, "expected 'property list <count type> <item type> <name>'");
        }
        property.is_list = true;
        property.name = std::string(d);
        if (!parse_type(b, property.count_type))
          in.fail_line(n, str_cat("unknown property type ", quoted_text(b)));
        if (!parse_type(c, property.type)) in.fail_line(n, str_cat("unknown property type ", quoted_text(c)));
        if (!is_integer(property.count_type)) {
          in.fail_line(n, str_cat("list ", quoted_text(d), ": the count type ", quoted_text(b),
                                  " must be an integer type"));
        }
      } else {
        if (!tokens.next(b) || tokens.next(extra)) in.fail_line(n, "expected 'property <type> <name>'");
        property.name = std::string(b);
        if (!parse_type(a, property.type)) in.fail_line(n, str_cat("unknown property type ", quoted_text(a)));
      }
      element.properties.push_back(std::move(property));
    } else {
      in.fail_line(n, str_cat("unexpected ", quoted_text(keyword), " in the PLY header"));
    }
  }
  if (!have_format) in.fail_line(in.line_number(), "no 'format' line in the header");
  return header;
}

// Gives the vertex coordinates and index lists their roles and checks the element counts
// against the file size, before anything is allocated.
void check_header(InputFile& in, Header& header, std::uint64_t& vertex_count) {
  const Element* vertex = nullptr;
  for (Element& e : header.elements) {
    if (e.kind == Kind::vertex) {
      vertex = &e;
      static constexpr std::string_view axes[3] = {"x", "y", "z"};
      for (int axis = 0; axis < 3; ++axis) {
        Property* found = nullptr;
        for (Property& p : e.properties) {
          if (p.name == axes[axis]) {
            found = &p;
            break;
          }
        }
        if (found == nullptr)
          in.fail_line(e.line, str_cat("element 'vertex' has no property '", axes[axis], "'"));
        if (found->is_list)
          in.fail_line(e.line, str_cat("property '", axes[axis], "' of element 'vertex' is a list"));
        found->axis = axis;
      }
    } else if (e.kind == Kind::face || e.kind == Kind::tristrips) {
      Property* found = nullptr;
      for (Property& p : e.properties) {
        if (p.name == "vertex_indices" || p.name == "vertex_index") {
          found = &p;
          break;
        }
      }
      if (found == nullptr || !found->is_list) {
        in.fail_line(e.line,
                     str_cat("element ", quoted_text(e.name), " has no 'vertex_indices' list property"));
      }
      if (!is_integer(found->type)) {
        in.fail_line(e.line, str_cat("element ", quoted_text(e.name),
                                     ": the vertex indices must have an integer type"));
      }
      found->indices = true;
    }
  }
  if (vertex == nullptr) in.fail_line(in.line_number(), "no 'vertex' element in the header");
  if (vertex->count > max_vertices) {
    in.fail_line(vertex->line,
                 str_cat("vertex count ", vertex->count, " exceeds the limit of ", max_vertices));
  }
  vertex_count = vertex->count;

  // Smallest possible record: binary, the scalars and the list counts; ASCII, one digit and
  // one separator per scalar or list count (the last separator may be missing).
  const bool ascii = header.format == Format::ascii;
  const std::uint64_t available = in.remaining() + (ascii ? 1 : 0);
  std::uint64_t needed = 0;
  for (const Element& e : header.elements) {
    std::uint64_t record = 0;
    for (const Property& p : e.properties) record += ascii ? 2 : type_size(p.is_list ? p.count_type : p.type);
    if (record == 0) continue;
    if (e.count > available / record || needed + e.count * record > available) {
      in.fail_line(e.line,
                   str_cat("element ", quoted_text(e.name), " claims ", e.count, " records of at least ",
                           record, " bytes, more than the ", in.remaining(), " bytes after the header"));
    }
    needed += e.count * record;
  }
}

// Turns index lists into triangles: polygons through the FaceBuilder, strips directly.
class ElementSink {
 public:
  ElementSink(InputFile& in, TriangleSoup& mesh, FaceBuilder& faces, std::uint64_t vertex_count, bool binary)
      : in_(in), mesh_(mesh), faces_(faces), vertex_count_(vertex_count), binary_(binary) {}

  void begin_record(const Element& e, std::uint64_t record, std::uint64_t where) {
    element_ = &e;
    record_ = record;
    record_where_ = where;
    face_.clear();
    strip_length_ = 0;
  }

  // `where` is a byte offset (binary) or a line number (ASCII).
  void index(std::int64_t value, PlyType type, std::uint64_t where) {
    if (element_->kind == Kind::tristrips) {
      strip_index(value, type, where);
      return;
    }
    check_index(value, where);
    face_.push_back(static_cast<std::uint32_t>(value));
  }

  // A strip of n indices gives at most n - 2 triangles; reserving avoids regrowing the
  // triangle list of a file that is one long strip.
  void expect_items(std::uint64_t n) {
    if (element_->kind == Kind::tristrips && n > 2) mesh_.triangles.reserve(mesh_.triangles.size() + (n - 2));
  }

  void end_record() {
    if (element_->kind != Kind::face) return;
    if (face_.size() < 3) {
      fail(record_where_, str_cat("element 'face' record ", record_, ": face has ", face_.size(),
                                  " vertices (at least 3 needed)"));
    }
    faces_.add(face_);
  }

  [[noreturn]] void fail(std::uint64_t where, std::string_view what) const {
    binary_ ? in_.fail_byte(where, what) : in_.fail_line(where, what);
  }

  [[nodiscard]] std::uint64_t strip_triangles() const { return strip_triangles_; }

 private:
  void check_index(std::int64_t value, std::uint64_t where) const {
    if (value < 0 || static_cast<std::uint64_t>(value) >= vertex_count_) {
      fail(where, str_cat("element ", quoted_text(element_->name), " record ", record_, ": vertex index ",
                          value, " out of range (the file has ", vertex_count_, " vertices)"));
    }
  }

  // Strip triangle i is (v_i, v_i+1, v_i+2), with the winding flipped for odd i so that all
  // triangles of a strip face the same way; -1 (or the all-ones value of an unsigned type
  // when it is no valid index) restarts the strip. Triangles with a repeated vertex only
  // join strips and are dropped.
  void strip_index(std::int64_t value, PlyType type, std::uint64_t where) {
    if (value == -1 || (is_unsigned(type) && value == max_value(type) &&
                        static_cast<std::uint64_t>(value) >= vertex_count_)) {
      strip_length_ = 0;
      return;
    }
    check_index(value, where);
    const auto c = static_cast<std::uint32_t>(value);
    if (strip_length_ >= 2 && strip_a_ != strip_b_ && strip_b_ != c && strip_a_ != c) {
      if (strip_length_ % 2 == 0) {
        mesh_.triangles.push_back({strip_a_, strip_b_, c});
      } else {
        mesh_.triangles.push_back({strip_a_, c, strip_b_});
      }
      ++strip_triangles_;
    }
    strip_a_ = strip_b_;
    strip_b_ = c;
    ++strip_length_;
  }

  InputFile& in_;
  TriangleSoup& mesh_;
  FaceBuilder& faces_;
  std::uint64_t vertex_count_;
  bool binary_;
  const Element* element_ = nullptr;
  std::uint64_t record_ = 0;
  std::uint64_t record_where_ = 0;
  std::vector<std::uint32_t> face_;
  std::uint64_t strip_length_ = 0;
  std::uint32_t strip_a_ = 0;
  std::uint32_t strip_b_ = 0;
  std::uint64_t strip_triangles_ = 0;
};

[[noreturn]] void fail_truncated(InputFile& in, const Element& e, std::uint64_t record, std::uint64_t where,
                                 bool binary) {
  const std::string what =
      str_cat("file ends inside element ", quoted_text(e.name), " (record ", record, " of ", e.count, ")");
  binary ? in.fail_byte(where, what) : in.fail_line(where, what);
}

void read_binary_element(InputFile& in, const Element& e, bool big, ElementSink& sink, TriangleSoup& mesh) {
  // Records of scalars have a fixed size: the vertex element of nearly every file.
  bool fixed = true;
  std::uint64_t record_size = 0;
  std::uint64_t axis_offset[3] = {0, 0, 0};
  PlyType axis_type[3] = {PlyType::float32, PlyType::float32, PlyType::float32};
  for (const Property& p : e.properties) {
    if (p.is_list) fixed = false;
    if (p.axis >= 0) {
      axis_offset[p.axis] = record_size;
      axis_type[p.axis] = p.type;
    }
    record_size += type_size(p.type);
  }
  if (e.properties.empty()) return;

  if (fixed && e.kind != Kind::vertex) {
    const std::uint64_t start = in.offset();
    if (!in.skip(e.count * record_size)) {
      const std::uint64_t complete = (in.offset() - start) / record_size;
      fail_truncated(in, e, complete, start + complete * record_size, true);
    }
    return;
  }
  if (fixed) {
    std::vector<unsigned char> record(record_size);
    for (std::uint64_t r = 0; r < e.count; ++r) {
      const std::uint64_t offset = in.offset();
      if (!in.read(record.data(), record.size())) fail_truncated(in, e, r, offset, true);
      Vec3 p;
      for (int axis = 0; axis < 3; ++axis) {
        p[static_cast<std::size_t>(axis)] =
            decode_real(axis_type[axis], record.data() + axis_offset[axis], big);
        if (!std::isfinite(p[static_cast<std::size_t>(axis)])) {
          in.fail_byte(offset + axis_offset[axis],
                       str_cat("element 'vertex' record ", r, ": coordinate ", "xyz"[axis], " = ",
                               p[static_cast<std::size_t>(axis)], " is not a finite number"));
        }
      }
      mesh.points.push_back(p);
    }
    return;
  }

  unsigned char scalar[8];
  std::vector<unsigned char> items;
  for (std::uint64_t r = 0; r < e.count; ++r) {
    const std::uint64_t offset = in.offset();
    sink.begin_record(e, r, offset);
    Vec3 point;
    for (const Property& p : e.properties) {
      if (!p.is_list) {
        const std::uint64_t where = in.offset();
        if (!in.read(scalar, type_size(p.type))) fail_truncated(in, e, r, offset, true);
        if (p.axis >= 0) {
          const double value = decode_real(p.type, scalar, big);
          if (!std::isfinite(value)) {
            in.fail_byte(where, str_cat("element 'vertex' record ", r, ": coordinate ", p.name, " = ", value,
                                        " is not a finite number"));
          }
          point[static_cast<std::size_t>(p.axis)] = value;
        }
        continue;
      }
      const std::uint64_t count_offset = in.offset();
      if (!in.read(scalar, type_size(p.count_type))) fail_truncated(in, e, r, offset, true);
      const std::int64_t count = decode_integer(p.count_type, scalar, big);
      if (count < 0) {
        in.fail_byte(count_offset, str_cat("element ", quoted_text(e.name), " record ", r, ": list ",
                                           quoted_text(p.name), " has negative length ", count));
      }
      const std::uint64_t item_size = type_size(p.type);
      const auto length = static_cast<std::uint64_t>(count);
      if (length > in.remaining() / item_size) fail_truncated(in, e, r, offset, true);
      if (!p.indices) {
        if (!in.skip(length * item_size)) fail_truncated(in, e, r, offset, true);
        continue;
      }
      sink.expect_items(length);
      // In chunks: a strip can hold most of the file.
      constexpr std::uint64_t chunk_size = 4096;
      for (std::uint64_t done = 0; done < length;) {
        const std::uint64_t k = std::min(chunk_size, length - done);
        const std::uint64_t chunk_offset = in.offset();
        items.resize(k * item_size);
        if (!in.read(items.data(), items.size())) fail_truncated(in, e, r, offset, true);
        for (std::uint64_t i = 0; i < k; ++i) {
          sink.index(decode_integer(p.type, items.data() + i * item_size, big), p.type,
                     chunk_offset + i * item_size);
        }
        done += k;
      }
    }
    if (e.kind == Kind::vertex) mesh.points.push_back(point);
    sink.end_record();
  }
}

void read_ascii_element(TokenReader& tokens, InputFile& in, const Element& e, ElementSink& sink,
                        TriangleSoup& mesh) {
  if (e.properties.empty()) return;
  std::string_view token;
  for (std::uint64_t r = 0; r < e.count; ++r) {
    sink.begin_record(e, r, tokens.line());
    Vec3 point;
    for (const Property& p : e.properties) {
      if (!tokens.next(token)) fail_truncated(in, e, r, tokens.line(), false);
      if (!p.is_list) {
        double value = 0.0;
        if (!parse_double(token, value)) {
          tokens.fail(str_cat("element ", quoted_text(e.name), " record ", r, ": property ",
                              quoted_text(p.name), ": ", quoted_text(token), " is not a number"));
        }
        if (p.axis >= 0) {
          if (!std::isfinite(value)) {
            tokens.fail(str_cat("element 'vertex' record ", r, ": coordinate ", quoted_text(token),
                                " is not a finite number"));
          }
          point[static_cast<std::size_t>(p.axis)] = value;
        }
        continue;
      }
      std::int64_t count = 0;
      if (!parse_int(token, count) || count < 0) {
        tokens.fail(str_cat("element ", quoted_text(e.name), " record ", r, ": list length ",
                            quoted_text(token), " is not a non-negative integer"));
      }
      // Each item needs at least two bytes.
      if (static_cast<std::uint64_t>(count) > tokens.remaining() / 2 + 1)
        fail_truncated(in, e, r, tokens.line(), false);
      for (std::int64_t i = 0; i < count; ++i) {
        if (!tokens.next(token)) fail_truncated(in, e, r, tokens.line(), false);
        if (p.indices) {
          std::int64_t index = 0;
          if (!parse_int(token, index)) {
            tokens.fail(str_cat("element ", quoted_text(e.name), " record ", r, ": vertex index ",
                                quoted_text(token), " is not an integer"));
          }
          sink.index(index, p.type, tokens.line());
        } else {
          double value = 0.0;
          if (!parse_double(token, value)) {
            tokens.fail(str_cat("element ", quoted_text(e.name), " record ", r, ": list ",
                                quoted_text(p.name), ": ", quoted_text(token), " is not a number"));
          }
        }
      }
    }
    if (e.kind == Kind::vertex) mesh.points.push_back(point);
    sink.end_record();
  }
}

}  // namespace

TriangleSoup read_ply_file(InputFile& in, ReadReport* report) {
  Header header = parse_header(in);
  std::uint64_t vertex_count = 0;
  check_header(in, header, vertex_count);

  TriangleSoup mesh;
  mesh.points.reserve(vertex_count);
  bool vertices_first = true;  // polygons can be triangulated as they come
  std::uint64_t face_estimate = 0;
  for (const Element& e : header.elements) {
    if (e.kind == Kind::vertex) break;
    if (e.kind == Kind::face || e.kind == Kind::tristrips) vertices_first = false;
  }
  for (const Element& e : header.elements) {
    if (e.kind == Kind::face) face_estimate += e.count;
  }
  mesh.triangles.reserve(face_estimate);
  FaceBuilder faces(mesh, vertices_first);
  const bool binary = header.format != Format::ascii;
  ElementSink sink(in, mesh, faces, vertex_count, binary);

  if (binary) {
    const bool big = header.format == Format::binary_be;
    for (const Element& e : header.elements) read_binary_element(in, e, big, sink, mesh);
    if (!in.at_end()) {
      in.fail_byte(in.offset(),
                   str_cat("unexpected data after the last element (", in.remaining(), " bytes)"));
    }
  } else {
    TokenReader tokens(in);
    for (const Element& e : header.elements) read_ascii_element(tokens, in, e, sink, mesh);
    std::string_view token;
    if (tokens.next(token))
      tokens.fail(str_cat("unexpected content after the last element: ", quoted_text(token)));
  }
  faces.finish();

  if (report != nullptr) {
    *report = {};
    report->format = header.format == Format::ascii       ? "ply-ascii"
                     : header.format == Format::binary_le ? "ply-binary-le"
                                                          : "ply-binary-be";
    report->polygons = faces.polygons() + sink.strip_triangles();
    report->polygons_triangulated = faces.polygons_triangulated();
  }
  return mesh;
}

}  // namespace hpdsmt::io_detail
