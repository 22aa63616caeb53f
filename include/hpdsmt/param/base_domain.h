// SPDX-License-Identifier: GPL-3.0-or-later
// Base domains and the dense-to-coarse parametrization of §8 of the paper (after MAPS, Lee et
// al. 1998): every input vertex and every MT sample is carried, node by node, from the root
// mesh T_0 down to a front of the MT (by default the drain), ending with a base triangle and
// barycentric coordinates in it. Each vertex removal flattens the star of the removed sample
// with the re-scaled polar map k(z) = z^a / |z|^((a-1)h) and relocates the points of the star
// into the new triangles, which the MT presets (no planar retriangulation is computed).
// See docs/parametrization.md for the choices and the two failure cases of §8.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "hpdsmt/extract/front.h"
#include "hpdsmt/mesh/triangle_mesh.h"

namespace hpdsmt {

/// The angles of the star used by the polar map.
enum class StarAngles {
  geometric,  ///< the 3D angles at the removed sample, a = 2*pi / (their sum) (default)
  uniform,    ///< every star triangle counts pi/3, a = 6 / valence (the paper's formula)
};

/// How an input vertex is first located on |T_0|, the root mesh over the samples.
enum class InitialLocation {
  closest_point,  ///< its closest point on |T_0| (default)
  normal_line,    ///< where the line along its vertex normal meets |T_0| nearest (folds more on
                  ///< coarse inputs, whose vertex normals cross: see docs/parametrization.md)
};

struct ParamOptions {
  /// Exponent of the re-scaled polar map: 1 keeps the 3D distances to the removed sample
  /// (the paper's default), 0 gives the conformal map z^a of MAPS.
  double h = 1.0;
  StarAngles angles = StarAngles::geometric;
  InitialLocation initial = InitialLocation::closest_point;
  /// MAPS' local fix: passes of moving a vertex of a folded or collapsed input triangle to
  /// the mean of its neighbours' images (or towards it) in a chart of the current front, kept
  /// only when fewer of its triangles fold; run on |T_0|, after every removal that folds an
  /// input triangle, and on the result; 0 disables.
  int untangle_passes = 10;
  /// MAPS' other remedy, keeping the vertex: a removal that still folds input triangles after
  /// the local fix and a re-flattening with h = 0 and on the unit disk is left out of the front,
  /// with every node above it in the DAG (the front stays valid and keeps the MT's shape
  /// bounds; it is a little larger than requested). false: every removal of the requested
  /// front is replayed, folds or not.
  bool keep_folding_vertices = true;
};

/// A point of the base domain: base face `face` (an index into the base mesh's triangles)
/// with barycentric coordinates (1 - u - v, u, v) of its three corners, in order.
struct BaseLocation {
  static constexpr std::uint32_t none = 0xffffffffU;
  std::uint32_t face = none;
  double u = 0.0, v = 0.0;
  [[nodiscard]] bool valid() const { return face != none; }
};

struct ParamStats {
  std::size_t nodes_applied = 0;  ///< vertex removals replayed (the reached front's applied nodes, root excluded)
  /// Failure case 1 of §8: a new triangle of the preset retriangulation is flipped or
  /// degenerate in the polar flattening of the star (the two planar domains do not coincide);
  /// the star was flattened on the unit disk (r = 1) instead.
  std::size_t unit_disk_flattenings = 0;
  /// Failure case 2 of §8: a star triangle is flipped by the flattening (its scaled angle at
  /// the removed sample reaches pi); the star was flattened as a regular polygon (uniform
  /// angles on the unit disk), where every triangle of the hole is positive.
  std::size_t flipped_star_flattenings = 0;
  std::size_t point_moves = 0;       ///< point relocations summed over all removals
  std::size_t points_outside = 0;    ///< relocations that fell outside every new triangle (then clamped)
  double worst_outside = 0.0;        ///< the most negative barycentric coordinate clamped (0: none)
  /// Initial location of the input vertices on |T_0| by closest point.
  double initial_max_distance = 0.0;   ///< largest input-vertex distance to |T_0|
  double initial_mean_distance = 0.0;
  std::size_t initial_back_facing = 0;  ///< closest T_0 triangle faced away from the vertex normal
  std::size_t initial_back_facing_fixed = 0;  ///< of those, relocated to a front-facing triangle nearby
  std::size_t initial_normal_line = 0;  ///< located on the normal line (else: closest point)
  /// Input triangles whose image folds or collapses on |T_0| (in the charts of T_0), and
  /// those whose vertices lie in T_0 triangles without a common vertex (no chart yet).
  std::size_t folded_at_root = 0;
  std::size_t no_chart_at_root = 0;
  /// Remedies for a removal that folds input triangles (the folds are counted in the charts of
  /// the front after the removal, against the same triangles before it):
  std::size_t folding_removals = 0;  ///< removals whose polar map folded input triangles
  std::size_t local_fixes = 0;       ///< ... made fold-free by the local fix (untangling)
  std::size_t reflattenings = 0;     ///< ... made fold-free by flattening with h = 0 or on the unit disk
  std::size_t kept_vertices = 0;     ///< ... left out of the front (keep the vertex)
  std::size_t kept_above = 0;        ///< nodes left out because they lie above a kept vertex in the DAG
  std::size_t untangle_moves = 0;    ///< vertex moves the local fix kept, in all its runs
  std::size_t folded_before_final_fix = 0;  ///< images folded, collapsed or without chart before the last untangling
  std::size_t unmapped_vertices = 0;  ///< input vertices without a base location (0 unless the MT is broken)
  std::size_t unmapped_samples = 0;   ///< MT samples used by no root triangle
  double seconds = 0.0;
};

struct Parametrization {
  /// The front used: the requested one minus the kept vertices and the nodes above them.
  std::vector<std::uint8_t> applied;
  /// The base mesh: the front's triangles over its samples (extract/front.h); base face f is
  /// MT triangle base.face_triangle[f].
  FrontMesh base;
  std::vector<BaseLocation> vertex_location;  ///< one per input vertex
  std::vector<BaseLocation> sample_location;  ///< one per MT sample (front samples: a corner)
  ParamStats stats;
};

/// Parametrizes `input` (the mesh the MT was built from) over the front given by `applied`
/// (one flag per node, a valid front: check_front), or over a slightly larger front when
/// removals are kept (ParamOptions::keep_folding_vertices). Throws InvalidArgument for an
/// invalid front or an MT whose removal floor is not the star of its sample.
[[nodiscard]] Parametrization parametrize(const MtGraph& graph, const TriangleMesh& input,
                                          std::span<const std::uint8_t> applied,
                                          const ParamOptions& options = {});

/// The drain front: every node but the drain applied.
[[nodiscard]] std::vector<std::uint8_t> drain_front(const MtGraph& graph);

}  // namespace hpdsmt
