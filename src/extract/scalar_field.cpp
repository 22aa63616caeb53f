// SPDX-License-Identifier: GPL-3.0-or-later
#include "hpdsmt/extract/scalar_field.h"

#include <algorithm>
#include <cmath>

#include "hpdsmt/mesh/exceptions.h"
#include "io/io_util.h"

namespace hpdsmt {

std::vector<double> mean_curvature(const TriangleMesh& mesh) {
  const std::uint32_t n = mesh.n_vertices();
  std::vector<Vec3> laplacian(n);
  std::vector<double> area(n, 0.0);
  for (Face f : mesh.faces()) {
    const auto v = mesh.vertices(f);
    const std::array<Vec3, 3> p{mesh.position(v[0]), mesh.position(v[1]), mesh.position(v[2])};
    const double a = 0.5 * norm(cross(p[1] - p[0], p[2] - p[0]));
    if (!(a > 0.0)) continue;
    std::array<double, 3> cot{};
    for (int i = 0; i < 3; ++i) {
      // The cotangent at corner i weighs the opposite edge (j, k).
      const int j = (i + 1) % 3;
      const int k = (i + 2) % 3;
      cot[i] = dot(p[j] - p[i], p[k] - p[i]) / (2.0 * a);  // |u x w| = 2a
      laplacian[v[j].idx] += cot[i] * (p[k] - p[j]);
      laplacian[v[k].idx] += cot[i] * (p[j] - p[k]);
    }
    // Mixed Voronoi area (Meyer et al. 2003): the Voronoi part of the triangle at each corner,
    // or a / 2 at an obtuse corner and a / 4 at the two others.
    const int obtuse = cot[0] < 0.0 ? 0 : (cot[1] < 0.0 ? 1 : (cot[2] < 0.0 ? 2 : -1));
    for (int i = 0; i < 3; ++i) {
      const int j = (i + 1) % 3;
      const int k = (i + 2) % 3;
      if (obtuse < 0) {
        area[v[i].idx] +=
            (squared_distance(p[i], p[k]) * cot[j] + squared_distance(p[i], p[j]) * cot[k]) / 8.0;
      } else {
        area[v[i].idx] += obtuse == i ? a / 2.0 : a / 4.0;
      }
    }
  }
  std::vector<double> h(n, 0.0);
  for (std::uint32_t i = 0; i < n; ++i) {
    if (area[i] > 0.0) h[i] = norm(laplacian[i]) / (4.0 * area[i]);
  }
  return h;
}

std::vector<double> values_at_samples(const MultiTriangulation& mt, const TriangleMesh& input,
                                      const std::vector<double>& vertex_values) {
  if (vertex_values.size() != input.n_vertices()) {
    throw InvalidArgument("scalar field: " + std::to_string(vertex_values.size()) + " values for " +
                          std::to_string(input.n_vertices()) + " input vertices");
  }
  std::vector<double> out;
  out.reserve(mt.samples.size());
  for (std::size_t s = 0; s < mt.samples.size(); ++s) {
    const MtSample& sample = mt.samples[s];
    if (sample.face >= input.n_faces()) {
      throw InvalidArgument("scalar field: sample " + std::to_string(s) + " lies on face " +
                            std::to_string(sample.face) + " but the input mesh has " +
                            std::to_string(input.n_faces()) + " faces (not the mesh the MT was built from?)");
    }
    const auto v = input.vertices(Face(sample.face));
    out.push_back((1.0 - sample.u - sample.v) * vertex_values[v[0].idx] + sample.u * vertex_values[v[1].idx] +
                  sample.v * vertex_values[v[2].idx]);
  }
  return out;
}

std::vector<double> radii_from_values(const std::vector<double>& values, const FieldMapping& mapping) {
  if (!(mapping.min_radius > 0.0) || !(mapping.min_radius <= mapping.max_radius) ||
      !std::isfinite(mapping.max_radius)) {
    throw InvalidArgument("scalar field: need 0 < min radius <= max radius (finite)");
  }
  if (!(mapping.clamp_quantile >= 0.0 && mapping.clamp_quantile < 0.5)) {
    throw InvalidArgument("scalar field: the clamp quantile must be in [0, 0.5)");
  }
  if (!std::all_of(values.begin(), values.end(), [](double x) { return std::isfinite(x); })) {
    throw InvalidArgument("scalar field: a value is not finite");
  }
  std::vector<double> out(values.size(), mapping.max_radius);
  if (values.empty()) return out;
  std::vector<double> sorted = values;
  std::sort(sorted.begin(), sorted.end());
  const auto at = [&](double q) {
    const auto i = static_cast<std::size_t>(std::floor(q * static_cast<double>(sorted.size() - 1)));
    return sorted[i];
  };
  const double lo = at(mapping.clamp_quantile);
  const double hi = at(1.0 - mapping.clamp_quantile);
  if (!(hi > lo)) return out;
  for (std::size_t i = 0; i < values.size(); ++i) {
    const double t = (std::clamp(values[i], lo, hi) - lo) / (hi - lo);
    out[i] = mapping.max_radius + t * (mapping.min_radius - mapping.max_radius);
  }
  return out;
}

std::vector<double> read_scalar_values(const std::filesystem::path& file) {
  io_detail::InputFile in(file);
  std::vector<double> out;
  std::string_view line;
  while (in.next_line(line)) {
    io_detail::Tokens tokens(io_detail::strip_comment(line));
    std::string_view token;
    while (tokens.next(token)) {
      double x = 0.0;
      if (!io_detail::parse_double(token, x) || !std::isfinite(x)) {
        in.fail_line(in.line_number(),
                     io_detail::str_cat("not a finite number: ", io_detail::quoted_text(token)));
      }
      out.push_back(x);
    }
  }
  return out;
}

}  // namespace hpdsmt
