// SPDX-License-Identifier: GPL-3.0-or-later
#include "hpdsmt/sampling/poisson_disk.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <memory>
#include <numeric>
#include <sstream>
#include <tuple>

#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>

#include "hpdsmt/mesh/exceptions.h"
#include "hpdsmt/sampling/local_feature_size.h"
#include "hpdsmt/sampling/localized_neighborhood.h"
#include "hpdsmt/sampling/misplaced_pairs.h"
#include "hpdsmt/util/random.h"
#include "sampling/point_grid.h"

namespace hpdsmt {

namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

// A sub-triangle of a face, by the barycentric (u, v) of its corners.
struct Fragment {
  std::uint32_t face;
  std::uint32_t depth;
  std::array<double, 3> u;
  std::array<double, 3> v;
  // Size of the face's ball list when the fragment was last found uncovered: the balls of a
  // face only grow within a level, so an unchanged list means it is still uncovered.
  std::uint32_t checked = 0;
};

// A registered neighbourhood: the sample and its position, kept with the face's list so the
// coverage tests read contiguous memory.
struct Ball {
  Vec3 p;
  std::uint32_t id;
};

struct FaceGeometry {
  Vec3 a, ab, ac;
  double area;
};

class LevelSampler {
 public:
  LevelSampler(const TriangleMesh& mesh, std::vector<Sample>& samples,
               std::vector<std::vector<std::uint32_t>>& samples_in_face, const std::vector<FaceGeometry>& geometry,
               const SamplingOptions& options)
      : mesh_(mesh),
        samples_(samples),
        samples_in_face_(samples_in_face),
        geometry_(geometry),
        options_(options),
        adjacency_(std::make_shared<const FaceAdjacency>(mesh)),
        query_(mesh, adjacency_),
        queries_([this] { return NeighborhoodQuery(mesh_, adjacency_); }),
        disks_(mesh.n_faces()) {}

  [[nodiscard]] const std::shared_ptr<const FaceAdjacency>& adjacency() const { return adjacency_; }

