// SPDX-License-Identifier: GPL-3.0-or-later
#include "hpdsmt/sampling/misplaced_pairs.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <memory>

#include <tbb/blocked_range.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>

#include "hpdsmt/sampling/localized_neighborhood.h"
#include "sampling/point_grid.h"

namespace hpdsmt {

namespace {

// The part of segment [a, b] where |x - p|^2 <= |x - t|^2, as an interval of the segment
// parameter intersected into [lo, hi].
void clip_to_halfspace(const Vec3& a, const Vec3& b, const Vec3& p, const Vec3& t, double& lo, double& hi) {
  // |x-p|^2 - |x-t|^2 = 2 x.(t - p) + |p|^2 - |t|^2 <= 0, with x = a + s (b - a).
  const Vec3 n = t - p;
  const double c0 = 2.0 * dot(a, n) + squared_norm(p) - squared_norm(t);
  const double c1 = 2.0 * dot(b - a, n);
  if (std::abs(c1) < 1e-300) {
    if (c0 > 0.0) hi = lo - 1.0;  // empty
    return;
  }
  const double s = -c0 / c1;
  if (c1 > 0.0) {
    hi = std::min(hi, s);
  } else {
    lo = std::max(lo, s);
  }
}

}  // namespace

MisplacedPairs count_misplaced_pairs(const TriangleMesh& mesh, const std::vector<SurfacePoint>& samples, double alpha,
                                     double beta) {
  std::vector<Vec3> pos(samples.size());
  for (std::size_t i = 0; i < samples.size(); ++i) pos[i] = position(mesh, samples[i]);
  const PointGrid near_alpha(pos, alpha);
  std::vector<std::pair<std::uint32_t, std::uint32_t>> candidates;
  for (std::uint32_t i = 0; i < pos.size(); ++i) {
    near_alpha.for_each_near(pos[i], [&](std::uint32_t j) {
      if (j > i && squared_distance(pos[i], pos[j]) < alpha * alpha) candidates.emplace_back(i, j);
    });
  }
  std::sort(candidates.begin(), candidates.end());
  return count_misplaced_pairs(mesh, samples, candidates, beta);
}

// The adjacency (of the mesh, in its numbering) and the per-thread floods of the counts.
struct MisplacedPairCounter::State {
  struct Scratch {
    NeighborhoodQuery query;
    std::map<std::uint32_t, std::vector<std::uint32_t>> reach;  // sample -> sorted faces of N_beta
  };
  explicit State(const TriangleMesh& mesh)
      : adjacency(std::make_shared<const FaceAdjacency>(mesh)),
        scratch([&mesh, this] { return Scratch{NeighborhoodQuery(mesh, adjacency), {}}; }) {}
  std::shared_ptr<const FaceAdjacency> adjacency;
  tbb::enumerable_thread_specific<Scratch> scratch;
};

MisplacedPairCounter::MisplacedPairCounter(const TriangleMesh& mesh) : mesh_(mesh) {}
MisplacedPairCounter::~MisplacedPairCounter() = default;

MisplacedPairs count_misplaced_pairs(const TriangleMesh& mesh, const std::vector<SurfacePoint>& samples,
                                     const std::vector<std::pair<std::uint32_t, std::uint32_t>>& candidates,
                                     double beta) {
  return MisplacedPairCounter(mesh).count(samples, candidates, beta);
}

MisplacedPairs MisplacedPairCounter::count(
    const std::vector<SurfacePoint>& samples,
    const std::vector<std::pair<std::uint32_t, std::uint32_t>>& candidates, double beta) {
  const TriangleMesh& mesh = mesh_;
  MisplacedPairs out;
  out.candidates = candidates.size();
  if (candidates.empty()) return out;
  std::vector<Vec3> pos(samples.size());
  for (std::size_t i = 0; i < samples.size(); ++i) pos[i] = position(mesh, samples[i]);

  // Other samples that may own points of a pair's shared faces: those in the 27 grid cells
  // of size 2 beta around p. With few candidates, a scan of all samples finds the same set
  // without building the grid.
  const bool scan = candidates.size() <= 32;
  std::unique_ptr<PointGrid> grid;
  if (!scan) grid = std::make_unique<PointGrid>(pos, 2.0 * beta);
  const double h = 2.0 * beta;
  const auto cell = [h](const Vec3& x) {
    return std::array<long, 3>{static_cast<long>(std::floor(x.x / h)), static_cast<long>(std::floor(x.y / h)),
                               static_cast<long>(std::floor(x.z / h))};
  };
  // The pairs are decided in parallel (their floods, of radius beta, can each cover much of
  // the mesh); each thread keeps its own floods, for this call (the cache of N_beta is
  // cleared: the samples and beta change between calls).
  if (!state_) state_ = std::make_unique<State>(mesh);
  using Scratch = State::Scratch;
  tbb::enumerable_thread_specific<Scratch>& scratch = state_->scratch;
  for (Scratch& local : scratch) local.reach.clear();
  // The sorted faces of N_beta(s), flooded once per thread.
  const auto faces_of = [&](Scratch& local, std::uint32_t s) -> const std::vector<std::uint32_t>& {
    auto it = local.reach.find(s);
    if (it == local.reach.end()) {
      std::vector<std::uint32_t> f = local.query.faces_within(pos[s], samples[s].face, beta);
      std::sort(f.begin(), f.end());
      it = local.reach.emplace(s, std::move(f)).first;
    }
    return it->second;  // std::map: references stay valid
  };
  const auto adjacent = [&](Scratch& local, std::uint32_t p, std::uint32_t q) {
    const std::vector<std::uint32_t>& fp = faces_of(local, p);
    const std::vector<std::uint32_t>& fq = faces_of(local, q);
    std::vector<std::uint32_t> shared;
    std::set_intersection(fp.begin(), fp.end(), fq.begin(), fq.end(), std::back_inserter(shared));
    if (shared.empty()) return false;
    // Other samples that may own points of the shared faces.
    std::vector<std::uint32_t> others;
    if (scan) {
      const auto cp = cell(pos[p]);
      const auto key = [](long v) { return static_cast<std::uint64_t>(v) & 0x1fffffULL; };
      for (std::uint32_t t = 0; t < pos.size(); ++t) {
        if (t == p || t == q) continue;
        const auto ct = cell(pos[t]);
        // Same cells as the grid's (its keys wrap at 21 bits per axis).
        bool near = true;
        for (int k = 0; k < 3 && near; ++k) {
          const std::uint64_t d = (key(ct[k]) - key(cp[k])) & 0x1fffffULL;
          near = d <= 1 || d == 0x1fffffULL;
        }
        if (near) others.push_back(t);
      }
    } else {
      grid->for_each_near(pos[p], [&](std::uint32_t t) {
        if (t != p && t != q) others.push_back(t);
      });
    }
    std::sort(others.begin(), others.end());
    for (std::uint32_t f : shared) {
      const auto v = mesh.vertices(Face(f));
      const std::array<Vec3, 3> c = {mesh.position(v[0]), mesh.position(v[1]), mesh.position(v[2])};
      // Bisector plane of p and q cut with the triangle: a segment [a, b].
      const Vec3 n = pos[q] - pos[p];
      const Vec3 m = (pos[p] + pos[q]) * 0.5;
      std::array<Vec3, 3> hits{};
      int n_hits = 0;
      for (int e = 0; e < 3 && n_hits < 3; ++e) {
        const Vec3& x = c[e];
        const Vec3& y = c[(e + 1) % 3];
        const double dx = dot(x - m, n);
        const double dy = dot(y - m, n);
        if ((dx <= 0.0 && dy > 0.0) || (dx > 0.0 && dy <= 0.0)) {
          hits[n_hits++] = x + (y - x) * (dx / (dx - dy));
        }
      }
      if (n_hits < 2) continue;
      double lo = 0.0;
      double hi = 1.0;
      // Only points inside N_beta(p) (hence of q too, on the bisector) can be owned by p.
      {
        const Vec3 d = hits[1] - hits[0];
        const Vec3 w = hits[0] - pos[p];
        const double qa = squared_norm(d);
        const double qb = 2.0 * dot(d, w);
        const double qc = squared_norm(w) - beta * beta;
        const double disc = qb * qb - 4.0 * qa * qc;
        if (qa <= 0.0 || disc <= 0.0) continue;
        const double root = std::sqrt(disc);
        lo = std::max(lo, (-qb - root) / (2.0 * qa));
        hi = std::min(hi, (-qb + root) / (2.0 * qa));
        if (lo > hi) continue;
      }
      for (std::uint32_t t : others) {
        const std::vector<std::uint32_t>& ft = faces_of(local, t);
        if (!std::binary_search(ft.begin(), ft.end(), f)) continue;
        clip_to_halfspace(hits[0], hits[1], pos[p], pos[t], lo, hi);
        if (lo > hi) break;
      }
      if (lo <= hi) return true;
    }
    return false;
  };
  std::vector<char> is_adjacent(candidates.size(), 0);
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, candidates.size(), 1),
                    [&](const tbb::blocked_range<std::size_t>& range) {
                      Scratch& local = scratch.local();
                      for (std::size_t i = range.begin(); i != range.end(); ++i) {
                        is_adjacent[i] = adjacent(local, candidates[i].first, candidates[i].second) ? 1 : 0;
                      }
                    });
  out.misplaced = static_cast<std::size_t>(std::count(is_adjacent.begin(), is_adjacent.end(), 1));
  return out;
}

}  // namespace hpdsmt
