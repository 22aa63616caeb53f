// SPDX-License-Identifier: GPL-3.0-or-later
// Closest point on a triangle or a segment to a query point.
//
// The triangle case follows Ericson, "Real-Time Collision Detection" (2005), §5.1.5: the
// query is classified into one of the seven Voronoi regions of the triangle (three
// vertices, three edges, the face) with dot products only, so a projection onto the
// supporting plane happens only when the point really lies above the face.
//
// Zero-area and near-zero-area triangles (repeated or collinear corners): the region tests
// and the face case (which divides by |ab x ac|^2) are then dominated by rounding, so for
// such triangles the region answer is compared with the closest points of the three edges
// and the nearest one is returned. Every candidate is a point of the triangle, so the result
// is always a point of the (possibly degenerate) triangle with finite barycentric
// coordinates in [0, 1] that sum to 1.
//
// These functions are inline because the AABB tree calls them in its inner loop.
#pragma once

#include <algorithm>
#include <array>

#include "hpdsmt/mesh/vec3.h"

namespace hpdsmt {

struct TriangleClosestPoint {
  Vec3 point;                                        ///< closest point of the triangle
  double squared_distance = 0.0;                     ///< |query - point|^2
  std::array<double, 3> barycentric{1.0, 0.0, 0.0};  ///< point = b0 a + b1 b + b2 c; each in [0,1], sum 1
};

struct SegmentClosestPoint {
  Vec3 point;
  double squared_distance = 0.0;
  double t = 0.0;  ///< point = a + t (b - a), t in [0,1]; 0 for a zero-length segment
};

/// Closest point of the segment [a, b] to p.
[[nodiscard]] inline SegmentClosestPoint closest_point_on_segment(const Vec3& p, const Vec3& a,
                                                                  const Vec3& b) {
  const Vec3 ab = b - a;
  const double len2 = dot(ab, ab);
  double t = 0.0;
  if (len2 > 0.0) t = std::clamp(dot(p - a, ab) / len2, 0.0, 1.0);
  SegmentClosestPoint r;
  r.point = t == 1.0 ? b : a + ab * t;
  r.squared_distance = squared_distance(p, r.point);
  r.t = t;
  return r;
}

namespace detail {

inline TriangleClosestPoint make_triangle_hit(const Vec3& p, const Vec3& point, double b0, double b1,
                                              double b2) {
  return {point, squared_distance(p, point), {b0, b1, b2}};
}

/// Nearest of the three edges of (a, b, c): the answer for a degenerate triangle.
inline TriangleClosestPoint closest_point_on_triangle_edges(const Vec3& p, const Vec3& a, const Vec3& b,
                                                            const Vec3& c) {
  const SegmentClosestPoint e0 = closest_point_on_segment(p, a, b);
  const SegmentClosestPoint e1 = closest_point_on_segment(p, b, c);
  const SegmentClosestPoint e2 = closest_point_on_segment(p, c, a);
  if (e0.squared_distance <= e1.squared_distance && e0.squared_distance <= e2.squared_distance) {
    return {e0.point, e0.squared_distance, {1.0 - e0.t, e0.t, 0.0}};
  }
  if (e1.squared_distance <= e2.squared_distance) {
    return {e1.point, e1.squared_distance, {0.0, 1.0 - e1.t, e1.t}};
  }
  return {e2.point, e2.squared_distance, {e2.t, 0.0, 1.0 - e2.t}};
}

}  // namespace detail

namespace detail {

/// Ericson's region walk. For a degenerate triangle the region tests are meaningless but
/// every branch still returns a point of the triangle, so the caller can compare it with
/// the edges.
inline TriangleClosestPoint closest_point_by_regions(const Vec3& p, const Vec3& a, const Vec3& b,
                                                     const Vec3& c) {
  const Vec3 ab = b - a;
  const Vec3 ac = c - a;
  const Vec3 ap = p - a;
  const double d1 = dot(ab, ap);
  const double d2 = dot(ac, ap);
  if (d1 <= 0.0 && d2 <= 0.0) return make_triangle_hit(p, a, 1.0, 0.0, 0.0);

  const Vec3 bp = p - b;
  const double d3 = dot(ab, bp);
  const double d4 = dot(ac, bp);
  if (d3 >= 0.0 && d4 <= d3) return make_triangle_hit(p, b, 0.0, 1.0, 0.0);

  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0) {
    const double den = d1 - d3;  // = |ab|^2 in exact arithmetic
    const double v = den > 0.0 ? std::min(d1 / den, 1.0) : 0.0;
    return make_triangle_hit(p, a + ab * v, 1.0 - v, v, 0.0);
  }