  SamplingLevel run(std::uint32_t level, double radius, std::uint32_t n_levels) {
    const auto t0 = Clock::now();
    SamplingLevel info;
    info.level = level;
    info.radius = radius;
    radius_ = radius;
    radius2_ = radius * radius;
    blocked_cover_ = 0.0;
    Random rng(options_.seed, level);

    for (auto& d : disks_) d.clear();
    pos_.resize(samples_.size());
    for (std::size_t s = 0; s < samples_.size(); ++s) pos_[s] = samples_[s].position;
    register_all_disks();

    // The faces no single ball covers, found in parallel by fixed chunks kept in order.
    std::vector<Fragment> fragments;
    {
      const std::uint32_t nf = mesh_.n_faces();
      constexpr std::uint32_t chunk = 4096;
      const std::uint32_t n_chunks = (nf + chunk - 1) / chunk;
      std::vector<std::vector<Fragment>> open(n_chunks);
      tbb::parallel_for(std::uint32_t{0}, n_chunks, [&](std::uint32_t c) {
        for (std::uint32_t f = c * chunk; f < std::min(nf, (c + 1) * chunk); ++f) {
          Fragment frag{f, 0, {0.0, 1.0, 0.0}, {0.0, 0.0, 1.0}};
          if (!covered(frag)) {
            frag.checked = static_cast<std::uint32_t>(disks_[f].size());
            open[c].push_back(frag);
          }
        }
      });
      for (const auto& part : open) fragments.insert(fragments.end(), part.begin(), part.end());
    }

    const std::size_t before = samples_.size();
    std::vector<double> cumulative;
    std::vector<Fragment> next;
    while (!fragments.empty()) {
      // Dart throwing, area-weighted over the remaining fragments.
      cumulative.resize(fragments.size());
      double total = 0.0;
      // Darts go only into fragments small against r: the voids of a level are thin rings
      // (about (1 - c) r wide) around the previous level's disks, so a dart in a large
      // fragment nearly always lands on covered ground; large fragments are split first.
      const double small2 = 0.0625 * radius2_;
      std::size_t dart_fragments = 0;
      for (std::size_t i = 0; i < fragments.size(); ++i) {
        if (fragment_longest_edge2(fragments[i]) <= small2) {
          total += fragment_area(fragments[i]);
          ++dart_fragments;
        }
        cumulative[i] = total;
      }
      const std::size_t darts = total > 0.0 ? dart_fragments : 0;
      for (std::size_t k = 0; k < darts; ++k) {
        const double pick = rng.uniform() * total;
        const std::size_t i = std::min<std::size_t>(
            static_cast<std::size_t>(std::upper_bound(cumulative.begin(), cumulative.end(), pick) -
                                     cumulative.begin()),
            fragments.size() - 1);
        const Fragment& frag = fragments[i];
        double r1 = rng.uniform();
        double r2 = rng.uniform();
        if (r1 + r2 > 1.0) {
          r1 = 1.0 - r1;
          r2 = 1.0 - r2;
        }
        const double u = frag.u[0] + r1 * (frag.u[1] - frag.u[0]) + r2 * (frag.u[2] - frag.u[0]);
        const double v = frag.v[0] + r1 * (frag.v[1] - frag.v[0]) + r2 * (frag.v[2] - frag.v[0]);
        ++info.darts;
        if (!try_insert(SurfacePoint{frag.face, u, v}, level, info)) ++info.rejected_darts;
      }
      // Void refinement: drop covered fragments, split the others.
      ++info.rounds;
      info.fragments += fragments.size();
      next.clear();
      for (const Fragment& frag : fragments) {
        if (frag.checked != disks_[frag.face].size() && covered(frag)) continue;
        if (static_cast<int>(frag.depth) >= options_.max_fragment_depth) {
          if (blocked(frag, true)) {
            ++info.blocked_fragments;
          } else {
            ++info.unresolved_fragments;
          }
          continue;
        }
        if (frag.depth >= 2 && blocked(frag, false)) {
          ++info.blocked_fragments;
          ++info.asymmetric_rejections;
          continue;
        }
        const double mu[3] = {0.5 * (frag.u[0] + frag.u[1]), 0.5 * (frag.u[1] + frag.u[2]),
                              0.5 * (frag.u[2] + frag.u[0])};
        const double mv[3] = {0.5 * (frag.v[0] + frag.v[1]), 0.5 * (frag.v[1] + frag.v[2]),
                              0.5 * (frag.v[2] + frag.v[0])};
        const std::uint32_t d = frag.depth + 1;
        Fragment children[4] = {
            {frag.face, d, {frag.u[0], mu[0], mu[2]}, {frag.v[0], mv[0], mv[2]}},
            {frag.face, d, {mu[0], frag.u[1], mu[1]}, {mv[0], frag.v[1], mv[1]}},
            {frag.face, d, {mu[2], mu[1], frag.u[2]}, {mv[2], mv[1], frag.v[2]}},
            {frag.face, d, {mu[0], mu[1], mu[2]}, {mv[0], mv[1], mv[2]}},
        };
        for (Fragment& c : children) {
          if (!covered(c)) {
            c.checked = static_cast<std::uint32_t>(disks_[c.face].size());
            next.push_back(c);
          }
        }
      }
      fragments.swap(next);
      report_progress(options_.progress, "sampling",
                      (static_cast<double>(level - 1) + 0.5) / static_cast<double>(n_levels));
    }
    info.covering_radius = std::max(radius, blocked_cover_);
    info.total = samples_.size();
    info.added = samples_.size() - before;
    info.seconds = seconds_since(t0);
    return info;
  }

 private:
  Vec3 point(std::uint32_t face, double u, double v) const {
    const FaceGeometry& g = geometry_[face];
    return g.a + g.ab * u + g.ac * v;
  }

