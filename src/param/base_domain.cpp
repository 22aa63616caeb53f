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

// Input triangles around v whose image is not positive (folded, collapsed or without chart).
std::size_t bad_around(const param_detail::BaseCharts& charts, const TriangleSoup& soup,
                       const std::vector<std::vector<std::uint32_t>>& faces_of, const std::vector<BaseLocation>& loc,
                       std::uint32_t v) {
  std::size_t bad = 0;
  for (std::uint32_t t : faces_of[v]) {
    const param_detail::TriangleImage im = param_detail::image_of(charts, loc, soup.triangles[t]);
    if (im.kind == param_detail::TriangleImage::Kind::unmapped) continue;
    if (im.kind == param_detail::TriangleImage::Kind::no_chart) {
      ++bad;
      continue;
    }
    const double area = 0.5 * param_detail::orient(im.q[0], im.q[1], im.q[2]);
    bad += area > 1e-14 * im.reference_area ? 0 : 1;
  }
  return bad;
}

void untangle(Parametrization& out, const TriangleMesh& input, int passes) {
  const param_detail::BaseCharts charts(out.base.mesh);
  const TriangleSoup soup = input.to_soup();
  std::vector<std::vector<std::uint32_t>> faces_of(input.n_vertices());
  for (std::uint32_t t = 0; t < soup.triangles.size(); ++t) {
    for (std::uint32_t v : soup.triangles[t]) faces_of[v].push_back(t);
  }
  auto& loc = out.vertex_location;
  for (std::uint32_t t = 0; t < soup.triangles.size(); ++t) {
    const param_detail::TriangleImage im = param_detail::image_of(charts, loc, soup.triangles[t]);
    if (im.kind == param_detail::TriangleImage::Kind::unmapped) continue;
    const bool bad = im.kind == param_detail::TriangleImage::Kind::no_chart ||
                     !(0.5 * param_detail::orient(im.q[0], im.q[1], im.q[2]) > 1e-14 * im.reference_area);
    out.stats.folded_before_untangle += bad ? 1 : 0;
  }
  for (int pass = 0; pass < passes; ++pass) {
    std::size_t moved = 0;
    for (Vertex v : input.vertices()) {
      if (!loc[v.idx].valid()) continue;
      const std::size_t bad = bad_around(charts, soup, faces_of, loc, v.idx);
      if (bad == 0) continue;
      std::vector<std::uint32_t> ring_faces{loc[v.idx].face};
      const std::vector<Vertex> ring = input.one_ring(v);
      bool mapped = true;
      for (Vertex n : ring) {
        mapped = mapped && loc[n.idx].valid();
        if (mapped) ring_faces.push_back(loc[n.idx].face);
      }
      if (!mapped) continue;
      const std::uint32_t w = charts.common_vertex(ring_faces);
      if (w == BaseLocation::none) continue;
      param_detail::Vec2 mean;
      std::vector<param_detail::Vec2> ring_q;
      for (Vertex n : ring) {
        ring_q.push_back(param_detail::at(charts.chart_corners(w, loc[n.idx].face), param_detail::bary_of(loc[n.idx])));
        mean = mean + ring_q.back() * (1.0 / static_cast<double>(ring.size()));
      }
      const param_detail::Vec2 here =
          param_detail::at(charts.chart_corners(w, loc[v.idx].face), param_detail::bary_of(loc[v.idx]));
      // Candidates: the neighbours' mean, then points between it and the current image and
      // between it and each neighbour (a non-convex ring's kernel need not hold the mean).
      std::vector<param_detail::Vec2> targets{mean, (mean + here) * 0.5};
      for (const param_detail::Vec2& q : ring_q) targets.push_back(mean * 0.75 + q * 0.25);
      const BaseLocation old = loc[v.idx];
      std::size_t best_bad = bad;
      BaseLocation best_loc = old;
      for (const param_detail::Vec2& target : targets) {
        double best = -std::numeric_limits<double>::infinity();
        BaseLocation candidate;
        for (const auto& s : charts.star(w)) {
          const std::array<double, 3> b = param_detail::barycentric(target, s.corners);
          const double m = std::min({b[0], b[1], b[2]});
          if (m > best) {
            best = m;
            const std::array<double, 3> c = param_detail::clamp_barycentric(b);
            candidate = {s.face, c[1], c[2]};
          }
        }
        if (best < -1e-9) continue;
        loc[v.idx] = candidate;
        const std::size_t now = bad_around(charts, soup, faces_of, loc, v.idx);
        if (now < best_bad) {
          best_bad = now;
          best_loc = candidate;
        }
        if (best_bad == 0) break;
      }
      loc[v.idx] = best_loc;
      if (best_bad < bad) ++moved;
    }
    out.stats.untangle_moves += moved;
    if (moved == 0) break;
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
    const bool back_facing = dot(root_normal[hit.face], normal) < 0.0;
    stats.initial_back_facing += back_facing ? 1 : 0;
    // The normal line through q approximates the inverse of the closest-point projection of
    // |T_0| onto the input surface, which is bijective where T_0 is close to the surface;
    // the closest point of q on |T_0| is not (it collapses concave regions onto edges and
    // vertices of T_0). Take the nearest front-facing crossing of the line within a few
    // times the distance, else the closest point.
    if (options.initial == InitialLocation::normal_line || back_facing) {
      const Vec3 n = normalized(normal);
      const double reach = 4.0 * std::sqrt(hit.squared_distance) + 1e-9 * (1.0 + norm(q));
      double best = std::numeric_limits<double>::infinity();
      ClosestHit chosen;
      for (std::uint32_t f : tree.triangles_in_ball(q, reach)) {
        if (dot(root_normal[f], n) <= 0.0) continue;
        const auto& tv = root_soup.triangles[f];
        const Vec3& a = root_soup.points[tv[0]];
        const Vec3& b = root_soup.points[tv[1]];
        const Vec3& c = root_soup.points[tv[2]];
        const double denom = dot(root_normal[f], n);
        const double t = dot(root_normal[f], a - q) / denom;
        const Vec3 x = q + n * t;
        const double area = norm(root_normal[f]);
        const double b0 = dot(cross(b - x, c - x), root_normal[f]) / (area * area);
        const double b1 = dot(cross(c - x, a - x), root_normal[f]) / (area * area);
        const double b2 = 1.0 - b0 - b1;
        if (b0 < -1e-12 || b1 < -1e-12 || b2 < -1e-12) continue;
        if (std::abs(t) < best) {
          best = std::abs(t);
          chosen.face = f;
          chosen.point = x;
          chosen.squared_distance = t * t;
          chosen.barycentric = {b0, b1, b2};
        }
      }
      if (chosen.found()) {
        stats.initial_normal_line += 1;
        stats.initial_back_facing_fixed += back_facing ? 1 : 0;
        hit = chosen;
        hit.barycentric = param_detail::clamp_barycentric(hit.barycentric);
      } else if (back_facing) {
        ClosestHit front;
        double nearest = std::numeric_limits<double>::infinity();
        for (std::uint32_t f : tree.triangles_in_ball(q, reach)) {
          if (dot(root_normal[f], n) <= 0.0) continue;
          const auto& tv = root_soup.triangles[f];
          const TriangleClosestPoint cp = closest_point_on_triangle(q, root_soup.points[tv[0]],
                                                                    root_soup.points[tv[1]], root_soup.points[tv[2]]);
          if (cp.squared_distance < nearest) {
            nearest = cp.squared_distance;
            front.face = f;
            front.point = cp.point;
            front.squared_distance = cp.squared_distance;
            front.barycentric = cp.barycentric;
          }
        }
        if (front.found()) {
          ++stats.initial_back_facing_fixed;
          hit = front;
        }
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
  untangle(out, input, options.untangle_passes);
  stats.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

}  // namespace hpdsmt
