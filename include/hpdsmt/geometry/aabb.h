// SPDX-License-Identifier: GPL-3.0-or-later
// Axis-aligned bounding boxes and the distance from a point to a box.
#pragma once

#include <limits>

#include "hpdsmt/mesh/vec3.h"

namespace hpdsmt {

/// A closed axis-aligned box. The default box is empty (min > max on every axis), so that
/// expanding it by a point gives that point's box.
struct Aabb {
  Vec3 min{std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity(),
           std::numeric_limits<double>::infinity()};
  Vec3 max{-std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity(),
           -std::numeric_limits<double>::infinity()};

  [[nodiscard]] constexpr bool is_empty() const {
    return !(min.x <= max.x && min.y <= max.y && min.z <= max.z);
  }
  constexpr void expand(const Vec3& p) {
    min = component_min(min, p);
    max = component_max(max, p);
  }
  constexpr void expand(const Aabb& b) {
    min = component_min(min, b.min);
    max = component_max(max, b.max);
  }
  [[nodiscard]] constexpr Vec3 extent() const { return max - min; }
  [[nodiscard]] constexpr Vec3 center() const { return (min + max) * 0.5; }
  /// Length of the main diagonal; 0 for an empty box.
  [[nodiscard]] double diagonal() const { return is_empty() ? 0.0 : norm(max - min); }
};

/// Squared Euclidean distance from p to the closest point of box b (0 inside;
/// +infinity for an empty box).
constexpr double squared_distance(const Aabb& b, const Vec3& p) {
  double d2 = 0.0;
  for (std::size_t i = 0; i < 3; ++i) {
    const double below = b.min[i] - p[i];
    const double above = p[i] - b.max[i];
    const double d = below > 0.0 ? below : (above > 0.0 ? above : 0.0);
    d2 += d * d;
  }
  return b.is_empty() ? std::numeric_limits<double>::infinity() : d2;
}

}  // namespace hpdsmt
