// SPDX-License-Identifier: GPL-3.0-or-later
// Format dispatch, and the writers (OFF, OBJ, binary little-endian PLY).
#include "hpdsmt/io/mesh_io.h"

#include <cmath>
#include <limits>
#include <string>

#include "hpdsmt/mesh/exceptions.h"
#include "io/readers.h"

namespace hpdsmt {

namespace fs = std::filesystem;
using io_detail::InputFile;
using io_detail::str_cat;

namespace {

enum class FileFormat { off, obj, ply, stl, unknown };

std::string lower_extension(const fs::path& file) {
  std::string ext = file.extension().string();
  for (char& c : ext) {
    if (c >= 'A' && c <= 'Z') c = static_cast<char>(c - 'A' + 'a');
  }
  return ext;
}

FileFormat format_from_extension(const fs::path& file) {
  const std::string ext = lower_extension(file);
  if (ext == ".off") return FileFormat::off;
  if (ext == ".obj") return FileFormat::obj;
  if (ext == ".ply") return FileFormat::ply;
  if (ext == ".stl") return FileFormat::stl;
  return FileFormat::unknown;
}

// The first word of the first line that is neither blank nor a '#' comment.
std::string_view first_word(std::string_view head) {
  while (!head.empty()) {
    const std::size_t end = head.find('\n');
    std::string_view line = io_detail::strip_comment(head.substr(0, end));
    io_detail::Tokens tokens(line);
    std::string_view word;
    if (tokens.next(word)) return word;
    if (end == std::string_view::npos) break;
    head.remove_prefix(end + 1);
  }
  return {};
}

FileFormat sniff(InputFile& in) {
  std::string_view head = in.peek(4096);
  if (head.starts_with("\xEF\xBB\xBF")) head.remove_prefix(3);  // UTF-8 byte order mark
  if (head.starts_with("ply\n") || head.starts_with("ply\r\n")) return FileFormat::ply;
  const std::string_view word = first_word(head);
  io_detail::OffKeyword keyword;
  if (io_detail::parse_off_keyword(word, keyword)) return FileFormat::off;
  if (head.size() >= 84) {
    const auto count =
        io_detail::load<std::uint32_t>(reinterpret_cast<const unsigned char*>(head.data()) + 80, false);
    if (in.size() == 84 + 50 * std::uint64_t{count}) return FileFormat::stl;
  }
  if (io_detail::iequals(word, "solid")) return FileFormat::stl;
  const FileFormat by_extension = format_from_extension(in.path());
  if (by_extension != FileFormat::unknown) return by_extension;
  static constexpr std::string_view obj_words[] = {"v", "vt", "vn", "f", "o", "g", "s", "mtllib", "usemtl"};
  for (std::string_view w : obj_words) {
    if (word == w) return FileFormat::obj;
  }
  return FileFormat::unknown;
}

}  // namespace

TriangleSoup read_mesh(const fs::path& file, ReadReport* report) {
  InputFile in(file);
  switch (sniff(in)) {
    case FileFormat::off:
      return io_detail::read_off_file(in, report);
    case FileFormat::obj:
      return io_detail::read_obj_file(in, report);
    case FileFormat::ply:
      return io_detail::read_ply_file(in, report);
    case FileFormat::stl:
      return io_detail::read_stl_file(in, report);
    case FileFormat::unknown:
      break;
  }
  if (in.size() == 0) in.fail("empty file");
  in.fail("unrecognised mesh format (neither the content nor the extension says OFF, OBJ, PLY or STL)");
}

TriangleSoup read_off(const fs::path& file, ReadReport* report) {
  InputFile in(file);
  return io_detail::read_off_file(in, report);
}

TriangleSoup read_obj(const fs::path& file, ReadReport* report) {
  InputFile in(file);
  return io_detail::read_obj_file(in, report);
}

TriangleSoup read_ply(const fs::path& file, ReadReport* report) {
  InputFile in(file);
  return io_detail::read_ply_file(in, report);
}

TriangleSoup read_stl(const fs::path& file, ReadReport* report) {
  InputFile in(file);
  return io_detail::read_stl_file(in, report);
}

// ---------------------------------------------------------------------------------------------
// Writers. The mesh and options are checked before the temporary file is created, so a
// caller's mistake never touches the file system.

namespace {

void check_mesh(const TriangleSoup& mesh, const fs::path& file) {
  const std::size_t n = mesh.points.size();
  for (std::size_t i = 0; i < n; ++i) {
    if (!is_finite(mesh.points[i])) {
      throw InvalidArgument(str_cat(file.string(), ": point ", i, " has a non-finite coordinate"));
    }
  }
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
    for (const std::uint32_t v : mesh.triangles[t]) {
      if (v >= n) {
        throw InvalidArgument(str_cat(file.string(), ": triangle ", t, " refers to vertex ", v,
                                      ", but the mesh has ", n, " points"));
      }
    }
  }
}

bool valid_property_name(std::string_view name) {
  if (name.empty()) return false;
  for (char c : name) {
    const auto u = static_cast<unsigned char>(c);
    if (u <= 0x20 || u >= 0x7f) return false;
  }
  return true;
}

void check_properties(const std::vector<ScalarProperty>& properties, std::size_t count,
                      std::string_view element, std::string_view reserved, const fs::path& file) {
  for (std::size_t i = 0; i < properties.size(); ++i) {
    const ScalarProperty& p = properties[i];
    const std::string where =
        str_cat(file.string(), ": ", element, " property ", io_detail::quoted_text(p.name));
    if (!valid_property_name(p.name)) {
      throw InvalidArgument(where + ": a name must be non-empty printable ASCII without spaces");
    }
    for (std::size_t k = 0; k < reserved.size();) {
      const std::size_t end = std::min(reserved.find(' ', k), reserved.size());
      if (p.name == reserved.substr(k, end - k))
        throw InvalidArgument(where + ": the name is used by the geometry");
      k = end + 1;
    }
    for (std::size_t j = 0; j < i; ++j) {
      if (properties[j].name == p.name) throw InvalidArgument(where + ": given twice");
    }
    if (p.values.size() != count) {
      throw InvalidArgument(
          str_cat(where, ": has ", p.values.size(), " values for ", count, " ", element, "s"));
    }
    for (std::size_t k = 0; k < p.values.size(); ++k) {
      const double v = p.values[k];
      if (p.as_int && !(v >= -2147483648.0 && v <= 2147483647.0 && std::trunc(v) == v)) {
        throw InvalidArgument(str_cat(where, ": value ", k, " (", v, ") is not an int32"));
      }
    }
  }
}

void write_property_values(io_detail::OutputFile& out, const std::vector<ScalarProperty>& properties,
                           std::size_t i) {
  for (const ScalarProperty& p : properties) {
    unsigned char bytes[8];
    if (p.as_int) {
      io_detail::store(bytes, static_cast<std::int32_t>(p.values[i]), false);
      out.write(bytes, 4);
    } else {
      io_detail::store(bytes, p.values[i], false);
      out.write(bytes, 8);
    }
  }
}

// One ASCII line per point ("PREFIX x y z") and per triangle ("PREFIX a b c", indices
// shifted by `first_index`): the body shared by the OFF and OBJ writers.
void write_ascii_body(io_detail::OutputFile& out, const TriangleSoup& mesh, const char* point_prefix,
                      const char* triangle_prefix, std::uint64_t first_index) {
  for (const Vec3& p : mesh.points) {
    out.write(point_prefix);
    io_detail::append_double(out, p.x);
    out.write(" ");
    io_detail::append_double(out, p.y);
    out.write(" ");
    io_detail::append_double(out, p.z);
    out.write("\n");
  }
  for (const Triangle& t : mesh.triangles) {
    out.write(triangle_prefix);
    io_detail::append_integer(out, std::uint64_t{t[0]} + first_index);
    out.write(" ");
    io_detail::append_integer(out, std::uint64_t{t[1]} + first_index);
    out.write(" ");
    io_detail::append_integer(out, std::uint64_t{t[2]} + first_index);
    out.write("\n");
  }
}

void write_off_unchecked(const TriangleSoup& mesh, const fs::path& file) {
  io_detail::OutputFile out(file);
  out.write("OFF\n");
  io_detail::append_integer(out, mesh.points.size());
  out.write(" ");
  io_detail::append_integer(out, mesh.triangles.size());
  out.write(" 0\n");
  write_ascii_body(out, mesh, "", "3 ", 0);
  out.commit();
}

void write_obj_unchecked(const TriangleSoup& mesh, const fs::path& file) {
  io_detail::OutputFile out(file);
  out.write("# written by hpdsmt\n");
  write_ascii_body(out, mesh, "v ", "f ", 1);  // OBJ indices start at 1
  out.commit();
}

void write_ply_unchecked(const TriangleSoup& mesh, const fs::path& file, const WriteOptions& options) {
  std::string header = "ply\nformat binary_little_endian 1.0\ncomment written by hpdsmt\n";
  header += str_cat("element vertex ", mesh.points.size(), "\n");
  header += "property double x\nproperty double y\nproperty double z\n";
  for (const ScalarProperty& p : options.vertex_properties) {
    header += str_cat("property ", p.as_int ? "int " : "double ", p.name, "\n");
  }
  header += str_cat("element face ", mesh.triangles.size(), "\n");
  header += "property list uchar int vertex_indices\n";
  for (const ScalarProperty& p : options.face_properties) {
    header += str_cat("property ", p.as_int ? "int " : "double ", p.name, "\n");
  }
  header += "end_header\n";

  io_detail::OutputFile out(file);
  out.write(header);
  for (std::size_t i = 0; i < mesh.points.size(); ++i) {
    unsigned char bytes[24];
    io_detail::store(bytes, mesh.points[i].x, false);
    io_detail::store(bytes + 8, mesh.points[i].y, false);
    io_detail::store(bytes + 16, mesh.points[i].z, false);
    out.write(bytes, sizeof bytes);
    write_property_values(out, options.vertex_properties, i);
  }
  for (std::size_t i = 0; i < mesh.triangles.size(); ++i) {
    unsigned char bytes[13];
    bytes[0] = 3;
    for (std::size_t k = 0; k < 3; ++k) {
      io_detail::store(bytes + 1 + 4 * k, static_cast<std::int32_t>(mesh.triangles[i][k]), false);
    }
    out.write(bytes, sizeof bytes);
    write_property_values(out, options.face_properties, i);
  }
  out.commit();
}

void check_ply(const TriangleSoup& mesh, const fs::path& file, const WriteOptions& options) {
  // PLY indices are written as int.
  if (mesh.points.size() > static_cast<std::size_t>(std::numeric_limits<std::int32_t>::max())) {
    throw InvalidArgument(str_cat(file.string(), ": too many points for PLY int indices"));
  }
  check_properties(options.vertex_properties, mesh.points.size(), "vertex", "x y z", file);
  check_properties(options.face_properties, mesh.triangles.size(), "face", "vertex_indices", file);
}

}  // namespace

