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
  std::vector<std::uint32_t> succ_first, succ, created_first, created, floor_first, floor;
  build_csr(n, pairs, succ_first, succ);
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
  build_csr(n, pairs, created_first, created);
  pairs.clear();
  for (std::uint32_t t = 0; t < mt.triangles.size(); ++t) pairs.emplace_back(mt.triangles[t].destroyer, t);
  build_csr(n, pairs, floor_first, floor);
  pairs = {};

  links_.resize(n);
  links_data_.reserve(pred_.size() + succ.size() + 2 * created.size() + 2 * floor.size());
  const auto append = [&](const std::vector<std::uint32_t>& first, const std::vector<std::uint32_t>& data,
                          std::uint32_t j) {
    links_data_.insert(links_data_.end(), data.begin() + first[j], data.begin() + first[j + 1]);
    return first[j + 1] - first[j];
  };
  for (std::uint32_t j = 0; j < n; ++j) {
    NodeLinks& l = links_[j];
    l.first = links_data_.size();
    l.predecessors = append(pred_first_, pred_, j);
    l.successors = append(succ_first, succ, j);
    l.created = append(created_first, created, j);
    for (std::uint32_t i = created_first[j]; i < created_first[j + 1]; ++i)
      links_data_.push_back(mt.triangles[created[i]].destroyer);
    l.floor = append(floor_first, floor, j);
    for (std::uint32_t i = floor_first[j]; i < floor_first[j + 1]; ++i)
      links_data_.push_back(mt.triangles[floor[i]].creator);
  }

  node_position_.assign(n, Vec3{});
  node_radius_.assign(n, 0.0);
  for (std::uint32_t j = 1; j + 1 < n; ++j) {
    const std::uint32_t s = mt.nodes[j].sample;
    if (s >= n_samples) throw InvalidArgument("MtGraph: a node refers to a missing sample");
    node_position_[j] = mt.samples[s].position;
    node_radius_[j] = mt.samples[s].radius;
    max_node_radius_ = std::max(max_node_radius_, node_radius_[j]);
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

  // Grids: band b holds the nodes of radius in (max / 2^(b+1), max / 2^b] (the last band also
  // every smaller radius), each band's grid about two node samples per cell on average.
  constexpr std::uint32_t max_bands = 24;
  std::vector<std::uint32_t> band_of(n, 0);
  std::vector<std::uint32_t> band_count;
  for (std::uint32_t j = 1; j + 1 < n; ++j) {
    std::uint32_t b = max_bands - 1;
    if (node_radius_[j] > 0.0) {
      const double octaves = std::floor(std::log2(max_node_radius_ / node_radius_[j]));
      b = static_cast<std::uint32_t>(std::clamp(octaves, 0.0, static_cast<double>(max_bands - 1)));
    }
    band_of[j] = b;
    if (band_count.size() <= b) band_count.resize(b + 1, 0);
    ++band_count[b];
  }
  bands_.assign(band_count.size(), GridBand{});
  std::vector<std::uint8_t> seen(bands_.size(), 0);
  for (std::uint32_t j = 1; j + 1 < n; ++j) {
    GridBand& band = bands_[band_of[j]];
    if (seen[band_of[j]] == 0) {
      band.lo = band.hi = node_position_[j];
      seen[band_of[j]] = 1;
    }
    band.lo = component_min(band.lo, node_position_[j]);
    band.hi = component_max(band.hi, node_position_[j]);
    band.reach = std::max(band.reach, node_radius_[j]);
  }
  std::uint32_t cells = 0;
  for (std::uint32_t b = 0; b < bands_.size(); ++b) {
    GridBand& band = bands_[b];
    const Vec3 extent = band.hi - band.lo;
    const double longest = std::max({extent.x, extent.y, extent.z, 1e-300});
    const double volume = std::max(extent.x, longest * 1e-3) * std::max(extent.y, longest * 1e-3) *
                          std::max(extent.z, longest * 1e-3);
    band.cell = std::max(std::cbrt(volume / std::max(1.0, band_count[b] / 2.0)), longest / 1024.0);
    for (int a = 0; a < 3; ++a) {
      band.dims[a] = static_cast<std::uint32_t>(std::min(1024.0, std::floor(extent[a] / band.cell) + 1.0));
    }
    band.nodes = band_count[b];
    band.first_cell = cells;
    cells += band.nodes == 0 ? 0 : band.dims[0] * band.dims[1] * band.dims[2];
  }
  const auto cell_of = [&](const GridBand& band, const Vec3& p) {
    std::array<std::uint32_t, 3> c{};
    for (int a = 0; a < 3; ++a) {
      const double f = std::floor((p[a] - band.lo[a]) / band.cell);
      c[a] = static_cast<std::uint32_t>(std::clamp(f, 0.0, static_cast<double>(band.dims[a] - 1)));
    }
    return band.first_cell + (c[2] * band.dims[1] + c[1]) * band.dims[0] + c[0];
  };
  pairs.clear();
  for (std::uint32_t j = 1; j + 1 < n; ++j)
    pairs.emplace_back(cell_of(bands_[band_of[j]], node_position_[j]), j);
  build_csr(cells, pairs, cell_first_, cell_nodes_);
  cell_points_.resize(cell_nodes_.size());
  for (std::size_t i = 0; i < cell_nodes_.size(); ++i)
    cell_points_[i] = {node_position_[cell_nodes_[i]], node_radius_[cell_nodes_[i]]};
}

MtGraph::CellRange MtGraph::cell_range(const GridBand& band, const ReachBox* box) {
  CellRange r;
  if (box == nullptr || band.nodes == 0 || (box->grow && band.reach < box->min_radius)) return r;
  const double grow = box->grow ? band.reach : 0.0;
  for (int a = 0; a < 3; ++a) {
    const double l = box->lo[a] - grow, h = box->hi[a] + grow;
    // Every node of the band lies in [band.lo, band.hi]; the last cell also holds any node
    // beyond the capped grid, so only a box entirely outside that range can be skipped.
    if (h < band.lo[a] || l > band.hi[a]) return r;
    const double max_cell = static_cast<double>(band.dims[a] - 1);
    r.lo[a] = static_cast<std::uint32_t>(std::clamp(std::floor((l - band.lo[a]) / band.cell), 0.0, max_cell));
    r.hi[a] = static_cast<std::uint32_t>(std::clamp(std::floor((h - band.lo[a]) / band.cell), 0.0, max_cell));
  }
  r.empty = false;
  return r;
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
