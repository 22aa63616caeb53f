// SPDX-License-Identifier: GPL-3.0-or-later
// Baseline for bench/sampling_bench.cpp only (not part of the library): classical,
// single-level, NON-maximal Poisson disk dart throwing on a triangle mesh with the plain
// EUCLIDEAN distance. A dart is an area-weighted random triangle and a uniform point in it;
// it is rejected when an accepted sample lies within r (3D distance, found through a
// uniform grid hash of cell size r over the 3D positions, 27 cells per query). Throwing
// stops after `max_consecutive_failures` rejections in a row, so the result is a Poisson
// disk set but, unlike the HLR-PDS levels, its disks need not cover the surface:
// euclidean_coverage_gap() measures how much of it they miss.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <vector>

#include "hpdsmt/mesh/triangle_mesh.h"
#include "hpdsmt/mesh/vec3.h"
#include "hpdsmt/util/random.h"

namespace hpdsmt::bench {

/// Area-weighted triangle picking plus uniform barycentric points (sqrt parametrization).
class SurfaceDartBoard {
 public:
  explicit SurfaceDartBoard(const TriangleMesh& mesh) {
    a_.reserve(mesh.n_faces());
    ab_.reserve(mesh.n_faces());
    ac_.reserve(mesh.n_faces());
    cdf_.reserve(mesh.n_faces());
    double total = 0.0;
    for (Face f : mesh.faces()) {
      const auto v = mesh.vertices(f);
      const Vec3& a = mesh.position(v[0]);
      a_.push_back(a);
      ab_.push_back(mesh.position(v[1]) - a);
      ac_.push_back(mesh.position(v[2]) - a);
      total += 0.5 * norm(cross(ab_.back(), ac_.back()));
      cdf_.push_back(total);
    }
    if (!(total > 0.0)) throw std::invalid_argument("mesh has zero area");
    area_ = total;
  }

  [[nodiscard]] double area() const { return area_; }

  Vec3 random_point(Random& rng) const {
    const double t = rng.uniform() * area_;
    auto it = std::upper_bound(cdf_.begin(), cdf_.end(), t);
    if (it == cdf_.end()) --it;
    const auto f = static_cast<std::size_t>(it - cdf_.begin());
    const double s = std::sqrt(rng.uniform());
    const double w = rng.uniform();
    return a_[f] + ab_[f] * (s * (1.0 - w)) + ac_[f] * (s * w);
  }

 private:
  std::vector<Vec3> a_, ab_, ac_;
  std::vector<double> cdf_;  // cumulative triangle areas
  double area_ = 0.0;
};

/// Uniform 3D grid of cell size r, hashed (open addressing), each cell a linked list of
/// sample indices. Answers "is any sample within r of p".
class EuclideanGridHash {
 public:
  EuclideanGridHash(double r, std::size_t expected_points) : r_(r), r2_(r * r), inv_cell_(1.0 / r) {
    std::size_t cap = 64;
    while (cap < 2 * expected_points) cap *= 2;
    keys_.assign(cap, kEmpty);
    heads_.assign(cap, kNone);
    mask_ = cap - 1;
  }

  [[nodiscard]] const std::vector<Vec3>& points() const { return points_; }

  [[nodiscard]] bool has_point_within_r(const Vec3& p) const {
    const auto c = cell_of(p);
    for (std::int64_t dx = -1; dx <= 1; ++dx) {
      for (std::int64_t dy = -1; dy <= 1; ++dy) {
        for (std::int64_t dz = -1; dz <= 1; ++dz) {
          const std::uint64_t key = pack(c[0] + dx, c[1] + dy, c[2] + dz);
          for (std::uint32_t i = head(key); i != kNone; i = next_[i]) {
            if (squared_distance(points_[i], p) < r2_) return true;
          }
        }
      }
    }
    return false;
  }

  void insert(const Vec3& p) {
    if (2 * (used_ + 1) > keys_.size()) grow();
    const auto c = cell_of(p);
    const auto idx = static_cast<std::uint32_t>(points_.size());
    points_.push_back(p);
    const std::size_t slot = find_slot(pack(c[0], c[1], c[2]));
    if (keys_[slot] == kEmpty) {
      keys_[slot] = pack(c[0], c[1], c[2]);
      ++used_;
    }
    next_.push_back(heads_[slot]);
    heads_[slot] = idx;
  }

  [[nodiscard]] double radius() const { return r_; }