  double fragment_longest_edge2(const Fragment& f) const {
    const Vec3 c0 = point(f.face, f.u[0], f.v[0]);
    const Vec3 c1 = point(f.face, f.u[1], f.v[1]);
    const Vec3 c2 = point(f.face, f.u[2], f.v[2]);
    return std::max({squared_distance(c0, c1), squared_distance(c1, c2), squared_distance(c2, c0)});
  }

  double fragment_area(const Fragment& f) const {
    const double det = (f.u[1] - f.u[0]) * (f.v[2] - f.v[0]) - (f.u[2] - f.u[0]) * (f.v[1] - f.v[0]);
    return std::abs(det) * geometry_[f.face].area;
  }

  // The neighbourhoods of all current samples, flooded in parallel by fixed chunks and
  // merged in chunk order, so every face's list is in sample order whatever the scheduling.
  void register_all_disks() {
    const auto n = static_cast<std::uint32_t>(samples_.size());
    constexpr std::uint32_t chunk = 512;
    const std::uint32_t n_chunks = (n + chunk - 1) / chunk;
    std::vector<std::vector<std::pair<std::uint32_t, std::uint32_t>>> found(n_chunks);
    tbb::parallel_for(std::uint32_t{0}, n_chunks, [&](std::uint32_t c) {
      NeighborhoodQuery& query = queries_.local();
      auto& out = found[c];
      for (std::uint32_t s = c * chunk; s < std::min(n, (c + 1) * chunk); ++s) {
        const Sample& smp = samples_[s];
        for (std::uint32_t g : query.faces_within(smp.position, smp.where.face, radius_)) out.emplace_back(g, s);
      }
    });
    for (const auto& out : found) {
      for (const auto& [g, s] : out) disks_[g].push_back({pos_[s], s});
    }
  }

