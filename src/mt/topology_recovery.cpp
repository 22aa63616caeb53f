// SPDX-License-Identifier: GPL-3.0-or-later
#include "hpdsmt/mt/topology_recovery.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <numeric>
#include <span>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_sort.h>

#include "hpdsmt/geometry/aabb_tree.h"
#include "sampling/point_grid.h"

namespace hpdsmt {

namespace {

// Squared distance from p to the nearest of `points` listed in `grid` (cell size h), capped
// at h^2: only the 27 cells around p are looked at.
double nearest_squared(const PointGrid& grid, const std::vector<Vec3>& points, const Vec3& p, double h) {
  double best = h * h;
  grid.for_each_near(p, [&](std::uint32_t j) { best = std::min(best, squared_distance(p, points[j])); });
  return best;
}

struct Candidate {
  SurfacePoint where;
  Vec3 position;
};

// The input's vertices (as a corner of one incident face) and face centroids.
std::vector<Candidate> surface_candidates(const TriangleMesh& input) {
  std::vector<Candidate> out;
  std::vector<bool> seen(input.n_vertices(), false);
  for (Face f : input.faces()) {
    const auto v = input.vertices(f);
    const std::array<SurfacePoint, 3> corners{SurfacePoint{f.idx, 0.0, 0.0}, SurfacePoint{f.idx, 1.0, 0.0},
                                              SurfacePoint{f.idx, 0.0, 1.0}};
    for (int i = 0; i < 3; ++i) {
      if (seen[v[i].idx]) continue;
      seen[v[i].idx] = true;
      out.push_back({corners[i], input.position(v[i])});
    }
    const SurfacePoint c{f.idx, 1.0 / 3.0, 1.0 / 3.0};
    out.push_back({c, position(input, c)});
  }
  return out;
}

}  // namespace

std::vector<std::uint32_t> topological_defect_vertices(const TriangleSoup& soup) {
  using DirectedEdge = std::pair<std::uint32_t, std::uint32_t>;
  const auto n = static_cast<std::uint32_t>(soup.points.size());
  // The directed edges, sorted (a total order: the parallel sort gives the one result); an
  // edge is fine when it is used once and its reverse once.
  std::vector<DirectedEdge> directed;
  directed.reserve(3 * soup.triangles.size());
  std::vector<std::uint32_t> fan_begin(static_cast<std::size_t>(n) + 1, 0);  // triangles at each vertex
  for (const Triangle& t : soup.triangles) {
    for (int i = 0; i < 3; ++i) {
      directed.emplace_back(t[i], t[(i + 1) % 3]);
      ++fan_begin[t[i] + 1];
    }
  }
  tbb::parallel_sort(directed.begin(), directed.end());
  const auto uses = [&](const DirectedEdge& e) {
    const auto range = std::equal_range(directed.begin(), directed.end(), e);
    return range.second - range.first;
  };
  std::vector<std::uint32_t> out;
  for (std::size_t i = 0; i < directed.size();) {
    std::size_t j = i + 1;
    while (j < directed.size() && directed[j] == directed[i]) ++j;
    const DirectedEdge& e = directed[i];
    if (j - i != 1 || uses({e.second, e.first}) != 1) {
      out.push_back(e.first);
      out.push_back(e.second);
    }
    i = j;
  }
  // Fans: the triangles at v, linked through shared edges at v, must form one cycle. The
  // wedges (a, b) of each vertex in triangle order, in one flat array.
  std::partial_sum(fan_begin.begin(), fan_begin.end(), fan_begin.begin());
  std::vector<DirectedEdge> wedges(fan_begin[n]);
  {
    std::vector<std::uint32_t> next_slot(fan_begin.begin(), fan_begin.end() - 1);
    for (const Triangle& t : soup.triangles) {
      for (int i = 0; i < 3; ++i) wedges[next_slot[t[i]]++] = {t[(i + 1) % 3], t[(i + 2) % 3]};
    }
  }
  std::vector<std::uint8_t> bad_fan(n, 0);
  tbb::parallel_for(tbb::blocked_range<std::uint32_t>(0, n, 4096), [&](const tbb::blocked_range<std::uint32_t>& r) {
    for (std::uint32_t v = r.begin(); v < r.end(); ++v) {
      const std::span<const DirectedEdge> fan(wedges.data() + fan_begin[v], fan_begin[v + 1] - fan_begin[v]);
      if (fan.empty()) {
        bad_fan[v] = 1;
        continue;
      }
      // Walk next = the wedge starting where the previous one ended (the last such wedge
      // when several start at the same vertex).
      const auto next = [&](std::uint32_t x, std::uint32_t& to) {
        bool found = false;
        for (const DirectedEdge& w : fan) {
          if (w.first == x) {
            to = w.second;
            found = true;
          }
        }
        return found;
      };
      const std::uint32_t start = fan.front().first;
      std::uint32_t x = start;
      std::size_t steps = 0;
      do {
        std::uint32_t to = 0;
        if (!next(x, to)) break;
        x = to;
        ++steps;
      } while (x != start && steps <= fan.size());
      if (x != start || steps != fan.size()) bad_fan[v] = 1;
    }
  });
  for (std::uint32_t v = 0; v < n; ++v) {
    if (bad_fan[v] != 0) out.push_back(v);
  }
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

TopologyRecoveryResult recover_topology(const TriangleMesh& input, std::vector<Sample> samples,
                                        RestrictedDelaunayResult rdt, double ratio, double finest_radius,
                                        double covering_radius, const TopologyRecoveryOptions& options) {
  TopologyRecoveryResult result;
  const std::vector<Candidate> candidates = surface_candidates(input);
  const std::uint32_t finest_level = samples.empty() ? 0 : samples.back().level;
  double radius = finest_radius;
  for (int round = 1; round <= options.max_rounds && !rdt.homeomorphic_candidate; ++round) {
    radius *= ratio;
    result.rounds = round;
    // Where to look: near the defects, and where |M| is far from |RDT|.
    const std::vector<std::uint32_t> defects = topological_defect_vertices(rdt.triangulation);
    const double search = 2.0 * finest_radius;
    const PointGrid near_defect(rdt.triangulation.points, defects, search);
    const TriangleAabbTree rdt_tree(rdt.triangulation);
    std::vector<Vec3> positions;  // of the samples, then of the points accepted this round
    positions.reserve(samples.size());
    for (const Sample& s : samples) positions.push_back(s.position);
    PointGrid spacing(positions, radius);
    const PointGrid spread(positions, search);

    // Priority: distance to the nearest sample (near a defect) or to |RDT| (far from it).
    // Without local defects the RDT is a closed manifold of the wrong genus (a handle lost or
    // added): then the points of |M| farther from |RDT| than half the largest such distance
    // are where it went wrong.
    // (Distances and priorities per candidate in parallel; the order is made afterwards.)
    const auto n_candidates = static_cast<std::uint32_t>(candidates.size());
    std::vector<double> to_rdt(n_candidates, std::numeric_limits<double>::infinity());
    if (!rdt_tree.empty()) {
      tbb::parallel_for(tbb::blocked_range<std::uint32_t>(0, n_candidates, 1024),
                        [&](const tbb::blocked_range<std::uint32_t>& r) {
                          for (std::uint32_t i = r.begin(); i < r.end(); ++i) {
                            to_rdt[i] = std::sqrt(rdt_tree.closest_point(candidates[i].position).squared_distance);
                          }
                        });
    }
    double farthest = 0.0;
    for (const double d : to_rdt) farthest = std::max(farthest, d);
    const double far_threshold = defects.empty() ? 0.5 * farthest : finest_radius;
    std::vector<double> priorities(n_candidates, -1.0);
    tbb::parallel_for(tbb::blocked_range<std::uint32_t>(0, n_candidates, 1024),
                      [&](const tbb::blocked_range<std::uint32_t>& r) {
                        for (std::uint32_t i = r.begin(); i < r.end(); ++i) {
                          const Vec3& p = candidates[i].position;
                          double priority = -1.0;
                          if (nearest_squared(near_defect, rdt.triangulation.points, p, search) < search * search) {
                            priority = std::sqrt(nearest_squared(spread, positions, p, search));
                          }
                          if (to_rdt[i] > far_threshold) priority = std::max(priority, to_rdt[i]);
                          priorities[i] = priority;
                        }
                      });
    std::vector<std::pair<double, std::uint32_t>> order;
    std::size_t far = 0;
    for (std::uint32_t i = 0; i < n_candidates; ++i) {
      if (to_rdt[i] > far_threshold) ++far;
      if (priorities[i] >= radius) order.push_back({-priorities[i], i});
    }
    if (round == 1) {
      result.defect_samples = defects.size();
      result.far_points = far;
    }
    std::sort(order.begin(), order.end());
    std::size_t added = 0;
    for (const auto& [neg_priority, i] : order) {
      const Candidate& c = candidates[i];
      if (nearest_squared(spacing, positions, c.position, radius) < radius * radius) continue;
      spacing.insert(static_cast<std::uint32_t>(positions.size()), c.position);
      positions.push_back(c.position);
      Sample s;
      s.where = c.where;
      s.position = c.position;
      s.level = finest_level + static_cast<std::uint32_t>(round);
      s.radius = radius;
      s.alpha = radius;
      s.beta = covering_radius;
      samples.push_back(s);
      ++added;
    }
    result.inserted += added;
    if (added == 0) continue;  // nothing fits at this spacing: try the next, finer level
    std::vector<Vec3> points;
    points.reserve(samples.size());
    for (const Sample& s : samples) points.push_back(s.position);
    rdt = restricted_delaunay(input, points, options.rdt);
  }
  result.recovered = rdt.homeomorphic_candidate;
  result.samples = std::move(samples);
  result.rdt = std::move(rdt);
  return result;
}

}  // namespace hpdsmt
