// SPDX-License-Identifier: GPL-3.0-or-later
// Internal: where the CGAL triangulations' cells and vertices live (see delaunay_3.h).
//
// CGAL's parallel triangulation takes its memory blocks from TBB's scalable allocator, which
// backs them with 4 KB pages unless transparent huge pages are on for everything (here they
// are on request: [madvise]). A first touch of a 4 KB page costs about 8 us on the virtual
// machines this runs on (a 2 MB huge page: about 3 ms, i.e. 6 us per 4 KB), and a 4 KB page
// freed and taken again costs as much as a fresh one (a huge page: 0.1 ms); the cells of
// bunny00's triangulation took 20,000 such faults. The blocks come from this arena instead:
// regions of 32 MB or more, aligned to 2 MB and asked for huge pages (madvise), cut in order
// under a lock (a triangulation asks for a few hundred blocks), and given back to the system
// when every block is (the triangulation is cleared or destroyed).
#pragma once

#include <cstddef>

namespace hpdsmt::delaunay_detail {

/// `bytes` of memory aligned to 64 bytes; throws std::bad_alloc.
void* arena_allocate(std::size_t bytes);
/// Gives back a block of arena_allocate(bytes).
void arena_deallocate(void* p, std::size_t bytes) noexcept;

}  // namespace hpdsmt::delaunay_detail
