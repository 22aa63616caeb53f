// SPDX-License-Identifier: GPL-3.0-or-later
// Where the tests find the shared meshes, their scratch folder and the CLI.
#pragma once

#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>

namespace hpdsmt::test {

/// The shared data folder: $HPDSMT_DATA_DIR if set, else the path configured at build time.
inline std::filesystem::path data_dir() {
  if (const char* env = std::getenv("HPDSMT_DATA_DIR"); env != nullptr && *env != '\0') return env;
  return HPDSMT_DATA_DIR;
}

/// Path of a shared mesh, or empty when it is absent (the caller skips).
inline std::filesystem::path data_file(const std::string& name) {
  const std::filesystem::path p = data_dir() / name;
  return std::filesystem::exists(p) ? p : std::filesystem::path{};
}

/// A fresh scratch folder for one test, inside the build tree.
inline std::filesystem::path scratch_dir(const std::string& name) {
  const std::filesystem::path p = std::filesystem::path(HPDSMT_TEST_TMP_DIR) / name;
  std::filesystem::remove_all(p);
  std::filesystem::create_directories(p);
  return p;
}

/// Writes bytes to a file (a test fails if it cannot).
inline void write_file(const std::filesystem::path& file, std::string_view bytes) {
  std::ofstream out(file, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  ASSERT_TRUE(out.good()) << "cannot write " << file;
}

/// The bytes of a file; empty when it cannot be opened.
inline std::string read_file(const std::filesystem::path& file) {
  std::string bytes;
  std::FILE* f = std::fopen(file.string().c_str(), "rb");
  if (f == nullptr) return bytes;
  char buffer[65536];
  std::size_t got = 0;
  while ((got = std::fread(buffer, 1, sizeof buffer, f)) > 0) bytes.append(buffer, got);
  std::fclose(f);
  return bytes;
}

}  // namespace hpdsmt::test

/// Skips the current test with a clear message when a shared mesh is missing.
#define HPDSMT_REQUIRE_DATA(var, name)                                                          \
  const std::filesystem::path var = ::hpdsmt::test::data_file(name);                          \
  if (var.empty()) {                                                                          \
    GTEST_SKIP() << "shared mesh " << (name) << " not found in " << ::hpdsmt::test::data_dir() \
                 << " (set HPDSMT_DATA_DIR or configure -DHPDSMT_DATA_DIR)";                   \
  }
