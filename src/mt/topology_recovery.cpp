// SPDX-License-Identifier: GPL-3.0-or-later
#include "hpdsmt/mt/topology_recovery.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <numeric>
#include <unordered_map>

#include "hpdsmt/geometry/aabb_tree.h"

namespace hpdsmt {

namespace {

// A grid hash that grows: points within h of a query are in the 27 cells around it.
class DynamicGrid {
 public:
  explicit DynamicGrid(double h) : h_(h) {}
  void add(const Vec3& p) {
    cells_[key(p, 0, 0, 0)].push_back(p);
  }
  /// Squared distance to the nearest point within h (h^2 when none is).
  [[nodiscard]] double nearest_squared(const Vec3& p) const {
    double best = h_ * h_;
    for (int dx = -1; dx <= 1; ++dx) {
      for (int dy = -1; dy <= 1; ++dy) {
        for (int dz = -1; dz <= 1; ++dz) {
          const auto it = cells_.find(key(p, dx, dy, dz));
          if (it == cells_.end()) continue;
          for (const Vec3& q : it->second) best = std::min(best, squared_distance(p, q));
        }
      }
    }
    return best;
  }

 private:
  [[nodiscard]] std::uint64_t key(const Vec3& p, int dx, int dy, int dz) const {
    const auto u = [&](double c, int d) {
      return static_cast<std::uint64_t>(static_cast<long long>(std::floor(c / h_)) + d) & 0x1fffffULL;
    };
    return (u(p.x, dx) << 42) | (u(p.y, dy) << 21) | u(p.z, dz);
  }
  double h_;
  std::unordered_map<std::uint64_t, std::vector<Vec3>> cells_;
};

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
    DynamicGrid near_defect(2.0 * finest_radius);
    for (std::uint32_t d : defects) near_defect.add(rdt.triangulation.points[d]);
    const TriangleAabbTree rdt_tree(rdt.triangulation);
    DynamicGrid spacing(radius);
    DynamicGrid spread(2.0 * finest_radius);
    for (const Sample& s : samples) {
      spacing.add(s.position);
      spread.add(s.position);
    }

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
    const double search = 2.0 * finest_radius;
    for (std::uint32_t i = 0; i < candidates.size(); ++i) {
      const Vec3& p = candidates[i].position;
      double priority = -1.0;
      if (near_defect.nearest_squared(p) < search * search) priority = std::sqrt(spread.nearest_squared(p));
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
      if (spacing.nearest_squared(c.position) < radius * radius) continue;
      spacing.add(c.position);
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