  // True when the open balls of the samples whose neighbourhood reaches the face cover the
  // whole fragment. All balls of a level have the radius r, so their union is the union over
  // i of (ball i ∩ Voronoi cell i of the centres): the fragment is covered exactly when, for
  // every i, the part of the fragment closer to centre i than to the other centres (a convex
  // polygon: the triangle clipped by the bisector planes) lies in ball i, i.e. its vertices
  // do. One ball holding the three corners is the quick case.
  bool covered(const Fragment& f) const {
    const Vec3 c0 = point(f.face, f.u[0], f.v[0]);
    const Vec3 c1 = point(f.face, f.u[1], f.v[1]);
    const Vec3 c2 = point(f.face, f.u[2], f.v[2]);
    const std::vector<Ball>& all_balls = disks_[f.face];
    bool held0 = false;
    bool held1 = false;
    bool held2 = false;
    for (const Ball& ball : all_balls) {
      const Vec3& p = ball.p;
      const bool in0 = squared_distance(p, c0) < radius2_;
      const bool in1 = squared_distance(p, c1) < radius2_;
      const bool in2 = squared_distance(p, c2) < radius2_;
      if (in0 && in1 && in2) return true;
      held0 = held0 || in0;
      held1 = held1 || in1;
      held2 = held2 || in2;
    }
    // A corner in no ball is an uncovered point (this also settles fewer than two balls).
    if (!(held0 && held1 && held2)) return false;
    // Only the balls meeting the fragment matter: dropping a ball that holds no point of
    // the fragment leaves the union over the fragment unchanged. A ball whose centre is at
    // least r + R from the centroid (R: the fragment's circumradius about it) holds none.
    const Vec3 mid = (c0 + c1 + c2) * (1.0 / 3.0);
    const double big_r =
        std::sqrt(std::max({squared_distance(mid, c0), squared_distance(mid, c1), squared_distance(mid, c2)}));
    const double reach = (radius_ + big_r) * (1.0 + 1e-9);
    const double reach2 = reach * reach;
    constexpr std::size_t max_vertices = 40;
    std::array<Vec3, max_vertices> balls;
    std::size_t n_balls = 0;
    bool held_m = false;
    for (const Ball& ball : all_balls) {
      const double d2 = squared_distance(ball.p, mid);
      if (!(d2 < reach2)) continue;
      held_m = held_m || d2 < radius2_;
      if (n_balls + 3 >= max_vertices) return false;  // never seen; fall back to splitting
      balls[n_balls++] = ball.p;
    }
    if (!held_m) return false;  // the centroid is an uncovered point
    // So is an edge midpoint in no ball: cheap to rule out before the clipping.
    {
      const Vec3 m01 = (c0 + c1) * 0.5;
      const Vec3 m12 = (c1 + c2) * 0.5;
      const Vec3 m20 = (c2 + c0) * 0.5;
      bool h01 = false;
      bool h12 = false;
      bool h20 = false;
      for (std::size_t bi = 0; bi < n_balls; ++bi) {
        h01 = h01 || squared_distance(balls[bi], m01) < radius2_;
        h12 = h12 || squared_distance(balls[bi], m12) < radius2_;
        h20 = h20 || squared_distance(balls[bi], m20) < radius2_;
      }
      if (!(h01 && h12 && h20)) return false;
    }
    std::array<Vec3, max_vertices> poly;
    std::array<Vec3, max_vertices> clipped;
    std::array<std::pair<double, std::uint32_t>, max_vertices> order;
    for (std::size_t bi = 0; bi < n_balls; ++bi) {
      const Vec3& xi = balls[bi];
      // The other centres by distance to xi: the nearest bisectors cut the most, so the
      // clipped polygon soon lies in ball i (clipping only shrinks it) or vanishes.
      std::size_t n_order = 0;
      for (std::size_t bj = 0; bj < n_balls; ++bj) {
        if (bj == bi) continue;
        order[n_order++] = {squared_distance(balls[bj], xi), static_cast<std::uint32_t>(bj)};
      }
      std::sort(order.begin(), order.begin() + static_cast<std::ptrdiff_t>(n_order));
      std::size_t n = 3;
      poly[0] = c0;
      poly[1] = c1;
      poly[2] = c2;
      bool inside = false;
      for (std::size_t oj = 0; oj < n_order && n > 0; ++oj) {
        const Vec3& xj = balls[order[oj].second];
        // Keep |x - xi|^2 <= |x - xj|^2, i.e. 2 x.(xj - xi) <= |xj|^2 - |xi|^2.
        const Vec3 normal = (xj - xi) * 2.0;
        const double offset = squared_norm(xj) - squared_norm(xi);
        std::size_t m = 0;
        bool cut = false;
        for (std::size_t k = 0; k < n; ++k) {
          const Vec3& a = poly[k];
          const Vec3& b = poly[(k + 1) % n];
          const double da = dot(a, normal) - offset;
          const double db = dot(b, normal) - offset;
          if (da <= 0.0) {
            clipped[m++] = a;
          } else {
            cut = true;
          }
          if ((da < 0.0 && db > 0.0) || (da > 0.0 && db < 0.0)) clipped[m++] = a + (b - a) * (da / (da - db));
        }
        if (!cut) continue;  // the polygon is unchanged
        n = m;
        std::copy_n(clipped.begin(), n, poly.begin());
        inside = true;
        for (std::size_t k = 0; k < n && inside; ++k) inside = squared_distance(poly[k], xi) < radius2_;
        if (inside) break;  // further clipping keeps it inside ball i
      }
      if (inside) continue;
      for (std::size_t k = 0; k < n; ++k) {
        if (!(squared_distance(poly[k], xi) < radius2_)) return false;
      }
    }
    return true;
  }

  std::uint32_t disk_holding(std::uint32_t face, const Vec3& x) const {
    for (const Ball& ball : disks_[face]) {
      if (squared_distance(ball.p, x) < radius2_) return ball.id;
    }
    return Vertex::invalid_index;
  }

