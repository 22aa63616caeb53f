// SPDX-License-Identifier: GPL-3.0-or-later
// Checks and measures of a dense-to-coarse parametrization (param/base_domain.h): whether the
// map from the input mesh to the base domain is bijective, and its area and angle distortion
// as AIP (Pietroni et al. 2010, MeshLab's Iso Parametrization) reports them.
// See docs/parametrization.md for the precise definitions.
#pragma once

#include <cstddef>
#include <span>

#include "hpdsmt/mesh/triangle_mesh.h"
#include "hpdsmt/param/base_domain.h"

namespace hpdsmt {

/// The image of an input triangle is its three mapped vertices joined by straight segments in
/// a chart of the base domain: the base face's own equilateral chart when the three vertices
/// lie in one base face, else the polar chart of the smallest base vertex common to the three
/// base faces, else (a triangle across small base faces) the polar chart of one of their
/// vertices with the other faces unfolded beside its star, up to two faces out. The map is
/// bijective when every image has positive signed area (the input and the base mesh are both
/// oriented outwards) and the images cover the base domain once.
struct BijectivityReport {
  std::size_t triangles = 0;        ///< input triangles checked
  std::size_t inside_one_face = 0;  ///< their three vertices in one base face
  std::size_t straddling = 0;       ///< in a vertex chart
  std::size_t folded = 0;           ///< negative signed area: the triangle folds over
  std::size_t degenerate = 0;       ///< |signed area| below 1e-14 of the chart's triangle: collapsed
  std::size_t no_common_vertex = 0; ///< no chart: no shared vertex, and no unfolding reaches them
  std::size_t unmapped = 0;         ///< a vertex without a base location
  /// Sum of the images' areas, each in units of the base face holding it (straddling
  /// triangles: of the chart area of the face of their first vertex), over the base faces:
  /// about 1 for a map of degree 1, about 2 when the surface is covered twice.
  double coverage = 0.0;
  [[nodiscard]] bool bijective() const {
    return triangles > 0 && folded == 0 && degenerate == 0 && no_common_vertex == 0 && unmapped == 0 &&
           coverage > 0.5 && coverage < 1.5;
  }
};

[[nodiscard]] BijectivityReport check_bijectivity(const Parametrization& param, const TriangleMesh& input);

/// AIP's measures on the input triangles whose three vertices lie in one base face, every
/// base face an equilateral triangle of area 1/F of the domain: with a3 and a2 the triangle's
/// share of the input's area and of the domain's, area distortion is the a3-weighted mean of
/// (a3/a2 + a2/a3)/2 - 1 (each ratio clamped to 10) and angle distortion the a3-weighted mean
/// of (s1/s2 + s2/s1)/2 - 1, s1, s2 the singular values of the map. 0 is best for both.
struct DistortionReport {
  double area_distortion = 0.0;
  double angle_distortion = 0.0;
  std::size_t measured_triangles = 0;  ///< inside one base face (the others are not measured)
  double measured_area_fraction = 0.0; ///< their share of the input's area
};

[[nodiscard]] DistortionReport map_distortion(const Parametrization& param, const TriangleMesh& input);

}  // namespace hpdsmt
