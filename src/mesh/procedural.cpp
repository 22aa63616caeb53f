// SPDX-License-Identifier: GPL-3.0-or-later
#include "hpdsmt/mesh/procedural.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <numbers>
#include <set>
#include <tuple>

#include "hpdsmt/mesh/exceptions.h"

namespace hpdsmt {

TriangleSoup icosphere(int subdivisions, double radius) {
  if (subdivisions < 0 || subdivisions > 9) throw InvalidArgument("icosphere: subdivisions must be in [0, 9]");
  const double t = (1.0 + std::sqrt(5.0)) / 2.0;
  TriangleSoup s;
  s.points = {{-1, t, 0}, {1, t, 0}, {-1, -t, 0}, {1, -t, 0}, {0, -1, t}, {0, 1, t},
              {0, -1, -t}, {0, 1, -t}, {t, 0, -1}, {t, 0, 1}, {-t, 0, -1}, {-t, 0, 1}};
  s.triangles = {{0, 11, 5}, {0, 5, 1},  {0, 1, 7},   {0, 7, 10}, {0, 10, 11}, {1, 5, 9}, {5, 11, 4},
                 {11, 10, 2}, {10, 7, 6}, {7, 1, 8},  {3, 9, 4},  {3, 4, 2},   {3, 2, 6}, {3, 6, 8},
                 {3, 8, 9},  {4, 9, 5},  {2, 4, 11}, {6, 2, 10}, {8, 6, 7},   {9, 8, 1}};
  for (Vec3& p : s.points) p = normalized(p);
  for (int level = 0; level < subdivisions; ++level) {
    std::map<std::pair<std::uint32_t, std::uint32_t>, std::uint32_t> midpoint;
    const auto mid = [&](std::uint32_t a, std::uint32_t b) {
      const auto key = std::minmax(a, b);
      auto it = midpoint.find(key);
      if (it != midpoint.end()) return it->second;
      const auto idx = static_cast<std::uint32_t>(s.points.size());
      s.points.push_back(normalized(s.points[a] + s.points[b]));
      midpoint.emplace(key, idx);
      return idx;
    };
    std::vector<Triangle> next;
    next.reserve(s.triangles.size() * 4);
    for (const Triangle& tri : s.triangles) {
      const std::uint32_t ab = mid(tri[0], tri[1]);
      const std::uint32_t bc = mid(tri[1], tri[2]);
      const std::uint32_t ca = mid(tri[2], tri[0]);
      next.push_back({tri[0], ab, ca});
      next.push_back({tri[1], bc, ab});
      next.push_back({tri[2], ca, bc});
      next.push_back({ab, bc, ca});
    }
    s.triangles = std::move(next);
  }
  for (Vec3& p : s.points) p *= radius;
  return s;
}

TriangleSoup torus(double major_radius, double minor_radius, int nu, int nv) {
  if (nu < 3 || nv < 3) throw InvalidArgument("torus: nu and nv must be at least 3");
  if (!(minor_radius > 0.0 && major_radius > minor_radius)) {
    throw InvalidArgument("torus: need major_radius > minor_radius > 0");
  }
  TriangleSoup s;
  const double two_pi = 2.0 * std::numbers::pi;
  for (int i = 0; i < nu; ++i) {
    const double u = two_pi * i / nu;
    for (int j = 0; j < nv; ++j) {
      const double v = two_pi * j / nv;
      const double ring = major_radius + minor_radius * std::cos(v);
      s.points.push_back({ring * std::cos(u), ring * std::sin(u), minor_radius * std::sin(v)});
    }
  }
  const auto id = [&](int i, int j) { return static_cast<std::uint32_t>(((i + nu) % nu) * nv + (j + nv) % nv); };
  for (int i = 0; i < nu; ++i) {
    for (int j = 0; j < nv; ++j) {
      s.triangles.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1)});
      s.triangles.push_back({id(i, j), id(i + 1, j + 1), id(i, j + 1)});
    }
  }
  return s;
}