void write_off(const TriangleSoup& mesh, const fs::path& file) {
  check_mesh(mesh, file);
  write_off_unchecked(mesh, file);
}

void write_obj(const TriangleSoup& mesh, const fs::path& file) {
  check_mesh(mesh, file);
  write_obj_unchecked(mesh, file);
}

void write_ply(const TriangleSoup& mesh, const fs::path& file, const WriteOptions& options) {
  check_mesh(mesh, file);
  check_ply(mesh, file, options);
  write_ply_unchecked(mesh, file, options);
}

void write_mesh(const TriangleSoup& mesh, const fs::path& file, const WriteOptions& options) {
  const FileFormat format = format_from_extension(file);
  const bool has_properties = !options.vertex_properties.empty() || !options.face_properties.empty();
  if (has_properties && format != FileFormat::ply) {
    throw InvalidArgument(str_cat(file.string(), ": vertex and face properties can only be written to PLY"));
  }
  switch (format) {
    case FileFormat::off:
      return write_off(mesh, file);
    case FileFormat::obj:
      return write_obj(mesh, file);
    case FileFormat::ply:
      return write_ply(mesh, file, options);
    case FileFormat::stl:
    case FileFormat::unknown:
      break;
  }
  throw InvalidArgument(
      str_cat(file.string(), ": cannot write this format (the extension must be .off, .obj or .ply)"));
}

}  // namespace hpdsmt
