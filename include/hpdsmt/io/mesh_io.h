// SPDX-License-Identifier: GPL-3.0-or-later
// Reading and writing triangle meshes: OFF (ASCII and binary), OBJ, PLY (ASCII and binary,
// with triangle strips) and STL (ASCII and binary). Readers validate everything they read
// and throw IoError with "FILE:LINE: problem" (text) or "FILE: byte N: problem" (binary);
// they never abort on input. Polygons are triangulated (io/polygon_triangulation.h).
// docs/io.md lists what each reader accepts and the limits.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "hpdsmt/mesh/triangle_soup.h"

namespace hpdsmt {

/// What a reader found, beyond the mesh itself.
struct ReadReport {
  /// "off", "off-binary", "obj", "ply-ascii", "ply-binary-le", "ply-binary-be",
  /// "stl-ascii" or "stl-binary".
  std::string format;
  /// Faces as stored in the file (PLY triangle strips: the non-degenerate strip triangles;
  /// STL: the facets).
  std::uint64_t polygons = 0;
  /// Faces with more than three sides, each replaced by (sides - 2) triangles.
  std::uint64_t polygons_triangulated = 0;
  /// STL only: facet corners merged into an earlier vertex with exactly equal coordinates
  /// (3 * facets - vertices).
  std::uint64_t welded_vertices = 0;
};

/// Reads any supported format. The format is recognised by content ("ply", an OFF keyword,
/// the binary STL size rule, "solid"), then by extension (.obj, .off, .ply, .stl).
TriangleSoup read_mesh(const std::filesystem::path& file, ReadReport* report = nullptr);

TriangleSoup read_off(const std::filesystem::path& file, ReadReport* report = nullptr);
TriangleSoup read_obj(const std::filesystem::path& file, ReadReport* report = nullptr);
TriangleSoup read_ply(const std::filesystem::path& file, ReadReport* report = nullptr);
TriangleSoup read_stl(const std::filesystem::path& file, ReadReport* report = nullptr);

/// A named per-vertex or per-face value stored with a PLY file.
struct ScalarProperty {
  std::string name;
  std::vector<double> values;  ///< one per vertex (or face)
  bool as_int = false;  ///< written as PLY "int" (values must be integers in int32 range), else "double"
};

struct WriteOptions {
  std::vector<ScalarProperty> vertex_properties;  ///< PLY only
  std::vector<ScalarProperty> face_properties;    ///< PLY only
};

/// Writes by extension: .off (ASCII), .obj or .ply (binary little endian). Writing is
/// atomic (temporary file in the same folder, then rename). Throws InvalidArgument for an
/// unknown extension, properties with a format other than PLY, bad properties, or a mesh with
/// out-of-range indices or non-finite points; IoError when the file cannot be written.
void write_mesh(const TriangleSoup& mesh, const std::filesystem::path& file,
                const WriteOptions& options = {});

void write_off(const TriangleSoup& mesh, const std::filesystem::path& file);
void write_obj(const TriangleSoup& mesh, const std::filesystem::path& file);
void write_ply(const TriangleSoup& mesh, const std::filesystem::path& file, const WriteOptions& options = {});

}  // namespace hpdsmt
