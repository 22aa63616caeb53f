// SPDX-License-Identifier: GPL-3.0-or-later
#include "hpdsmt/util/hash.h"

#include <array>
#include <cstdio>
#include <fstream>

#include "hpdsmt/mesh/exceptions.h"

namespace hpdsmt {

std::uint64_t fnv1a64(std::string_view bytes, std::uint64_t seed) {
  std::uint64_t h = seed;
  for (const char c : bytes) {
    h ^= static_cast<unsigned char>(c);
    h *= 0x100000001b3ULL;
  }
  return h;
}

std::string file_hash_hex(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw IoError(file.string() + ": cannot open for reading");
  std::array<char, 1 << 16> buffer{};
  std::uint64_t h = 0xcbf29ce484222325ULL;
  while (in) {
    in.read(buffer.data(), buffer.size());
    const auto got = static_cast<std::size_t>(in.gcount());
    if (got == 0) break;
    h = fnv1a64(std::string_view(buffer.data(), got), h);
  }
  std::array<char, 17> hex{};
  std::snprintf(hex.data(), hex.size(), "%016llx", static_cast<unsigned long long>(h));
  return {hex.data(), 16};
}

}  // namespace hpdsmt
