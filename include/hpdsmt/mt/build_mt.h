// SPDX-License-Identifier: GPL-3.0-or-later
// MT construction (§4.3, §6.2, §6.4 of the paper): the initial triangulation T_0 = RDT(P_h),
// the dense mesh M_d (two sqrt3 steps of T_0) with a discrete LRVD by region growing, and
// Algorithm 1, which removes the graded samples from the finest to the coarsest and records
// every accepted removal as a local modification of the multi-triangulation.
//
// A removal whose new triangles fail a check is retried after cluster refinement (§6.4.1);
// one that still fails is refused (the vertex stays, a conflicting vertex of Fig. 6), so every
// triangle of the MT keeps the shape bound of Proposition 4. A refused vertex is tried again
// after each level while its star changes (a later node). See docs/build-mt.md.
#pragma once

#include <cstddef>
#include <cstdint>

#include "hpdsmt/mesh/triangle_mesh.h"
#include "hpdsmt/mt/multi_triangulation.h"
#include "hpdsmt/sampling/poisson_disk.h"
#include "hpdsmt/util/progress.h"

namespace hpdsmt {

struct BuildOptions {
  /// Refuse a removal whose new triangles have an aspect ratio above the bound of the ratio
  /// (Proposition 4); off keeps the paper's plain Algorithm 1.
  bool enforce_shape_bound = true;
  /// sqrt3 steps from T_0 to the dense mesh M_d (the paper uses two).
  int dense_subdivisions = 2;
  /// n_r of §6.4.1: how many times a cluster is refined (one adaptive sqrt3 step each) when
  /// the new triangles of a removal fail a check; 0 disables cluster refinement.
  int refinement_levels = 4;
  /// Clusters with more dense vertices than this are not refined: they already resolve
  /// their cell, and what fails there is topology (cond_2 on a coarse mesh of a surface of
  /// genus > 0), which refinement does not change. Measured on fertility: every refined
  /// cluster of up to ~500 vertices was rescued, none of those above 9,000.
  std::size_t refinement_max_cluster = 2048;
  /// What happens to a vertex that cannot be removed (a conflict, Fig. 6). True (default):
  /// it stays in the clustering as it stays in C, so D and C remain in step around it and
  /// its neighbours can still go; their new triangles meet a vertex closer than alpha and
  /// are checked against the shape bound like all others. False, the paper's literal
  /// Algorithm 1: the clustering moves on to D_{w-1} without it, so its coarser neighbours
  /// fail cond_1 and stay too (a cascade). Measured drains: kitten 60 vs 152 triangles,
  /// fertility 170 vs 286. See docs/build-mt.md.
  bool conflicts_stay_in_clustering = true;
  /// Try the refused vertices again after each level, those whose star in C has changed since
  /// they were last tried (with conflicts_stay_in_clustering only). A refusal at a fine level
  /// otherwise stays for good and its neighbours, whose new triangles meet it, are refused in
  /// turn: a cascade of kept vertices. See docs/build-mt.md.
  bool retry_kept = true;
  /// Topology recovery (§6.2): finer levels tried when RDT(P_h) is not homeomorphic to the
  /// input (topology_recovery.h); 0 refuses such an input instead.
  int topology_recovery_rounds = 16;
  /// Root repair: rounds of dropping the finest-level samples at which RDT(P_h) has
  /// triangles outside the shape bounds (a sharp crease); 0 keeps P_h whole. See
  /// docs/build-mt.md, "Where the root breaks the bounds".
  int root_repair_rounds = 4;
  ProgressCallback progress;
};

struct BuildStats {
  std::size_t samples = 0;          ///< MT vertices: the graded samples, plus any inserted by recovery
  std::size_t recovery_rounds = 0;  ///< finer levels added by topology recovery (0: not needed)
  std::size_t recovery_inserted = 0;  ///< surface points inserted by it
  /// T_0's triangles whose normal-based orientation was flipped to their neighbours' (see
  /// RestrictedDelaunayResult::reoriented_triangles)
  std::size_t reoriented_triangles = 0;
  std::size_t root_outside_bounds_before = 0;  ///< RDT(P_h)'s triangles outside the shape bounds
  std::size_t root_dropped_samples = 0;        ///< finest-level samples dropped by root repair
  std::size_t root_outside_bounds_after = 0;   ///< those left in T_0's RDT after it
  std::size_t dense_vertices = 0;
  std::size_t dense_triangles = 0;
  std::size_t removed = 0;
  std::size_t kept_mismatch = 0;     ///< cond_1 failed: C and D_w differ around p_w
  std::size_t kept_topology = 0;     ///< cond_2 failed: a neighbour would lose the disk property
  std::size_t kept_not_disk = 0;     ///< the new triangles do not fill the hole (LM1)
  std::size_t kept_shape = 0;        ///< a new triangle would break the shape bound
  /// All the vertices kept (every sample but the first is removed or kept).
  [[nodiscard]] std::size_t kept() const {
    return kept_mismatch + kept_topology + kept_not_disk + kept_shape;
  }
  std::size_t removed_on_retry = 0;  ///< of the removed, those refused once and removed later
  std::size_t refinements = 0;       ///< cluster refinement steps (§6.4.1)
  std::size_t refined_removals = 0;  ///< removals that needed at least one refinement step
  std::size_t rescued_by_refinement = 0;  ///< of those, the ones accepted in the end
  std::size_t refined_faces = 0;     ///< dense faces split by cluster refinement
  std::size_t dense_vertices_final = 0;   ///< M_d after all refinements
  std::size_t dense_triangles_final = 0;
  bool initial_from_clustering = false;  ///< T_0 = D_h of the clustering (else the RDT)
  std::size_t root_triangles = 0;
  std::size_t drain_triangles = 0;
  /// Steps of Algorithm 1 run side by side (docs/build-mt.md, "Side-by-side removals"), and
  /// steps of their windows deferred (run one by one after the earlier steps) because their
  /// touch sets met an earlier one's. They depend on the threads, the MT does not.
  std::size_t steps_side_by_side = 0;
  std::size_t steps_deferred = 0;
  double seconds_initial = 0.0;
  double seconds_dense = 0.0;
  double seconds_decimation = 0.0;
  /// Peak resident memory of each phase in bytes (0 where the system does not tell).
  std::size_t peak_bytes_initial = 0;
  std::size_t peak_bytes_dense = 0;
  std::size_t peak_bytes_decimation = 0;
};

struct BuildResult {
  MultiTriangulation mt;
  BuildStats stats;
};

/// `sampling` must come from sample_hierarchy on the same mesh. Throws TopologyError when
/// RDT(P_h) is not homeomorphic to the input and topology recovery does not repair it.
[[nodiscard]] BuildResult build_mt(const TriangleMesh& input, const SamplingResult& sampling,
                                   const BuildOptions& options = {});

/// Checks the DAG invariants: arcs go from lower to higher node ids (acyclic), every triangle
/// has creator < destroyer, the triangles of each node's floor and of its own form
/// minimally compatible modifications (LM1: same boundary; LM2: no common triangle) and no
/// triangle is created twice (non-redundant). Returns an empty string when all hold.
[[nodiscard]] std::string check_mt(const MultiTriangulation& mt);

/// The triangles alive after applying nodes [0, k) (k = 1: the root mesh; all but the drain:
/// the drain mesh), as a soup over the MT samples.
[[nodiscard]] TriangleSoup mt_front_mesh(const MultiTriangulation& mt, std::uint32_t applied_nodes);

}  // namespace hpdsmt
