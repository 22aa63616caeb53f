// SPDX-License-Identifier: GPL-3.0-or-later
// Planar helpers and the charts of the base domain shared by the param stage.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <optional>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "hpdsmt/mesh/exceptions.h"
#include "hpdsmt/mesh/triangle_mesh.h"
#include "hpdsmt/param/base_domain.h"

namespace hpdsmt::param_detail {

struct Vec2 {
  double x = 0.0, y = 0.0;
};
inline Vec2 operator+(Vec2 a, Vec2 b) { return {a.x + b.x, a.y + b.y}; }
inline Vec2 operator-(Vec2 a, Vec2 b) { return {a.x - b.x, a.y - b.y}; }
inline Vec2 operator*(Vec2 a, double s) { return {a.x * s, a.y * s}; }
inline double cross2(Vec2 a, Vec2 b) { return a.x * b.y - a.y * b.x; }
inline double norm2(Vec2 a) { return std::hypot(a.x, a.y); }
inline double orient(Vec2 a, Vec2 b, Vec2 c) { return cross2(b - a, c - a); }

/// Barycentric coordinates of q in triangle t (any sign; NaN-free for a non-degenerate t).
inline std::array<double, 3> barycentric(Vec2 q, const std::array<Vec2, 3>& t) {
  const double area = orient(t[0], t[1], t[2]);
  if (area == 0.0) return {-1e300, -1e300, -1e300};
  const double b1 = orient(t[0], q, t[2]) / area;
  const double b2 = orient(t[0], t[1], q) / area;
  return {1.0 - b1 - b2, b1, b2};
}

/// Negative coordinates set to 0, the rest scaled to sum 1.
inline std::array<double, 3> clamp_barycentric(std::array<double, 3> b) {
  double sum = 0.0;
  for (double& x : b) {
    x = std::max(x, 0.0);
    sum += x;
  }
  if (sum <= 0.0) return {1.0 / 3.0, 1.0 / 3.0, 1.0 / 3.0};
  for (double& x : b) x /= sum;
  return b;
}

inline std::array<double, 3> bary_of(const BaseLocation& l) { return {1.0 - l.u - l.v, l.u, l.v}; }

/// The equilateral chart of a single base face (AIP's abstract domain).
inline const std::array<Vec2, 3>& equilateral() {
  static const std::array<Vec2, 3> t{Vec2{0.0, 0.0}, Vec2{1.0, 0.0}, Vec2{0.5, std::sqrt(3.0) / 2.0}};
  return t;
}

inline Vec2 at(const std::array<Vec2, 3>& corners, const std::array<double, 3>& b) {
  return corners[0] * b[0] + corners[1] * b[1] + corners[2] * b[2];
}

/// A star face of a chart: the face and its corners in the chart, in the face's vertex order.
struct StarFace {
  std::uint32_t face;
  std::array<Vec2, 3> corners;
};

/// The polar layout of a star around `center` (the chart of a base vertex and of a vertex of
/// the front during the replay): the ring vertices, counter-clockwise, keep their 3D distance
/// to the center (h = 1) and their angles, scaled to sum 2 pi; when a scaled angle would reach
/// pi (or the angles are degenerate) the ring is a regular polygon on the unit circle instead.
/// Every triangle (center, ring[k], ring[k + 1]) is then positive in the layout.
inline std::vector<Vec2> polar_layout(const Vec3& center, std::span<const Vec3> ring) {
  const std::size_t n = ring.size();
  std::vector<double> theta(n);
  double total = 0.0;
  for (std::size_t k = 0; k < n; ++k) {
    const Vec3 a = ring[k] - center;
    const Vec3 b = ring[(k + 1) % n] - center;
    theta[k] = std::atan2(norm(cross(a, b)), dot(a, b));
    total += theta[k];
  }
  bool regular = !(total > 0.0);
  for (double t : theta) regular = regular || !(t * 2.0 * std::numbers::pi / total < std::numbers::pi * 0.999);
  std::vector<Vec2> out(n);
  double psi = 0.0;
  for (std::size_t k = 0; k < n; ++k) {
    const double r = regular ? 1.0 : distance(ring[k], center);
    out[k] = {r * std::cos(psi), r * std::sin(psi)};
    psi += regular ? 2.0 * std::numbers::pi / static_cast<double>(n) : theta[k] * 2.0 * std::numbers::pi / total;
  }
  return out;
}

/// Face f (vertices fv counter-clockwise, positions fp) laid out beside a chart face g (vertices
/// gv, corners gc) across the edge they share, with f's 3D shape: the chart extended by one
/// face. Nothing when they share no edge.
inline std::optional<std::array<Vec2, 3>> unfold_across(const Triangle& fv, const std::array<Vec3, 3>& fp,
                                                        const Triangle& gv, const std::array<Vec2, 3>& gc) {
  const auto in_g = [&](std::uint32_t x) {
    for (int k = 0; k < 3; ++k) {
      if (gv[k] == x) return k;
    }
    return -1;
  };
  for (int i = 0; i < 3; ++i) {
    const int j = (i + 1) % 3, k = (i + 2) % 3;
    const int ga = in_g(fv[i]), gb = in_g(fv[j]);
    if (ga < 0 || gb < 0 || in_g(fv[k]) >= 0) continue;
    const Vec3 e = fp[j] - fp[i], d = fp[k] - fp[i];
    const double ee = dot(e, e);
    if (!(ee > 0.0)) return std::nullopt;
    const double along = dot(d, e) / ee, across = norm(cross(e, d)) / ee;
    const Vec2 a = gc[static_cast<std::size_t>(ga)], b = gc[static_cast<std::size_t>(gb)];
    const Vec2 ab = b - a;
    std::array<Vec2, 3> out;
    out[static_cast<std::size_t>(i)] = a;
    out[static_cast<std::size_t>(j)] = b;
    out[static_cast<std::size_t>(k)] = a + ab * along + Vec2{-ab.y, ab.x} * across;
    return out;
  }
  return std::nullopt;
}

/// Corners of face f in the chart of w: its star corners, or f unfolded beside a star face;
/// with depth 2 also f unfolded beside a face g that is itself unfolded beside a star face s
/// across the edge of s away from w (a strip of two faces out of the star).
template <class Charts>
std::optional<std::array<Vec2, 3>> image_corners(const Charts& charts, std::uint32_t w, std::uint32_t f,
                                                 int depth = 1) {
  if (const auto* c = charts.corners(w, f)) return *c;
  const auto positions = [&](const Triangle& t) {
    return std::array<Vec3, 3>{charts.position(t[0]), charts.position(t[1]), charts.position(t[2])};
  };
  const Triangle& fv = charts.triangle(f);
  const std::array<Vec3, 3> fp = positions(fv);
  for (const StarFace& s : charts.star(w)) {
    if (auto u = unfold_across(fv, fp, charts.triangle(s.face), s.corners)) return u;
  }
  if (depth < 2) return std::nullopt;
  for (const StarFace& s : charts.star(w)) {
    const Triangle& sv = charts.triangle(s.face);
    const int k = sv[0] == w ? 0 : (sv[1] == w ? 1 : 2);
    const std::uint32_t a = sv[static_cast<std::size_t>((k + 1) % 3)];
    const std::uint32_t b = sv[static_cast<std::size_t>((k + 2) % 3)];
    for (const StarFace& n : charts.star(a)) {  // the face across the edge (a, b) holds a
      const Triangle& gv = charts.triangle(n.face);
      if (n.face == s.face || (gv[0] != b && gv[1] != b && gv[2] != b)) continue;
      const auto gc = unfold_across(gv, positions(gv), sv, s.corners);
      if (!gc) continue;
      if (auto u = unfold_across(fv, fp, gv, *gc)) return u;
    }
  }
  return std::nullopt;
}

/// The chart an input triangle's image is drawn in, given the faces holding its vertices: the
/// smallest vertex common to them; else, when the charts allow it (`unfolds()`), for images
/// across a small base face, the smallest vertex of theirs whose star holds each face or
/// shares an edge with it (that face unfolded beside it, unfold_across); else, up to the
/// charts' `unfold_depth()`, the same with faces two out of the star (image_corners); else
/// none. Returns the vertex and the depth used (0: no unfolding). `Charts` gives star,
/// corners, triangle, position, unfolds and unfold_depth.
template <class Charts>
std::pair<std::uint32_t, int> image_chart(const Charts& charts, std::span<const std::uint32_t> faces) {
  const std::uint32_t common = charts.common_vertex(faces);
  if (common != BaseLocation::none || !charts.unfolds()) return {common, 0};
  std::vector<std::uint32_t> candidates;
  for (std::uint32_t f : faces) {
    for (std::uint32_t w : charts.triangle(f)) candidates.push_back(w);
  }
  std::sort(candidates.begin(), candidates.end());
  candidates.erase(std::unique(candidates.begin(), candidates.end()), candidates.end());
  for (int depth = 1; depth <= charts.unfold_depth(); ++depth) {
    for (std::uint32_t w : candidates) {
      bool all = true;
      for (std::uint32_t f : faces) all = all && image_corners(charts, w, f, depth).has_value();
      if (all) return {w, depth};
    }
  }
  return {BaseLocation::none, 0};
}

/// For every base vertex w, its star laid out in the plane by polar_layout. Each star face
/// keeps its corners in the base mesh's vertex order, so a base location maps into the chart
/// linearly.
class BaseCharts {
 public:
  explicit BaseCharts(const TriangleSoup& base) : soup_(&base), mesh_(TriangleMesh::from_soup(base)) {
    for (Face f : mesh_.faces()) {
      const auto v = mesh_.vertices(f);
      const Triangle& t = base.triangles[f.idx];
      const bool same = (v[0].idx == t[0] && v[1].idx == t[1] && v[2].idx == t[2]) ||
                        (v[0].idx == t[1] && v[1].idx == t[2] && v[2].idx == t[0]) ||
                        (v[0].idx == t[2] && v[1].idx == t[0] && v[2].idx == t[1]);
      if (!same) throw InvalidArgument("base charts: the halfedge mesh renumbered the base faces");
    }
    star_first_.push_back(0);
    std::vector<Vec3> ring_position;
    for (Vertex w : mesh_.vertices()) {
      std::vector<Halfedge> out = mesh_.outgoing_halfedges(w);
      const std::size_t n = out.size();
      ring_position.clear();
      for (std::size_t k = 0; k < n; ++k) ring_position.push_back(mesh_.position(mesh_.to_vertex(out[k])));
      const std::vector<Vec2> ring = polar_layout(mesh_.position(w), ring_position);
      for (std::size_t k = 0; k < n; ++k) {
        const Face f = mesh_.face(out[k]);
        const Triangle& t = base.triangles[f.idx];
        std::array<Vec2, 3> corners;
        for (int i = 0; i < 3; ++i) {
          if (t[i] == w.idx) {
            corners[i] = {0.0, 0.0};
          } else if (t[i] == mesh_.to_vertex(out[k]).idx) {
            corners[i] = ring[k];
          } else {
            corners[i] = ring[(k + 1) % n];
          }
        }
        star_.push_back({f.idx, corners});
      }
      star_first_.push_back(static_cast<std::uint32_t>(star_.size()));
    }
  }

