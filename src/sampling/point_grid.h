// SPDX-License-Identifier: GPL-3.0-or-later
// Internal: a uniform grid hash over points for neighbour queries within one cell size.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <vector>

#include "hpdsmt/mesh/vec3.h"

namespace hpdsmt {

// Uniform grid hash over cells of size h; neighbours within h are in the 27 cells around, and
// those within a <= h / 2 in the (at most 2 x 2 x 2) cells meeting the cube [p - a, p + a].
// The cells are found through an open-addressing table (linear probing) of their keys; a
// cell lists its points in insertion order.
class PointGrid {
 public:
  /// An empty grid with cells of size h (0: none yet).
  explicit PointGrid(double h = 0.0) : h_(h) {}
  PointGrid(const std::vector<Vec3>& points, double h) : h_(h) {
    for (std::uint32_t i = 0; i < points.size(); ++i) insert(i, points[i]);
  }
  PointGrid(const std::vector<Vec3>& points, const std::vector<std::uint32_t>& ids, double h) : h_(h) {
    for (std::uint32_t id : ids) insert(id, points[id]);
  }
  /// Adds point `id` at p (for grids that grow as points are accepted).
  void insert(std::uint32_t id, const Vec3& p) {
    if (2 * (lists_.size() + 1) > keys_.size()) grow();
    const std::uint64_t k = key(cell(p));
    std::size_t slot = home(k);
    while (keys_[slot] != k && keys_[slot] != kEmpty) slot = (slot + 1) & mask_;
    if (keys_[slot] == kEmpty) {
      keys_[slot] = k;
      lists_of_[slot] = static_cast<std::uint32_t>(lists_.size());
      lists_.emplace_back();
    }
    lists_[lists_of_[slot]].push_back(id);
  }
  /// f(j) for every point j in the 27 cells around p.
  template <class F>
  void for_each_near(const Vec3& p, F&& f) const {
    (void)any_near(p, [&f](std::uint32_t j) {
      f(j);
      return false;
    });
  }
  [[nodiscard]] double cell_size() const { return h_; }
  /// f(j) for every point j in the cells meeting the cube [p - a, p + a] (a hair wider,
  /// against the rounding of p +- a), so for every point closer than a to p.
  template <class F>
  void for_each_in_box(const Vec3& p, double a, F&& f) const {
    (void)any_in_box(p, a, [&f](std::uint32_t j) {
      f(j);
      return false;
    });
  }
  /// True when pred(j) holds for some point j of those cells (stops at the first).
  template <class F>
  [[nodiscard]] bool any_in_box(const Vec3& p, double a, F&& pred) const {
    const double w = a * (1.0 + 1e-6);
    const auto lo = cell(p - Vec3{w, w, w});
    const auto hi = cell(p + Vec3{w, w, w});
    for (long i = lo[0]; i <= hi[0]; ++i) {
      for (long j = lo[1]; j <= hi[1]; ++j) {
        for (long k = lo[2]; k <= hi[2]; ++k) {
          const std::vector<std::uint32_t>* list = find(key({i, j, k}));
          if (list == nullptr) continue;
          for (std::uint32_t id : *list) {
            if (pred(id)) return true;
          }
        }
      }
    }
    return false;
  }
  /// True when pred(j) holds for some point j in the 27 cells around p (stops at the first).
  template <class F>
  [[nodiscard]] bool any_near(const Vec3& p, F&& pred) const {
    const auto c = cell(p);
    for (long dx = -1; dx <= 1; ++dx) {
      for (long dy = -1; dy <= 1; ++dy) {
        for (long dz = -1; dz <= 1; ++dz) {
          const std::vector<std::uint32_t>* list = find(key({c[0] + dx, c[1] + dy, c[2] + dz}));
          if (list == nullptr) continue;
          for (std::uint32_t j : *list) {
            if (pred(j)) return true;
          }
        }
      }
    }
    return false;
  }

 private:
  [[nodiscard]] std::array<long, 3> cell(const Vec3& p) const {
    return {static_cast<long>(std::floor(p.x / h_)), static_cast<long>(std::floor(p.y / h_)),
            static_cast<long>(std::floor(p.z / h_))};
  }
  static std::uint64_t key(const std::array<long, 3>& c) {
    const auto u = [](long v) { return static_cast<std::uint64_t>(v) & 0x1fffffULL; };
    return (u(c[0]) << 42) | (u(c[1]) << 21) | u(c[2]);
  }
  // Keys use 63 bits, so this is none.
  static constexpr std::uint64_t kEmpty = ~std::uint64_t{0};
  [[nodiscard]] std::size_t home(std::uint64_t k) const {
    return static_cast<std::size_t>((k * 0x9e3779b97f4a7c15ULL) >> shift_);
  }
  [[nodiscard]] const std::vector<std::uint32_t>* find(std::uint64_t k) const {
    if (keys_.empty()) return nullptr;
    for (std::size_t slot = home(k);; slot = (slot + 1) & mask_) {
      if (keys_[slot] == k) return &lists_[lists_of_[slot]];
      if (keys_[slot] == kEmpty) return nullptr;
    }
  }
  // Doubles the table (at least 64 slots), keeping the load at most 1/2.
  void grow() {
    const std::size_t capacity = std::max<std::size_t>(64, 2 * keys_.size());
    std::vector<std::uint64_t> old_keys(capacity, kEmpty);
    std::vector<std::uint32_t> old_lists(capacity, 0);
    old_keys.swap(keys_);
    old_lists.swap(lists_of_);
    mask_ = capacity - 1;
    shift_ = 64;
    for (std::size_t c = capacity; c > 1; c >>= 1) --shift_;
    for (std::size_t s = 0; s < old_keys.size(); ++s) {
      if (old_keys[s] == kEmpty) continue;
      std::size_t slot = home(old_keys[s]);
      while (keys_[slot] != kEmpty) slot = (slot + 1) & mask_;
      keys_[slot] = old_keys[s];
      lists_of_[slot] = old_lists[s];
    }
  }
  double h_;
  std::vector<std::uint64_t> keys_;      // per slot, a cell key or kEmpty
  std::vector<std::uint32_t> lists_of_;  // per used slot, its cell's index in lists_
  std::vector<std::vector<std::uint32_t>> lists_;
  std::size_t mask_ = 0;
  int shift_ = 64;
};


}  // namespace hpdsmt
