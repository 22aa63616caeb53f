// SPDX-License-Identifier: GPL-3.0-or-later
// What an extraction asks for: a resolution filter and an optional focus (the vocabulary of
// the Multi-Tessellation library the paper uses in §8). See docs/extraction.md.
//
// Every part of the filter demands a radius at a point of the surface; the demands combine
// by taking the smallest (the finest wins). A node j (the removal of sample p_j of radius
// r_j) is *needed* when r_j >= demand(p_j): its sample must stay, so the node stays
// un-applied. The extracted front is the coarsest one that keeps every needed sample: a node
// is applied exactly when neither it nor any of its ancestors is needed.
//
//   uniform radius R   demand R everywhere: every sample of radius >= R stays (a level W is
//                      R = r_W); infinity demands nothing (the drain mesh, the coarsest).
//   lens               demand `radius` at the nodes in focus: a node is in focus when its
//                      sample's disk meets the region (distance(p_j, region) <= r_j).
//   per-sample radius  demand sample_radius[p_j] (a scalar field mapped to radii).
//   view               demand max(min_radius, radius_per_distance * |p_j - camera|).
#pragma once

#include <cstddef>
#include <cstdint>
#include <limits>
#include <memory>
#include <optional>
#include <vector>

#include "hpdsmt/extract/front.h"
#include "hpdsmt/mesh/vec3.h"

namespace hpdsmt {

/// Magic lens (Fig. 1 left): a box or a sphere inside which the resolution is `radius`.
struct Lens {
  enum class Shape { box, sphere };
  Shape shape = Shape::box;
  Vec3 box_min{}, box_max{};   ///< box corners (shape == box)
  Vec3 center{};               ///< sphere centre (shape == sphere)
  double sphere_radius = 0.0;  ///< sphere radius (shape == sphere)
  double radius = 0.0;         ///< resolution inside: samples with radius >= this stay

  /// Euclidean distance from p to the region (0 inside).
  [[nodiscard]] double distance(const Vec3& p) const;
  /// Bounding box of the region.
  [[nodiscard]] Vec3 bounds_min() const;
  [[nodiscard]] Vec3 bounds_max() const;
  friend bool operator==(const Lens&, const Lens&) = default;
};

/// View-dependent resolution: the radius grows linearly with the distance to the camera
/// (radius_per_distance is the tolerated angle in radians, roughly an edge's size on screen).
struct ViewFilter {
  Vec3 camera{};
  double radius_per_distance = 0.01;
  double min_radius = 0.0;
  friend bool operator==(const ViewFilter&, const ViewFilter&) = default;
};

struct ExtractionFilter {
  /// Uniform demand everywhere (outside the lens, with a lens). Infinity: no demand.
  double uniform_radius = std::numeric_limits<double>::infinity();
  std::optional<Lens> lens{};
  /// Demanded radius per MT sample (e.g. radii_from_values of a scalar field); null: none.
  std::shared_ptr<const std::vector<double>> sample_radius{};
  std::optional<ViewFilter> view{};
};

/// Relative slack of the needed test, so that a level's own radius (computed as r_h / c^k
/// in floating point) counts as reached: needed when r_j >= demand * (1 - radius_tolerance).
inline constexpr double radius_tolerance = 1e-9;

/// The smallest radius the filter demands at node j's sample (infinity: none).
[[nodiscard]] double demanded_radius(const ExtractionFilter& filter, const MtGraph& graph,
                                     std::uint32_t node);

/// Whether node j (not the root or the drain) must stay un-applied.
[[nodiscard]] inline bool is_needed(const ExtractionFilter& filter, const MtGraph& graph,
                                    std::uint32_t node) {
  return graph.radius(node) >= demanded_radius(filter, graph, node) * (1.0 - radius_tolerance);
}

/// The lens's part of is_needed: node j of radius r at p is needed by the lens alone when it
/// is in focus and r reaches the lens resolution. Since the demands combine by the minimum,
/// is_needed(filter) is exactly this or is_needed of the filter without its lens.
[[nodiscard]] inline bool lens_needs(const Lens& lens, const Vec3& p, double r) {
  return r >= lens.radius * (1.0 - radius_tolerance) && lens.distance(p) <= r;
}

/// Throws InvalidArgument naming the problem: a radius that is NaN or not positive, an empty
/// or inverted box, a non-finite point, a per-sample radius vector of the wrong size.
void validate_filter(const ExtractionFilter& filter, const MultiTriangulation& mt);

/// The uniform front of each level: level W keeps every sample of radius >= r_W (the front of
/// ExtractionFilter{.uniform_radius = r_W}). With build_mt's order (finest removals first) it
/// is the prefix front of the nodes of levels finer than W.
struct UniformFront {
  std::uint32_t level = 0;    ///< W (0: no sample demanded, the drain mesh)
  double radius = 0.0;        ///< r_W (infinity for W = 0)
  std::size_t triangles = 0;  ///< triangles of the front
};

/// One entry per level W = 0 (drain) .. finest, coarse to fine.
[[nodiscard]] std::vector<UniformFront> uniform_fronts(const MtGraph& graph);

/// The uniform front whose triangle count is closest to `triangles` (ties: the finer one), with
/// the coarsest level that gives it.
[[nodiscard]] UniformFront uniform_front_for_budget(const MtGraph& graph, std::size_t triangles);

}  // namespace hpdsmt
