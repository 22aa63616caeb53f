// SPDX-License-Identifier: GPL-3.0-or-later
// The resident-memory readings the build reports per phase: an allocation that is touched
// shows in the current and peak sizes, and a reset peak drops back below it once freed.
#include "hpdsmt/util/memory.h"

#include <gtest/gtest.h>

#include <cstring>
#include <memory>

using namespace hpdsmt;

TEST(Memory, PeakFollowsTouchedAllocation) {
  const std::size_t before = current_rss_bytes();
  if (before == 0) GTEST_SKIP() << "no /proc/self/status on this system";
  constexpr std::size_t size = 256U << 20U;  // 256 MiB
  {
    auto block = std::make_unique<char[]>(size);
    std::memset(block.get(), 1, size);
    EXPECT_GE(current_rss_bytes(), before + size / 2);
    EXPECT_GE(peak_rss_bytes(), before + size / 2);
    EXPECT_EQ(block[size - 1], 1);
  }
  if (!reset_peak_rss()) GTEST_SKIP() << "the peak cannot be reset here";
  EXPECT_LT(peak_rss_bytes(), before + size / 2);
}
