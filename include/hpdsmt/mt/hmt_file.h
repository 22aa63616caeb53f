// SPDX-License-Identifier: GPL-3.0-or-later
// The .hmt file: a MultiTriangulation in a checksummed, little-endian binary container.
// The layout, the checks made when reading and the versioning policy are in docs/hmt-format.md.
#pragma once

#include <cstdint>
#include <filesystem>

#include "hpdsmt/mt/multi_triangulation.h"

namespace hpdsmt {

/// The format version this build writes, and the newest one it reads.
inline constexpr std::uint32_t hmt_format_version = 1;

/// Writes `mt` to `file` atomically: a reader of `file` sees the old file or the complete
/// new one, never a partial write. Throws InvalidArgument (and writes nothing) when `mt`
/// is one read_hmt would refuse (fewer than 2 nodes, an index out of range, metadata_json
/// not valid UTF-8); throws IoError when the file cannot be written.
void write_hmt(const MultiTriangulation& mt, const std::filesystem::path& file);

/// Reads an .hmt file, checking its structure, every checksum and every index. Throws
/// IoError naming the file, the byte offset where it applies and the problem.
[[nodiscard]] MultiTriangulation read_hmt(const std::filesystem::path& file);

}  // namespace hpdsmt
