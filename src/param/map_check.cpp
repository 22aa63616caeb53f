// SPDX-License-Identifier: GPL-3.0-or-later
// Bijectivity check and AIP's distortion measures of a parametrization.
#include "hpdsmt/param/map_check.h"

#include <algorithm>
#include <cmath>

#include "param_internal.h"

namespace hpdsmt {

using param_detail::TriangleImage;

BijectivityReport check_bijectivity(const Parametrization& param, const TriangleMesh& input) {
  BijectivityReport r;
  if (param.vertex_location.size() != input.n_vertices()) {
    throw InvalidArgument("check_bijectivity: the parametrization is not one of this mesh");
  }
  const param_detail::BaseCharts charts(param.base.mesh);
  const TriangleSoup soup = input.to_soup();
  double coverage = 0.0;
  for (const Triangle& t : soup.triangles) {
    ++r.triangles;
    const TriangleImage im = param_detail::image_of(charts, param.vertex_location, t);
    if (im.kind == TriangleImage::Kind::unmapped) {
      ++r.unmapped;
      continue;
    }
    if (im.kind == TriangleImage::Kind::no_chart) {
      ++r.no_common_vertex;
      continue;
    }
    (im.kind == TriangleImage::Kind::one_face ? r.inside_one_face : r.straddling) += 1;
    const double area = 0.5 * param_detail::orient(im.q[0], im.q[1], im.q[2]);
    if (std::abs(area) < 1e-14 * im.reference_area) {
      ++r.degenerate;
    } else if (area < 0.0) {
      ++r.folded;
    }
    coverage += area / im.reference_area;
  }
  r.coverage = param.base.mesh.triangles.empty() ? 0.0 : coverage / static_cast<double>(param.base.mesh.triangles.size());
  return r;
}

DistortionReport map_distortion(const Parametrization& param, const TriangleMesh& input) {
  DistortionReport r;
  const param_detail::BaseCharts charts(param.base.mesh);
  const TriangleSoup soup = input.to_soup();
  const double faces = static_cast<double>(param.base.mesh.triangles.size());
  const double eq_area = 0.5 * param_detail::orient(param_detail::equilateral()[0], param_detail::equilateral()[1],
                                                    param_detail::equilateral()[2]);
  double total3 = 0.0;
  for (const Triangle& t : soup.triangles) {
    total3 += 0.5 * norm(cross(soup.points[t[1]] - soup.points[t[0]], soup.points[t[2]] - soup.points[t[0]]));
  }
  if (!(total3 > 0.0) || faces == 0.0) return r;
  constexpr double max_ratio = 10.0, epsilon = 1e-6;
  double area_sum = 0.0, angle_sum = 0.0, weight = 0.0, measured = 0.0;
  for (const Triangle& t : soup.triangles) {
    const TriangleImage im = param_detail::image_of(charts, param.vertex_location, t);
    if (im.kind != TriangleImage::Kind::one_face) continue;
    const Vec3 e1 = soup.points[t[1]] - soup.points[t[0]];
    const Vec3 e2 = soup.points[t[2]] - soup.points[t[0]];
    const double a3d = 0.5 * norm(cross(e1, e2));
    const double a2d = 0.5 * param_detail::orient(im.q[0], im.q[1], im.q[2]);
    if (!(a2d > 0.0) || !(a3d > 0.0)) continue;  // folds and collapses are the check's business
    ++r.measured_triangles;
    measured += a3d / total3;
    const double s3 = std::max(a3d / total3, epsilon);
    const double s2 = std::max(a2d / (faces * eq_area), epsilon);
    area_sum += s3 * (std::min(s3 / s2, max_ratio) + std::min(s2 / s3, max_ratio));
    // Metric G = M^T E^T E M of the linear map uv -> 3D, M = [d1 d2]^-1.
    const param_detail::Vec2 d1 = im.q[1] - im.q[0], d2 = im.q[2] - im.q[0];
    const double det_d = param_detail::cross2(d1, d2);
    const double m00 = d2.y / det_d, m01 = -d2.x / det_d, m10 = -d1.y / det_d, m11 = d1.x / det_d;
    const double g11 = dot(e1, e1), g12 = dot(e1, e2), g22 = dot(e2, e2);
    // G = M^T Ge M
    const double a00 = m00 * g11 + m10 * g12, a01 = m00 * g12 + m10 * g22;
    const double a10 = m01 * g11 + m11 * g12, a11 = m01 * g12 + m11 * g22;
    const double G00 = a00 * m00 + a01 * m10, G11 = a10 * m01 + a11 * m11;
    const double det_g = (g11 * g22 - g12 * g12) * (1.0 / (det_d * det_d));
    const double conformal = det_g > 0.0 ? std::min((G00 + G11) / (2.0 * std::sqrt(det_g)), max_ratio) : max_ratio;
    angle_sum += s3 * conformal;
    weight += s3;
  }
  if (weight > 0.0) {
    r.area_distortion = area_sum / (2.0 * weight) - 1.0;
    r.angle_distortion = angle_sum / weight - 1.0;
    r.measured_area_fraction = measured;
  }
  return r;
}

}  // namespace hpdsmt
