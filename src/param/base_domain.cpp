// SPDX-License-Identifier: GPL-3.0-or-later
// Replaying the MT's vertex removals to carry points from T_0 to a front (§8 of the paper).
#include "hpdsmt/param/base_domain.h"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <numbers>
#include <string>

#include "hpdsmt/geometry/aabb_tree.h"
#include "hpdsmt/geometry/closest_point.h"
#include "hpdsmt/mesh/exceptions.h"
#include "param_internal.h"

namespace hpdsmt {

namespace {

using param_detail::Vec2;

// A point carried through the removals: its current MT triangle and barycentric coordinates
// with respect to that triangle's vertices, in order.
struct TrackedPoint {
  std::uint32_t triangle = MultiTriangulation::invalid;
  std::array<double, 3> bary{0.0, 0.0, 0.0};
};

double angle_between(const Vec3& a, const Vec3& b) {
  return std::atan2(norm(cross(a, b)), dot(a, b));
}

// The flattened 1-ring of the removed sample: ring vertices in counter-clockwise order and
// their images; the sample itself maps to the origin.
struct FlatStar {
  std::vector<std::uint32_t> ring;
  std::vector<Vec2> z;
};

enum class Flattening { polar, unit_disk, regular_polygon };

void flatten(const MultiTriangulation& mt, std::uint32_t p, const std::vector<std::uint32_t>& ring,
             const ParamOptions& options, Flattening mode, std::vector<Vec2>& z) {
  const std::size_t n = ring.size();
  const Vec3& c = mt.samples[p].position;
  std::vector<double> theta(n);
  double total = 0.0;
  for (std::size_t k = 0; k < n; ++k) {
    if (mode == Flattening::regular_polygon || options.angles == StarAngles::uniform) {
      theta[k] = std::numbers::pi / 3.0;
    } else {
      theta[k] = angle_between(mt.samples[ring[k]].position - c, mt.samples[ring[(k + 1) % n]].position - c);
    }
    total += theta[k];
  }
  const double a = 2.0 * std::numbers::pi / total;
  double psi = 0.0;
  z.resize(n);
  for (std::size_t k = 0; k < n; ++k) {
    double rho = 1.0;
    if (mode == Flattening::polar) {
      const double r = distance(mt.samples[ring[k]].position, c);
      rho = std::pow(r, a - (a - 1.0) * options.h);
    }
    z[k] = {rho * std::cos(psi), rho * std::sin(psi)};
    psi += a * theta[k];
  }
}

}  // namespace

std::vector<std::uint8_t> drain_front(const MtGraph& graph) {
  std::vector<std::uint8_t> applied(graph.n_nodes(), 1);
  applied[graph.drain()] = 0;
  return applied;
}

Parametrization parametrize(const MtGraph& graph, const TriangleMesh& input, std::span<const std::uint8_t> applied,
                            const ParamOptions& options) {
  const auto t0 = std::chrono::steady_clock::now();
  const MultiTriangulation& mt = graph.mt();
  if (applied.size() != graph.n_nodes()) {
    throw InvalidArgument("parametrize: " + std::to_string(applied.size()) + " front flags for " +
                          std::to_string(graph.n_nodes()) + " nodes");
  }
  if (const std::string why = check_front(graph, applied); !why.empty()) {
    throw InvalidArgument("parametrize: invalid front: " + why);
  }
  if (!(options.h >= 0.0 && options.h <= 1.0)) throw InvalidArgument("parametrize: h must lie in [0, 1]");

  Parametrization out;
  ParamStats& stats = out.stats;
  const std::uint32_t nv = input.n_vertices();
  const auto ns = static_cast<std::uint32_t>(mt.samples.size());
  std::vector<TrackedPoint> points(std::size_t{nv} + ns);
  std::vector<std::vector<std::uint32_t>> bucket(mt.triangles.size());

  // -- initial location on |T_0| ------------------------------------------------------
  const std::span<const std::uint32_t> root = graph.created(graph.mt().root());
  TriangleSoup root_soup;
  root_soup.points.reserve(ns);
  for (const MtSample& s : mt.samples) root_soup.points.push_back(s.position);
  for (std::uint32_t t : root) root_soup.triangles.push_back(mt.triangles[t].vertices);
  const TriangleAabbTree tree(root_soup);
  std::vector<Vec3> root_normal(root.size());
  for (std::size_t i = 0; i < root.size(); ++i) {
    const auto& v = root_soup.triangles[i];
    root_normal[i] = cross(root_soup.points[v[1]] - root_soup.points[v[0]], root_soup.points[v[2]] - root_soup.points[v[0]]);
  }
  std::uint32_t hint = ClosestHit::no_face;
  double sum_distance = 0.0;
  for (Vertex v : input.vertices()) {
    const Vec3& q = input.position(v);
    Vec3 normal;
    for (Face f : input.incident_faces(v)) normal += face_normal(input, f) * face_area(input, f);
    ClosestHit hit = tree.closest_point(q, {.hint_face = hint});
    if (!hit.found()) {
      ++stats.unmapped_vertices;
      continue;
    }
    hint = hit.face;
    if (dot(root_normal[hit.face], normal) < 0.0) {
      // Thin parts: the nearest sheet of T_0 may be the other side. Take the nearest
      // front-facing triangle within a few times the distance, when there is one.
      ++stats.initial_back_facing;
      const double reach = 4.0 * std::sqrt(hit.squared_distance) + 1e-12;
      double best = std::numeric_limits<double>::infinity();
      ClosestHit chosen;
      for (std::uint32_t f : tree.triangles_in_ball(q, reach)) {
        if (dot(root_normal[f], normal) <= 0.0) continue;
        const auto& tv = root_soup.triangles[f];
        const TriangleClosestPoint cp =
            closest_point_on_triangle(q, root_soup.points[tv[0]], root_soup.points[tv[1]], root_soup.points[tv[2]]);
        if (cp.squared_distance < best) {
          best = cp.squared_distance;
          chosen.face = f;
          chosen.point = cp.point;
          chosen.squared_distance = cp.squared_distance;
          chosen.barycentric = {cp.barycentric[0], cp.barycentric[1], cp.barycentric[2]};
        }
      }
      if (chosen.found()) {
        ++stats.initial_back_facing_fixed;
        hit = chosen;
      }
    }
    const double d = std::sqrt(hit.squared_distance);
    stats.initial_max_distance = std::max(stats.initial_max_distance, d);
    sum_distance += d;
    TrackedPoint& tp = points[v.idx];
    tp.triangle = root[hit.face];
    tp.bary = {hit.barycentric[0], hit.barycentric[1], hit.barycentric[2]};
    bucket[tp.triangle].push_back(v.idx);
  }
  stats.initial_mean_distance = nv > 0 ? sum_distance / nv : 0.0;
  for (std::uint32_t t : root) {
    for (int k = 0; k < 3; ++k) {
      TrackedPoint& tp = points[std::size_t{nv} + mt.triangles[t].vertices[k]];
      if (tp.triangle != MultiTriangulation::invalid) continue;
      tp.triangle = t;
      tp.bary = {0.0, 0.0, 0.0};
      tp.bary[k] = 1.0;
      bucket[t].push_back(nv + mt.triangles[t].vertices[k]);
    }
  }

  // -- replay the removals --------------------------------------------------------------
  std::vector<std::uint32_t> ring, next_of;
  std::vector<Vec2> z;
  std::vector<std::array<std::uint32_t, 3>> star_local;  // per floor triangle: ring slots of (p, a, b)
  std::vector<std::array<Vec2, 3>> new_flat;
  std::vector<std::uint32_t> moving;
  for (std::uint32_t j = 1; j < graph.drain(); ++j) {
    if (applied[j] == 0) continue;
    ++stats.nodes_applied;
    const std::uint32_t p = mt.nodes[j].sample;
    const std::span<const std::uint32_t> floor = graph.floor(j);
    const std::span<const std::uint32_t> created = graph.created(j);
    // The ring: floor triangle (p, a, b) counter-clockwise gives a -> b.
    std::vector<std::pair<std::uint32_t, std::uint32_t>> links;
    for (std::uint32_t t : floor) {
      const auto& v = mt.triangles[t].vertices;
      int k = 0;
      while (k < 3 && v[k] != p) ++k;
      if (k == 3) {
        throw InvalidArgument("parametrize: the floor of node " + std::to_string(j) +
                              " is not the star of its sample " + std::to_string(p));
      }
      links.emplace_back(v[(k + 1) % 3], v[(k + 2) % 3]);
    }
    ring.clear();
    ring.push_back(links.front().first);
    while (ring.size() <= links.size()) {
      const auto it = std::find_if(links.begin(), links.end(), [&](const auto& l) { return l.first == ring.back(); });
      if (it == links.end()) break;
      if (it->second == ring.front()) break;
      ring.push_back(it->second);
    }
    if (ring.size() != links.size()) {
      throw InvalidArgument("parametrize: the star of sample " + std::to_string(p) + " (node " +
                            std::to_string(j) + ") is not a disk");
    }
    const auto slot = [&](std::uint32_t s) -> std::uint32_t {
      const auto it = std::find(ring.begin(), ring.end(), s);
      return it == ring.end() ? MultiTriangulation::invalid : static_cast<std::uint32_t>(it - ring.begin());
    };
    const std::size_t n = ring.size();

    // Flatten, falling back as §8 says when the planar domains do not agree.
    const auto star_ok = [&]() {
      for (std::size_t k = 0; k < n; ++k) {
        const Vec2& a = z[k];
        const Vec2& b = z[(k + 1) % n];
        if (!(param_detail::cross2(a, b) > 1e-12 * param_detail::norm2(a) * param_detail::norm2(b))) return false;
      }
      return true;
    };
    const auto new_ok = [&]() {
      for (std::uint32_t t : created) {
        const auto& v = mt.triangles[t].vertices;
        const std::uint32_t s0 = slot(v[0]), s1 = slot(v[1]), s2 = slot(v[2]);
        if (s0 == MultiTriangulation::invalid || s1 == MultiTriangulation::invalid || s2 == MultiTriangulation::invalid) {
          throw InvalidArgument("parametrize: node " + std::to_string(j) + " creates a triangle off the ring of its star");
        }
        const double scale = param_detail::norm2(z[s1] - z[s0]) * param_detail::norm2(z[s2] - z[s0]);
        if (!(param_detail::orient(z[s0], z[s1], z[s2]) > 1e-12 * scale)) return false;
      }
      return true;
    };
    flatten(mt, p, ring, options, Flattening::polar, z);
    if (!star_ok()) {
      ++stats.flipped_star_flattenings;
      flatten(mt, p, ring, options, Flattening::regular_polygon, z);
    } else if (!new_ok()) {
      ++stats.unit_disk_flattenings;
      flatten(mt, p, ring, options, Flattening::unit_disk, z);
      if (!new_ok()) flatten(mt, p, ring, options, Flattening::regular_polygon, z);
    }

    new_flat.clear();
    for (std::uint32_t t : created) {
      const auto& v = mt.triangles[t].vertices;
      new_flat.push_back({z[slot(v[0])], z[slot(v[1])], z[slot(v[2])]});
    }
    // Relocate the points of the star.
    for (std::uint32_t t : floor) {
      const auto& v = mt.triangles[t].vertices;
      std::array<Vec2, 3> corner;
      for (int k = 0; k < 3; ++k) corner[k] = v[k] == p ? Vec2{0.0, 0.0} : z[slot(v[k])];
      for (std::uint32_t id : bucket[t]) {
        TrackedPoint& tp = points[id];
        const Vec2 q = corner[0] * tp.bary[0] + corner[1] * tp.bary[1] + corner[2] * tp.bary[2];
        std::size_t best = 0;
        std::array<double, 3> best_bary{};
        double best_min = -std::numeric_limits<double>::infinity();
        for (std::size_t c = 0; c < new_flat.size(); ++c) {
          const std::array<double, 3> b = param_detail::barycentric(q, new_flat[c]);
          const double m = std::min({b[0], b[1], b[2]});
          if (m > best_min) {
            best_min = m;
            best = c;
            best_bary = b;
          }
        }
        if (best_min < -1e-9) {
          ++stats.points_outside;
          stats.worst_outside = std::min(stats.worst_outside, best_min);
        }
        tp.triangle = created[best];
        tp.bary = param_detail::clamp_barycentric(best_bary);
        bucket[tp.triangle].push_back(id);
        ++stats.point_moves;
      }
      bucket[t].clear();
      bucket[t].shrink_to_fit();
    }
  }

  // -- read the locations off the front --------------------------------------------------
  out.base = front_mesh(mt, front_triangles(graph, applied));
  std::vector<std::uint32_t> face_of(mt.triangles.size(), BaseLocation::none);
  for (std::uint32_t f = 0; f < out.base.face_triangle.size(); ++f) face_of[out.base.face_triangle[f]] = f;
  const auto location = [&](const TrackedPoint& tp) {
    BaseLocation l;
    if (tp.triangle == MultiTriangulation::invalid) return l;
    l.face = face_of[tp.triangle];
    if (l.face == BaseLocation::none) {
      throw InvalidArgument("parametrize: a point ended in MT triangle " + std::to_string(tp.triangle) +
                            ", which is not in the front");
    }
    l.u = tp.bary[1];
    l.v = tp.bary[2];
    return l;
  };
  out.vertex_location.reserve(nv);
  for (std::uint32_t i = 0; i < nv; ++i) out.vertex_location.push_back(location(points[i]));
  out.sample_location.reserve(ns);
  for (std::uint32_t s = 0; s < ns; ++s) {
    out.sample_location.push_back(location(points[std::size_t{nv} + s]));
    if (!out.sample_location.back().valid()) ++stats.unmapped_samples;
  }
  stats.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

}  // namespace hpdsmt
