// SPDX-License-Identifier: GPL-3.0-or-later
// Topology recovery for the initial triangulation (§6.2 of the paper, in the spirit of
// TOPORECOV): when RDT_|M|(P_h) is not homeomorphic to the input, insert surface points into
// finer levels P_{h+1}, P_{h+2}, ... until it is.
//
// Each round k uses the radius r_{h+k} = c^k r_h and inserts, greedily, candidate points of
// the input (its vertices and face centroids) that are at least r_{h+k} from every sample
// (so the new level is conflict-free at alpha = r_{h+k}, in space and hence on the surface):
//   - near the defects of the RDT (vertices of boundary, non-manifold or inconsistently
//     oriented edges, non-manifold and unused samples), within 2 r_h of one, farthest from
//     the samples first (locally farthest points);
//   - and where the RDT is far from the surface (a point of |M| farther than r_h from |RDT|,
//     which Proposition 5 rules out for a good RDT: a lost handle or sheet), farthest first;
//     when there is no local defect (a closed manifold of the wrong genus), farther than
//     half the largest distance from |M| to |RDT|.
// The new samples have level h + k, radius and alpha r_{h+k}, and beta = the certified
// covering radius of P_h (any superset of P_h covers at least as well). See
// docs/build-mt.md.
#pragma once

#include <cstddef>
#include <vector>

#include "hpdsmt/mesh/triangle_mesh.h"
#include "hpdsmt/mt/restricted_delaunay.h"
#include "hpdsmt/sampling/poisson_disk.h"

namespace hpdsmt {

struct TopologyRecoveryOptions {
  int max_rounds = 8;  ///< finer levels tried before giving up
  /// For the restricted Delaunay triangulations of the rounds. A circumradius filter valid for
  /// the given samples stays valid: inserted points only shrink the covering radius.
  RestrictedDelaunayOptions rdt;
};

struct TopologyRecoveryResult {
  std::vector<Sample> samples;    ///< the given samples, then the inserted ones (graded order)
  RestrictedDelaunayResult rdt;   ///< of all of them
  bool recovered = false;         ///< rdt.homeomorphic_candidate
  std::size_t inserted = 0;       ///< surface points added
  int rounds = 0;                 ///< levels added (rounds run)
  std::size_t defect_samples = 0;  ///< samples at local defects of the first RDT
  std::size_t far_points = 0;      ///< candidates farther than r_h from the first RDT
};

/// Vertices of the soup at a local defect: on an edge that is not shared by exactly two
/// triangles in opposite directions, at a vertex whose triangles form several fans, or used
/// by no triangle. Sorted.
[[nodiscard]] std::vector<std::uint32_t> topological_defect_vertices(const TriangleSoup& soup);

/// Runs the rounds above from `rdt` = restricted_delaunay(input, positions of samples) until
/// the RDT is a homeomorphic candidate or max_rounds have run. `ratio` is c, `finest_radius`
/// r_h and `covering_radius` the certified covering radius of P_h.
[[nodiscard]] TopologyRecoveryResult recover_topology(const TriangleMesh& input, std::vector<Sample> samples,
                                                      RestrictedDelaunayResult rdt, double ratio,
                                                      double finest_radius, double covering_radius,
                                                      const TopologyRecoveryOptions& options = {});

}  // namespace hpdsmt
