// SPDX-License-Identifier: GPL-3.0-or-later
// Internal to the front searches (shape_search.cpp, distance_search.cpp): a front that moves by
// chains of moves and takes them back, and the sampled Hausdorff distance of fronts to a fixed
// reference with samples fixed once. Not installed.
#pragma once

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <span>
#include <utility>
#include <vector>

#include "hpdsmt/extract/front.h"
#include "hpdsmt/geometry/aabb_tree.h"
#include "hpdsmt/mesh/exceptions.h"
#include "hpdsmt/metrics/hausdorff.h"
#include "hpdsmt/metrics/triangle_quality.h"
#include "hpdsmt/util/random.h"

namespace hpdsmt::front_search {

struct Move {
  std::uint32_t node = 0;
  bool coarsen = false;  // apply the node (coarser there), else un-apply it (finer there)
};

struct Measures {
  std::size_t triangles = 0;
  double min_angle = 0.0;
  double max_aspect = 0.0;
};

// A front that moves by chains of moves and takes them back: the applied flags, the alive
// triangles, and the triangles that joined since the last rebase(), so that a chain's front is
// measured from the lists sorted at the rebase plus what the chain changed.
class MovingFront {
 public:
  MovingFront(const MtGraph& graph, std::span<const std::uint8_t> start, const std::vector<double>& angle,
              const std::vector<double>& aspect)
      : graph_(graph),
        angle_(angle),
        aspect_(aspect),
        applied_(start.begin(), start.end()),
        alive_(graph.mt().triangles.size(), 0) {
    by_angle_ = front_triangles(graph, applied_);  // the base until rebase() sorts it
    for (const std::uint32_t t : by_angle_) {
      alive_[t] = 1;
      ++count_;
    }
    rebase();
  }

  struct Mark {
    std::size_t log = 0, added = 0;
  };
  [[nodiscard]] Mark mark() const { return {log_.size(), added_.size()}; }
  void undo(const Mark& m) {
    while (log_.size() > m.log) {
      const std::uint32_t x = log_.back();
      log_.pop_back();
      flip(x);
    }
    added_.resize(m.added);
  }

  // The move with the nodes the front's validity needs with it: applying a node needs its
  // predecessors applied, un-applying it needs its successors un-applied.
  void apply(const Move& m) {
    std::vector<std::uint32_t>& stack = stack_;
    stack.assign(1, m.node);
    const std::uint8_t goal = m.coarsen ? 1 : 0;
    while (!stack.empty()) {
      const std::uint32_t x = stack.back();
      if (applied_[x] == goal) {
        stack.pop_back();
        continue;
      }
      bool ready = true;
      for (const std::uint32_t y : m.coarsen ? graph_.predecessors(x) : graph_.successors(x)) {
        if (applied_[y] != goal) {
          stack.push_back(y);
          ready = false;
        }
      }
      if (ready) {
        stack.pop_back();
        flip(x);
        log_.push_back(x);
      }
    }
  }

  [[nodiscard]] Measures measures() const {
    Measures m{count_, 180.0, 0.0};
    for (const std::uint32_t t : by_angle_) {
      if (alive_[t] != 0) {
        m.min_angle = angle_[t];
        break;
      }
    }
    for (const std::uint32_t t : by_aspect_) {
      if (alive_[t] != 0) {
        m.max_aspect = aspect_[t];
        break;
      }
    }
    for (const std::uint32_t t : added_) {
      if (alive_[t] == 0) continue;
      m.min_angle = std::min(m.min_angle, angle_[t]);
      m.max_aspect = std::max(m.max_aspect, aspect_[t]);
    }
    return m;
  }

  // The k alive triangles of least minimum angle (ties by index), least first.
  [[nodiscard]] std::vector<std::uint32_t> worst(std::size_t k) const {
    std::vector<std::uint32_t> out;
    for (const std::uint32_t t : by_angle_) {
      if (out.size() == k) break;
      if (alive_[t] != 0) out.push_back(t);
    }
    for (const std::uint32_t t : added_) {
      if (alive_[t] != 0) out.push_back(t);
    }
    const auto less = [&](std::uint32_t a, std::uint32_t b) {
      return angle_[a] != angle_[b] ? angle_[a] < angle_[b] : a < b;
    };
    std::sort(out.begin(), out.end(), less);
    out.erase(std::unique(out.begin(), out.end()), out.end());
    if (out.size() > k) out.resize(k);
    return out;
  }

