// SPDX-License-Identifier: GPL-3.0-or-later
#include "hpdsmt/extract/distance_search.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <mutex>
#include <optional>

#include "front_search.h"
#include "hpdsmt/extract/extractor.h"
#include "hpdsmt/extract/filter.h"
#include "hpdsmt/geometry/aabb_tree.h"
#include "hpdsmt/geometry/closest_point.h"
#include "hpdsmt/mesh/exceptions.h"

namespace hpdsmt {

using front_search::FrontDistance;
using front_search::Measures;
using front_search::MovingFront;

namespace {

constexpr std::uint32_t none = std::numeric_limits<std::uint32_t>::max();

std::vector<std::uint8_t> uniform_applied(const MtGraph& graph, std::size_t triangles, UniformFront& u) {
  u = uniform_front_for_budget(graph, triangles);
  ExtractionFilter filter;
  filter.uniform_radius = u.radius;
  return extract_static(graph, filter).applied;
}

// One search from the start front of options.start_factor (search_front_distance validates).
// The triangles' shapes and the fixed-sample distance (with the distances of the MT triangles'
// own samples it has computed so far) serve every start.
DistanceSearchResult search_from_start(const MtGraph& graph, const TriangleSoup& reference,
                                       const DistanceSearchOptions& options,
                                       const front_search::TriangleShapes& shapes, FrontDistance& distances);

}  // namespace

DistanceSearchResult search_front_distance(const MtGraph& graph, const TriangleSoup& reference,
                                           const DistanceSearchOptions& options) {
  if (options.triangles == 0) throw InvalidArgument("distance search: the triangle budget is 0");
  if (!(options.tolerance >= 0.0 && options.tolerance < 1.0)) {
    throw InvalidArgument("distance search: the tolerance must be in [0, 1)");
  }
  if (!(options.start_factor >= 1.0 && options.start_factor <= 1000.0)) {
    throw InvalidArgument("distance search: the start factor must be in [1, 1000]");
  }
  if (!std::isnan(options.min_angle) && !(options.min_angle >= 0.0 && options.min_angle <= 60.0)) {
    throw InvalidArgument("distance search: the minimum angle must be in [0, 60] degrees");
  }
  if (!std::isnan(options.max_aspect) && !(options.max_aspect >= 1.0 && std::isfinite(options.max_aspect))) {
    throw InvalidArgument("distance search: the maximum aspect ratio must be at least 1");
  }
  for (const double f : options.other_start_factors) {
    if (!(f >= 1.0 && f <= 1000.0)) {
      throw InvalidArgument("distance search: the start factors must be in [1, 1000]");
    }
  }
  const front_search::TriangleShapes shapes = front_search::triangle_shapes(graph.mt());
  FrontDistance distances(graph.mt(), reference, options.hausdorff);
  DistanceSearchResult result = search_from_start(graph, reference, options, shapes, distances);
  result.start_factor = options.start_factor;
  // No front in range with the shape kept, or only fronts farther than the uniform one (a
  // floor asked for that the start front's triangles are far from: the coarsening keeps or
  // improves the shape only where it coarsens, and a triangle below the floor that it never
  // removes keeps every front below it): the other start fronts, in order, until one does as
  // well as that; the result is the closest front in range that any of them found.
  const auto good = [](const DistanceSearchResult& r) {
    return r.in_range && r.end.hausdorff <= r.uniform.hausdorff;
  };
  std::size_t tries = 0, moves = result.moves_evaluated;
  for (std::size_t i = 0; !good(result) && i < options.other_start_factors.size(); ++i) {
    const double f = options.other_start_factors[i];
    if (f == options.start_factor) continue;
    DistanceSearchOptions other = options;
    other.start_factor = f;
    DistanceSearchResult again = search_from_start(graph, reference, other, shapes, distances);
    ++tries;
    moves += again.moves_evaluated;
    if (again.in_range && (!result.in_range || again.end.hausdorff < result.end.hausdorff)) {
      again.start_factor = f;
      result = std::move(again);
    }
  }
  result.start_tries = tries;
  result.moves_evaluated = moves;
  return result;
}

namespace {

DistanceSearchResult search_from_start(const MtGraph& graph, const TriangleSoup& reference,
                                       const DistanceSearchOptions& options,
                                       const front_search::TriangleShapes& shapes, FrontDistance& distances) {
  const MultiTriangulation& mt = graph.mt();
  const std::vector<double>& angle = shapes.angle;
  const std::vector<double>& aspect = shapes.aspect;

  const std::size_t n = options.triangles;
  const front_search::CountRange range = front_search::count_range(n, options.tolerance);
  const std::size_t lo = range.lo;
  const auto in_range = [&](std::size_t c) { return range.contains(c); };

  DistanceSearchResult result;

  // The uniform front closest to N: the shape floor, and the result unless a better one is found.
  UniformFront u;
  const std::vector<std::uint8_t> uniform = uniform_applied(graph, n, u);
  Measures floor;
  {
    const MovingFront f(graph, uniform, angle, aspect);
    floor = f.measures();
    const double h = distances.measure(f.triangles()).value;
    result.uniform = {floor.triangles, floor.min_angle, floor.max_aspect, h};
  }
  if (!std::isnan(options.min_angle)) floor.min_angle = options.min_angle;
  if (!std::isnan(options.max_aspect)) floor.max_aspect = options.max_aspect;
  result.min_angle = floor.min_angle;
  result.max_aspect = floor.max_aspect;
  result.applied = uniform;
  result.end = result.uniform;
  result.in_range = in_range(result.uniform.triangles) && result.uniform.min_angle_deg >= floor.min_angle &&
                    result.uniform.max_aspect <= floor.max_aspect;
  double best = result.in_range ? result.uniform.hausdorff : std::numeric_limits<double>::infinity();

  UniformFront s;
  std::vector<std::uint8_t> start_applied = uniform_applied(
      graph, static_cast<std::size_t>(std::llround(options.start_factor * static_cast<double>(n))), s);
  if (s.triangles < u.triangles) start_applied = uniform;
  if (options.shape_first && s.triangles > u.triangles) {
    // Better triangles to start from: the shape search at the start's budget (its count
    // within the default tolerance of it, its distance no larger).
    ShapeSearchOptions shape;
    shape.triangles = s.triangles;
    shape.hausdorff = options.hausdorff;
    start_applied = search_front_shape(graph, start_applied, reference, shape).applied;
  }
  MovingFront front(graph, start_applied, angle, aspect);

  const std::vector<Vec3>& points = distances.reference_samples();
  std::vector<std::uint32_t> local(mt.triangles.size(), none);  // MT triangle -> its face in the front mesh
  std::vector<std::uint32_t> owner(points.size());              // the front face nearest to each point
  std::vector<double> owner_d2(points.size());
  const auto tri_d2 = [&](const Vec3& q, std::uint32_t t) {
    const auto& v = mt.triangles[t].vertices;
    return closest_point_on_triangle(q, mt.samples[v[0]].position, mt.samples[v[1]].position,
                                     mt.samples[v[2]].position)
        .squared_distance;
  };
  const std::size_t start_count = front.measures().triangles;

  for (bool first = true;; first = false) {
    const Measures cur = front.measures();
    const std::vector<std::uint32_t> tris = front.triangles();
    const FrontMesh mesh = front_mesh(mt, tris);
    const TriangleAabbTree tree(mesh.mesh);
    const auto nf = static_cast<std::uint32_t>(mesh.face_triangle.size());
    for (std::uint32_t j = 0; j < nf; ++j) local[mesh.face_triangle[j]] = j;
    // The front's distance: each face's own samples to the reference, each reference point
    // to the front.
    std::vector<double> face_h(nf);
    distances.fill(mesh.face_triangle);
    for (std::uint32_t j = 0; j < nf; ++j) face_h[j] = distances.known_distance(mesh.face_triangle[j]);
    tbb::parallel_for(std::size_t{0}, points.size(), [&](std::size_t i) {
      const ClosestHit hit = tree.closest_point(points[i]);
      owner[i] = hit.face;
      owner_d2[i] = hit.squared_distance;
    });
    double h = 0.0;
    for (const double d : face_h) h = std::max(h, d);
    for (const double d2 : owner_d2) h = std::max(h, std::sqrt(d2));
    if (first) result.start = {cur.triangles, cur.min_angle, cur.max_aspect, h};
    const bool shape_kept = cur.min_angle >= floor.min_angle && cur.max_aspect <= floor.max_aspect;
    // (Equal distances: the count nearer N; several fronts on the way often share the farthest
    // point.)
    const auto gap = [&](std::size_t c) { return c > n ? c - n : n - c; };
    if (in_range(cur.triangles) && shape_kept &&
        (h < best || (h == best && result.in_range && gap(cur.triangles) < gap(result.end.triangles)))) {
      best = h;
      result.applied = front.applied();
      result.end = {cur.triangles, cur.min_angle, cur.max_aspect, h};
      result.in_range = true;
    }
    if (cur.triangles <= lo) break;

    // The reference points by face (CSR), the faces and points by distance, largest first.
    std::vector<std::uint32_t> first_point(nf + 1, 0);
    for (const std::uint32_t f : owner) ++first_point[f + 1];
    for (std::uint32_t j = 0; j < nf; ++j) first_point[j + 1] += first_point[j];
    std::vector<std::uint32_t> owned(points.size());
    {
      std::vector<std::uint32_t> at(first_point.begin(), first_point.end() - 1);
      for (std::uint32_t i = 0; i < points.size(); ++i) owned[at[owner[i]]++] = i;
    }
    std::vector<std::uint32_t> faces_by_h(nf);
    for (std::uint32_t j = 0; j < nf; ++j) faces_by_h[j] = j;
    std::stable_sort(faces_by_h.begin(), faces_by_h.end(),
                     [&](std::uint32_t a, std::uint32_t b) { return face_h[a] > face_h[b]; });
    std::vector<std::uint32_t> points_by_d(points.size());
    for (std::uint32_t i = 0; i < points.size(); ++i) points_by_d[i] = i;
    std::stable_sort(points_by_d.begin(), points_by_d.end(),
                     [&](std::uint32_t a, std::uint32_t b) { return owner_d2[a] > owner_d2[b]; });

    // Candidates: the destroyers of the front's triangles.
    std::vector<std::uint32_t> candidates;
    for (const std::uint32_t t : tris) {
      if (mt.triangles[t].destroyer != graph.drain()) candidates.push_back(mt.triangles[t].destroyer);
    }
    std::sort(candidates.begin(), candidates.end());
    candidates.erase(std::unique(candidates.begin(), candidates.end()), candidates.end());

    // The moves allowed, with the faces each removes and the triangles it adds (one by one:
    // the front moves), then their distances (in parallel: the front, its tree and the
    // triangles' samples are only read), then the choice (in candidate order).
    struct Move {
      std::uint32_t node;
      std::size_t triangles;
      std::vector<std::uint32_t> removed;  // faces of the front mesh, ascending
      std::vector<std::uint32_t> joined;   // MT triangles
    };
    std::vector<Move> moves;
    // A move may not make the shape worse than both the floor and the current front: from a
    // start worse shaped than the floor, the fronts climb back to it as they coarsen.
    const double angle_floor = std::min(floor.min_angle, cur.min_angle);
    const double aspect_ceiling = std::max(floor.max_aspect, cur.max_aspect);
    for (const std::uint32_t c : candidates) {
      const MovingFront::Mark mark = front.mark();
      front.apply({c, true});
      const Measures m = front.measures();
      if (m.triangles < cur.triangles && m.min_angle >= angle_floor && m.max_aspect <= aspect_ceiling) {
        Move mv{c, m.triangles, {}, {}};
        for (const std::uint32_t x : front.flipped_since(mark)) {
          for (const std::uint32_t t : graph.floor(x)) {
            if (local[t] != none && !front.alive(t)) mv.removed.push_back(local[t]);
          }
        }
        std::sort(mv.removed.begin(), mv.removed.end());
        mv.removed.erase(std::unique(mv.removed.begin(), mv.removed.end()), mv.removed.end());
        for (const std::uint32_t t : front.joined_since(mark)) {
          if (front.alive(t)) mv.joined.push_back(t);
        }
        moves.push_back(std::move(mv));
      }
      front.undo(mark);
    }
    result.moves_evaluated += moves.size();
    {
      std::vector<std::uint32_t> fresh;
      for (const Move& mv : moves) fresh.insert(fresh.end(), mv.joined.begin(), mv.joined.end());
      distances.fill(fresh);
    }
    // The choice is the least (distance, count, candidate order). Its distance bounds the
    // others from above: a move whose distance is already known to be no better (a part of it,
    // a lower bound, gives a larger triple) is dropped before the rest is computed. The triples
    // are total, so the choice is the same whatever the order the moves finish in.
    struct Choice {
      double h = std::numeric_limits<double>::infinity();
      std::size_t triangles = std::numeric_limits<std::size_t>::max();
      std::size_t index = std::numeric_limits<std::size_t>::max();
    };
    const auto precedes = [](double d, std::size_t triangles, std::size_t index, const Choice& c) {
      return d < c.h ||
             (d == c.h && (triangles < c.triangles || (triangles == c.triangles && index < c.index)));
    };
    Choice best_move;
    std::mutex best_mutex;
    const auto best_now = [&] {
      const std::lock_guard<std::mutex> lock(best_mutex);
      return best_move;
    };
    tbb::parallel_for(std::size_t{0}, moves.size(), [&](std::size_t k) {
      const Move& mv = moves[k];
      const auto gone = [&](std::uint32_t f) {
        return std::binary_search(mv.removed.begin(), mv.removed.end(), f);
      };
      // Exactly for the samples fixed: the new triangles' own distances, the largest of the faces
      // kept, the largest of the points of the faces kept, the points of the faces removed
      // against the new triangles and the faces kept near them.
      double hc = 0.0;
      for (const std::uint32_t t : mv.joined) hc = std::max(hc, distances.known_distance(t));
      for (const std::uint32_t j : faces_by_h) {
        if (!gone(j)) {
          hc = std::max(hc, face_h[j]);
          break;
        }
      }
      double r2 = 0.0;
      for (const std::uint32_t i : points_by_d) {
        if (!gone(owner[i])) {
          r2 = std::max(r2, owner_d2[i]);
          break;
        }
      }
      Choice bound = best_now();
      if (!precedes(std::max(hc, std::sqrt(r2)), mv.triangles, k, bound)) return;
      for (const std::uint32_t j : mv.removed) {
        for (std::uint32_t i = first_point[j]; i < first_point[j + 1]; ++i) {
          const Vec3& q = points[owned[i]];
          double b = std::numeric_limits<double>::infinity();
          for (const std::uint32_t t : mv.joined) b = std::min(b, tri_d2(q, t));
          tree.for_each_triangle_in_ball(q, std::sqrt(b), [&](std::uint32_t f) {
            if (!gone(f)) b = std::min(b, tri_d2(q, mesh.face_triangle[f]));
          });
          if (b > r2) {
            r2 = b;
            if (!precedes(std::max(hc, std::sqrt(r2)), mv.triangles, k, bound)) {
              bound = best_now();  // (it may have moved on since)
              if (!precedes(std::max(hc, std::sqrt(r2)), mv.triangles, k, bound)) return;
            }
          }
        }
      }
      const double move_h = std::max(hc, std::sqrt(r2));
      const std::lock_guard<std::mutex> lock(best_mutex);
      if (precedes(move_h, mv.triangles, k, best_move)) best_move = {move_h, mv.triangles, k};
    });
    std::optional<std::uint32_t> chosen;
    std::size_t chosen_count = 0;
    if (best_move.index < moves.size()) {
      chosen = moves[best_move.index].node;
      chosen_count = moves[best_move.index].triangles;
    }
    for (const std::uint32_t t : mesh.face_triangle) local[t] = none;
    if (!chosen) break;
    front.apply({*chosen, true});
    front.rebase();
    ++result.steps;
    const double span = static_cast<double>(start_count > lo ? start_count - lo : 1);
    report_progress(
        options.progress, "distance search",
        std::clamp(static_cast<double>(start_count - std::min(start_count, chosen_count)) / span, 0.0, 1.0));
  }
  // Polish: the coarsening may have gone one step too far near the farthest point. From the
  // result, put back one of the samples nearest to it (applied nodes, by distance over radius:
  // a coarse sample near it first) when that lowers the distance and keeps the count in range
  // and the shape at least the floor; repeat while it does.
  if (result.in_range && options.polish_tries > 0) {
    MovingFront f(graph, result.applied, angle, aspect);
    front_search::Distance current = distances.measure(f.triangles());
    for (std::size_t round = 0; round < options.polish_rounds; ++round) {
      const std::vector<std::uint32_t> near =
          front_search::nearest_applied(graph, f.applied(), current.farthest, 8 * options.polish_tries);
      std::size_t tried = 0;
      std::optional<std::pair<std::uint32_t, front_search::Distance>> better;
      for (std::size_t i = 0; i < near.size() && tried < options.polish_tries; ++i) {
        const MovingFront::Mark mark = f.mark();
        f.apply({near[i], false});
        const Measures m = f.measures();
        if (in_range(m.triangles) && m.min_angle >= floor.min_angle && m.max_aspect <= floor.max_aspect) {
          ++tried;
          ++result.moves_evaluated;
          const front_search::Distance d = distances.measure(f.triangles());
          if (d.value < (better ? better->second.value : current.value)) better = std::pair{near[i], d};
        }
        f.undo(mark);
      }
      if (!better) break;
      f.apply({better->first, false});
      f.rebase();
      current = better->second;
      const Measures m = f.measures();
      result.applied = f.applied();
      result.end = {m.triangles, m.min_angle, m.max_aspect, current.value};
      ++result.polish_steps;
    }
  }
  report_progress(options.progress, "distance search", 1.0);
  return result;
}

}  // namespace

}  // namespace hpdsmt
