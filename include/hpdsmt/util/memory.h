// SPDX-License-Identifier: GPL-3.0-or-later
// Resident memory of this process, for the per-phase peaks the build reports. Linux reads
// /proc/self/status; elsewhere the functions return 0 / false.
#pragma once

#include <cstddef>

namespace hpdsmt {

/// Current resident set size in bytes (VmRSS), 0 where unknown.
[[nodiscard]] std::size_t current_rss_bytes();

/// Peak resident set size in bytes since the process started or since the last successful
/// reset_peak_rss() (VmHWM), 0 where unknown.
[[nodiscard]] std::size_t peak_rss_bytes();

/// Resets the peak to the current resident size (Linux: "5" into /proc/self/clear_refs), so
/// that the next peak_rss_bytes() is the peak of the phase in between. False where the
/// system does not allow it; the peak then stays the process-wide one.
bool reset_peak_rss();

/// Transparent huge pages for this process's large allocations. The pipeline's arrays (some
/// 400 MB for bunny00) faulted in 4 KiB pages cost 0.4-0.7 s of page faults on a virtual
/// machine; 2 MiB pages cut that to a few hundred faults (docs/build-mt.md, *Huge pages*).
/// TBB's scalable allocator is switched in place (it takes huge pages only where the system
/// gives them to everything; CGAL's triangulation cells are not there but in the arena of
/// src/geometry/huge_page_arena.h). glibc's malloc
/// reads its switch, the tunable `glibc.malloc.hugetlb=1`, only when a program starts, so this
/// re-executes the program once (`/proc/self/exe`, the same arguments) with the tunable added to
/// GLIBC_TUNABLES, when all of these hold: the system gives huge pages on request
/// (`[madvise]` in /sys/kernel/mm/transparent_hugepage/enabled; with `[always]` it needs no
/// tunable), GLIBC_TUNABLES does not name `glibc.malloc.hugetlb` already, HPDSMT_HUGE_PAGES is
/// not `0`, and malloc is glibc's (not under valgrind or a sanitizer). Call it first in main,
/// before any output or thread. It returns when it does not re-execute (or the exec fails);
/// nothing computed depends on it.
void use_huge_pages(char** argv);

}  // namespace hpdsmt