  const Vec3 cp = p - c;
  const double d5 = dot(ab, cp);
  const double d6 = dot(ac, cp);
  if (d6 >= 0.0 && d5 <= d6) return make_triangle_hit(p, c, 0.0, 0.0, 1.0);

  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0) {
    const double den = d2 - d6;  // = |ac|^2
    const double w = den > 0.0 ? std::min(d2 / den, 1.0) : 0.0;
    return make_triangle_hit(p, a + ac * w, 1.0 - w, 0.0, w);
  }

  const double va = d3 * d6 - d5 * d4;
  const double e43 = d4 - d3;
  const double e56 = d5 - d6;
  if (va <= 0.0 && e43 >= 0.0 && e56 >= 0.0) {
    const double den = e43 + e56;  // = |bc|^2
    const double w = den > 0.0 ? std::min(e43 / den, 1.0) : 0.0;
    return make_triangle_hit(p, b + (c - b) * w, 0.0, 1.0 - w, w);
  }

  // Face region. va + vb + vc = |ab x ac|^2 (Lagrange's identity).
  const double sum = va + vb + vc;
  if (!(sum > 0.0)) return make_triangle_hit(p, a, 1.0, 0.0, 0.0);  // degenerate: caller compares with edges
  // Rounding can push a coordinate of a point near an edge slightly outside [0, 1]: clamp.
  double v = std::max(vb / sum, 0.0);
  double w = std::max(vc / sum, 0.0);
  if (v + w > 1.0) {
    const double s = v + w;
    v /= s;
    w /= s;
  }
  const double u = std::max(1.0 - v - w, 0.0);
  return make_triangle_hit(p, a + ab * v + ac * w, u, v, w);
}

/// Closest point, given whether (a, b, c) is a sliver (see is_sliver_triangle).
inline TriangleClosestPoint closest_point_on_triangle(const Vec3& p, const Vec3& a, const Vec3& b,
                                                      const Vec3& c, bool sliver) {
  TriangleClosestPoint r = closest_point_by_regions(p, a, b, c);
  if (sliver) {
    TriangleClosestPoint e = closest_point_on_triangle_edges(p, a, b, c);
    if (e.squared_distance < r.squared_distance) return e;
  }
  return r;
}

}  // namespace detail

/// True when the triangle is degenerate or so thin (|ab x ac|^2 < 1e-10 L^4, L the longest
/// edge, i.e. the sine of its smallest angle below about 1e-5) that the region tests of
/// Ericson's method are dominated by rounding.
[[nodiscard]] inline bool is_sliver_triangle(const Vec3& a, const Vec3& b, const Vec3& c) {
  const Vec3 ab = b - a;
  const Vec3 ac = c - a;
  const Vec3 n = cross(ab, ac);
  const double longest2 = std::max({dot(ab, ab), dot(ac, ac), squared_distance(b, c)});
  return !(dot(n, n) > 1e-10 * longest2 * longest2);
}

/// Closest point of triangle (a, b, c) to p (Ericson's region method). Exact up to
/// floating-point rounding; robust for zero-area triangles: for slivers
/// (is_sliver_triangle) the region answer is compared with the nearest point of the three
/// edges and the closer one is returned.
[[nodiscard]] inline TriangleClosestPoint closest_point_on_triangle(const Vec3& p, const Vec3& a,
                                                                    const Vec3& b, const Vec3& c) {
  return detail::closest_point_on_triangle(p, a, b, c, is_sliver_triangle(a, b, c));
}

/// Squared distance from p to triangle (a, b, c).
[[nodiscard]] inline double squared_distance_to_triangle(const Vec3& p, const Vec3& a, const Vec3& b,
                                                         const Vec3& c) {
  return closest_point_on_triangle(p, a, b, c).squared_distance;
}

}  // namespace hpdsmt
