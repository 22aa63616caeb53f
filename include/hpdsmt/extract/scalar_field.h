// SPDX-License-Identifier: GPL-3.0-or-later
// Scalar fields that drive an extraction (Fig. 13 left of the paper): per-vertex values on
// the input mesh, carried to the MT samples through their face and barycentric coordinates
// and mapped linearly to demanded radii. See docs/extraction.md.
#pragma once

#include <filesystem>
#include <vector>

#include "hpdsmt/mesh/triangle_mesh.h"
#include "hpdsmt/mt/multi_triangulation.h"

namespace hpdsmt {

/// Unsigned mean curvature |H| at every vertex by the cotangent Laplacian:
/// |H_i| = |sum_j (cot a_ij + cot b_ij) (x_j - x_i)| / (4 A_i), A_i the mixed Voronoi area
/// of Meyer et al. (2003) (1 on a unit sphere). Isolated vertices and vertices with no area get 0.
/// Boundary edges count their one cotangent.
[[nodiscard]] std::vector<double> mean_curvature(const TriangleMesh& mesh);

/// The per-vertex values interpolated at every MT sample: (1 - u - v) f0 + u f1 + v f2 on the
/// sample's input face. Throws InvalidArgument when the sizes or a sample's face do not fit.
[[nodiscard]] std::vector<double> values_at_samples(const MultiTriangulation& mt, const TriangleMesh& input,
                                                    const std::vector<double>& vertex_values);

struct FieldMapping {
  double min_radius = 0.0;  ///< radius demanded where the value is largest
  double max_radius = 0.0;  ///< radius demanded where the value is smallest
  /// Values are clamped to the [q, 1 - q] quantiles of the given values before mapping, so
  /// that a few extreme values (curvature spikes) do not squeeze the rest; 0: min and max.
  double clamp_quantile = 0.0;
};

/// Linear map of values to radii: the (clamped) smallest value -> max_radius, the largest ->
/// min_radius; a constant field maps to max_radius. Throws InvalidArgument unless
/// 0 < min_radius <= max_radius, 0 <= clamp_quantile < 0.5, and every value is finite.
[[nodiscard]] std::vector<double> radii_from_values(const std::vector<double>& values,
                                                    const FieldMapping& mapping);

/// Reads whitespace-separated numbers ('#' starts a comment). Throws IoError naming the file,
/// the line and the token that is not a finite number.
[[nodiscard]] std::vector<double> read_scalar_values(const std::filesystem::path& file);

}  // namespace hpdsmt
