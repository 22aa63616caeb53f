// SPDX-License-Identifier: GPL-3.0-or-later
#include "hpdsmt/sampling/sample_checks.h"

#include <algorithm>
#include <limits>

#include "hpdsmt/sampling/localized_neighborhood.h"
#include "hpdsmt/util/random.h"
#include "sampling/point_grid.h"

namespace hpdsmt {

namespace {

std::vector<std::vector<std::uint32_t>> bucket_by_face(const TriangleMesh& mesh,
                                                       const std::vector<SurfacePoint>& points) {
  std::vector<std::vector<std::uint32_t>> buckets(mesh.n_faces());
  for (std::uint32_t i = 0; i < points.size(); ++i) buckets[points[i].face].push_back(i);
  return buckets;
}

}  // namespace

ConflictCheck check_conflict_free(const TriangleMesh& mesh, const std::vector<SurfacePoint>& samples, double alpha) {
  ConflictCheck out;
  out.closest_localized = std::numeric_limits<double>::infinity();
  const auto buckets = bucket_by_face(mesh, samples);
  std::vector<Vec3> pos(samples.size());
  for (std::size_t i = 0; i < samples.size(); ++i) pos[i] = position(mesh, samples[i]);
  NeighborhoodQuery query(mesh);
  for (std::uint32_t i = 0; i < samples.size(); ++i) {
    const auto& reach = query.faces_within(pos[i], samples[i].face, alpha);
    for (std::uint32_t f : reach) {
      for (std::uint32_t j : buckets[f]) {
        if (j == i) continue;
        const double d = distance(pos[i], pos[j]);
        if (d < alpha) ++out.violations;
        out.closest_localized = std::min(out.closest_localized, d);
      }
    }
  }
  // Pairs close in space that the surface separates: the thin-part situation.
  const PointGrid grid(pos, alpha);
  for (std::uint32_t i = 0; i < samples.size(); ++i) {
    grid.for_each_near(pos[i], [&](std::uint32_t j) {
      if (j > i && distance(pos[i], pos[j]) < alpha) ++out.euclidean_closer;
    });
  }
  return out;
}

CoverageCheck check_coverage(const TriangleMesh& mesh, const std::vector<SurfacePoint>& samples, double beta,
                             const std::vector<SurfacePoint>& test_points) {
  CoverageCheck out;
  out.test_points = test_points.size();
  const auto buckets = bucket_by_face(mesh, test_points);
  std::vector<char> covered(test_points.size(), 0);
  std::vector<Vec3> tpos(test_points.size());
  for (std::size_t i = 0; i < test_points.size(); ++i) tpos[i] = position(mesh, test_points[i]);
  NeighborhoodQuery query(mesh);
  const double beta2 = beta * beta;
  for (const SurfacePoint& s : samples) {
    const Vec3 p = position(mesh, s);
    for (std::uint32_t f : query.faces_within(p, s.face, beta)) {
      for (std::uint32_t t : buckets[f]) {
        if (!covered[t] && squared_distance(p, tpos[t]) < beta2) covered[t] = 1;
      }
    }
  }
  bool first = true;
  for (std::uint32_t t = 0; t < test_points.size(); ++t) {
    if (!covered[t]) {
      ++out.uncovered;
      if (first) out.first_uncovered = t;
      first = false;
    }
  }
  return out;
}

std::vector<SurfacePoint> dense_test_points(const TriangleMesh& mesh, std::size_t count, std::uint64_t seed) {
  std::vector<SurfacePoint> pts;
  pts.reserve(count + mesh.n_vertices() + mesh.n_faces());
  std::vector<double> cumulative(mesh.n_faces());
  double total = 0.0;
  for (Face f : mesh.faces()) {
    total += face_area(mesh, f);
    cumulative[f.idx] = total;
  }
  Random rng(seed, 0x7e57);
  for (std::size_t k = 0; k < count; ++k) {
    const double pick = rng.uniform() * total;
    const auto f = static_cast<std::uint32_t>(std::min<std::size_t>(
        static_cast<std::size_t>(std::upper_bound(cumulative.begin(), cumulative.end(), pick) - cumulative.begin()),
        mesh.n_faces() - 1));
    double a = rng.uniform();
    double b = rng.uniform();
    if (a + b > 1.0) {
      a = 1.0 - a;
      b = 1.0 - b;
    }
    pts.push_back({f, a, b});
  }
  for (Vertex v : mesh.vertices()) {
    const Halfedge h = mesh.halfedge(v);
    if (!h.is_valid()) continue;
    const Face f = mesh.face(h).is_valid() ? mesh.face(h) : mesh.face(TriangleMesh::opposite(h));
    const auto fv = mesh.vertices(f);
    const double u = fv[1] == v ? 1.0 : 0.0;
    const double w = fv[2] == v ? 1.0 : 0.0;
    pts.push_back({f.idx, u, w});
  }
  for (Face f : mesh.faces()) pts.push_back({f.idx, 1.0 / 3.0, 1.0 / 3.0});
  return pts;
}

}  // namespace hpdsmt
