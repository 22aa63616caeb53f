// SPDX-License-Identifier: GPL-3.0-or-later
// Fronts of a multi-triangulation (§3.2 of the paper, Proposition 1) and the indexed DAG the
// extractors walk. See docs/extraction.md.
//
// A front is given by the set S of applied nodes: S holds the root, not the drain, and is
// closed under predecessors (a node is applied only after every node that creates a triangle
// of its floor). Its mesh is the set of triangles whose creator is in S and whose destroyer
// is not, i.e. the triangles labelling the arcs that leave S. Node 0 is the finest mesh, so
// applying a node coarsens and un-applying it refines.
#pragma once

#include <algorithm>
#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "hpdsmt/mesh/triangle_soup.h"
#include "hpdsmt/mesh/vec3.h"
#include "hpdsmt/mt/multi_triangulation.h"

namespace hpdsmt {

/// The DAG of an MT indexed for walking fronts: predecessors, successors, the triangles each
/// node creates and destroys with the node at each triangle's other end (one flat array, each
/// node's lists side by side so that a walk reads one block per node), per-node sample data,
/// the radius of every level and uniform grids over the node samples for focus queries. Keeps
/// a reference to the MT, which must outlive it and not change.
class MtGraph {
 public:
  /// Throws InvalidArgument when the MT has fewer than two nodes or an index out of range.
  explicit MtGraph(const MultiTriangulation& mt);

  [[nodiscard]] const MultiTriangulation& mt() const { return *mt_; }
  [[nodiscard]] std::uint32_t n_nodes() const { return static_cast<std::uint32_t>(node_radius_.size()); }
  [[nodiscard]] std::uint32_t drain() const { return n_nodes() - 1; }

  /// Nodes that create a triangle of this node's floor (arcs into it), ascending. (Also in
  /// the node's block; this compact copy is what the static walk streams through.)
  [[nodiscard]] std::span<const std::uint32_t> predecessors(std::uint32_t node) const {
    return {pred_.data() + pred_first_[node], pred_first_[node + 1] - pred_first_[node]};
  }
  /// The predecessors from the node's block, next to its other lists (same content).
  [[nodiscard]] std::span<const std::uint32_t> block_predecessors(std::uint32_t node) const {
    const NodeLinks& l = links_[node];
    return {links_data_.data() + l.first, l.predecessors};
  }
  /// Nodes that destroy a triangle this node creates (arcs out of it), ascending.
  [[nodiscard]] std::span<const std::uint32_t> successors(std::uint32_t node) const {
    const NodeLinks& l = links_[node];
    return {links_data_.data() + l.first + l.predecessors, l.successors};
  }
  /// Triangles the node creates / destroys (its floor), ascending.
  [[nodiscard]] std::span<const std::uint32_t> created(std::uint32_t node) const {
    const NodeLinks& l = links_[node];
    return {links_data_.data() + l.first + l.predecessors + l.successors, l.created};
  }
  [[nodiscard]] std::span<const std::uint32_t> floor(std::uint32_t node) const {
    const NodeLinks& l = links_[node];
    return {links_data_.data() + l.first + l.predecessors + l.successors + 2 * std::size_t{l.created},
            l.floor};
  }
  /// Parallel to created() / floor(): the destroyer of each created triangle and the creator
  /// of each floor triangle (so that a walk over a node's triangles reads no MtTriangle).
  [[nodiscard]] std::span<const std::uint32_t> created_destroyers(std::uint32_t node) const {
    const NodeLinks& l = links_[node];
    return {links_data_.data() + l.first + l.predecessors + l.successors + l.created, l.created};
  }
  [[nodiscard]] std::span<const std::uint32_t> floor_creators(std::uint32_t node) const {
    const NodeLinks& l = links_[node];
    return {
        links_data_.data() + l.first + l.predecessors + l.successors + 2 * std::size_t{l.created} + l.floor,
        l.floor};
  }