  // A sample inside N_r(x), or invalid when x could take a sample.
  std::uint32_t blocking_sample(std::uint32_t face, const Vec3& x) {
    for (std::uint32_t g : query_.faces_within(x, face, radius_)) {
      for (std::uint32_t s : samples_in_face_[g]) {
        if (squared_distance(samples_[s].position, x) < radius2_) return s;
      }
    }
    return Vertex::invalid_index;
  }

  // When the radius exceeds the local feature size, N_r is not symmetric: a point x may lie
  // in no sample's neighbourhood while its own neighbourhood holds a sample t (two sides of
  // a thin part near its rim). No sample can ever go there, so such a region stays out of
  // N_r of the level. A fragment whose corners and centre all conflict, at least one this
  // way, is dropped (as is a fragment at the depth limit), and the level's covering radius
  // grows to a certified bound for it: for a candidate sample t, every x of the fragment has
  // localized distance max(enter_t(face), |t - x|) <= max(enter_t(face), max over corners
  // |t - corner|), the distance being convex; the best candidate gives the bound. It is the
  // beta that the next level's graded prefixes get.
  bool blocked(const Fragment& f, bool at_depth_limit) {
    const double cu = (f.u[0] + f.u[1] + f.u[2]) / 3.0;
    const double cv = (f.v[0] + f.v[1] + f.v[2]) / 3.0;
    const std::array<std::pair<double, double>, 4> probes = {
        {{f.u[0], f.v[0]}, {f.u[1], f.v[1]}, {f.u[2], f.v[2]}, {cu, cv}}};
    std::array<std::uint32_t, 8> candidates{};
    std::size_t n_candidates = 0;
    bool asymmetric = false;
    for (const auto& [u, v] : probes) {
      const Vec3 x = point(f.face, u, v);
      const std::uint32_t holder = disk_holding(f.face, x);
      if (holder != Vertex::invalid_index) {
        candidates[n_candidates++] = holder;
        continue;
      }
      const std::uint32_t t = blocking_sample(f.face, x);
      if (t == Vertex::invalid_index) {
        if (!at_depth_limit) return false;  // a dart may still go there
        continue;
      }
      candidates[n_candidates++] = t;
      asymmetric = true;
    }
    if ((!asymmetric && !at_depth_limit) || n_candidates == 0) return false;
    const std::array<Vec3, 3> corners = {point(f.face, f.u[0], f.v[0]), point(f.face, f.u[1], f.v[1]),
                                         point(f.face, f.u[2], f.v[2])};
    double best = std::numeric_limits<double>::infinity();
    for (std::size_t i = 0; i < n_candidates; ++i) {
      const Sample& s = samples_[candidates[i]];
      double far = 0.0;
      for (const Vec3& c : corners) far = std::max(far, distance(s.position, c));
      if (far >= best) continue;
      for (const auto& [g, enter] : query_.entry_radii(s.position, s.where.face, std::min(best, 4.0 * radius_))) {
        if (g == f.face) {
          best = std::min(best, std::max(enter, far));
          break;
        }
      }
    }
    if (!std::isfinite(best)) return false;
    // A hair above the bound: the neighbourhoods are open balls.
    blocked_cover_ = std::max(blocked_cover_, best * (1.0 + 1e-12));
    return true;
  }

  bool try_insert(const SurfacePoint& where, std::uint32_t level, SamplingLevel& info) {
    const Vec3 q = point(where.face, where.u, where.v);
    // q must lie in no existing sample's neighbourhood ...
    for (const Ball& ball : disks_[where.face]) {
      if (squared_distance(ball.p, q) < radius2_) return false;
    }
    // ... and its own neighbourhood must hold no sample.
    const std::vector<std::uint32_t>& reach = query_.faces_within(q, where.face, radius_);
    for (std::uint32_t g : reach) {
      for (std::uint32_t s : samples_in_face_[g]) {
        if (squared_distance(pos_[s], q) < radius2_) {
          ++info.asymmetric_rejections;
          return false;
        }
      }
    }
    const auto id = static_cast<std::uint32_t>(samples_.size());
    Sample smp;
    smp.where = where;
    smp.position = q;
    smp.level = level;
    smp.radius = radius_;
    samples_.push_back(smp);
    pos_.push_back(q);
    samples_in_face_[where.face].push_back(id);
    for (std::uint32_t g : reach) disks_[g].push_back({q, id});
    return true;
  }

