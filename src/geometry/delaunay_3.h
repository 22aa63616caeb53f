// SPDX-License-Identifier: GPL-3.0-or-later
// Internal: the CGAL 3D Delaunay triangulation shared by the local feature size estimate
// (sampling/) and the restricted Delaunay triangulation (mt/), and the robust circumcenter
// both use for Voronoi vertices. CGAL types stay in src/, never in public headers.
#pragma once

// GCC 12 reports a false "potential null pointer dereference" inside CGAL's TDS once
// inlined (-Wnull-dereference is a project warning); silence it for CGAL's code only.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wnull-dereference"
#include <CGAL/Cartesian_converter.h>
#include <CGAL/Delaunay_triangulation_3.h>
#include <CGAL/Delaunay_triangulation_cell_base_3.h>
#include <CGAL/Exact_predicates_exact_constructions_kernel.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Triangulation_cell_base_with_info_3.h>
#include <CGAL/Triangulation_vertex_base_with_info_3.h>
#pragma GCC diagnostic pop
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/scalable_allocator.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <type_traits>
#include <utility>
#include <vector>

#include "hpdsmt/mesh/vec3.h"
#include "huge_page_arena.h"

namespace hpdsmt::delaunay_detail {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point = Kernel::Point_3;
// Circumcenters of flat cells are constructed with a lazy exact kernel (see circumcenter).
using ExactKernel = CGAL::Exact_predicates_exact_constructions_kernel;
using ToExact = CGAL::Cartesian_converter<Kernel, ExactKernel>;
// Vertex info: the index of the point. Cell info: the index of the cell's circumcenter.
// Classes of their own (CGAL's bases with info, rebound as CGAL's are), so that the memory
// the parallel triangulation takes for them comes from the huge-page arena
// (huge_page_arena.h; the allocator below).
template <class TdsOf = void>
struct VertexBaseOf
    : CGAL::Triangulation_vertex_base_with_info_3<
          std::uint32_t, Kernel,
          CGAL::Triangulation_vertex_base_3<Kernel, CGAL::Triangulation_ds_vertex_base_3<TdsOf>>> {
  using CGAL::Triangulation_vertex_base_with_info_3<
      std::uint32_t, Kernel,
      CGAL::Triangulation_vertex_base_3<Kernel, CGAL::Triangulation_ds_vertex_base_3<TdsOf>>>::
      Triangulation_vertex_base_with_info_3;
  template <class Tds2>
  struct Rebind_TDS {
    using Other = VertexBaseOf<Tds2>;
  };
};
template <class TdsOf = void>
struct CellBaseOf
    : CGAL::Triangulation_cell_base_with_info_3<
          std::uint32_t, Kernel,
          CGAL::Delaunay_triangulation_cell_base_3<
              Kernel, CGAL::Triangulation_cell_base_3<Kernel, CGAL::Triangulation_ds_cell_base_3<TdsOf>>>> {
  using CGAL::Triangulation_cell_base_with_info_3<
      std::uint32_t, Kernel,
      CGAL::Delaunay_triangulation_cell_base_3<
          Kernel, CGAL::Triangulation_cell_base_3<Kernel, CGAL::Triangulation_ds_cell_base_3<TdsOf>>>>::
      Triangulation_cell_base_with_info_3;
  template <class Tds2>
  struct Rebind_TDS {
    using Other = CellBaseOf<Tds2>;
  };
};
using VertexBase = VertexBaseOf<>;
using CellBase = CellBaseOf<>;
// Whether T is one of those classes (read from its template alone: T may be incomplete).
template <class T>
struct ArenaAllocated : std::false_type {};
template <class TdsOf>
struct ArenaAllocated<VertexBaseOf<TdsOf>> : std::true_type {};
template <class TdsOf>
struct ArenaAllocated<CellBaseOf<TdsOf>> : std::true_type {};
// Points go in in parallel (insert_sites). The triangulation does not depend on the
// insertion order: CGAL breaks cospherical ties by a symbolic perturbation of the points
// (Devillers and Teillaud), so the cells are the same, only their storage order varies;
// every user reads them in an order-free way or sorts what it gathers.
}  // namespace hpdsmt::delaunay_detail

// CGAL's parallel triangulation allocates its cells and vertices with tbb::scalable_allocator
// (hard-wired in Triangulation_data_structure_3): for the classes above (ArenaAllocated), that
// allocator takes its blocks from the huge-page arena.
namespace tbb::detail::d1 {
template <class T>
requires hpdsmt::delaunay_detail::ArenaAllocated<T>::value class scalable_allocator<T>
    : public std::allocator<T> {
 public:
  using value_type = T;
  scalable_allocator() = default;
  template <class U>
  explicit scalable_allocator(const scalable_allocator<U>& /*other*/) {}
  T* allocate(std::size_t n) {
    return static_cast<T*>(hpdsmt::delaunay_detail::arena_allocate(n * sizeof(T)));
  }
  void deallocate(T* p, std::size_t n) noexcept {
    hpdsmt::delaunay_detail::arena_deallocate(p, n * sizeof(T));
  }
  friend bool operator==(const scalable_allocator&, const scalable_allocator&) { return true; }
};
}  // namespace tbb::detail::d1

