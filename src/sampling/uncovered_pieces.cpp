// SPDX-License-Identifier: GPL-3.0-or-later
#include "hpdsmt/sampling/uncovered_pieces.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

namespace hpdsmt {

UncoveredResult UncoveredPieces::find(double a, double bx, double by, std::span<const PlaneDisc> discs) {
  corners_.clear();
  begin_.assign(1, 0);
  twice_area_.clear();
  dropped_ = 0;
  const std::size_t nd = discs.size();
  const double px[3] = {0.0, a, bx};
  const double py[3] = {0.0, 0.0, by};
  const std::array<double, 2> corner_uv[3] = {{0.0, 0.0}, {1.0, 0.0}, {0.0, 1.0}};
  // One disc holding the three corners holds the triangle (a disc is convex).
  for (const PlaneDisc& d : discs) {
    bool all = true;
    for (std::size_t c = 0; c < 3 && all; ++c) {
      all = (px[c] - d.x) * (px[c] - d.x) + (py[c] - d.y) * (py[c] - d.y) < d.r2;
    }
    if (all) return UncoveredResult::covered;
  }
  constexpr std::size_t none = std::numeric_limits<std::size_t>::max();
  const auto free_point = [&](double x, double y, std::size_t skip1, std::size_t skip2) {
    for (std::size_t k = 0; k < nd; ++k) {
      if (k == skip1 || k == skip2) continue;
      const PlaneDisc& d = discs[k];
      if ((x - d.x) * (x - d.x) + (y - d.y) * (y - d.y) < d.r2) return false;
    }
    return true;
  };
  const auto to_uv = [&](double x, double y) {
    const double v = y / by;
    return std::array<double, 2>{(x - v * bx) / a, v};
  };
  const auto in_triangle = [](const std::array<double, 2>& uv) {
    return uv[0] >= 0.0 && uv[1] >= 0.0 && uv[0] + uv[1] <= 1.0;
  };
  // A monotone stand-in for the angle about disc i's centre, in [0, 4).
  const auto angle = [&](std::size_t i, double x, double y) {
    const double dx = x - discs[i].x;
    const double dy = y - discs[i].y;
    const double p = dy / (std::abs(dx) + std::abs(dy));
    return dx < 0.0 ? 2.0 - p : (dy < 0.0 ? 4.0 + p : p);
  };
  points_.clear();
  if (on_circle_.size() < nd) on_circle_.resize(nd);
  for (std::size_t i = 0; i < nd; ++i) on_circle_[i].clear();

  // The candidate corners: the triangle's corners, ...
  bool any_free = false;
  for (std::size_t k = 0; k < 3; ++k) {
    const bool free = free_point(px[k], py[k], none, none);
    any_free = any_free || free;
    points_.push_back({px[k], py[k], corner_uv[k][0], corner_uv[k][1], free});
  }
  // ... the crossings of the circles with the edges, ...
  for (std::size_t k = 0; k < 3; ++k) {
    const std::size_t k1 = k == 2 ? 0 : k + 1;
    on_edge_[k].clear();
    on_edge_[k].emplace_back(0.0, static_cast<std::uint32_t>(k));
    on_edge_[k].emplace_back(1.0, static_cast<std::uint32_t>(k1));
    const double dx = px[k1] - px[k];
    const double dy = py[k1] - py[k];
    const double aa = dx * dx + dy * dy;
    for (std::size_t i = 0; i < nd; ++i) {
      const double ox = px[k] - discs[i].x;
      const double oy = py[k] - discs[i].y;
      const double b = dx * ox + dy * oy;  // half the linear coefficient
      const double c = ox * ox + oy * oy - discs[i].r2;
      const double disc = b * b - aa * c;
      if (!(disc > 0.0)) continue;
      const double sq = std::sqrt(disc);
      for (const double t : {(-b - sq) / aa, (-b + sq) / aa}) {
        if (!(t > 0.0 && t < 1.0)) continue;
        const double x = px[k] + t * dx;
        const double y = py[k] + t * dy;
        const bool free = free_point(x, y, i, none);
        any_free = any_free || free;
        // On the edge, in (u, v): from corner k to corner k1.
        const auto id = static_cast<std::uint32_t>(points_.size());
        points_.push_back({x, y, corner_uv[k][0] + t * (corner_uv[k1][0] - corner_uv[k][0]),
                           corner_uv[k][1] + t * (corner_uv[k1][1] - corner_uv[k][1]), free});
        on_edge_[k].emplace_back(t, id);
        on_circle_[i].emplace_back(angle(i, x, y), id);
      }
    }
  }
  // ... and those of two circles inside the triangle. Only the points in the triangle split
  // the arcs that matter: an arc leaving the triangle crosses an edge, at a point listed.
  for (std::size_t i = 0; i < nd; ++i) {
    for (std::size_t j = i + 1; j < nd; ++j) {
      const double dx = discs[j].x - discs[i].x;
      const double dy = discs[j].y - discs[i].y;
      const double d2 = dx * dx + dy * dy;
      if (!(d2 > 0.0)) continue;
      // Along the centre line from i, at a = (r_i^2 - r_j^2 + d^2) / (2 d); the crossing
      // points are at ±sqrt(r_i^2 - a^2) across it.
      const double a_over_d = (discs[i].r2 - discs[j].r2 + d2) / (2.0 * d2);
      const double h2_over_d2 = discs[i].r2 / d2 - a_over_d * a_over_d;
      if (!(h2_over_d2 > 0.0)) continue;
      const double h_over_d = std::sqrt(h2_over_d2);
      const double cx = discs[i].x + a_over_d * dx;
      const double cy = discs[i].y + a_over_d * dy;
      for (const double sgn : {-1.0, 1.0}) {
        const double x = cx - sgn * h_over_d * dy;
        const double y = cy + sgn * h_over_d * dx;
        const std::array<double, 2> uv = to_uv(x, y);
        if (!in_triangle(uv)) continue;
        const bool free = free_point(x, y, i, j);
        any_free = any_free || free;
        const auto id = static_cast<std::uint32_t>(points_.size());
        points_.push_back({x, y, uv[0], uv[1], free});
        on_circle_[i].emplace_back(angle(i, x, y), id);
        on_circle_[j].emplace_back(angle(j, x, y), id);
      }
    }
  }
  if (!any_free) return UncoveredResult::covered;

  // The pieces: two corners are in one piece when a free stretch of an edge or a free arc
  // joins them (its middle is in the triangle and in no other disc).
  parent_.resize(points_.size());
  std::iota(parent_.begin(), parent_.end(), 0U);
  const auto root = [&](std::uint32_t p) {
    while (parent_[p] != p) p = parent_[p] = parent_[parent_[p]];
    return p;
  };
  const auto join = [&](std::uint32_t p, std::uint32_t q) { parent_[root(p)] = root(q); };
  for (std::size_t k = 0; k < 3; ++k) {
    auto& list = on_edge_[k];
    std::sort(list.begin(), list.end());
    const std::size_t k1 = k == 2 ? 0 : k + 1;
    for (std::size_t m = 0; m + 1 < list.size(); ++m) {
      const std::uint32_t p = list[m].second;
      const std::uint32_t q = list[m + 1].second;
      if (!points_[p].free || !points_[q].free) continue;
      const double t = 0.5 * (list[m].first + list[m + 1].first);
      if (free_point(px[k] + t * (px[k1] - px[k]), py[k] + t * (py[k1] - py[k]), none, none)) join(p, q);
    }
  }
  for (std::size_t i = 0; i < nd; ++i) {
    auto& list = on_circle_[i];
    if (list.size() < 2) continue;
    std::sort(list.begin(), list.end());
    const double rho = std::sqrt(discs[i].r2);
    for (std::size_t m = 0; m < list.size(); ++m) {
      const std::size_t m1 = m + 1 == list.size() ? 0 : m + 1;
      const std::uint32_t p = list[m].second;
      const std::uint32_t q = list[m1].second;
      if (!points_[p].free || !points_[q].free) continue;
      // The middle of the arc from p to q, counterclockwise.
      const double ax = points_[p].x - discs[i].x;
      const double ay = points_[p].y - discs[i].y;
      const double bxx = points_[q].x - discs[i].x;
      const double byy = points_[q].y - discs[i].y;
      const double turn = ax * byy - ay * bxx;
      double dx = ax + bxx;
      double dy = ay + byy;
      if (!(dx * dx + dy * dy > 0.0)) {
        // A half circle: the middle is a quarter turn from p.
        dx = -ay;
        dy = ax;
      } else if (turn < 0.0) {
        // Longer than a half circle: the middle is opposite.
        dx = -dx;
        dy = -dy;
      }
      const double scale = rho / std::sqrt(dx * dx + dy * dy);
      const double x = discs[i].x + dx * scale;
      const double y = discs[i].y + dy * scale;
      if (in_triangle(to_uv(x, y)) && free_point(x, y, i, none)) join(p, q);
    }
  }
  groups_.clear();
  for (std::uint32_t p = 0; p < points_.size(); ++p) {
    if (points_[p].free) groups_.emplace_back(root(p), p);
  }
  std::sort(groups_.begin(), groups_.end());

  // Each group's convex hull (monotone chain) in (u, v): the map to the plane is affine.
  const auto turn = [](const std::array<double, 2>& o, const std::array<double, 2>& p,
                       const std::array<double, 2>& q) {
    return (p[0] - o[0]) * (q[1] - o[1]) - (p[1] - o[1]) * (q[0] - o[0]);
  };
  for (std::size_t m = 0; m < groups_.size();) {
    std::size_t e = m;
    piece_.clear();
    for (; e < groups_.size() && groups_[e].first == groups_[m].first; ++e) {
      const Point& pt = points_[groups_[e].second];
      piece_.push_back({pt.u, pt.v});
    }
    m = e;
    if (piece_.size() < 3) {
      ++dropped_;
      continue;
    }
    std::sort(piece_.begin(), piece_.end());
    hull_.assign(2 * piece_.size(), {0.0, 0.0});
    std::size_t n = 0;
    for (const auto& p : piece_) {
      while (n >= 2 && turn(hull_[n - 2], hull_[n - 1], p) <= 0.0) --n;
      hull_[n++] = p;
    }
    for (std::size_t i = piece_.size() - 1, lower = n + 1; i-- > 0;) {
      while (n >= lower && turn(hull_[n - 2], hull_[n - 1], piece_[i]) <= 0.0) --n;
      hull_[n++] = piece_[i];
    }
    --n;  // the last point repeats the first
    double twice = 0.0;
    for (std::size_t i = 1; i + 1 < n; ++i) twice += turn(hull_[0], hull_[i], hull_[i + 1]);
    if (n < 3 || !(twice > 1e-14)) {
      ++dropped_;
      continue;
    }
    corners_.insert(corners_.end(), hull_.begin(), hull_.begin() + static_cast<std::ptrdiff_t>(n));
    begin_.push_back(corners_.size());
    twice_area_.push_back(twice);
  }
  return size() > 0 ? UncoveredResult::pieces : UncoveredResult::degenerate;
}

}  // namespace hpdsmt
