// SPDX-License-Identifier: GPL-3.0-or-later
#include "hpdsmt/extract/front.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <sstream>

#include "hpdsmt/mesh/exceptions.h"

namespace hpdsmt {

namespace {

// CSR from (key, value) pairs with keys < n: first[k]..first[k+1] holds the values of key k,
// ascending.
void build_csr(std::uint32_t n, std::vector<std::pair<std::uint32_t, std::uint32_t>>& pairs,
               std::vector<std::uint32_t>& first, std::vector<std::uint32_t>& data) {
  std::sort(pairs.begin(), pairs.end());
  pairs.erase(std::unique(pairs.begin(), pairs.end()), pairs.end());
  first.assign(n + 1, 0);
  for (const auto& p : pairs) ++first[p.first + 1];
  for (std::uint32_t k = 0; k < n; ++k) first[k + 1] += first[k];
  data.resize(pairs.size());
  for (std::size_t i = 0; i < pairs.size(); ++i) data[i] = pairs[i].second;
}

}  // namespace

MtGraph::MtGraph(const MultiTriangulation& mt) : mt_(&mt) {
  if (mt.nodes.size() < 2) throw InvalidArgument("MtGraph: the MT needs at least a root and a drain");
  const auto n = static_cast<std::uint32_t>(mt.nodes.size());
  const auto n_samples = mt.samples.size();
  std::vector<std::pair<std::uint32_t, std::uint32_t>> pairs;
  pairs.reserve(mt.arcs.size());
  for (const MtArc& a : mt.arcs) {
    if (a.from >= n || a.to >= n || a.from >= a.to)
      throw InvalidArgument("MtGraph: an arc is out of range or backwards");
    pairs.emplace_back(a.from, a.to);
  }
  build_csr(n, pairs, succ_first_, succ_);
  for (auto& p : pairs) std::swap(p.first, p.second);
  build_csr(n, pairs, pred_first_, pred_);

  pairs.clear();
  pairs.reserve(mt.triangles.size());
  for (std::uint32_t t = 0; t < mt.triangles.size(); ++t) {
    const MtTriangle& tri = mt.triangles[t];
    if (tri.creator >= n || tri.destroyer >= n || tri.creator >= tri.destroyer) {
      throw InvalidArgument("MtGraph: a triangle has an invalid creator or destroyer");
    }
    for (std::uint32_t v : tri.vertices) {
      if (v >= n_samples) throw InvalidArgument("MtGraph: a triangle refers to a missing sample");
    }
    pairs.emplace_back(tri.creator, t);
  }
  build_csr(n, pairs, created_first_, created_);
  pairs.clear();
  for (std::uint32_t t = 0; t < mt.triangles.size(); ++t) pairs.emplace_back(mt.triangles[t].destroyer, t);
  build_csr(n, pairs, floor_first_, floor_);

  node_position_.assign(n, Vec3{});
  node_radius_.assign(n, 0.0);
  for (std::uint32_t j = 1; j + 1 < n; ++j) {
    const std::uint32_t s = mt.nodes[j].sample;
    if (s >= n_samples) throw InvalidArgument("MtGraph: a node refers to a missing sample");
    node_position_[j] = mt.samples[s].position;
    node_radius_[j] = mt.samples[s].radius;
    max_node_radius_ = std::max(max_node_radius_, node_radius_[j]);
  }
  {
    std::vector<double> radii(node_radius_.begin(), node_radius_.end());
    std::sort(radii.begin(), radii.end(), std::greater<>());
    focus_radius_ = radii.empty() ? 0.0 : radii[std::min<std::size_t>(radii.size() - 1, radii.size() / 32)];
    for (std::uint32_t j = 1; j + 1 < n; ++j) {
      if (node_radius_[j] > focus_radius_) wide_nodes_.push_back(j);
    }
  }
  std::uint32_t finest = 0;
  for (const MtSample& s : mt.samples) finest = std::max(finest, s.level);
  level_radii_.assign(finest + 1, 0.0);
  for (const MtSample& s : mt.samples) {
    if (s.level > 0) level_radii_[s.level] = std::max(level_radii_[s.level], s.radius);
  }
  // A level may add no sample; its radius follows the geometric progression r_w = r_a c^(w-a)
  // through the known levels.
  std::vector<std::uint32_t> known;
  for (std::uint32_t w = 1; w <= finest; ++w) {
    if (level_radii_[w] > 0.0) known.push_back(w);
  }
  if (known.size() >= 2 && known.size() < finest) {
    const std::uint32_t a = known.front(), b = known.back();
    const double c = std::pow(level_radii_[b] / level_radii_[a], 1.0 / static_cast<double>(b - a));
    for (std::uint32_t w = 1; w <= finest; ++w) {
      if (level_radii_[w] == 0.0) level_radii_[w] = level_radii_[a] * std::pow(c, static_cast<double>(w) - a);
    }
  }

  // Grid: about two node samples per cell on average.
  const std::uint32_t inner = n > 2 ? n - 2 : 0;
  Vec3 lo{}, hi{};
  if (inner > 0) {
    lo = hi = node_position_[1];
    for (std::uint32_t j = 1; j + 1 < n; ++j) {
      lo = component_min(lo, node_position_[j]);
      hi = component_max(hi, node_position_[j]);
    }
  }
  const Vec3 extent = hi - lo;
  const double longest = std::max({extent.x, extent.y, extent.z, 1e-300});
  const double volume = std::max(extent.x, longest * 1e-3) * std::max(extent.y, longest * 1e-3) *
                        std::max(extent.z, longest * 1e-3);
  grid_cell_ = std::max(std::cbrt(volume / std::max(1.0, inner / 2.0)), longest / 1024.0);
  grid_lo_ = lo;
  grid_hi_ = hi;
  for (int a = 0; a < 3; ++a) {
    grid_dims_[a] = static_cast<std::uint32_t>(std::min(1024.0, std::floor(extent[a] / grid_cell_) + 1.0));
  }
  const auto cell_of = [&](const Vec3& p) {
    std::array<std::uint32_t, 3> c{};
    for (int a = 0; a < 3; ++a) {
      const double f = std::floor((p[a] - grid_lo_[a]) / grid_cell_);
      c[a] = static_cast<std::uint32_t>(std::clamp(f, 0.0, static_cast<double>(grid_dims_[a] - 1)));
    }
    return (c[2] * grid_dims_[1] + c[1]) * grid_dims_[0] + c[0];
  };
  pairs.clear();
  for (std::uint32_t j = 1; j + 1 < n; ++j) pairs.emplace_back(cell_of(node_position_[j]), j);
  build_csr(grid_dims_[0] * grid_dims_[1] * grid_dims_[2], pairs, cell_first_, cell_nodes_);
}

void MtGraph::nodes_near_box(const Vec3& lo, const Vec3& hi, std::vector<std::uint32_t>& out) const {
  std::array<std::uint32_t, 3> c0{}, c1{};
  for (int a = 0; a < 3; ++a) {
    const double max_cell = static_cast<double>(grid_dims_[a] - 1);
    const double f0 = std::floor((lo[a] - grid_lo_[a]) / grid_cell_);
    const double f1 = std::floor((hi[a] - grid_lo_[a]) / grid_cell_);
    // Every node lies in [grid_lo_, grid_hi_]; the last cell also holds any node beyond the
    // capped grid, so only a box entirely outside that range can be skipped.
    if (hi[a] < grid_lo_[a] || lo[a] > grid_hi_[a]) return;
    c0[a] = static_cast<std::uint32_t>(std::clamp(f0, 0.0, max_cell));
    c1[a] = static_cast<std::uint32_t>(std::clamp(f1, 0.0, max_cell));
  }
  for (std::uint32_t z = c0[2]; z <= c1[2]; ++z) {
    for (std::uint32_t y = c0[1]; y <= c1[1]; ++y) {
      const std::uint32_t row = (z * grid_dims_[1] + y) * grid_dims_[0];
      out.insert(out.end(), cell_nodes_.begin() + cell_first_[row + c0[0]],
                 cell_nodes_.begin() + cell_first_[row + c1[0] + 1]);
    }
  }
}

std::string check_front(const MtGraph& graph, std::span<const std::uint8_t> applied) {
  std::ostringstream msg;
  if (applied.size() != graph.n_nodes()) {
    msg << applied.size() << " flags for " << graph.n_nodes() << " nodes";
    return msg.str();
  }
  if (applied[0] == 0) return "the root is not applied";
  if (applied[graph.drain()] != 0) return "the drain is applied";
  for (std::uint32_t j = 1; j < graph.drain(); ++j) {
    if (applied[j] == 0) continue;
    for (std::uint32_t p : graph.predecessors(j)) {
      if (applied[p] == 0) {
        msg << "node " << j << " is applied but its predecessor " << p << " is not";
        return msg.str();
      }
    }
  }
  return {};
}

std::vector<std::uint32_t> front_triangles(const MtGraph& graph, std::span<const std::uint8_t> applied) {
  const MultiTriangulation& mt = graph.mt();
  std::vector<std::uint32_t> out;
  for (const MtArc& a : mt.arcs) {
    if (applied[a.from] != 0 && applied[a.to] == 0) {
      out.insert(out.end(), mt.arc_triangles.begin() + a.first_triangle,
                 mt.arc_triangles.begin() + a.first_triangle + a.triangle_count);
    }
  }
  return out;
}

double front_hausdorff_bound(const MtGraph& graph, std::span<const std::uint8_t> applied) {
  // Proposition 6: z is the largest index with P_z in the front, i.e. the smallest removed
  // graded sample w; each node stores beta of P_w for its own w (the root: beta of all the
  // samples), and beta does not grow with the index, so beta_z is the largest stored value
  // over the applied nodes.
  const MultiTriangulation& mt = graph.mt();
  double bound = 0.0;
  for (std::uint32_t j = 0; j < graph.drain(); ++j) {
    if (applied[j] != 0) bound = std::max(bound, mt.nodes[j].hausdorff_bound);
  }
  return bound;
}

FrontMesh front_mesh(const MultiTriangulation& mt, std::span<const std::uint32_t> triangles) {
  FrontMesh out;
  constexpr std::uint32_t none = MultiTriangulation::invalid;
  std::vector<std::uint32_t> index(mt.samples.size(), none);
  for (std::uint32_t t : triangles) {
    for (std::uint32_t v : mt.triangles[t].vertices) index[v] = 0;
  }
  for (std::uint32_t s = 0; s < index.size(); ++s) {
    if (index[s] == none) continue;
    index[s] = static_cast<std::uint32_t>(out.vertex_sample.size());
    out.vertex_sample.push_back(s);
    out.mesh.points.push_back(mt.samples[s].position);
  }
  out.mesh.triangles.reserve(triangles.size());
  out.face_triangle.assign(triangles.begin(), triangles.end());
  for (std::uint32_t t : triangles) {
    const auto& v = mt.triangles[t].vertices;
    out.mesh.triangles.push_back({index[v[0]], index[v[1]], index[v[2]]});
  }
  return out;
}

}  // namespace hpdsmt
