// SPDX-License-Identifier: GPL-3.0-or-later
// Procedural test meshes shared by the geometry and metrics tests (header-only).
#pragma once

#include <array>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <random>

#include "hpdsmt/mesh/procedural.h"
#include "hpdsmt/mesh/triangle_soup.h"

namespace hpdsmt::test {

/// Regular icosahedron inscribed in the sphere of the given radius, outward-oriented.
inline TriangleSoup icosahedron(double radius = 1.0) { return hpdsmt::icosphere(0, radius); }

/// The library's icosphere (20 * 4^subdivisions triangles), moved to `center`.
inline TriangleSoup icosphere(int subdivisions, double radius = 1.0, const Vec3& center = {}) {
  TriangleSoup s = hpdsmt::icosphere(subdivisions, radius);
  for (Vec3& p : s.points) p += center;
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

/// The library's torus around the z axis (major radius R, minor radius r, n_major x n_minor
/// quads split into 2 n_major n_minor triangles). `bump` scales the tube radius by
/// 1 + bump sin(5u) cos(3v), a smooth ripple so the surface is not a surface of revolution.
inline TriangleSoup torus(std::uint32_t n_major, std::uint32_t n_minor, double major_radius = 1.0,
                          double minor_radius = 0.35, double bump = 0.0) {
  TriangleSoup s = hpdsmt::torus(major_radius, minor_radius, static_cast<int>(n_major), static_cast<int>(n_minor));
  if (bump == 0.0) return s;
  const double two_pi = 2.0 * std::numbers::pi;
  for (std::uint32_t i = 0; i < n_major; ++i) {
    const double u = two_pi * i / n_major;
    const Vec3 ring{major_radius * std::cos(u), major_radius * std::sin(u), 0.0};
    for (std::uint32_t j = 0; j < n_minor; ++j) {
      const double v = two_pi * j / n_minor;
      Vec3& p = s.points[i * n_minor + j];
      p = ring + (p - ring) * (1.0 + bump * std::sin(5.0 * u) * std::cos(3.0 * v));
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
