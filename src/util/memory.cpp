// SPDX-License-Identifier: GPL-3.0-or-later
#include "hpdsmt/util/memory.h"

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

#include <oneapi/tbb/scalable_allocator.h>

#if defined(__linux__)
#include <unistd.h>
#endif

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

namespace {

// malloc replaced by a checker (its allocator ignores glibc's tunables).
bool checked_malloc() {
#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
  return true;
#elif defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(thread_sanitizer) || __has_feature(memory_sanitizer)
  return true;
#else
  return false;
#endif
#else
  return false;
#endif
}

}  // namespace

void use_huge_pages([[maybe_unused]] char** argv) {
  const char* wanted = std::getenv("HPDSMT_HUGE_PAGES");
  if (wanted != nullptr && std::strcmp(wanted, "0") == 0) return;
  scalable_allocation_mode(TBBMALLOC_USE_HUGE_PAGES, 1);
#if defined(__linux__)
  if (argv == nullptr || checked_malloc()) return;
  const char* preload = std::getenv("LD_PRELOAD");
  if (preload != nullptr && std::strstr(preload, "vgpreload") != nullptr) return;  // valgrind
  const char* tunables_env = std::getenv("GLIBC_TUNABLES");
  const bool had_tunables = tunables_env != nullptr;
  const std::string tunables = had_tunables ? tunables_env : "";
  if (tunables.find("glibc.malloc.hugetlb") != std::string::npos) return;
  std::FILE* f = std::fopen("/sys/kernel/mm/transparent_hugepage/enabled", "r");
  if (f == nullptr) return;
  char line[128] = {};
  const bool read = std::fgets(line, sizeof line, f) != nullptr;
  std::fclose(f);
  if (!read || std::strstr(line, "[madvise]") == nullptr) return;
  const std::string value = (tunables.empty() ? "" : tunables + ":") + "glibc.malloc.hugetlb=1";
  if (setenv("GLIBC_TUNABLES", value.c_str(), 1) != 0) return;
  execv("/proc/self/exe", argv);
  // The exec failed: go on with 4 KiB pages (and leave the environment as it was).
  if (had_tunables) {
    setenv("GLIBC_TUNABLES", tunables.c_str(), 1);
  } else {
    unsetenv("GLIBC_TUNABLES");
  }
#endif
}

}  // namespace hpdsmt