  /// Cache hints for walks that know which nodes come next (no effect on results): the
  /// node's record, and (reading the record) its whole block of lists.
  void prefetch_record(std::uint32_t node) const { __builtin_prefetch(&links_[node]); }
  void prefetch_links(std::uint32_t node) const {
    const NodeLinks& l = links_[node];
    const std::uint32_t* first = links_data_.data() + l.first;
    const std::size_t size = l.predecessors + l.successors + 2 * (std::size_t{l.created} + l.floor);
    constexpr std::size_t per_line = 64 / sizeof(std::uint32_t), max_lines = 4;
    for (std::size_t i = 0; i < std::min(size, max_lines * per_line); i += per_line)
      __builtin_prefetch(first + i);
  }

  /// Position and radius of the sample a node removes (root and drain: origin, 0).
  [[nodiscard]] const Vec3& position(std::uint32_t node) const { return node_position_[node]; }
  [[nodiscard]] double radius(std::uint32_t node) const { return node_radius_[node]; }
  [[nodiscard]] double max_node_radius() const { return max_node_radius_; }

  /// Radius of each level, index = level (entry 0 unused, 0.0): the samples' radius, or for a
  /// level that added no sample the geometric progression through the other levels.
  [[nodiscard]] const std::vector<double>& level_radii() const { return level_radii_; }
  [[nodiscard]] std::uint32_t finest_level() const {
    return static_cast<std::uint32_t>(level_radii_.size() - 1);
  }

  /// Appends the non-root, non-drain nodes whose sample lies in the box [lo, hi] (a superset:
  /// every node of the grid cells the box meets), each once.
  void nodes_near_box(const Vec3& lo, const Vec3& hi, std::vector<std::uint32_t>& out) const {
    visit_nodes_near(ReachBox{.lo = lo, .hi = hi, .grow = false}, nullptr,
                     [&](std::uint32_t j, const Vec3&, double) { out.push_back(j); });
  }
  /// Appends the non-root, non-drain nodes whose disk can meet the box [lo, hi]: a superset,
  /// each once, of the nodes j with distance(position(j), box) <= radius(j), i.e. of the nodes
  /// a focus region inside the box puts in focus.
  void nodes_reaching_box(const Vec3& lo, const Vec3& hi, std::vector<std::uint32_t>& out) const {
    visit_nodes_near(ReachBox{.lo = lo, .hi = hi}, nullptr,
                     [&](std::uint32_t j, const Vec3&, double) { out.push_back(j); });
  }

  /// A box for visit_nodes_near: with `grow`, the nodes whose disk can meet it, else the
  /// nodes whose sample lies in it; nodes of radius below min_radius may be left out.
  struct ReachBox {
    Vec3 lo{}, hi{};
    double min_radius = 0.0;
    bool grow = true;
  };
  /// Calls visit(node, position, radius) once for every non-root, non-drain node near box `a`
  /// or box `b` (null: none) in the sense of ReachBox: a superset, every node of the grid
  /// cells the boxes meet (grown by the largest radius of each band), in grid order. The
  /// positions and radii are read from the grid's own copy, in memory order.
  template <class Visit>
  void visit_nodes_near(const ReachBox& a, const ReachBox* b, Visit&& visit) const;

 private:
  struct GridBand;
  struct CellRange {
    std::array<std::uint32_t, 3> lo{}, hi{};  // inclusive
    bool empty = true;
  };
  [[nodiscard]] static CellRange cell_range(const GridBand& band, const ReachBox* box);

