// SPDX-License-Identifier: GPL-3.0-or-later
// Misplaced pairs of an LR-PDS (§4.1): adjacent samples (their Voronoi regions meet) closer
// than alpha in space. By P2 such a pair is not within N_alpha of each other on the surface:
// it straddles a thin part. Propositions 3 and 4 assume a well-placed sampling (none).
//
// Adjacency is decided on the localized restricted Voronoi diagram in which a surface point
// x belongs to the nearest sample among those whose beta-neighbourhood holds x (by P1 there
// is one): p and q are adjacent when some face reached by both has a point of their bisector
// plane that is no farther from p and q than from every other sample reaching that face.
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <utility>
#include <vector>

#include "hpdsmt/mesh/triangle_mesh.h"
#include "hpdsmt/sampling/surface_point.h"

namespace hpdsmt {

struct MisplacedPairs {
  std::size_t candidates = 0;  ///< pairs closer than alpha in space
  std::size_t misplaced = 0;   ///< of those, the adjacent ones
};

[[nodiscard]] MisplacedPairs count_misplaced_pairs(const TriangleMesh& mesh, const std::vector<SurfacePoint>& samples,
                                                   double alpha, double beta);

/// The same for given candidates: the pairs (i < j, sorted) closer than alpha in space.
[[nodiscard]] MisplacedPairs count_misplaced_pairs(
    const TriangleMesh& mesh, const std::vector<SurfacePoint>& samples,
    const std::vector<std::pair<std::uint32_t, std::uint32_t>>& candidates, double beta);

/// count_misplaced_pairs with given candidates, for many samplings of one mesh (the levels of
/// a hierarchy): the mesh's face adjacency and the per-thread flood state are made once, not
/// per call. Not thread-safe (count() itself runs in parallel).
class MisplacedPairCounter {
 public:
  explicit MisplacedPairCounter(const TriangleMesh& mesh);
  ~MisplacedPairCounter();
  MisplacedPairCounter(const MisplacedPairCounter&) = delete;
  MisplacedPairCounter& operator=(const MisplacedPairCounter&) = delete;
  [[nodiscard]] MisplacedPairs count(const std::vector<SurfacePoint>& samples,
                                     const std::vector<std::pair<std::uint32_t, std::uint32_t>>& candidates,
                                     double beta);

 private:
  struct State;
  const TriangleMesh& mesh_;
  std::unique_ptr<State> state_;  // made at the first call with candidates
};

}  // namespace hpdsmt