  // The alive triangles, ascending.
  [[nodiscard]] std::vector<std::uint32_t> triangles() const {
    std::vector<std::uint32_t> out;
    out.reserve(count_);
    for (const std::uint32_t t : by_angle_) {
      if (alive_[t] != 0) out.push_back(t);
    }
    for (const std::uint32_t t : added_) {
      if (alive_[t] != 0) out.push_back(t);
    }
    std::sort(out.begin(), out.end());
    out.erase(std::unique(out.begin(), out.end()), out.end());
    return out;
  }

  // Makes the current front the base: sorted lists, no log.
  void rebase() {
    by_angle_ = triangles();
    by_aspect_ = by_angle_;
    std::stable_sort(by_angle_.begin(), by_angle_.end(),
                     [&](std::uint32_t a, std::uint32_t b) { return angle_[a] < angle_[b]; });
    std::stable_sort(by_aspect_.begin(), by_aspect_.end(),
                     [&](std::uint32_t a, std::uint32_t b) { return aspect_[a] > aspect_[b]; });
    log_.clear();
    added_.clear();
  }

  [[nodiscard]] const std::vector<std::uint8_t>& applied() const { return applied_; }
  [[nodiscard]] bool alive(std::uint32_t t) const { return alive_[t] != 0; }
  // The nodes flipped and the triangles that joined since the mark (some of those may have
  // left again).
  [[nodiscard]] std::span<const std::uint32_t> flipped_since(const Mark& m) const {
    return std::span(log_).subspan(m.log);
  }
  [[nodiscard]] std::span<const std::uint32_t> joined_since(const Mark& m) const {
    return std::span(added_).subspan(m.added);
  }

 private:
  // Applies or un-applies x; the caller keeps the front valid.
  void flip(std::uint32_t x) {
    const bool apply = applied_[x] == 0;
    applied_[x] = apply ? 1 : 0;
    const auto leave = apply ? graph_.floor(x) : graph_.created(x);
    const auto join = apply ? graph_.created(x) : graph_.floor(x);
    // (On a consistent MT every triangle that leaves is alive and every one that joins is not;
    // the checks keep the count right even on one whose arcs disagree with the triangles.)
    for (const std::uint32_t t : leave) {
      if (alive_[t] == 0) continue;
      alive_[t] = 0;
      --count_;
    }
    for (const std::uint32_t t : join) {
      if (alive_[t] != 0) continue;
      alive_[t] = 1;
      ++count_;
      added_.push_back(t);
    }
  }

  const MtGraph& graph_;
  const std::vector<double>& angle_;
  const std::vector<double>& aspect_;
  std::vector<std::uint8_t> applied_;
  std::vector<std::uint8_t> alive_;
  std::size_t count_ = 0;
  std::vector<std::uint32_t> by_angle_, by_aspect_;  // the base front, least angle / largest aspect first
  std::vector<std::uint32_t> log_;                   // flipped nodes since the base
  std::vector<std::uint32_t> added_;                 // triangles that joined since the base
  std::vector<std::uint32_t> stack_;
};

struct Distance {
  double value = 0.0;
  Vec3 farthest{};
};

// The two-sided sampled Hausdorff distance between fronts of the MT and a fixed reference,
// with samples fixed once: on every MT triangle (its corners, points along its edges and
// ceil(area x density) area points, from a stream of its own), whose largest distance to the
// reference is computed the first time the triangle is in a measured front and kept; and on
// the reference (stratified area points), measured against each front's own tree. A chain's
// front then costs its new triangles and one pass of the reference points over a small tree.
class FrontDistance {
 public:
  FrontDistance(const MultiTriangulation& mt, const TriangleSoup& reference, const HausdorffOptions& options)
      : mt_(mt),
        tree_(reference),
        seed_(options.seed),
        include_vertices_(options.include_vertices),
        include_edges_(options.include_edges),
        cached_(mt.triangles.size(), -1.0),
        where_(mt.triangles.size()) {
    std::vector<double> cumulative(reference.triangles.size());
    double area = 0.0;
    for (std::size_t i = 0; i < reference.triangles.size(); ++i) {
      const Triangle& t = reference.triangles[i];
      area += 0.5 * norm(cross(reference.points[t[1]] - reference.points[t[0]],
                               reference.points[t[2]] - reference.points[t[0]]));
      cumulative[i] = area;
    }
    if (!(area > 0.0)) throw InvalidArgument("front search: the reference surface has no area");
    const double wanted =
        std::max(static_cast<double>(options.min_samples), std::ceil(options.samples_per_unit_area * area));
    if (!(wanted >= 1.0 && wanted <= 1e8)) {
      throw InvalidArgument("front search: the distance needs 1 to 10^8 samples on the reference");
    }
    const auto count = static_cast<std::size_t>(wanted);
    density_ = static_cast<double>(count) / area;
    spacing_ = 1.0 / std::sqrt(density_);
    // The reference's stream; a triangle's is its index (the same stream as triangle 0x5ea4c4's own
    // would only correlate those two point sets, not bias either).
    Random rng(seed_, 0x5ea4c4);
    samples_.reserve(count);
    for (std::size_t i = 0; i < count; ++i) {  // stratified along the cumulative area
      const double target = (static_cast<double>(i) + rng.uniform()) / static_cast<double>(count) * area;
      const std::size_t f = std::min<std::size_t>(
          static_cast<std::size_t>(std::lower_bound(cumulative.begin(), cumulative.end(), target) -
                                   cumulative.begin()),
          cumulative.size() - 1);
      const Triangle& t = reference.triangles[f];
      samples_.push_back(
          point_in(reference.points[t[0]], reference.points[t[1]], reference.points[t[2]], rng));
    }
  }

