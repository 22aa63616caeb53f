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

}  // namespace hpdsmt
