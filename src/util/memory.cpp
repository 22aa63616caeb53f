// SPDX-License-Identifier: GPL-3.0-or-later
#include "hpdsmt/util/memory.h"

#include <cstdio>
#include <cstring>

namespace hpdsmt {

namespace {

// The value in kB of a "Key:   1234 kB" line of /proc/self/status, in bytes.
std::size_t status_field(const char* key) {
  std::FILE* f = std::fopen("/proc/self/status", "r");
  if (f == nullptr) return 0;
  char line[256];
  std::size_t bytes = 0;
  const std::size_t n = std::strlen(key);
  while (std::fgets(line, sizeof line, f) != nullptr) {
    if (std::strncmp(line, key, n) == 0 && line[n] == ':') {
      unsigned long long kb = 0;
      if (std::sscanf(line + n + 1, "%llu", &kb) == 1) bytes = static_cast<std::size_t>(kb) * 1024U;
      break;
    }
  }
  std::fclose(f);
  return bytes;
}

}  // namespace

std::size_t current_rss_bytes() { return status_field("VmRSS"); }

std::size_t peak_rss_bytes() { return status_field("VmHWM"); }

bool reset_peak_rss() {
  std::FILE* f = std::fopen("/proc/self/clear_refs", "w");
  if (f == nullptr) return false;
  const bool ok = std::fputs("5", f) >= 0;
  return std::fclose(f) == 0 && ok;
}

}  // namespace hpdsmt