  // `triangles`: the front's MT triangles, ascending.
  Distance measure(const std::vector<std::uint32_t>& triangles) {
    fill(triangles);
    Distance from_front{-1.0, {}};
    for (const std::uint32_t t : triangles) {  // ascending: ties go to the smallest triangle
      if (cached_[t] > from_front.value) from_front = {cached_[t], where_[t]};
    }
    const FrontMesh mesh = front_mesh(mt_, triangles);
    const TriangleAabbTree front_tree(mesh.mesh);
    constexpr std::size_t chunk = 1024;
    std::vector<Distance> part((samples_.size() + chunk - 1) / chunk, Distance{-1.0, {}});
    tbb::parallel_for(std::size_t{0}, part.size(), [&](std::size_t c) {
      for (std::size_t i = c * chunk; i < std::min(samples_.size(), (c + 1) * chunk); ++i) {
        const double d = std::sqrt(front_tree.closest_point(samples_[i]).squared_distance);
        if (d > part[c].value) part[c] = {d, samples_[i]};
      }
    });
    Distance to_front{-1.0, {}};
    for (const Distance& d : part) {
      if (d.value > to_front.value) to_front = d;
    }
    return from_front.value >= to_front.value ? from_front : to_front;
  }

  // Computes, in parallel, the distances of the triangles' own samples not known yet
  // (duplicates allowed).
  void fill(std::span<const std::uint32_t> triangles) {
    std::vector<std::uint32_t> missing;
    for (const std::uint32_t t : triangles) {
      if (cached_[t] < 0.0) missing.push_back(t);
    }
    std::sort(missing.begin(), missing.end());
    missing.erase(std::unique(missing.begin(), missing.end()), missing.end());
    tbb::parallel_for(std::size_t{0}, missing.size(), [&](std::size_t i) { fill(missing[i]); });
  }
  // The largest distance of MT triangle t's own samples to the reference, after fill().
  [[nodiscard]] double known_distance(std::uint32_t t) const { return cached_[t]; }
  // The fixed points on the reference.
  [[nodiscard]] const std::vector<Vec3>& reference_samples() const { return samples_; }

 private:
  static Vec3 point_in(const Vec3& a, const Vec3& b, const Vec3& c, Random& rng) {
    const double s = std::sqrt(rng.uniform());
    const double r = rng.uniform();
    return a * (1.0 - s) + b * (s * (1.0 - r)) + c * (s * r);
  }

