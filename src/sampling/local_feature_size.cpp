// SPDX-License-Identifier: GPL-3.0-or-later
#include "hpdsmt/sampling/local_feature_size.h"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <limits>
#include <numeric>
#include <string>
#include <utility>

#include <tbb/blocked_range.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>

#include "geometry/delaunay_3.h"
#include "hpdsmt/mesh/exceptions.h"

namespace hpdsmt {
namespace {

using namespace delaunay_detail;  // NOLINT(google-build-using-namespace): internal CGAL adapter

constexpr double infinity = std::numeric_limits<double>::infinity();

// Sums vectors in lexicographic order, so that the floating-point result does not depend
// on the order in which the contributions were found (vertex numbering, cell layout).
Vec3 canonical_sum(std::vector<Vec3>& terms) {
  std::sort(terms.begin(), terms.end(), lex_less);
  Vec3 sum;
  for (const Vec3& t : terms) sum += t;
  return sum;
}

// Twice the area times the unit normal of triangle (a, b, c), computed from the
// lexicographically smallest corner (a cyclic rotation keeps the orientation).
Vec3 canonical_area_normal(const Vec3& a, const Vec3& b, const Vec3& c) {
  if (lex_less(b, a) && !lex_less(c, b)) return cross(c - b, a - b);  // b first: (b, c, a)
  if (lex_less(c, a) && lex_less(c, b)) return cross(a - c, b - c);   // c first: (c, a, b)
  return cross(b - a, c - a);
}

double percentile(const std::vector<double>& sorted, double q) {
  const double pos = q * static_cast<double>(sorted.size() - 1);
  const auto lo = static_cast<std::size_t>(std::floor(pos));
  if (lo + 1 >= sorted.size()) return sorted.back();
  const double frac = pos - static_cast<double>(lo);
  return sorted[lo] + frac * (sorted[lo + 1] - sorted[lo]);
}

void fill_statistics(LfsEstimate& result) {
  const std::vector<double>& v = result.per_vertex;
  const auto it = std::min_element(v.begin(), v.end());  // first of the ties: smallest index
  result.argmin_vertex = static_cast<std::uint32_t>(it - v.begin());
  std::vector<double> sorted = v;
  std::sort(sorted.begin(), sorted.end());
  result.min = sorted.front();
  result.max = sorted.back();
  result.median = percentile(sorted, 0.5);
  result.p01 = percentile(sorted, 0.01);
  result.p05 = percentile(sorted, 0.05);
}

// Mesh vertices grouped by position: members of group g are order[begin[g] .. begin[g + 1]),
// in increasing index; groups are in lexicographic order of their position.
struct CoincidentGroups {
  std::vector<std::uint32_t> order;
  std::vector<std::uint32_t> begin;
  [[nodiscard]] std::uint32_t size() const { return static_cast<std::uint32_t>(begin.size() - 1); }
};

CoincidentGroups group_coincident(const std::vector<Vec3>& points) {
  CoincidentGroups g{std::vector<std::uint32_t>(points.size()), {}};
  std::iota(g.order.begin(), g.order.end(), 0U);
  std::stable_sort(g.order.begin(), g.order.end(),
                   [&](std::uint32_t a, std::uint32_t b) { return lex_less(points[a], points[b]); });
  for (std::uint32_t i = 0; i < g.order.size(); ++i) {
    if (i == 0 || lex_less(points[g.order[i - 1]], points[g.order[i]])) g.begin.push_back(i);
  }
  g.begin.push_back(static_cast<std::uint32_t>(g.order.size()));
  return g;
}

// Outward normal (area weighted, not normalised) of the convex hull at a hull vertex: the
// hull facets are the finite facets of its infinite cells. The outward side is read from the
// cell's combinatorial orientation (putting any point outside the hull in place of the
// infinite vertex gives a positively oriented cell), not from the position of a neighbour:
// hull facets are often coplanar with their neighbours (the quads of a torus, the faces of a
// box), which makes a geometric side test meaningless.
Vec3 hull_normal(const Delaunay& dt, const std::vector<Delaunay::Cell_handle>& cells, std::vector<Vec3>& terms) {
  terms.clear();
  for (const Delaunay::Cell_handle& c : cells) {
    if (!dt.is_infinite(c)) continue;
    const int i = c->index(dt.infinite_vertex());
    std::array<Vec3, 3> q;
    for (int k = 0, m = 0; k < 4; ++k) {
      if (k != i) q[static_cast<std::size_t>(m++)] = to_vec3(c->vertex(k)->point());
    }
    // (q0, q1, q2, infinite) is (v0, v1, v2, v3) with v_i moved last: 3 - i transpositions.
    // A positive orientation puts the fourth point on the side of cross(q1 - q0, q2 - q0).
    if ((3 - i) % 2 != 0) std::swap(q[1], q[2]);
    terms.push_back(canonical_area_normal(q[0], q[1], q[2]));
  }
  return canonical_sum(terms);
}

// Area-weighted normal of the faces around the mesh vertices of one group.
Vec3 mesh_normal(const TriangleMesh& mesh, const CoincidentGroups& groups, std::uint32_t group,
                 std::vector<Vec3>& terms) {
  terms.clear();
  for (std::uint32_t k = groups.begin[group]; k < groups.begin[group + 1]; ++k) {
    for (const Face f : mesh.incident_faces(Vertex(groups.order[k]))) {
      const auto [a, b, c] = mesh.vertices(f);
      terms.push_back(canonical_area_normal(mesh.position(a), mesh.position(b), mesh.position(c)));
    }
  }
  return canonical_sum(terms);
}

}  // namespace

LfsEstimate estimate_local_feature_size(const TriangleMesh& mesh, const LfsOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  const std::vector<Vec3>& points = mesh.positions();
  const std::uint32_t n = mesh.n_vertices();
  if (n < 4) {
    throw InvalidArgument("estimate_local_feature_size: the mesh has " + std::to_string(n) +
                          " vertices; at least 4 are needed");
  }
  Vec3 lo = points[0];
  Vec3 hi = points[0];
  for (std::uint32_t v = 0; v < n; ++v) {
    if (!is_finite(points[v])) {
      throw InvalidArgument("estimate_local_feature_size: vertex " + std::to_string(v) +
                            " has a non-finite coordinate");
    }
    lo = component_min(lo, points[v]);
    hi = component_max(hi, points[v]);
  }
  const double diagonal = distance(lo, hi);
  if (!(diagonal > 0.0)) {
    throw InvalidArgument("estimate_local_feature_size: all " + std::to_string(n) + " vertices coincide");
  }

  LfsEstimate result;
  const CoincidentGroups groups = group_coincident(points);

  ScopedDelaunay scoped;  // frees its memory at the end, see delaunay_3.h
  Delaunay& dt = scoped.dt;
  if (groups.size() >= 4) {
    std::vector<std::pair<Point, std::uint32_t>> sites;
    sites.reserve(groups.size());
    for (std::uint32_t g = 0; g < groups.size(); ++g) {
      sites.emplace_back(to_point(points[groups.order[groups.begin[g]]]), g);
    }
    insert_sites(dt, sites);
  }

  if (dt.dimension() < 3) {
    // Coplanar or collinear vertices: Voronoi cells are unbounded slabs and have no poles.
    result.per_vertex.assign(n, diagonal);
    result.hull_vertices = n;
  } else {
    // The cells, numbered, with their circumcenters, the Voronoi vertices (cell_centers,
    // delaunay_3.h); each vertex group's incident cells in flat arrays (one pass over the
    // cells: CGAL's incident_cells marks cells as it goes, so it cannot run in threads).
    const CellCenters voronoi_vertices = cell_centers(dt);
    const std::vector<Delaunay::Cell_handle>& all_cells = voronoi_vertices.cells;
    const std::vector<Vec3>& centers = voronoi_vertices.centers;
    const std::vector<char>& infinite = voronoi_vertices.infinite;
    const auto n_cells = static_cast<std::uint32_t>(all_cells.size());
    std::vector<std::uint32_t> first(groups.size() + 1, 0);
    for (const Delaunay::Cell_handle& c : all_cells) {
      for (int k = 0; k < 4; ++k) {
        if (!dt.is_infinite(c->vertex(k))) ++first[c->vertex(k)->info() + 1];
      }
    }
    for (std::uint32_t g = 0; g < groups.size(); ++g) first[g + 1] += first[g];
    std::vector<std::uint32_t> incident(first.back());
    {
      std::vector<std::uint32_t> fill(first.begin(), first.end() - 1);
      for (std::uint32_t i = 0; i < n_cells; ++i) {
        for (int k = 0; k < 4; ++k) {
          const Delaunay::Vertex_handle v = all_cells[i]->vertex(k);
          if (!dt.is_infinite(v)) incident[fill[v->info()]++] = i;
        }
      }
    }

    std::vector<double> group_lfs(groups.size(), diagonal);
    std::vector<char> group_on_hull(groups.size(), 0);
    struct Scratch {
      std::vector<Delaunay::Cell_handle> hull_cells;
      std::vector<Vec3> voronoi;
      std::vector<Vec3> terms;
    };
    tbb::enumerable_thread_specific<Scratch> scratch;
    tbb::parallel_for(
        tbb::blocked_range<std::uint32_t>(0, groups.size(), 1024),
        [&](const tbb::blocked_range<std::uint32_t>& range) {
          Scratch& local = scratch.local();
          std::vector<Delaunay::Cell_handle>& cells = local.hull_cells;
          std::vector<Vec3>& voronoi = local.voronoi;
          std::vector<Vec3>& terms = local.terms;
          for (std::uint32_t g = range.begin(); g < range.end(); ++g) {
            const Vec3 p = points[groups.order[groups.begin[g]]];
            cells.clear();
            voronoi.clear();
            bool on_hull = false;
            for (std::uint32_t k = first[g]; k < first[g + 1]; ++k) {
              const std::uint32_t c = incident[k];
              if (infinite[c] != 0) {
                on_hull = true;
                cells.push_back(all_cells[c]);
              } else if (const Vec3& cc = centers[c]; is_finite(cc)) {
                voronoi.push_back(cc);  // guard only: flat cells are constructed exactly, see circumcenter
              }
            }

            // Farthest Voronoi vertex; ties broken by position so the choice is order-free.
            double far2 = -1.0;
            Vec3 far;
            for (const Vec3& c : voronoi) {
              const double d2 = squared_distance(c, p);
              if (d2 > far2 || (d2 == far2 && lex_less(c, far))) {
                far2 = d2;
                far = c;
              }
            }

            // Direction of the first pole, and its distance (infinite on the hull).
            Vec3 direction;
            double plus = infinity;
            if (on_hull) {
              const Vec3 outward = hull_normal(dt, cells, terms);
              direction = outward;
              if (options.use_face_normals_for_hull) {
                const Vec3 face_based = mesh_normal(mesh, groups, g, terms);
                if (dot(face_based, outward) > 0.0) direction = face_based;
              }
            } else if (far2 >= 0.0) {
              direction = far - p;
              plus = std::sqrt(far2);
            }

            // Second pole: farthest Voronoi vertex on the other side of p.
            double minus2 = -1.0;
            for (const Vec3& c : voronoi) {
              const Vec3 d = c - p;
              if (dot(d, direction) < 0.0) minus2 = std::max(minus2, squared_norm(d));
            }

            double lfs = diagonal;
            if (minus2 >= 0.0) {
              lfs = std::min(plus, std::sqrt(minus2));
            } else if (far2 >= 0.0) {
              // No second pole: off the hull that is |p+ - v|; on the hull, where p+ is at
              // infinity, the farthest finite Voronoi vertex stands in (always finite).
              lfs = std::sqrt(far2);
            }
            group_lfs[g] = std::min(lfs, diagonal);
            group_on_hull[g] = on_hull ? 1 : 0;
          }
        });

    result.per_vertex.assign(n, diagonal);
    for (std::uint32_t g = 0; g < groups.size(); ++g) {
      for (std::uint32_t k = groups.begin[g]; k < groups.begin[g + 1]; ++k) {
        result.per_vertex[groups.order[k]] = group_lfs[g];
        if (group_on_hull[g] != 0) ++result.hull_vertices;
      }
    }
  }

  fill_statistics(result);
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result;
}

}  // namespace hpdsmt