namespace hpdsmt::delaunay_detail {

using Tds = CGAL::Triangulation_data_structure_3<VertexBase, CellBase, CGAL::Parallel_tag>;
using Delaunay = CGAL::Delaunay_triangulation_3<Kernel, Tds>;

// A triangulation that, once destroyed, hands its memory back to the system: its cells and
// vertices live in the huge-page arena, which gives its regions back with the last block;
// what else the parallel insertion allocates through TBB's scalable allocator is handed back
// from TBB's pools, which would keep it for no one else (the later phases allocate with
// malloc).
struct ScopedDelaunay {
  Delaunay dt;
  ScopedDelaunay() = default;
  ScopedDelaunay(const ScopedDelaunay&) = delete;
  ScopedDelaunay& operator=(const ScopedDelaunay&) = delete;
  ~ScopedDelaunay() {
    dt.clear();
    scalable_allocation_command(TBBMALLOC_CLEAN_ALL_BUFFERS, nullptr);
  }
};

// Inserts the (point, index) sites into an empty triangulation, in parallel.
inline void insert_sites(Delaunay& dt, const std::vector<std::pair<Point, std::uint32_t>>& sites) {
  if (sites.empty()) return;
  CGAL::Bbox_3 box = sites.front().first.bbox();
  for (const auto& site : sites) box += site.first.bbox();
  Delaunay::Lock_data_structure locks(box, 50);
  dt.set_lock_data_structure(&locks);
  dt.insert(sites.begin(), sites.end());  // spatially sorted with a fixed seed
  dt.set_lock_data_structure(nullptr);
}

inline bool lex_less(const Vec3& a, const Vec3& b) {
  if (a.x != b.x) return a.x < b.x;
  if (a.y != b.y) return a.y < b.y;
  return a.z < b.z;
}

inline Vec3 to_vec3(const Point& p) {
  return {p.x(), p.y(), p.z()};
}
inline Point to_point(const Vec3& p) {
  return {p.x, p.y, p.z};
}

// Circumcenter of the tetrahedron q (corners in a canonical order, so the result does not
// depend on the cell's vertex order). Grids and symmetric shapes are full of nearly
// cospherical points whose flat Delaunay cells get wildly wrong double-precision
// circumcenters (spurious far poles). In double precision the error is at most a few ulps
// of |a| |b| |c| on the determinant; above the threshold below that bounds the error of the
// centre by ~1e-9 of the cell's edge length. Flatter cells are constructed exactly (lazily:
// intervals first) and rounded.
// The double-precision part, alone (no lazy exact object is made: threads may run it):
// false for a cell too flat for it, which circumcenter() then constructs exactly.
inline bool inexact_circumcenter(const std::array<Vec3, 4>& q, Vec3& center) {
  const Vec3 a = q[1] - q[0];
  const Vec3 b = q[2] - q[0];
  const Vec3 c = q[3] - q[0];
  const Vec3 bc = cross(b, c);
  const Vec3 ca = cross(c, a);
  const Vec3 ab = cross(a, b);
  const double det = dot(a, bc);
  if (!(std::abs(det) > 1e-6 * norm(a) * norm(b) * norm(c))) return false;
  center = q[0] + (squared_norm(a) * bc + squared_norm(b) * ca + squared_norm(c) * ab) / (2.0 * det);
  return true;
}

inline Vec3 circumcenter(const std::array<Vec3, 4>& q, const ToExact& to_exact) {
  if (Vec3 center; inexact_circumcenter(q, center)) return center;
  const ExactKernel::Point_3 e = CGAL::circumcenter(to_exact(to_point(q[0])), to_exact(to_point(q[1])),
                                                    to_exact(to_point(q[2])), to_exact(to_point(q[3])));
  return {CGAL::to_double(e.x()), CGAL::to_double(e.y()), CGAL::to_double(e.z())};
}

// The cells of `dt` in storage order, and per cell its circumcenter (the Voronoi vertex;
// unset for an infinite cell) and whether it is infinite. Each circumcenter is computed from
// the corners in lexicographic order, so it does not depend on the cell's vertex order: in
// parallel, except the flat cells, whose exact construction runs after, in one thread.
struct CellCenters {
  std::vector<Delaunay::Cell_handle> cells;
  std::vector<Vec3> centers;
  std::vector<char> infinite;
};

inline CellCenters cell_centers(const Delaunay& dt) {
  CellCenters out;
  out.cells.reserve(dt.number_of_cells());
  for (const Delaunay::Cell_handle c : dt.all_cell_handles()) out.cells.push_back(c);
  const std::size_t n = out.cells.size();
  out.centers.resize(n);
  out.infinite.assign(n, 0);
  std::vector<char> flat(n, 0);
  const auto corners = [&](std::size_t i) {
    std::array<Vec3, 4> q;
    for (int k = 0; k < 4; ++k) q[static_cast<std::size_t>(k)] = to_vec3(out.cells[i]->vertex(k)->point());
    std::sort(q.begin(), q.end(), lex_less);
    return q;
  };
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, 4096),
                    [&](const tbb::blocked_range<std::size_t>& range) {
                      for (std::size_t i = range.begin(); i < range.end(); ++i) {
                        if (dt.is_infinite(out.cells[i])) {
                          out.infinite[i] = 1;
                        } else if (!inexact_circumcenter(corners(i), out.centers[i])) {
                          flat[i] = 1;
                        }
                      }
                    });
  const ToExact to_exact;
  for (std::size_t i = 0; i < n; ++i) {
    if (flat[i] != 0) out.centers[i] = circumcenter(corners(i), to_exact);
  }
  return out;
}

}  // namespace hpdsmt::delaunay_detail
