// SPDX-License-Identifier: GPL-3.0-or-later
#include "hpdsmt/mt/restricted_delaunay.h"

#include <tbb/blocked_range.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_sort.h>
#include <tbb/parallel_invoke.h>

#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/AABB_triangle_primitive.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <iterator>
#include <limits>
#include <numeric>
#include <string>
#include <utility>

#include "geometry/delaunay_3.h"
#include "hpdsmt/mesh/exceptions.h"

namespace hpdsmt {
namespace {

using namespace delaunay_detail;  // NOLINT(google-build-using-namespace): internal CGAL adapter

using SurfaceTriangles = std::vector<Kernel::Triangle_3>;
using Primitive = CGAL::AABB_triangle_primitive<Kernel, SurfaceTriangles::const_iterator>;
using AabbTraits = CGAL::AABB_traits<Kernel, Primitive>;
using AabbTree = CGAL::AABB_tree<AabbTraits>;

constexpr std::uint32_t no_index = std::numeric_limits<std::uint32_t>::max();

// Indices of the first point of every group of coincident points, in lexicographic order of
// position; `duplicates` receives how many points were left out.
std::vector<std::uint32_t> distinct_points(const std::vector<Vec3>& points, std::size_t& duplicates) {
  std::vector<std::uint32_t> order(points.size());
  std::iota(order.begin(), order.end(), 0U);
  std::stable_sort(order.begin(), order.end(),
                   [&](std::uint32_t a, std::uint32_t b) { return lex_less(points[a], points[b]); });
  std::vector<std::uint32_t> firsts;
  firsts.reserve(order.size());
  for (std::size_t i = 0; i < order.size(); ++i) {
    if (i == 0 || lex_less(points[order[i - 1]], points[order[i]])) firsts.push_back(order[i]);
  }
  duplicates = points.size() - firsts.size();
  return firsts;
}

// The triangle rotated so that its smallest index comes first (orientation kept).
Triangle canonical_rotation(const Triangle& t) {
  if (t[1] < t[0] && t[1] < t[2]) return {t[1], t[2], t[0]};
  if (t[2] < t[0] && t[2] < t[1]) return {t[2], t[0], t[1]};
  return t;
}

Triangle sorted_triple(Triangle t) {
  std::sort(t.begin(), t.end());
  return t;
}

}  // namespace

RestrictedDelaunayResult restricted_delaunay(const TriangleMesh& surface, const std::vector<Vec3>& points,
                                             const RestrictedDelaunayOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  if (surface.n_faces() == 0) throw InvalidArgument("restricted_delaunay: the surface has no face");
  if (points.size() >= no_index) {
    throw InvalidArgument("restricted_delaunay: " + std::to_string(points.size()) + " points is too many");
  }
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (!is_finite(points[i])) {
      throw InvalidArgument("restricted_delaunay: point " + std::to_string(i) + " has a non-finite coordinate");
    }
  }

  RestrictedDelaunayResult result;
  result.triangulation.points = points;

  // The surface's Euler characteristic and its AABB tree do not depend on the points: they
  // are built beside CGAL's insertion of the points (itself parallel, see insert_sites).
  SurfaceTriangles triangles;  // in face order, so a primitive's offset is its Face index
  AabbTree tree;
  ScopedDelaunay scoped;  // frees its memory at the end, see delaunay_3.h
  Delaunay& dt = scoped.dt;
  tbb::parallel_invoke(
      [&] {
        result.surface_euler_characteristic = analyze_topology(surface.to_soup()).euler_characteristic;
        triangles.reserve(surface.n_faces());
        for (const Face f : surface.faces()) {
          const auto [a, b, c] = surface.vertices(f);
          triangles.emplace_back(to_point(surface.position(a)), to_point(surface.position(b)),
                                 to_point(surface.position(c)));
        }
        tree.insert(triangles.begin(), triangles.end());
        tree.build();
      },
      [&] {
        const std::vector<std::uint32_t> sites_index = distinct_points(points, result.duplicate_points);
        if (sites_index.size() >= 4) {
          std::vector<std::pair<Point, std::uint32_t>> sites;
          sites.reserve(sites_index.size());
          for (const std::uint32_t i : sites_index) sites.emplace_back(to_point(points[i]), i);
          insert_sites(dt, sites);
        }
      });

