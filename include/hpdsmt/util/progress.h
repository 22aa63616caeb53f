// SPDX-License-Identifier: GPL-3.0-or-later
// Progress reporting for long runs: library code calls the callback, the CLI draws a bar.
#pragma once

#include <functional>
#include <string_view>

namespace hpdsmt {

/// Called with the phase name and the fraction done in [0, 1]. May be empty.
using ProgressCallback = std::function<void(std::string_view phase, double fraction)>;

inline void report_progress(const ProgressCallback& cb, std::string_view phase, double fraction) {
  if (cb) cb(phase, fraction);
}

}  // namespace hpdsmt
