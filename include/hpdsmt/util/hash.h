// SPDX-License-Identifier: GPL-3.0-or-later
// Content hashes recorded in reports and MT files so a result can be traced to its input.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>

namespace hpdsmt {

/// 64-bit FNV-1a of a byte string.
[[nodiscard]] std::uint64_t fnv1a64(std::string_view bytes, std::uint64_t seed = 0xcbf29ce484222325ULL);

/// FNV-1a 64 of a file's bytes, as 16 lowercase hex digits. Throws IoError if unreadable.
[[nodiscard]] std::string file_hash_hex(const std::filesystem::path& file);

}  // namespace hpdsmt