  [[nodiscard]] const TriangleMesh& mesh() const { return mesh_; }
  [[nodiscard]] const Triangle& triangle(std::uint32_t face) const { return soup_->triangles[face]; }
  [[nodiscard]] const Vec3& position(std::uint32_t w) const { return soup_->points[w]; }
  [[nodiscard]] bool unfolds() const { return true; }
  /// Faces up to two out of a star are unfolded (image_chart): an input triangle across a
  /// base face smaller than itself still gets a chart.
  [[nodiscard]] int unfold_depth() const { return 2; }
  [[nodiscard]] const TriangleSoup& soup() const { return *soup_; }

  using StarFace = param_detail::StarFace;
  [[nodiscard]] std::span<const StarFace> star(std::uint32_t w) const {
    return {star_.data() + star_first_[w], star_first_[w + 1] - star_first_[w]};
  }
  /// Corners of `face` in the chart of w, or nullptr when w is not a vertex of it.
  [[nodiscard]] const std::array<Vec2, 3>* corners(std::uint32_t w, std::uint32_t face) const {
    for (const StarFace& s : star(w)) {
      if (s.face == face) return &s.corners;
    }
    return nullptr;
  }
  /// Corners of `face` in the chart of w, which must be one of its vertices.
  [[nodiscard]] const std::array<Vec2, 3>& chart_corners(std::uint32_t w, std::uint32_t face) const {
    const auto* c = corners(w, face);
    if (c == nullptr) throw InvalidArgument("base charts: vertex " + std::to_string(w) + " is not a corner of face " + std::to_string(face));
    return *c;
  }
  /// The smallest base vertex common to the given faces, or none.
  [[nodiscard]] std::uint32_t common_vertex(std::span<const std::uint32_t> faces) const {
    std::uint32_t best = BaseLocation::none;
    for (std::uint32_t w : soup_->triangles[faces[0]]) {
      bool all = true;
      for (std::uint32_t f : faces) {
        const Triangle& t = soup_->triangles[f];
        all = all && (t[0] == w || t[1] == w || t[2] == w);
      }
      if (all) best = std::min(best, w);
    }
    return best;
  }

