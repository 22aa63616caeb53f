// SPDX-License-Identifier: GPL-3.0-or-later
#include "hpdsmt/mt/topology_recovery.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <numeric>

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
  std::vector<std::uint32_t> out;
  std::map<std::pair<std::uint32_t, std::uint32_t>, int> directed;
  std::vector<int> used(soup.points.size(), 0);
  for (const Triangle& t : soup.triangles) {
    for (int i = 0; i < 3; ++i) {
      ++directed[{t[i], t[(i + 1) % 3]}];
      ++used[t[i]];
    }
  }
  for (const auto& [e, n] : directed) {
    const auto rev = directed.find({e.second, e.first});
    if (n != 1 || rev == directed.end() || rev->second != 1) {
      out.push_back(e.first);
      out.push_back(e.second);
    }
  }
  // Fans: the triangles at v, linked through shared edges at v, must form one cycle.
  std::vector<std::vector<std::pair<std::uint32_t, std::uint32_t>>> wedges(soup.points.size());
  for (const Triangle& t : soup.triangles) {
    for (int i = 0; i < 3; ++i) wedges[t[i]].push_back({t[(i + 1) % 3], t[(i + 2) % 3]});
  }
  for (std::uint32_t v = 0; v < soup.points.size(); ++v) {
    if (used[v] == 0) {
      out.push_back(v);
      continue;
    }
    // Walk next = the wedge starting where the previous one ended.
    std::map<std::uint32_t, std::uint32_t> next;
    for (const auto& [a, b] : wedges[v]) next[a] = b;
    std::uint32_t start = wedges[v].front().first;
    std::uint32_t x = start;
    std::size_t steps = 0;
    do {
      const auto it = next.find(x);
      if (it == next.end()) break;
      x = it->second;
      ++steps;
    } while (x != start && steps <= wedges[v].size());
    if (x != start || steps != wedges[v].size()) out.push_back(v);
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
    std::vector<double> to_rdt(candidates.size(), std::numeric_limits<double>::infinity());
    double farthest = 0.0;
    for (std::uint32_t i = 0; i < candidates.size(); ++i) {
      if (!rdt_tree.empty()) to_rdt[i] = std::sqrt(rdt_tree.closest_point(candidates[i].position).squared_distance);
      farthest = std::max(farthest, to_rdt[i]);
    }
    const double far_threshold = defects.empty() ? 0.5 * farthest : finest_radius;
    std::vector<std::pair<double, std::uint32_t>> order;
    std::size_t far = 0;
    for (std::uint32_t i = 0; i < candidates.size(); ++i) {
      const Vec3& p = candidates[i].position;
      double priority = -1.0;
      if (nearest_squared(near_defect, rdt.triangulation.points, p, search) < search * search) {
        priority = std::sqrt(nearest_squared(spread, positions, p, search));
      }
      if (to_rdt[i] > far_threshold) {
        ++far;
        priority = std::max(priority, to_rdt[i]);
      }
      if (priority >= radius) order.push_back({-priority, i});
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
    rdt = restricted_delaunay(input, points);
  }
  result.recovered = rdt.homeomorphic_candidate;
  result.samples = std::move(samples);
  result.rdt = std::move(rdt);
  return result;
}

}  // namespace hpdsmt
