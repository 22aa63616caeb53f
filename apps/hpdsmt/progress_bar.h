// SPDX-License-Identifier: GPL-3.0-or-later
// A progress bar on stderr for long runs; silent when stderr is not a terminal or --quiet.
#pragma once

#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <string>
#include <string_view>

#include "hpdsmt/util/progress.h"

namespace hpdsmt::cli {

class ProgressBar {
 public:
  explicit ProgressBar(bool enabled) : enabled_(enabled && isatty(STDERR_FILENO) != 0) {}
  ~ProgressBar() { finish(); }
  ProgressBar(const ProgressBar&) = delete;
  ProgressBar& operator=(const ProgressBar&) = delete;

  [[nodiscard]] ProgressCallback callback() {
    if (!enabled_) return {};
    return [this](std::string_view phase, double fraction) { update(phase, fraction); };
  }

  void finish() {
    if (enabled_ && drawn_) std::fprintf(stderr, "\n");
    drawn_ = false;
  }

 private:
  void update(std::string_view phase, double fraction) {
    const auto now = std::chrono::steady_clock::now();
    const bool new_phase = phase != phase_;
    if (!new_phase && fraction < 1.0 && now - last_ < std::chrono::milliseconds(100)) return;
    if (new_phase && drawn_) std::fprintf(stderr, "\n");
    phase_ = std::string(phase);
    last_ = now;
    const int width = 40;
    const int filled = static_cast<int>(fraction * width + 0.5);
    std::string bar(static_cast<std::size_t>(width), ' ');
    for (int i = 0; i < filled && i < width; ++i) bar[static_cast<std::size_t>(i)] = '#';
    std::fprintf(stderr, "\r%-20s [%s] %5.1f%%", phase_.c_str(), bar.c_str(), 100.0 * fraction);
    std::fflush(stderr);
    drawn_ = true;
  }

  bool enabled_;
  bool drawn_ = false;
  std::string phase_;
  std::chrono::steady_clock::time_point last_{};
};

}  // namespace hpdsmt::cli