 private:
  const TriangleSoup* soup_;
  TriangleMesh mesh_;
  std::vector<StarFace> star_;
  std::vector<std::uint32_t> star_first_;
};

}  // namespace hpdsmt::param_detail

namespace hpdsmt::param_detail {

/// The image of an input triangle in the base domain (see BijectivityReport).
struct TriangleImage {
  enum class Kind { one_face, vertex_chart, no_chart, unmapped } kind = Kind::unmapped;
  std::array<std::uint32_t, 3> faces{};
  std::uint32_t chart_vertex = BaseLocation::none;  ///< for vertex_chart
  std::array<Vec2, 3> q{};
  double reference_area = 0.0;  ///< signed area of the reference face in the same chart
};

/// `Charts` is BaseCharts (faces are base faces) or the replay's charts of the current front
/// (faces are MT triangles): both give common_vertex and chart_corners.
template <class Charts>
TriangleImage image_of(const Charts& charts, std::span<const BaseLocation> loc, const Triangle& t) {
  TriangleImage im;
  for (int i = 0; i < 3; ++i) {
    if (!loc[t[i]].valid()) return im;
    im.faces[i] = loc[t[i]].face;
  }
  if (im.faces[0] == im.faces[1] && im.faces[1] == im.faces[2]) {
    im.kind = TriangleImage::Kind::one_face;
    for (int i = 0; i < 3; ++i) im.q[i] = at(equilateral(), bary_of(loc[t[i]]));
    im.reference_area = 0.5 * orient(equilateral()[0], equilateral()[1], equilateral()[2]);
    return im;
  }
  const auto [w, depth] = image_chart(charts, im.faces);
  if (w == BaseLocation::none) {
    im.kind = TriangleImage::Kind::no_chart;
    return im;
  }
  im.kind = TriangleImage::Kind::vertex_chart;
  im.chart_vertex = w;
  std::array<Vec2, 3> ref{};
  for (int i = 0; i < 3; ++i) {
    const std::array<Vec2, 3> c = *image_corners(charts, w, im.faces[i], depth);
    if (i == 0) ref = c;
    im.q[i] = at(c, bary_of(loc[t[i]]));
  }
  im.reference_area = 0.5 * orient(ref[0], ref[1], ref[2]);
  return im;
}

/// Whether an image counts as a positive (unfolded, not collapsed) triangle: the test of
/// check_bijectivity (signed area at least 1e-14 of its reference face).
inline bool positive_image(const TriangleImage& im) {
  if (im.kind != TriangleImage::Kind::one_face && im.kind != TriangleImage::Kind::vertex_chart) return false;
  const double area = 0.5 * orient(im.q[0], im.q[1], im.q[2]);
  return !(std::abs(area) < 1e-14 * im.reference_area) && !(area < 0.0);
}

}  // namespace hpdsmt::param_detail
