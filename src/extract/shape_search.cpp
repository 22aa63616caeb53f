// SPDX-License-Identifier: GPL-3.0-or-later
#include "hpdsmt/extract/shape_search.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <string>
#include <utility>

#include "hpdsmt/geometry/aabb_tree.h"
#include "hpdsmt/mesh/exceptions.h"
#include "hpdsmt/metrics/triangle_quality.h"
#include "hpdsmt/util/random.h"

namespace hpdsmt {
namespace {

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
    if (!(area > 0.0)) throw InvalidArgument("shape search: the reference surface has no area");
    const double wanted =
        std::max(static_cast<double>(options.min_samples), std::ceil(options.samples_per_unit_area * area));
    if (!(wanted >= 1.0 && wanted <= 1e8)) {
      throw InvalidArgument("shape search: the distance needs 1 to 10^8 samples on the reference");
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
    std::vector<std::uint32_t> missing;
    for (const std::uint32_t t : triangles) {
      if (cached_[t] < 0.0) missing.push_back(t);
    }
    tbb::parallel_for(std::size_t{0}, missing.size(), [&](std::size_t i) { fill(missing[i]); });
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

  const MultiTriangulation& mt_;
  TriangleAabbTree tree_;
  std::uint64_t seed_;
  bool include_vertices_, include_edges_;
  double density_ = 0.0, spacing_ = 0.0;
  std::vector<Vec3> samples_;   // on the reference
  std::vector<double> cached_;  // per MT triangle: the largest distance of its samples, or -1
  std::vector<Vec3> where_;     // ... and where it is
};

}  // namespace

ShapeSearchResult search_front_shape(const MtGraph& graph, std::span<const std::uint8_t> start,
                                     const TriangleSoup& reference, const ShapeSearchOptions& options) {
  if (options.triangles == 0) throw InvalidArgument("shape search: the triangle budget is 0");
  if (!(options.tolerance >= 0.0 && options.tolerance < 1.0)) {
    throw InvalidArgument("shape search: the tolerance must be in [0, 1)");
  }
  if (options.depth < 1 || options.first_choices == 0 || options.later_choices == 0 ||
      options.measured_per_round == 0 || options.max_rounds < 0) {
    throw InvalidArgument("shape search: depth, choices and measured candidates must be at least 1");
  }
  // A round evaluates about 2 first_choices (2 later_choices)^(depth - 1) chains.
  if (options.depth > 10 || options.first_choices > 64 || options.later_choices > 8) {
    throw InvalidArgument(
        "shape search: depth at most 10, first choices at most 64, later choices at most 8");
  }
  if (!(options.hausdorff_goal >= 0.0)) throw InvalidArgument("shape search: the distance goal must be >= 0");
  if (start.size() != graph.n_nodes())
    throw InvalidArgument("shape search: the start front has the wrong size");
  if (const std::string bad = check_front(graph, start); !bad.empty()) {
    throw InvalidArgument("shape search: the start is not a valid front: " + bad);
  }
  const MultiTriangulation& mt = graph.mt();

  // Every triangle's minimum angle and aspect ratio, once.
  std::vector<double> angle(mt.triangles.size()), aspect(mt.triangles.size());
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

  FrontDistance distances(mt, reference, options.hausdorff);
  ShapeSearchResult result;
  MovingFront front(graph, start, angle, aspect);
  const auto measure_distance = [&] {
    ++result.distances_measured;
    return distances.measure(front.triangles());
  };

  const std::size_t n = options.triangles;
  // (The epsilon keeps an exact product, 100 x 1.15, from rounding below its integer.)
  const auto lo =
      static_cast<std::size_t>(std::ceil(static_cast<double>(n) * (1.0 - options.tolerance) - 1e-9));
  const auto hi =
      static_cast<std::size_t>(std::floor(static_cast<double>(n) * (1.0 + options.tolerance) + 1e-9));
  // Chains may pass through counts this far outside the range on their way back into it.
  const std::size_t slack = std::max<std::size_t>(8, hi - lo);
  const auto in_range = [&](std::size_t c) { return c >= lo && c <= hi; };
  const auto gap = [&](std::size_t c) { return c > n ? c - n : n - c; };
  constexpr double eps = 1e-9;
  const auto better_shape = [&](const Measures& a, const Measures& b) {
    // (Never a smaller minimum angle, not even by eps.)
    return a.min_angle > b.min_angle + eps ||
           (a.min_angle >= b.min_angle && a.max_aspect < b.max_aspect - eps);
  };

  Measures current = front.measures();
  Distance current_distance = measure_distance();
  result.start = {current.triangles, current.min_angle, current.max_aspect, current_distance.value};

  struct Candidate {
    Measures m;
    std::vector<Move> chain;
  };
  std::vector<Candidate> candidates;
  std::vector<Move> chain;
  // Chains of moves on the worst triangles, followed while they have not improved the shape.
  const auto explore = [&](const auto& self, int d) -> void {
    const std::vector<std::uint32_t> worst =
        front.worst(d == 0 ? options.first_choices : options.later_choices);
    for (const std::uint32_t t : worst) {
      const MtTriangle& tri = mt.triangles[t];
      for (const bool coarsen : {true, false}) {
        if (coarsen ? tri.destroyer == graph.drain() : tri.creator == mt.root()) continue;
        const MovingFront::Mark mark = front.mark();
        const Move move{coarsen ? tri.destroyer : tri.creator, coarsen};
        front.apply(move);
        chain.push_back(move);
        ++result.chains_evaluated;
        const Measures m = front.measures();
        if (in_range(m.triangles) && better_shape(m, current)) candidates.push_back({m, chain});
        if (d + 1 < options.depth && !(m.min_angle > current.min_angle + eps) && m.triangles + slack >= lo &&
            m.triangles <= hi + slack) {
          self(self, d + 1);
        }
        chain.pop_back();
        front.undo(mark);
      }
    }
  };
  const auto replay = [&](const std::vector<Move>& moves) {
    for (const Move& m : moves) front.apply(m);
  };

  for (int round = 0; round < options.max_rounds; ++round) {
    bool moved = false;
    // Shape step: the best chain whose distance stays within max(goal, current).
    candidates.clear();
    explore(explore, 0);
    std::stable_sort(candidates.begin(), candidates.end(), [&](const Candidate& a, const Candidate& b) {
      if (a.m.min_angle != b.m.min_angle) return a.m.min_angle > b.m.min_angle;
      if (a.m.max_aspect != b.m.max_aspect) return a.m.max_aspect < b.m.max_aspect;
      return gap(a.m.triangles) < gap(b.m.triangles);
    });
    const double allowed = std::max(options.hausdorff_goal, current_distance.value);
    for (std::size_t i = 0; i < std::min(candidates.size(), options.measured_per_round); ++i) {
      const MovingFront::Mark mark = front.mark();
      replay(candidates[i].chain);
      const Distance d = measure_distance();
      if (d.value <= allowed) {
        current = candidates[i].m;
        current_distance = d;
        front.rebase();
        moved = true;
        break;
      }
      front.undo(mark);
    }
    // Distance step: refine next to the farthest point, keeping the shape.
    if (current_distance.value > options.hausdorff_goal) {
      // The applied nodes (samples not in the front) nearest to the farthest point: un-applying
      // one puts its sample back there.
      std::vector<std::pair<double, std::uint32_t>> near;
      for (std::uint32_t j = 1; j < graph.drain(); ++j) {
        if (front.applied()[j] != 0) {
          const double r = graph.radius(j);
          near.emplace_back(r > 0.0 ? distance(graph.position(j), current_distance.farthest) / r
                                    : std::numeric_limits<double>::infinity(),
                            j);
        }
      }
      // (Most of the nearest are fine samples whose return refines far too much: up to
      // 8 first_choices nearest are tried until first_choices fronts in range were measured.)
      const std::size_t k = std::min(near.size(), 8 * options.first_choices);
      std::partial_sort(near.begin(), near.begin() + static_cast<std::ptrdiff_t>(k), near.end());
      std::size_t tried = 0;
      std::optional<std::pair<Move, Distance>> best;
      Measures best_m{};
      for (std::size_t i = 0; i < k && tried < options.first_choices; ++i) {
        const MovingFront::Mark mark = front.mark();
        const Move move{near[i].second, false};
        front.apply(move);
        ++result.chains_evaluated;
        const Measures m = front.measures();
        if (in_range(m.triangles)) ++tried;
        // With a goal, the distance comes first until it is reached: the shape may get worse
        // than the current front's, but never worse than the start's (a minimum angle at least
        // the start's, and a maximum aspect ratio at most the start's unless the angle rose);
        // without a goal it may not get worse than the current front's.
        const bool shape_kept = m.min_angle >= current.min_angle && m.max_aspect <= current.max_aspect;
        const bool start_kept =
            m.min_angle >= result.start.min_angle_deg &&
            (m.min_angle > result.start.min_angle_deg || m.max_aspect <= result.start.max_aspect);
        if (in_range(m.triangles) && (shape_kept || (options.hausdorff_goal > 0.0 && start_kept))) {
          const Distance d = measure_distance();
          const bool closer = best ? d.value < best->second.value ||
                                         (d.value == best->second.value && better_shape(m, best_m))
                                   : d.value < current_distance.value;
          if (closer) {
            best = std::pair{move, d};
            best_m = m;
          }
        }
        front.undo(mark);
      }
      if (best) {
        front.apply(best->first);
        current = best_m;
        current_distance = best->second;
        front.rebase();
        moved = true;
      }
    }
    if (!moved) break;
    ++result.rounds;
    report_progress(options.progress, "shape search", static_cast<double>(round + 1) / options.max_rounds);
  }
  report_progress(options.progress, "shape search", 1.0);
  result.applied = front.applied();
  result.end = {current.triangles, current.min_angle, current.max_aspect, current_distance.value};
  return result;
}

}  // namespace hpdsmt