  const MultiTriangulation* mt_;
  // Node j's block in links_data_ from links_[j].first: its predecessors, successors, created
  // triangles, their destroyers, floor triangles, their creators.
  struct NodeLinks {
    std::size_t first = 0;
    std::uint32_t predecessors = 0, successors = 0, created = 0, floor = 0;
  };
  std::vector<NodeLinks> links_;
  std::vector<std::uint32_t> links_data_;
  std::vector<std::uint32_t> pred_first_, pred_;
  std::vector<Vec3> node_position_;
  std::vector<double> node_radius_;
  double max_node_radius_ = 0.0;
  std::vector<double> level_radii_;
  // One uniform grid over the node samples per radius band (radii within a factor of 2), so
  // that a focus query grows the box by each band's own largest radius; all the bands' cells
  // in one CSR.
  struct GridBand {
    double reach = 0.0;  // largest node radius of the band
    Vec3 lo{}, hi{};     // bounding box of its samples
    double cell = 1.0;
    std::array<std::uint32_t, 3> dims{1, 1, 1};
    std::uint32_t nodes = 0;
    std::uint32_t first_cell = 0;
  };
  std::vector<GridBand> bands_;
  std::vector<std::uint32_t> cell_first_, cell_nodes_;
  struct GridPoint {
    Vec3 position;
    double radius;
  };
  std::vector<GridPoint> cell_points_;  // parallel to cell_nodes_
};

template <class Visit>
void MtGraph::visit_nodes_near(const ReachBox& a, const ReachBox* b, Visit&& visit) const {
  for (const GridBand& band : bands_) {
    const CellRange ra = cell_range(band, &a), rb = cell_range(band, b);
    if (ra.empty && rb.empty) continue;
    const auto inside = [](const CellRange& r, int axis, std::uint32_t c) {
      return !r.empty && c >= r.lo[axis] && c <= r.hi[axis];
    };
    // The union of the two ranges, each cell once: rows of either, and per row the x span of
    // each range that holds the row, merged when they overlap.
    const auto lo = [&](int axis) {
      return std::min(ra.empty ? ~0U : ra.lo[axis], rb.empty ? ~0U : rb.lo[axis]);
    };
    const auto hi = [&](int axis) {
      return std::max(ra.empty ? 0U : ra.hi[axis], rb.empty ? 0U : rb.hi[axis]);
    };
    const auto span_of = [&](std::uint32_t row, std::uint32_t x0, std::uint32_t x1) {
      for (std::uint32_t i = cell_first_[row + x0]; i < cell_first_[row + x1 + 1]; ++i)
        visit(cell_nodes_[i], cell_points_[i].position, cell_points_[i].radius);
    };
    for (std::uint32_t z = lo(2); z <= hi(2); ++z) {
      for (std::uint32_t y = lo(1); y <= hi(1); ++y) {
        const bool in_a = inside(ra, 2, z) && inside(ra, 1, y), in_b = inside(rb, 2, z) && inside(rb, 1, y);
        const std::uint32_t row = band.first_cell + (z * band.dims[1] + y) * band.dims[0];
        if (in_a && in_b && ra.lo[0] <= rb.hi[0] + 1 && rb.lo[0] <= ra.hi[0] + 1) {
          span_of(row, std::min(ra.lo[0], rb.lo[0]), std::max(ra.hi[0], rb.hi[0]));
        } else {
          if (in_a) span_of(row, ra.lo[0], ra.hi[0]);
          if (in_b) span_of(row, rb.lo[0], rb.hi[0]);
        }
      }
    }
  }
}

/// Empty when `applied` (one flag per node) is a valid front: the root applied, the drain
/// not, every applied node's predecessors applied; else the first violation.
[[nodiscard]] std::string check_front(const MtGraph& graph, std::span<const std::uint8_t> applied);

/// The triangles of the front (creator applied, destroyer not), read from the arcs leaving
/// the applied set, in arc order (deterministic). `applied` must be a valid front.
[[nodiscard]] std::vector<std::uint32_t> front_triangles(const MtGraph& graph,
                                                         std::span<const std::uint8_t> applied);

/// Proposition 6's bound on H(S, |front|) read from the nodes' `hausdorff_bound`: with m the
/// largest applied node, every sample of the graded prefix ending with the sample of node m+1
/// is in the front (node m+1 and all later ones are un-applied), so the bound of the prefix
/// front {0..m} (node m+1's hausdorff_bound, "fronts just above this node") holds. When m+1 is
/// the drain and its hausdorff_bound is not set (0), the covering radius beta of the graded
/// prefix the drain mesh keeps is used. +infinity when that prefix is a coarsest-level prefix
/// (beta is infinite on level 1).
[[nodiscard]] double front_hausdorff_bound(const MtGraph& graph, std::span<const std::uint8_t> applied);

/// A front's triangles as a compact mesh: the used samples only, renumbered in ascending
/// sample order; `vertex_sample[i]` is the MT sample of vertex i and `face_triangle[f]` the MT
/// triangle of face f (faces in the order given).
struct FrontMesh {
  TriangleSoup mesh;
  std::vector<std::uint32_t> vertex_sample;
  std::vector<std::uint32_t> face_triangle;
};
[[nodiscard]] FrontMesh front_mesh(const MultiTriangulation& mt, std::span<const std::uint32_t> triangles);

}  // namespace hpdsmt
