// SPDX-License-Identifier: GPL-3.0-or-later
// The multi-triangulation (§3.2 of the paper) as flat, index-linked arrays (STYLE.md §4).
//
// Node 0 is the root T_0 (it creates the initial triangles); the last node is the drain.
// Every other node is one local modification T_j = Cl(D_{w-1} - D_w) that removes the
// vertex of one graded sample: it destroys the triangles of its floor and creates its own.
// Every triangle knows the node that creates it and the node that removes it (the drain for
// the triangles of the coarsest mesh). An arc (from, to) exists when a triangle created by
// `from` is removed by `to`; it is labelled by those triangles (lattice representation).
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "hpdsmt/mesh/vec3.h"

namespace hpdsmt {

struct MtSample {
  Vec3 position;
  std::uint32_t face = 0;  ///< input face holding the sample
  double u = 0.0, v = 0.0;
  std::uint32_t level = 0;  ///< HLR-PDS level (1 = coarsest)
  double radius = 0.0, alpha = 0.0, beta = 0.0;
};

struct MtTriangle {
  std::array<std::uint32_t, 3> vertices{};  ///< sample indices, counter-clockwise seen from outside
  std::uint32_t creator = 0;                ///< node that creates it
  std::uint32_t destroyer = 0;              ///< node that removes it (drain: never removed)
};

struct MtNode {
  std::uint32_t sample = 0;   ///< removed sample (root and drain: invalid)
  std::uint32_t level = 0;    ///< its level
  double alpha = 0.0;         ///< graded alpha of the sample
  double beta = 0.0;          ///< graded beta of the sample
  double hausdorff_bound = 0.0;  ///< beta_z of Proposition 6 for fronts just above this node
};

struct MtArc {
  std::uint32_t from = 0;
  std::uint32_t to = 0;
  std::uint32_t first_triangle = 0;  ///< into MultiTriangulation::arc_triangles
  std::uint32_t triangle_count = 0;
};

struct MultiTriangulation {
  static constexpr std::uint32_t invalid = 0xffffffffU;
  std::vector<MtSample> samples;
  std::vector<MtTriangle> triangles;
  std::vector<MtNode> nodes;              ///< 0 = root, back() = drain
  std::vector<MtArc> arcs;                ///< sorted by (from, to)
  std::vector<std::uint32_t> arc_triangles;  ///< triangle indices labelling the arcs
  std::string metadata_json;              ///< options, seed, input hash, version, bounds

  [[nodiscard]] std::uint32_t root() const { return 0; }
  [[nodiscard]] std::uint32_t drain() const { return static_cast<std::uint32_t>(nodes.size() - 1); }
};

}  // namespace hpdsmt
