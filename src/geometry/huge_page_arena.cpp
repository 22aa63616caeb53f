// SPDX-License-Identifier: GPL-3.0-or-later
#include "huge_page_arena.h"

#include <algorithm>
#include <cstdint>
#include <cstdlib>
#include <mutex>
#include <new>
#include <vector>

#if defined(__linux__)
#include <sys/mman.h>
#endif

namespace hpdsmt::delaunay_detail {

namespace {

constexpr std::size_t huge_page = std::size_t{2} << 20U;
constexpr std::size_t region_bytes = std::size_t{32} << 20U;  // the arena grows by this much at least
constexpr std::size_t alignment = 64;

struct Arena {
  std::mutex mutex;
  struct Region {
    void* base;
    std::size_t bytes;
  };
  std::vector<Region> regions;
  char* next = nullptr;
  std::size_t left = 0;
  std::size_t outstanding = 0;  // bytes handed out and not given back
};

Arena& arena() {
  static Arena a;
  return a;
}

}  // namespace

void* arena_allocate(std::size_t bytes) {
#if defined(__linux__)
  bytes = (bytes + alignment - 1) & ~(alignment - 1);
  Arena& a = arena();
  const std::lock_guard<std::mutex> lock(a.mutex);
  if (bytes > a.left) {
    // A new region, its start on a huge-page boundary, asked to be backed by huge pages.
    const std::size_t size = (std::max(region_bytes, bytes) + huge_page - 1) & ~(huge_page - 1);
    void* base = mmap(nullptr, size + huge_page, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
    if (base == MAP_FAILED) throw std::bad_alloc();
    a.regions.push_back({base, size + huge_page});
    char* const start = static_cast<char*>(base);
    char* const aligned =
        start + (huge_page - reinterpret_cast<std::uintptr_t>(start) % huge_page) % huge_page;
    (void)madvise(aligned, size, MADV_HUGEPAGE);  // a hint: no huge pages is fine
    a.next = aligned;
    a.left = size;
  }
  void* out = a.next;
  a.next += bytes;
  a.left -= bytes;
  a.outstanding += bytes;
  return out;
#else
  void* out = std::malloc(bytes);
  if (out == nullptr) throw std::bad_alloc();
  return out;
#endif
}

void arena_deallocate(void* p, std::size_t bytes) noexcept {
#if defined(__linux__)
  (void)p;
  bytes = (bytes + alignment - 1) & ~(alignment - 1);
  Arena& a = arena();
  const std::lock_guard<std::mutex> lock(a.mutex);
  a.outstanding -= std::min(a.outstanding, bytes);
  if (a.outstanding > 0) return;
  // Everything was given back (the triangulation is gone): the regions go back to the system.
  for (const Arena::Region& r : a.regions) (void)munmap(r.base, r.bytes);
  a.regions.clear();
  a.next = nullptr;
  a.left = 0;
#else
  (void)bytes;
  std::free(p);
#endif
}

}  // namespace hpdsmt::delaunay_detail