TriangleSoup voxel_surface(const std::vector<std::array<int, 3>>& cells, int subdivisions, const Vec3& cell_size) {
  if (subdivisions < 1) throw InvalidArgument("voxel_surface: subdivisions must be at least 1");
  const std::set<std::array<int, 3>> filled(cells.begin(), cells.end());
  const int n = subdivisions;
  TriangleSoup s;
  std::map<std::array<int, 3>, std::uint32_t> lattice;  // fine lattice point -> vertex
  const auto vertex = [&](const std::array<int, 3>& q) {
    auto it = lattice.find(q);
    if (it != lattice.end()) return it->second;
    const auto idx = static_cast<std::uint32_t>(s.points.size());
    s.points.push_back({cell_size.x * q[0] / n, cell_size.y * q[1] / n, cell_size.z * q[2] / n});
    lattice.emplace(q, idx);
    return idx;
  };
  for (const auto& c : filled) {
    for (int axis = 0; axis < 3; ++axis) {
      for (int side = 0; side < 2; ++side) {
        std::array<int, 3> nb = c;
        nb[axis] += side == 0 ? -1 : 1;
        if (filled.count(nb)) continue;
        // The face lies on plane coordinate c[axis] + side; (u, w) span the other two axes,
        // ordered so that u x w points outward.
        int ua = (axis + 1) % 3;
        int wa = (axis + 2) % 3;
        if (side == 0) std::swap(ua, wa);
        for (int i = 0; i < n; ++i) {
          for (int j = 0; j < n; ++j) {
            const auto corner = [&](int di, int dj) {
              std::array<int, 3> q{};
              q[axis] = (c[axis] + side) * n;
              q[ua] = c[ua] * n + i + di;
              q[wa] = c[wa] * n + j + dj;
              return vertex(q);
            };
            const std::uint32_t a = corner(0, 0);
            const std::uint32_t b = corner(1, 0);
            const std::uint32_t cc = corner(1, 1);
            const std::uint32_t d = corner(0, 1);
            s.triangles.push_back({a, b, cc});
            s.triangles.push_back({a, cc, d});
          }
        }
      }
    }
  }
  return s;
}

void taubin_smooth(TriangleSoup& soup, int iterations, double lambda, double mu) {
  const std::size_t nv = soup.points.size();
  std::vector<std::vector<std::uint32_t>> neighbours(nv);
  for (const Triangle& t : soup.triangles) {
    for (unsigned i = 0; i < 3; ++i) {
      neighbours[t[i]].push_back(t[(i + 1) % 3]);
      neighbours[t[i]].push_back(t[(i + 2) % 3]);
    }
  }
  for (auto& nb : neighbours) {
    std::sort(nb.begin(), nb.end());
    nb.erase(std::unique(nb.begin(), nb.end()), nb.end());
  }
  std::vector<Vec3> delta(nv);
  const auto step = [&](double factor) {
    for (std::size_t v = 0; v < nv; ++v) {
      if (neighbours[v].empty()) continue;
      Vec3 mean;
      for (std::uint32_t w : neighbours[v]) mean += soup.points[w];
      mean /= static_cast<double>(neighbours[v].size());
      delta[v] = (mean - soup.points[v]) * factor;
    }
    for (std::size_t v = 0; v < nv; ++v) soup.points[v] += delta[v];
  };
  for (int it = 0; it < iterations; ++it) {
    step(lambda);
    step(mu);
  }
}

TriangleSoup double_torus(int subdivisions, int smoothing_iterations) {
  std::vector<std::array<int, 3>> cells;
  for (int x = 0; x < 5; ++x) {
    for (int y = 0; y < 3; ++y) {
      if (y == 1 && (x == 1 || x == 3)) continue;
      cells.push_back({x, y, 0});
    }
  }
  TriangleSoup s = voxel_surface(cells, subdivisions);
  taubin_smooth(s, smoothing_iterations);
  return s;
}

TriangleSoup box(const Vec3& size, double cell) {
  if (!(cell > 0.0) || !(size.x > 0.0) || !(size.y > 0.0) || !(size.z > 0.0)) {
    throw InvalidArgument("box: sizes and cell must be positive");
  }
  // One voxel whose faces are subdivided; non-cubic boxes use a per-axis scale, and the
  // subdivision follows the longest side.
  const double longest = std::max({size.x, size.y, size.z});
  const int n = std::max(1, static_cast<int>(std::ceil(longest / cell)));
  return voxel_surface({{0, 0, 0}}, n, size);
}

}  // namespace hpdsmt
