// SPDX-License-Identifier: GPL-3.0-or-later
#include "hpdsmt/io/polygon_triangulation.h"

#include <array>
#include <cmath>
#include <string>

#include "hpdsmt/mesh/exceptions.h"

namespace hpdsmt {

namespace {

using Point2 = std::array<double, 2>;

double orient(const Point2& a, const Point2& b, const Point2& c) {
  return (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]);
}

// Closed: a corner on an edge of the candidate ear also blocks it, since cutting the ear
// would leave that corner on the new boundary with a zero-width sliver.
bool in_closed_triangle(const Point2& p, const Point2& a, const Point2& b, const Point2& c) {
  return orient(a, b, p) >= 0.0 && orient(b, c, p) >= 0.0 && orient(c, a, p) >= 0.0;
}

// Readers call this for every polygon; reusing the buffers avoids allocations per face.
struct Scratch {
  std::vector<Point2> projected;
  std::vector<std::uint32_t> prev, next;
};

void fan_from(std::span<const std::uint32_t> polygon, const std::vector<std::uint32_t>& next,
              std::uint32_t first, std::size_t remaining, std::vector<Triangle>& out) {
  std::uint32_t b = next[first];
  for (std::size_t k = 0; k + 2 < remaining; ++k) {
    const std::uint32_t c = next[b];
    out.push_back({polygon[first], polygon[b], polygon[c]});
    b = c;
  }
}

}  // namespace

bool triangulate_polygon(std::span<const Vec3> points, std::span<const std::uint32_t> polygon,
                         std::vector<Triangle>& out) {
  const std::size_t n = polygon.size();
  if (n < 3)
    throw InvalidArgument("triangulate_polygon: a polygon needs at least 3 corners, got " +
                          std::to_string(n));
  for (const std::uint32_t index : polygon) {
    if (index >= points.size()) {
      throw InvalidArgument("triangulate_polygon: corner index " + std::to_string(index) + " out of range (" +
                            std::to_string(points.size()) + " points)");
    }
  }
  if (n == 3) {
    out.push_back({polygon[0], polygon[1], polygon[2]});
    return true;
  }

  thread_local Scratch scratch;
  std::vector<std::uint32_t>& prev = scratch.prev;
  std::vector<std::uint32_t>& next = scratch.next;
  prev.resize(n);
  next.resize(n);
  const auto count = static_cast<std::uint32_t>(n);
  for (std::uint32_t i = 0; i < count; ++i) {
    prev[i] = i == 0 ? count - 1 : i - 1;
    next[i] = i + 1 == count ? 0 : i + 1;
  }
  if (n > max_ear_clipping_vertices) {
    fan_from(polygon, next, 0, n, out);
    return false;
  }

  // Newell's normal is well defined for non-planar and non-convex polygons, and points to
  // the side from which the corners run counter-clockwise. Coordinates relative to the
  // first corner keep the products small for meshes far from the origin.
  const Vec3 origin = points[polygon[0]];
  Vec3 normal{};
  for (std::size_t i = 0; i < n; ++i) {
    const Vec3 a = points[polygon[i]] - origin;
    const Vec3 b = points[polygon[(i + 1) % n]] - origin;
    normal.x += (a.y - b.y) * (a.z + b.z);
    normal.y += (a.z - b.z) * (a.x + b.x);
    normal.z += (a.x - b.x) * (a.y + b.y);
  }
  const double length = norm(normal);
  if (!(length > 0.0) || !std::isfinite(length)) {
    fan_from(polygon, next, 0, n, out);
    return false;
  }
  const Vec3 w = normal / length;
  // (u, v, w) right-handed, so the projection keeps the counter-clockwise order.
  const Vec3 helper = std::abs(w.x) < 0.9 ? Vec3{1.0, 0.0, 0.0} : Vec3{0.0, 1.0, 0.0};
  const Vec3 u = normalized(cross(helper, w));
  const Vec3 v = cross(w, u);
  std::vector<Point2>& q = scratch.projected;
  q.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    const Vec3 d = points[polygon[i]] - origin;
    q[i] = {dot(d, u), dot(d, v)};
  }

  const auto is_ear = [&](std::uint32_t b) {
    const std::uint32_t a = prev[b];
    const std::uint32_t c = next[b];
    if (!(orient(q[a], q[b], q[c]) > 0.0)) return false;
    for (std::uint32_t j = next[c]; j != a; j = next[j]) {
      if (in_closed_triangle(q[j], q[a], q[b], q[c])) return false;
    }
    return true;
  };

  std::size_t remaining = n;
  std::uint32_t i = 0;
  std::size_t failed = 0;  // corners tried since the last cut
  while (remaining > 3) {
    if (is_ear(i)) {
      const std::uint32_t a = prev[i];
      const std::uint32_t c = next[i];
      out.push_back({polygon[a], polygon[i], polygon[c]});
      next[a] = c;
      prev[c] = a;
      --remaining;
      i = c;
      failed = 0;
      continue;
    }
    i = next[i];
    if (++failed >= remaining) {
      fan_from(polygon, next, i, remaining, out);
      return false;
    }
  }
  out.push_back({polygon[prev[i]], polygon[i], polygon[next[i]]});
  return true;
}

}  // namespace hpdsmt
