// SPDX-License-Identifier: GPL-3.0-or-later
// Procedural test meshes shared by the geometry and metrics tests (header-only).
#pragma once

#include <array>
#include <cmath>
#include <cstdint>
#include <map>
#include <numbers>
#include <random>
#include <utility>

#include "hpdsmt/mesh/triangle_soup.h"

namespace hpdsmt::test {

/// Regular icosahedron inscribed in the sphere of the given radius, outward-oriented.
inline TriangleSoup icosahedron(double radius = 1.0) {
  const double t = (1.0 + std::sqrt(5.0)) / 2.0;
  TriangleSoup s;
  s.points = {{-1, t, 0},  {1, t, 0},  {-1, -t, 0}, {1, -t, 0}, {0, -1, t},  {0, 1, t},
              {0, -1, -t}, {0, 1, -t}, {t, 0, -1},  {t, 0, 1},  {-t, 0, -1}, {-t, 0, 1}};
  for (Vec3& p : s.points) p = normalized(p) * radius;
  s.triangles = {{0, 11, 5},  {0, 5, 1},  {0, 1, 7},  {0, 7, 10}, {0, 10, 11}, {1, 5, 9}, {5, 11, 4},
                 {11, 10, 2}, {10, 7, 6}, {7, 1, 8},  {3, 9, 4},  {3, 4, 2},   {3, 2, 6}, {3, 6, 8},
                 {3, 8, 9},   {4, 9, 5},  {2, 4, 11}, {6, 2, 10}, {8, 6, 7},   {9, 8, 1}};
  return s;
}

/// Icosahedron subdivided 1-to-4 `subdivisions` times, points pushed onto the sphere:
/// 20 * 4^subdivisions triangles.
inline TriangleSoup icosphere(int subdivisions, double radius = 1.0, const Vec3& center = {}) {
  TriangleSoup s = icosahedron(1.0);
  for (int level = 0; level < subdivisions; ++level) {
    std::map<std::pair<std::uint32_t, std::uint32_t>, std::uint32_t> midpoint;
    auto mid = [&](std::uint32_t a, std::uint32_t b) {
      const auto key = std::minmax(a, b);
      const auto it = midpoint.find(key);
      if (it != midpoint.end()) return it->second;
      s.points.push_back(normalized(s.points[a] + s.points[b]));
      const auto id = static_cast<std::uint32_t>(s.points.size() - 1);
      midpoint.emplace(key, id);
      return id;
    };
    std::vector<Triangle> next;
    next.reserve(s.triangles.size() * 4);
    for (const Triangle& t : s.triangles) {
      const std::uint32_t ab = mid(t[0], t[1]), bc = mid(t[1], t[2]), ca = mid(t[2], t[0]);
      next.push_back({t[0], ab, ca});
      next.push_back({t[1], bc, ab});
      next.push_back({t[2], ca, bc});
      next.push_back({ab, bc, ca});
    }
    s.triangles = std::move(next);
  }
  for (Vec3& p : s.points) p = p * radius + center;
  return s;
}

/// Octahedron with vertices on the unit axes.
inline TriangleSoup octahedron() {
  return {{{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}},
          {{0, 2, 4}, {2, 1, 4}, {1, 3, 4}, {3, 0, 4}, {2, 0, 5}, {1, 2, 5}, {3, 1, 5}, {0, 3, 5}}};
}

/// Regular-ish tetrahedron.
inline TriangleSoup tetrahedron() {
  return {{{1, 1, 1}, {1, -1, -1}, {-1, 1, -1}, {-1, -1, 1}}, {{0, 1, 2}, {0, 3, 1}, {0, 2, 3}, {1, 3, 2}}};
}

/// Torus around the z axis: major radius R, minor radius r, n_major x n_minor quads split
/// into 2 n_major n_minor triangles. `bump` adds a smooth radial ripple of that amplitude
/// (relative to r) so the surface is not a surface of revolution.
inline TriangleSoup torus(std::uint32_t n_major, std::uint32_t n_minor, double major_radius = 1.0,
                          double minor_radius = 0.35, double bump = 0.0) {
  TriangleSoup s;
  const double two_pi = 2.0 * std::numbers::pi;
  for (std::uint32_t i = 0; i < n_major; ++i) {
    const double u = two_pi * i / n_major;
    for (std::uint32_t j = 0; j < n_minor; ++j) {
      const double v = two_pi * j / n_minor;
      const double r = minor_radius * (1.0 + bump * std::sin(5.0 * u) * std::cos(3.0 * v));
      s.points.push_back({(major_radius + r * std::cos(v)) * std::cos(u),
                          (major_radius + r * std::cos(v)) * std::sin(u), r * std::sin(v)});
    }
  }
  auto id = [&](std::uint32_t i, std::uint32_t j) { return (i % n_major) * n_minor + (j % n_minor); };
  for (std::uint32_t i = 0; i < n_major; ++i) {
    for (std::uint32_t j = 0; j < n_minor; ++j) {
      s.triangles.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1)});
      s.triangles.push_back({id(i, j), id(i + 1, j + 1), id(i, j + 1)});
    }
  }
  return s;
}

/// Moves every point by a seeded random offset of at most `amplitude` along each axis.
inline TriangleSoup jitter(TriangleSoup s, double amplitude, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-amplitude, amplitude);
  for (Vec3& p : s.points) p += Vec3{u(rng), u(rng), u(rng)};
  return s;
}

inline TriangleSoup translated(TriangleSoup s, const Vec3& t) {
  for (Vec3& p : s.points) p += t;
  return s;
}

}  // namespace hpdsmt::test
