// SPDX-License-Identifier: GPL-3.0-or-later
// Internal: a uniform grid hash over points for neighbour queries within one cell size.
#pragma once

#include <array>
#include <cmath>
#include <cstdint>
#include <unordered_map>
#include <vector>

#include "hpdsmt/mesh/vec3.h"

namespace hpdsmt {

// Uniform grid hash over cells of size h; neighbours within h are in the 27 cells around, and
// those within a <= h / 2 in the (at most 2 x 2 x 2) cells meeting the cube [p - a, p + a].
class PointGrid {
 public:
  /// An empty grid with cells of size h (0: none yet).
  explicit PointGrid(double h = 0.0) : h_(h) {}
  PointGrid(const std::vector<Vec3>& points, double h) : h_(h) {
    for (std::uint32_t i = 0; i < points.size(); ++i) cells_[key(cell(points[i]))].push_back(i);
  }
  PointGrid(const std::vector<Vec3>& points, const std::vector<std::uint32_t>& ids, double h) : h_(h) {
    for (std::uint32_t id : ids) insert(id, points[id]);
  }
  /// Adds point `id` at p (for grids that grow as points are accepted).
  void insert(std::uint32_t id, const Vec3& p) { cells_[key(cell(p))].push_back(id); }
  template <class F>
  void for_each_near(const Vec3& p, F&& f) const {
    const auto c = cell(p);
    for (long dx = -1; dx <= 1; ++dx) {
      for (long dy = -1; dy <= 1; ++dy) {
        for (long dz = -1; dz <= 1; ++dz) {
          const auto it = cells_.find(key({c[0] + dx, c[1] + dy, c[2] + dz}));
          if (it == cells_.end()) continue;
          for (std::uint32_t j : it->second) f(j);
        }
      }
    }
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
          const auto it = cells_.find(key({i, j, k}));
          if (it == cells_.end()) continue;
          for (std::uint32_t id : it->second) {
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
          const auto it = cells_.find(key({c[0] + dx, c[1] + dy, c[2] + dz}));
          if (it == cells_.end()) continue;
          for (std::uint32_t j : it->second) {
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
  double h_;
  std::unordered_map<std::uint64_t, std::vector<std::uint32_t>> cells_;
};


}  // namespace hpdsmt