 private:
  static constexpr std::uint64_t kEmpty = ~std::uint64_t{0};
  static constexpr std::uint32_t kNone = ~std::uint32_t{0};

  [[nodiscard]] std::array<std::int64_t, 3> cell_of(const Vec3& p) const {
    return {static_cast<std::int64_t>(std::floor(p.x * inv_cell_)), static_cast<std::int64_t>(std::floor(p.y * inv_cell_)),
            static_cast<std::int64_t>(std::floor(p.z * inv_cell_))};
  }
  // 21 bits per axis, offset so that negative cells pack too (ample for r >= 1e-6 x extent).
  static std::uint64_t pack(std::int64_t x, std::int64_t y, std::int64_t z) {
    constexpr std::int64_t off = std::int64_t{1} << 20;
    constexpr std::uint64_t m = (std::uint64_t{1} << 21) - 1;
    return (static_cast<std::uint64_t>(x + off) & m) | ((static_cast<std::uint64_t>(y + off) & m) << 21) |
           ((static_cast<std::uint64_t>(z + off) & m) << 42);
  }
  [[nodiscard]] std::size_t find_slot(std::uint64_t key) const {
    std::size_t s = static_cast<std::size_t>(splitmix64(key)) & mask_;
    while (keys_[s] != kEmpty && keys_[s] != key) s = (s + 1) & mask_;
    return s;
  }
  [[nodiscard]] std::uint32_t head(std::uint64_t key) const {
    const std::size_t s = find_slot(key);
    return keys_[s] == key ? heads_[s] : kNone;
  }
  void grow() {
    std::vector<std::uint64_t> old_keys = std::move(keys_);
    std::vector<std::uint32_t> old_heads = std::move(heads_);
    keys_.assign(old_keys.size() * 2, kEmpty);
    heads_.assign(old_keys.size() * 2, kNone);
    mask_ = keys_.size() - 1;
    for (std::size_t s = 0; s < old_keys.size(); ++s) {
      if (old_keys[s] == kEmpty) continue;
      const std::size_t t = find_slot(old_keys[s]);
      keys_[t] = old_keys[s];
      heads_[t] = old_heads[s];
    }
  }

  double r_, r2_, inv_cell_;
  std::vector<Vec3> points_;
  std::vector<std::uint32_t> next_;
  std::vector<std::uint64_t> keys_;
  std::vector<std::uint32_t> heads_;
  std::size_t mask_ = 0;
  std::size_t used_ = 0;
};

struct EuclideanDartThrowingResult {
  std::vector<Vec3> samples;
  std::size_t darts = 0;
};

/// Classical dart throwing at radius r, stopping after `max_consecutive_failures` rejected
/// darts in a row.
inline EuclideanDartThrowingResult euclidean_dart_throwing(const SurfaceDartBoard& board, double r,
                                                           std::size_t max_consecutive_failures = 1000,
                                                           std::uint64_t seed = 1) {
  Random rng(seed, 0xDA27);
  // A maximal set has about 0.74 A / r^2 points; a non-maximal one fewer.
  const auto expected = static_cast<std::size_t>(0.74 * board.area() / (r * r)) + 16;
  EuclideanGridHash grid(r, expected);
  EuclideanDartThrowingResult result;
  std::size_t failures = 0;
  while (failures < max_consecutive_failures) {
    const Vec3 p = board.random_point(rng);
    ++result.darts;
    if (grid.has_point_within_r(p)) {
      ++failures;
    } else {
      grid.insert(p);
      failures = 0;
    }
  }
  result.samples = grid.points();
  return result;
}

/// Fraction of `n_probes` uniform random surface points farther than r (Euclidean) from
/// every sample: 0 for a set whose r-balls cover the surface.
inline double euclidean_coverage_gap(const SurfaceDartBoard& board, const std::vector<Vec3>& samples, double r,
                                     std::size_t n_probes = 100000, std::uint64_t seed = 12345) {
  EuclideanGridHash grid(r, samples.size());
  for (const Vec3& s : samples) grid.insert(s);
  Random rng(seed, 0xC0FE);
  std::size_t uncovered = 0;
  for (std::size_t k = 0; k < n_probes; ++k) {
    if (!grid.has_point_within_r(board.random_point(rng))) ++uncovered;
  }
  return static_cast<double>(uncovered) / static_cast<double>(n_probes);
}

}  // namespace hpdsmt::bench