  const TriangleMesh& mesh_;
  std::vector<Sample>& samples_;
  std::vector<std::vector<std::uint32_t>>& samples_in_face_;
  const std::vector<FaceGeometry>& geometry_;
  const SamplingOptions& options_;
  std::shared_ptr<const FaceAdjacency> adjacency_;
  NeighborhoodQuery query_;
  tbb::enumerable_thread_specific<NeighborhoodQuery> queries_;
  std::vector<std::vector<Ball>> disks_;
  std::vector<Vec3> pos_;  // samples_[s].position, contiguous
  double radius_ = 0.0;
  double radius2_ = 0.0;
  double blocked_cover_ = 0.0;
};

// Orders the new samples [begin, end) of one level by the inflating-neighbourhood process
// of §6.3 and sets their alpha. Returns the permutation (indices into samples) in graded
// order and counts the samples no conflict removed (alpha set to the limit).
std::vector<std::uint32_t> grade_level(const TriangleMesh& mesh, const std::shared_ptr<const FaceAdjacency>& adjacency,
                                       std::vector<Sample>& samples,
                                       const std::vector<std::vector<std::uint32_t>>& samples_in_face,
                                       std::uint32_t begin, std::uint32_t end, double limit, bool coarsest,
                                       std::size_t& ungraded) {
  struct Conflict {
    double d;
    std::uint32_t victim, keeper;
  };
  const auto is_new = [&](std::uint32_t s) { return s >= begin && s < end; };
  // Only samples with a new sample closer than the limit can take part in a conflict.
  std::vector<Vec3> positions(end);
  std::vector<std::uint32_t> new_ids;
  for (std::uint32_t s = 0; s < end; ++s) positions[s] = samples[s].position;
  for (std::uint32_t s = begin; s < end; ++s) new_ids.push_back(s);
  const bool bounded = !coarsest;  // on level 1 every sample is new
  const PointGrid grid(positions, new_ids, limit);
  const double limit2 = limit * limit;
  const double limit2_margin = limit2 * (1.0 + 1e-9);
  // Conflicts are collected in parallel by fixed chunks of a; they are sorted afterwards.
  constexpr std::uint32_t chunk = 256;
  const std::uint32_t n_chunks = (end + chunk - 1) / chunk;
  std::vector<std::vector<Conflict>> found(n_chunks);
  tbb::enumerable_thread_specific<NeighborhoodQuery> queries([&] { return NeighborhoodQuery(mesh, adjacency); });
  tbb::parallel_for(std::uint32_t{0}, n_chunks, [&](std::uint32_t c) {
  NeighborhoodQuery& query = queries.local();
  std::vector<Conflict>& conflicts = found[c];
  for (std::uint32_t a = c * chunk; a < std::min(end, (c + 1) * chunk); ++a) {
    const Sample& sa = samples[a];
    if (bounded && !is_new(a)) {
      const bool near = grid.any_near(
          sa.position, [&](std::uint32_t b) { return squared_distance(sa.position, positions[b]) < limit2; });
      if (!near) continue;
    }
    for (const auto& [face, enter] : query.entry_radii(sa.position, sa.where.face, limit)) {
      for (std::uint32_t b : samples_in_face[face]) {
        if (b >= end) break;  // samples_in_face is in increasing sample order
        if (b == a) continue;
        if (!is_new(a) && !is_new(b)) continue;
        // Squared prefilter with a margin; the exact test below decides.
        const double d2 = squared_distance(sa.position, positions[b]);
        if (!(d2 < limit2_margin)) continue;
        const double d = std::max(enter, std::sqrt(d2));
        if (!(d < limit)) continue;
        // a's inflating neighbourhood reaches b at radius d: the reached new sample goes.
        const std::uint32_t victim = is_new(b) ? b : a;
        conflicts.push_back({d, victim, victim == b ? a : b});
      }
    }
  }
  });
  std::vector<Conflict> conflicts;
  for (auto& f : found) conflicts.insert(conflicts.end(), f.begin(), f.end());
  std::sort(conflicts.begin(), conflicts.end(), [](const Conflict& x, const Conflict& y) {
    return std::tie(x.d, x.victim, x.keeper) < std::tie(y.d, y.victim, y.keeper);
  });
  std::vector<char> removed(end - begin, 0);
  std::vector<std::uint32_t> removal_order;
  removal_order.reserve(end - begin);
  for (const Conflict& c : conflicts) {
    if (removed[c.victim - begin]) continue;
    if (is_new(c.keeper) && removed[c.keeper - begin]) continue;
    removed[c.victim - begin] = 1;
    samples[c.victim].alpha = c.d;
    removal_order.push_back(c.victim);
  }
  // Samples never reached (the last survivor of level 1, or a coverage gap) come first.
  std::vector<std::uint32_t> order;
  order.reserve(end - begin);
  for (std::uint32_t s = begin; s < end; ++s) {
    if (!removed[s - begin]) {
      samples[s].alpha = limit;
      order.push_back(s);
      if (!coarsest) ++ungraded;
    }
  }
  // Graded insertion order is the reverse of the removal order.
  order.insert(order.end(), removal_order.rbegin(), removal_order.rend());
  return order;
}

}  // namespace