  if (dt.dimension() == 3) {
    // Voronoi vertices: one circumcenter per finite cell (cell_centers, delaunay_3.h); a
    // cell's info is its index there.
    const CellCenters cc = cell_centers(dt);
    const std::vector<Vec3>& centers = cc.centers;
    const std::size_t n_cells = cc.cells.size();
    // The finite facets as dt.finite_facets_begin() .. end() lists them, each once, from the
    // same cell (the cells in container order, cc.cells' order, and facet (c, k) for k = 0..3
    // unless c->neighbor(k) < c), gathered in parallel: the iterator walks ~10^6 facets one by
    // one into a growing vector.
    constexpr std::size_t block = 4096;
    const std::size_t n_blocks = (n_cells + block - 1) / block;
    std::vector<std::size_t> block_begin(n_blocks + 1, 0);
    const Delaunay::Vertex_handle infinite_vertex = dt.infinite_vertex();
    const auto listed = [&](std::size_t i, int k) {
      const Delaunay::Cell_handle c = cc.cells[i];
      if (c->neighbor(k) < c) return false;
      return cc.infinite[i] == 0 || c->vertex(k) == infinite_vertex;  // a finite facet
    };
    tbb::parallel_for(std::size_t{0}, n_blocks, [&](std::size_t b) {
      std::size_t count = 0;
      for (std::size_t i = b * block; i < std::min(n_cells, (b + 1) * block); ++i) {
        cc.cells[i]->info() = cc.infinite[i] != 0 ? no_index : static_cast<std::uint32_t>(i);
        for (int k = 0; k < 4; ++k) count += listed(i, k) ? 1 : 0;
      }
      block_begin[b + 1] = count;
    });
    std::partial_sum(block_begin.begin(), block_begin.end(), block_begin.begin());
    std::vector<Delaunay::Facet> facets(block_begin.back());
    tbb::parallel_for(std::size_t{0}, n_blocks, [&](std::size_t b) {
      std::size_t out = block_begin[b];
      for (std::size_t i = b * block; i < std::min(n_cells, (b + 1) * block); ++i) {
        for (int k = 0; k < 4; ++k) {
          if (listed(i, k)) facets[out++] = Delaunay::Facet(cc.cells[i], k);
        }
      }
    });

    // The dual edges are tested in parallel (the tree and the triangulation are only read),
    // each facet's outcome in its own slot, then gathered in facet order.
    enum : std::uint8_t { missed = 0, degenerate = 1, restricted = 2, skipped = 3 };
    const double max_r2 = options.max_circumradius * options.max_circumradius;
    std::vector<std::uint8_t> status(facets.size(), missed);
    std::vector<Triangle> oriented(facets.size());
    tbb::enumerable_thread_specific<std::vector<Primitive::Id>> crossed_scratch;
    const auto test_facet = [&](std::size_t i) {
      const Delaunay::Facet& facet = facets[i];
      // Make `cell` finite; `other` is the cell on the other side (maybe infinite).
      Delaunay::Cell_handle cell = facet.first;
      int opposite = facet.second;
      if (dt.is_infinite(cell)) {
        const Delaunay::Facet m = dt.mirror_facet(facet);
        cell = m.first;
        opposite = m.second;
      }
      const Delaunay::Cell_handle other = cell->neighbor(opposite);
      std::array<Point, 3> corner;
      Triangle tri{};
      for (int k = 0, m = 0; k < 4; ++k) {
        if (k == opposite) continue;
        corner[static_cast<std::size_t>(m)] = cell->vertex(k)->point();
        tri[static_cast<std::size_t>(m)] = cell->vertex(k)->info();
        ++m;
      }
      const Point apex = cell->vertex(opposite)->point();
      if (std::isfinite(max_r2)) {
        // Circumradius^2 of the facet's triangle: |a|^2 |b|^2 |a - b|^2 / (4 |a x b|^2).
        const Vec3 p0 = to_vec3(corner[0]);
        const Vec3 a = to_vec3(corner[1]) - p0;
        const Vec3 b = to_vec3(corner[2]) - p0;
        const double area2 = squared_norm(cross(a, b));
        const double r2 = squared_norm(a) * squared_norm(b) * squared_norm(a - b);
        if (!(r2 < 4.0 * area2 * max_r2)) {
          status[i] = skipped;
          return;
        }
      }

      // The dual edge as a ray (source, direction); for a segment also its end.
      Vec3 source = centers[cell->info()];
      Vec3 direction;
      const bool segment = !dt.is_infinite(other);
      Vec3 end;
      if (segment) {
        end = centers[other->info()];
        if (lex_less(end, source)) std::swap(source, end);  // order-free choice of the first end
        direction = end - source;
        if (!(squared_norm(direction) > 0.0)) {
          status[i] = degenerate;
          return;
        }
      } else {
        // Away from the finite cell: exact side test on the facet's plane.
        direction = to_vec3(CGAL::ORIGIN + CGAL::cross_product(corner[1] - corner[0], corner[2] - corner[0]));
        if (CGAL::orientation(corner[0], corner[1], corner[2], apex) == CGAL::POSITIVE) direction = -direction;
      }
      // With a covering radius, only the part of the dual edge near the corners can meet the
      // surface: a crossing x is at the same distance d(x) from the three corners, its
      // nearest points, and d(x) is below the covering radius, at most max_circumradius. So
      // the edge is clipped to the ball of 1.01 max_circumradius about the first corner, a
      // short segment that the tree answers with few boxes; the same crossings, so the same
      // outcome. Computed from the edge's end nearer to the corner; where both ends are far
      // (a flat cell's circumcentre), the rounding could exceed the margin, and the whole edge
      // is tested.
      bool clipped = false;
      if (const double clip_r2 = 1.0201 * max_r2; std::isfinite(max_r2)) {
        const Vec3 c = to_vec3(corner[0]);
        const bool from_end = segment && squared_distance(end, c) < squared_distance(source, c);
        const Vec3& anchor = from_end ? end : source;
        const Vec3 offset = anchor - c;
        if (squared_norm(offset) < 1e8 * max_r2) {
          const Vec3 unit = normalized(from_end ? -direction : direction);  // from the anchor
          const double along = dot(offset, unit);
          const double perp2 = squared_norm(offset - unit * along);
          if (!(perp2 < clip_r2)) return;  // the edge's line misses the ball
          const double half = std::sqrt(clip_r2 - perp2);
          const double length = segment ? norm(direction) : std::numeric_limits<double>::infinity();
          const double lo = std::max(0.0, -along - half);
          const double hi = std::min(length, -along + half);
          if (!(lo < hi)) return;
          Vec3 first = anchor + unit * lo;
          Vec3 last = anchor + unit * hi;
          if (from_end) std::swap(first, last);  // in the edge's own direction
          source = first;
          end = last;
          clipped = true;
        }
      }
      const Kernel::Ray_3 ray(to_point(source), Kernel::Vector_3(direction.x, direction.y, direction.z));
      // A segment crossing exactly one surface triangle: that triangle is the first along the
      // ray through the segment too (an earlier one would lie on the segment), so the ray query
      // below is needed only for several crossings and for rays.
      std::vector<Primitive::Id>& crossed = crossed_scratch.local();
      crossed.clear();
      if (segment || clipped) {
        tree.all_intersected_primitives(Kernel::Segment_3(to_point(source), to_point(end)), std::back_inserter(crossed));
        if (crossed.empty()) return;
      } else if (!tree.do_intersect(ray)) {
        return;
      }

      // The first surface triangle along the dual edge (for a segment the first along the
      // ray through it lies on the segment, since the segment meets the surface).
      Vec3 surface_normal;
      if (crossed.size() == 1) {
        surface_normal = face_normal(surface, Face(static_cast<std::uint32_t>(crossed.front() - triangles.cbegin())));
      } else if (const auto first = tree.first_intersection(ray)) {
        const auto face_index = static_cast<std::uint32_t>(first->second - triangles.cbegin());
        surface_normal = face_normal(surface, Face(face_index));
      } else if (const auto any = tree.any_intersected_primitive(ray)) {  // guard only
        surface_normal = face_normal(surface, Face(static_cast<std::uint32_t>(*any - triangles.cbegin())));
      }
      const Vec3 a = to_vec3(corner[0]);
      const Vec3 normal = cross(to_vec3(corner[1]) - a, to_vec3(corner[2]) - a);
      if (dot(normal, surface_normal) < 0.0) std::swap(tri[1], tri[2]);
      oriented[i] = canonical_rotation(tri);
      status[i] = restricted;
    };
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, facets.size(), 1024),
                      [&](const tbb::blocked_range<std::size_t>& r) {
                        for (std::size_t i = r.begin(); i != r.end(); ++i) test_facet(i);
                      });
    std::vector<Triangle>& out = result.triangulation.triangles;
    for (std::size_t i = 0; i < facets.size(); ++i) {
      if (status[i] == degenerate) ++result.degenerate_dual_edges;
      if (status[i] == skipped) ++result.facets_skipped;
      if (status[i] != restricted) continue;
      ++result.restricted_triangles;
      out.push_back(oriented[i]);
    }
    result.dual_edges_tested = facets.size() - result.facets_skipped;
    // Distinct triangles (one per facet): a total order, so the parallel sort gives the same.
    tbb::parallel_sort(out.begin(), out.end(), [](const Triangle& x, const Triangle& y) {
      const Triangle sx = sorted_triple(x);
      const Triangle sy = sorted_triple(y);
      return sx != sy ? sx < sy : x < y;
    });
  }

  result.topology = analyze_topology(result.triangulation);
  if (result.topology.closed && result.topology.manifold && !result.topology.consistently_oriented) {
    // The surface normal at a dual edge's first crossing can disagree with its neighbours'
    // (a crossing at a grazing angle, a thin part): the triangles are right, a few
    // orientations are not. Orient each component consistently, keeping the majority.
    TriangleSoup& soup = result.triangulation;
    if (const auto flipped = orient_consistently(soup); flipped && *flipped > 0) {
      result.reoriented_triangles = *flipped;
      for (Triangle& tri : soup.triangles) tri = canonical_rotation(tri);
      std::sort(soup.triangles.begin(), soup.triangles.end(), [](const Triangle& x, const Triangle& y) {
        const Triangle sx = sorted_triple(x);
        const Triangle sy = sorted_triple(y);
        return sx != sy ? sx < sy : x < y;
      });
      result.topology = analyze_topology(soup);
    }
  }
  const TopologyReport& t = result.topology;
  result.homeomorphic_candidate = t.is_closed_connected_oriented_manifold() && t.isolated_vertices == 0 &&
                                  t.euler_characteristic == result.surface_euler_characteristic;
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result;
}

}  // namespace hpdsmt