  void fill(std::uint32_t t) {
    const auto& v = mt_.triangles[t].vertices;
    const Vec3& a = mt_.samples[v[0]].position;
    const Vec3& b = mt_.samples[v[1]].position;
    const Vec3& c = mt_.samples[v[2]].position;
    double best = -1.0;
    Vec3 where{};
    const auto probe = [&](const Vec3& q) {
      const double d = std::sqrt(tree_.closest_point(q).squared_distance);
      if (d > best) {
        best = d;
        where = q;
      }
    };
    if (include_vertices_) {
      probe(a);
      probe(b);
      probe(c);
    }
    if (include_edges_) {
      for (const auto& [p, q] : {std::pair{a, b}, std::pair{b, c}, std::pair{c, a}}) {
        const auto k = static_cast<std::size_t>(std::ceil(distance(p, q) / spacing_));
        for (std::size_t i = 1; i < k; ++i)
          probe(p + (q - p) * (static_cast<double>(i) / static_cast<double>(k)));
      }
    }
    Random rng(seed_, t);
    const double area = 0.5 * norm(cross(b - a, c - a));
    const auto k = static_cast<std::size_t>(std::max(1.0, std::ceil(area * density_)));
    for (std::size_t i = 0; i < k; ++i) probe(point_in(a, b, c, rng));
    where_[t] = where;
    cached_[t] = best;
  }

 private:
  const MultiTriangulation& mt_;
  TriangleAabbTree tree_;
  std::uint64_t seed_;
  bool include_vertices_, include_edges_;
  double density_ = 0.0, spacing_ = 0.0;
  std::vector<Vec3> samples_;   // on the reference
  std::vector<double> cached_;  // per MT triangle: the largest distance of its samples, or -1
  std::vector<Vec3> where_;     // ... and where it is
};

// The triangle counts [lo, hi] within N (1 +- tolerance). (The epsilon keeps an exact product,
// 100 x 1.15, from rounding below its integer.)
struct CountRange {
  std::size_t lo = 0, hi = 0;
  [[nodiscard]] bool contains(std::size_t c) const { return c >= lo && c <= hi; }
};
inline CountRange count_range(std::size_t n, double tolerance) {
  return {static_cast<std::size_t>(std::ceil(static_cast<double>(n) * (1.0 - tolerance) - 1e-9)),
          static_cast<std::size_t>(std::floor(static_cast<double>(n) * (1.0 + tolerance) + 1e-9))};
}

// The applied nodes other than the root and the drain (samples not in the front: un-applying
// one puts its sample back) nearest to `point` by distance over their radius, so that a coarse
// sample near it comes first (a node of radius 0 last): the first k, in order (then by index).
inline std::vector<std::uint32_t> nearest_applied(const MtGraph& graph, std::span<const std::uint8_t> applied,
                                                  const Vec3& point, std::size_t k) {
  std::vector<std::pair<double, std::uint32_t>> near;
  for (std::uint32_t j = 1; j < graph.drain(); ++j) {
    if (applied[j] != 0) {
      const double r = graph.radius(j);
      near.emplace_back(
          r > 0.0 ? distance(graph.position(j), point) / r : std::numeric_limits<double>::infinity(), j);
    }
  }
  k = std::min(near.size(), k);
  std::partial_sort(near.begin(), near.begin() + static_cast<std::ptrdiff_t>(k), near.end());
  std::vector<std::uint32_t> out(k);
  for (std::size_t i = 0; i < k; ++i) out[i] = near[i].second;
  return out;
}

// Every MT triangle's minimum angle (degrees) and aspect ratio.
struct TriangleShapes {
  std::vector<double> angle, aspect;
};
inline TriangleShapes triangle_shapes(const MultiTriangulation& mt) {
  TriangleShapes shapes{std::vector<double>(mt.triangles.size()), std::vector<double>(mt.triangles.size())};
  std::vector<double>& angle = shapes.angle;
  std::vector<double>& aspect = shapes.aspect;
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, mt.triangles.size(), 16384),
                    [&](const tbb::blocked_range<std::size_t>& r) {
                      for (std::size_t t = r.begin(); t != r.end(); ++t) {
                        const auto& v = mt.triangles[t].vertices;
                        const Vec3& a = mt.samples[v[0]].position;
                        const Vec3& b = mt.samples[v[1]].position;
                        const Vec3& c = mt.samples[v[2]].position;
                        angle[t] = min_angle_degrees(a, b, c);
                        aspect[t] = aspect_ratio(a, b, c);
                      }
                    });
  return shapes;
}

}  // namespace hpdsmt::front_search