double expected_sample_count(double area, double radius) {
  // A maximal Poisson disk sampling of radius r packs disks of radius r/2 at a density of
  // about 0.58 (Ebeida et al.), i.e. about 0.74 A / r^2 samples.
  return 0.74 * area / (radius * radius);
}

SamplingResult sample_hierarchy(const TriangleMesh& mesh, const SamplingOptions& options) {
  if (!(options.ratio > 0.0 && options.ratio < 1.0)) throw InvalidArgument("ratio must be in (0, 1)");
  if (mesh.n_faces() == 0) throw InvalidArgument("the mesh has no triangles");
  for (Halfedge h : mesh.halfedges()) {
    if (mesh.is_boundary(h)) {
      std::ostringstream msg;
      msg << "the mesh has a boundary (first boundary edge at vertex " << mesh.from_vertex(h).idx
          << "); the HPDS-MT needs a closed surface";
      throw TopologyError(msg.str());
    }
  }
  SamplingResult result;
  result.ratio = options.ratio;
  const auto t_start = Clock::now();

  std::vector<FaceGeometry> geometry(mesh.n_faces());
  double area = 0.0;
  for (Face f : mesh.faces()) {
    const auto v = mesh.vertices(f);
    FaceGeometry& g = geometry[f.idx];
    g.a = mesh.position(v[0]);
    g.ab = mesh.position(v[1]) - g.a;
    g.ac = mesh.position(v[2]) - g.a;
    g.area = 0.5 * norm(cross(g.ab, g.ac));
    area += g.area;
  }

  double finest = options.finest_radius;
  if (finest <= 0.0) {
    const auto t0 = Clock::now();
    report_progress(options.progress, "local feature size", 0.0);
    const LfsEstimate lfs = estimate_local_feature_size(mesh);
    result.lfs_min = lfs.min;
    result.lfs_median = lfs.median;
    result.seconds_lfs = seconds_since(t0);
    finest = lfs.min;
  }
  if (!(finest > 0.0) || !std::isfinite(finest)) {
    std::ostringstream msg;
    msg << "the finest radius is " << finest << "; give a positive --finest-radius";
    throw InvalidArgument(msg.str());
  }
  const double estimate = expected_sample_count(area, finest);
  result.estimated_finest_samples = static_cast<std::size_t>(estimate);
  const double budget = options.sample_budget * static_cast<double>(mesh.n_vertices());
  if (estimate > budget && !options.force) {
    std::ostringstream msg;
    msg << "finest radius " << finest;
    if (options.finest_radius <= 0.0) {
      msg << " (the smallest local feature size found at the input vertices; median " << result.lfs_median << ")";
    }
    msg << " would need about " << static_cast<std::size_t>(estimate) << " samples, over the budget of "
        << options.sample_budget << " x " << mesh.n_vertices() << " input vertices = "
        << static_cast<std::size_t>(budget) << "; the smallest radius within budget is "
        << std::sqrt(0.74 * area / budget) << ". Give a larger --finest-radius, or --force";
    throw InvalidArgument(msg.str());
  }
  double coarsest = options.coarsest_radius;
  if (coarsest <= 0.0) {
    coarsest = std::sqrt(0.74 * area / static_cast<double>(std::max<std::size_t>(options.coarsest_samples, 1)));
  }
  coarsest = std::max(coarsest, finest);
  const auto n_levels =
      static_cast<std::uint32_t>(1 + std::llround(std::log(coarsest / finest) / std::log(1.0 / options.ratio)));
  result.finest_radius = finest;
  result.coarsest_radius = finest * std::pow(options.ratio, -static_cast<double>(n_levels - 1));

  std::vector<Sample> samples;
  std::vector<std::vector<std::uint32_t>> samples_in_face(mesh.n_faces());
  std::vector<std::uint32_t> level_begin;
  std::shared_ptr<const FaceAdjacency> adjacency;
  {
    const auto t0 = Clock::now();
    LevelSampler sampler(mesh, samples, samples_in_face, geometry, options);
    adjacency = sampler.adjacency();
    for (std::uint32_t w = 1; w <= n_levels; ++w) {
      const double r = finest * std::pow(options.ratio, -static_cast<double>(n_levels - w));
      level_begin.push_back(static_cast<std::uint32_t>(samples.size()));
      result.levels.push_back(sampler.run(w, r, n_levels));
      if (options.count_misplaced_pairs) {
        std::vector<SurfacePoint> where;
        where.reserve(samples.size());
        for (const Sample& smp : samples) where.push_back(smp.where);
        const MisplacedPairs mp = count_misplaced_pairs(mesh, where, r, result.levels.back().covering_radius);
        result.levels.back().close_pairs = mp.candidates;
        result.levels.back().misplaced_pairs = mp.misplaced;
      }
      report_progress(options.progress, "sampling", static_cast<double>(w) / n_levels);
    }
    level_begin.push_back(static_cast<std::uint32_t>(samples.size()));
    result.seconds_sampling = seconds_since(t0);
  }

  {
    const auto t0 = Clock::now();
    std::vector<std::uint32_t> graded;
    graded.reserve(samples.size());
    for (std::uint32_t w = 1; w <= n_levels; ++w) {
      // Level 1 has no previous level to bound the conflicts: pairs farther than four
      // radii are left unordered, and the samples surviving them get alpha = 4 r_1 (the
      // prefix they end is conflict-free at that radius) and beta = +inf.
      const double limit = w == 1 ? 4.0 * result.levels[0].covering_radius : result.levels[w - 2].covering_radius;
      const std::uint32_t begin = level_begin[w - 1];
      const std::uint32_t end = level_begin[w];
      const std::vector<std::uint32_t> order =
          grade_level(mesh, adjacency, samples, samples_in_face, begin, end, limit, w == 1, result.levels[w - 1].ungraded);
      const double beta = w == 1 ? std::numeric_limits<double>::infinity() : limit;
      for (std::uint32_t s = begin; s < end; ++s) samples[s].beta = beta;
      graded.insert(graded.end(), order.begin(), order.end());
      report_progress(options.progress, "grading", static_cast<double>(w) / n_levels);
    }
    result.samples.reserve(samples.size());
    for (std::uint32_t s : graded) result.samples.push_back(samples[s]);
    result.seconds_grading = seconds_since(t0);
  }
  (void)t_start;
  return result;
}

}  // namespace hpdsmt
