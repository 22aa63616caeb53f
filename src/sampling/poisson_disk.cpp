// SPDX-License-Identifier: GPL-3.0-or-later
#include "hpdsmt/sampling/poisson_disk.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <memory>
#include <numeric>
#include <span>
#include <sstream>
#include <tuple>


#include <tbb/enumerable_thread_specific.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_invoke.h>
#include <tbb/parallel_sort.h>
#include <tbb/task_arena.h>

#include "hpdsmt/mesh/exceptions.h"
#include "hpdsmt/sampling/local_feature_size.h"
#include "hpdsmt/sampling/localized_neighborhood.h"
#include "hpdsmt/sampling/misplaced_pairs.h"
#include "hpdsmt/sampling/uncovered_pieces.h"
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

// A registered neighbourhood: the sample, its position and the radius at which its inflating
// neighbourhood enters the face (the face is in N_r(sample) iff enter < r), kept with the
// face's list so the coverage tests read contiguous memory. Every sample floods once, when
// it is created, up to the radius of the level before its own; the lists then serve every
// later level (N_r shrinks with r, and the entry radii say exactly which faces remain) and
// the grading of its level and the later ones.
struct Ball {
  Vec3 p;
  double enter;
  std::uint32_t id;
};

constexpr double kInf = std::numeric_limits<double>::infinity();

struct FaceGeometry {
  Vec3 a, ab, ac;
  double area;
};

// The samples in a uniform grid whose cells are at least 2 r, so that B(x, r) meets about
// 2 x 2 x 2 cells; rebuilt with cells 2 r when the radius falls below a quarter of the cell.
class SampleGrid {
 public:
  void prepare(const std::vector<Vec3>& positions, double radius) {
    if (grid_.cell_size() > 0.0 && 4.0 * radius >= grid_.cell_size()) return;
    grid_ = PointGrid(positions, 2.0 * radius);
  }
  void insert(std::uint32_t id, const Vec3& p) { grid_.insert(id, p); }
  /// True when some sample is closer than r to x (r at most half the cell size).
  [[nodiscard]] bool any_within(const Vec3& x, double r, const std::vector<Vec3>& positions) const {
    const double r2 = r * r;
    return grid_.any_in_box(x, r, [&](std::uint32_t s) { return squared_distance(positions[s], x) < r2; });
  }
  /// f(s) for every sample s closer than r to x (r at most half the cell size).
  template <class F>
  void for_each_within(const Vec3& x, double r, const std::vector<Vec3>& positions, F&& f) const {
    const double r2 = r * r;
    grid_.for_each_in_box(x, r, [&](std::uint32_t s) {
      if (squared_distance(positions[s], x) < r2) f(s);
    });
  }

 private:
  PointGrid grid_;
};

class LevelSampler {
 public:
  // The sampler numbers the faces as `adjacency` does (`order`: its faces in mesh order), and
  // so do `geometry`, `samples_in_face` and the samples' faces.
  LevelSampler(const TriangleMesh& mesh, std::vector<Sample>& samples,
               std::vector<std::vector<std::uint32_t>>& samples_in_face, const std::vector<FaceGeometry>& geometry,
               std::shared_ptr<const FaceAdjacency> adjacency, const std::vector<std::uint32_t>& order,
               const std::vector<double>& radii, const SamplingOptions& options)
      : mesh_(mesh),
        samples_(samples),
        samples_in_face_(samples_in_face),
        geometry_(geometry),
        order_(order),
        radii_(radii),
        options_(options),
        adjacency_(std::move(adjacency)),
        queries_([this] { return NeighborhoodQuery(mesh_, adjacency_); }),
        disks_(mesh.n_faces()),
        touched_level_(mesh.n_faces(), 0),
        bound_(mesh.n_faces(), kInf),
        due_(radii.size()) {
    for (const FaceGeometry& g : geometry_) total_area_ += g.area;
    due_[1].resize(mesh.n_faces());  // every bound is +inf: all faces are due at level 1
    std::iota(due_[1].begin(), due_[1].end(), 0U);
  }

  /// Per face, the registered neighbourhoods with entry radius below the current level's
  /// flood limit, in sample order.
  [[nodiscard]] const std::vector<std::vector<Ball>>& disks() const { return disks_; }
  /// The faces whose list holds a sample of the last level run, in increasing order (the
  /// sampler's numbering follows a space-filling curve: neighbouring faces' data are near).
  [[nodiscard]] const std::vector<std::uint32_t>& touched() const { return touched_; }
  /// The samples in a grid whose cells are at least twice the last level's radius.
  [[nodiscard]] const SampleGrid& grid() const { return grid_; }
  /// The samples' positions, contiguous.
  [[nodiscard]] const std::vector<Vec3>& positions() const { return pos_; }

  /// Samples level `level` (1 .. n) at its radius; its new samples flood up to the previous
  /// level's radius (the flood limit, radii[0] for level 1).
  SamplingLevel run(std::uint32_t level) {
    const double radius = radii_[level];
    const double flood_limit = radii_[level - 1];
    const auto n_levels = static_cast<std::uint32_t>(radii_.size() - 1);
    const auto t0 = Clock::now();
    SamplingLevel info;
    info.level = level;
    info.radius = radius;
    radius_ = radius;
    radius2_ = radius * radius;
    flood_limit_ = flood_limit;
    blocked_cover_ = 0.0;
    Random rng(options_.seed, level);
    touched_.clear();
    grid_.prepare(pos_, radius);

    const std::uint32_t nf = mesh_.n_faces();
    constexpr std::uint32_t chunk = 4096;
    // The faces not covered by the previous level's balls at this radius, found in parallel by
    // fixed chunks. A face whose certified bound on the distance to the nearest sample is
    // below the radius is covered without a test: the bound only decreases as samples are
    // added. So only the faces due at this level, whose bound is at or above its radius, are
    // visited: each face waits in the list of the first level whose radius its bound reaches
    // (the radii decrease), and a level's cost does not grow with the whole mesh. A visited
    // face first forgets the neighbourhood pieces no later use needs (entries at or above
    // this level's flood limit); the other lists keep theirs until their face is due or
    // touched (every reader skips entries above its radius), see the end of run().
    // (The buffers of a level are kept from level to level: large blocks freed and taken
    // again would be faulted in anew each time.)
    const auto stale = [&](const Ball& b) { return !(b.enter < flood_limit); };
    std::vector<Fragment>& fragments = buffers_.fragments;
    fragments.clear();
    {
      std::vector<std::uint32_t> faces = std::move(due_[level]);
      const auto n_due = static_cast<std::uint32_t>(faces.size());
      const std::uint32_t n_due_chunks = (n_due + chunk - 1) / chunk;
      std::vector<std::vector<Fragment>>& open = buffers_.open;
      open.resize(n_due_chunks);
      for (auto& part : open) part.clear();
      std::vector<std::vector<std::pair<std::uint32_t, std::uint32_t>>> later(n_due_chunks);  // (level, face)
      tbb::parallel_for(std::uint32_t{0}, n_due_chunks, [&](std::uint32_t c) {
        const std::uint32_t end = std::min(n_due, (c + 1) * chunk);
        for (std::uint32_t i = c * chunk; i < end; ++i) {
          const std::uint32_t f = faces[i];
          if (i + 4 < end && !disks_[faces[i + 4]].empty()) __builtin_prefetch(disks_[faces[i + 4]].data());
          std::erase_if(disks_[f], stale);
          // Due: its bound is at or above this radius (due_level), so it is tested.
          Fragment frag = whole_face(f);
          double bound = kInf;
          if (covered(frag, disks_[f], &bound)) {
            bound_[f] = bound;
          } else {
            bound_[f] = kInf;
            frag.checked = static_cast<std::uint32_t>(disks_[f].size());
            open[c].push_back(frag);
          }
          const std::uint32_t next = due_level(bound_[f], level);
          if (next < due_.size()) later[c].emplace_back(next, f);
        }
      });
      for (const auto& part : later) {
        for (const auto& [w, f] : part) due_[w].push_back(f);
      }
      for (const auto& part : open) fragments.insert(fragments.end(), part.begin(), part.end());
      // In the mesh's face order, whatever the sampler's numbering.
      std::sort(fragments.begin(), fragments.end(),
                [&](const Fragment& x, const Fragment& y) { return order_[x.face] < order_[y.face]; });
    }

    const std::size_t before = samples_.size();
    std::vector<double>& cumulative = buffers_.cumulative;
    std::vector<std::uint32_t>& guide = buffers_.guide;
    std::vector<Fragment>& next = buffers_.next;
    std::vector<Refined>& refined = buffers_.refined;
    std::vector<Dart>& darts = buffers_.darts;
    // Darts per flood batch: about 16k faces of speculative flooding, and at least one
    // per thread (a flood wasted on a dart that an earlier one of the batch rejects then
    // costs a thread that would wait anyway). The batches do not change the result.
    const double faces_per_flood =
        std::max(1.0, 3.14159 * flood_limit * flood_limit / (total_area_ / static_cast<double>(nf)));
    const double threads = tbb::this_task_arena::max_concurrency();
    flood_batch_ =
        static_cast<std::size_t>(std::clamp(16384.0 / faces_per_flood, std::min(threads, 256.0), 256.0));
    // With VoidFilling::exact, void filling first on exact voids: an uncovered face's part
    // outside the balls is held by the convex hull of its corners (see find_voids), and the
    // darts go into those polygons, area-weighted. A face left with uncovered corners but no
    // polygon is certified by covered(); one it does not certify, or whose polygons take
    // darts but no sample for a few rounds while its list stays the same (a region no sample
    // can take, where N_r is not symmetric), goes on to the fragment refinement below, which
    // settles it (and does all the work with VoidFilling::fragments).
    // (Level 1 has no balls: its faces are whole voids already, and the fragments are those,
    // without a void list over the whole mesh.)
    if (options_.void_filling == VoidFilling::exact && level > 1) {
      std::vector<Void>& voids = buffers_.voids;
      std::vector<Fragment>& fallback = buffers_.fallback;
      std::vector<VoidRound>& parts = buffers_.void_parts;
      constexpr std::size_t void_chunk = 256;
      // Turns the fragments of the face tests (whole faces, uncovered) into voids.
      {
        const std::size_t n_chunks = (fragments.size() + void_chunk - 1) / void_chunk;
        parts.resize(std::max(parts.size(), n_chunks));
        tbb::parallel_for(std::size_t{0}, n_chunks, [&](std::size_t c) {
          VoidRound& out = parts[c];
          out.clear();
          for (std::size_t i = c * void_chunk; i < std::min(fragments.size(), (c + 1) * void_chunk); ++i) {
            const Fragment& frag = fragments[i];
            // (covered() found the face uncovered: a disagreement goes to the refinement.)
            if (find_voids(frag.face, disks_[frag.face], out.kept) != VoidSearch::found) {
              out.fallback.push_back(frag);
            }
          }
        });
        fallback.clear();
        merge_parts(std::span(parts).first(n_chunks), voids, fallback);
      }
      std::vector<Void>& next_voids = buffers_.next_voids;
      for (std::size_t round = 0; !voids.empty(); ++round) {
        if (round == kMaxVoidRounds) {
          // Never seen: the fragment refinement takes over.
          for (std::size_t i = 0; i < voids.size(); ++i) {
            if (i == 0 || voids[i - 1].face != voids[i].face) {
              fallback.push_back(whole_face(voids[i].face));
            }
          }
          break;
        }
        cumulative.resize(voids.size());
        double total = 0.0;
        for (std::size_t i = 0; i < voids.size(); ++i) {
          total += voids[i].area;
          cumulative[i] = total;
        }
        draw_darts(total > 0.0 ? voids.size() : 0, total, rng, darts);
        tbb::parallel_for(tbb::blocked_range<std::size_t>(0, darts.size(), 1024),
                          [&](const tbb::blocked_range<std::size_t>& range) {
                            for (std::size_t k = range.begin(); k < range.end(); ++k) {
                              Dart& dart = darts[k];
                              const std::size_t i = std::min<std::size_t>(
                                  std::upper_bound(cumulative.begin(), cumulative.end(), dart.pick) -
                                      cumulative.begin(),
                                  voids.size() - 1);
                              const double rest = dart.pick - (i > 0 ? cumulative[i - 1] : 0.0);
                              dart.where = void_point(voids[i], rest, dart.r1, dart.r2);
                              dart.target = static_cast<std::uint32_t>(i);
                            }
                          });
        try_darts(darts, level, info);
        ++info.rounds;
        info.fragments += voids.size();
        // The voids whose face's list changed are found anew; the others are kept.
        std::vector<char>& hit = buffers_.hit;
        hit.assign(voids.size(), 0);
        for (const Dart& dart : darts) hit[dart.target] = 1;
        const std::size_t n_chunks = (voids.size() + void_chunk - 1) / void_chunk;
        parts.resize(std::max(parts.size(), n_chunks));
        tbb::parallel_for(std::size_t{0}, n_chunks, [&](std::size_t c) {
          VoidRound& out = parts[c];
          out.clear();
          for (std::size_t i = c * void_chunk; i < std::min(voids.size(), (c + 1) * void_chunk); ++i) {
            // A face's voids are consecutive: the first one stands for them all.
            const Void& old = voids[i];
            if (i > 0 && voids[i - 1].face == old.face) continue;
            std::size_t end_of_face = i + 1;
            while (end_of_face < voids.size() && voids[end_of_face].face == old.face) ++end_of_face;
            const std::vector<Ball>& balls = disks_[old.face];
            Fragment whole = whole_face(old.face);
            const bool partial = std::any_of(voids.begin() + static_cast<std::ptrdiff_t>(i),
                                             voids.begin() + static_cast<std::ptrdiff_t>(end_of_face),
                                             [](const Void& v) { return v.partial; });
            if (balls.size() == old.checked) {
              // Unchanged: idle one more round if a dart went there (and was not taken).
              const bool tried = std::any_of(hit.begin() + static_cast<std::ptrdiff_t>(i),
                                             hit.begin() + static_cast<std::ptrdiff_t>(end_of_face),
                                             [](char h) { return h != 0; });
              if (!tried || old.idle + 1 < kIdleRounds) {
                for (std::size_t k = i; k < end_of_face; ++k) {
                  out.kept.push_back(voids[k]);
                  if (tried) ++out.kept.back().idle;
                }
              } else if (partial) {
                out.fallback.push_back(whole);
              } else {
                // Refined from the triangles of the polygons' fans, which hold the face's
                // uncovered part, at the depth where the blocked test applies.
                for (std::size_t k = i; k < end_of_face; ++k) {
                  const Void& item = voids[k];
                  for (std::uint32_t t = 1; t + 1 < item.n; ++t) {
                    out.fallback.push_back({item.face,
                                            2,
                                            {item.u[0], item.u[t], item.u[t + 1]},
                                            {item.v[0], item.v[t], item.v[t + 1]}});
                  }
                }
              }
              continue;
            }
            // Most changes are settled without a new search: a void whose polygon lies in
            // one new ball is gone, one that no new ball meets is as it was.
            bool search = false;
            const std::size_t first_kept = out.kept.size();
            for (std::size_t k = i; k < end_of_face && !search; ++k) {
              switch (void_change(voids[k], balls)) {
                case VoidChange::gone:
                  break;
                case VoidChange::none:
                  out.kept.push_back(voids[k]);
                  out.kept.back().checked = static_cast<std::uint32_t>(balls.size());
                  out.kept.back().idle = 0;
                  break;
                case VoidChange::some:
                  search = true;
                  break;
              }
            }
            if (!search) {
              // A face left without voids whose search left out a piece is certified.
              if (out.kept.size() == first_kept && partial && !covered(whole, balls)) {
                whole.checked = static_cast<std::uint32_t>(balls.size());
                out.fallback.push_back(whole);
              }
              continue;
            }
            out.kept.resize(first_kept);
            if (find_voids(old.face, balls, out.kept) == VoidSearch::degenerate && !covered(whole, balls)) {
              whole.checked = static_cast<std::uint32_t>(balls.size());
              out.fallback.push_back(whole);
            }
          }
        });
        merge_parts(std::span(parts).first(n_chunks), next_voids, fallback);
        voids.swap(next_voids);
        report_progress(options_.progress, "sampling",
                        (static_cast<double>(level - 1) + 0.5) / static_cast<double>(n_levels));
      }
      // The fragments refined below, in the mesh's face order.
      std::stable_sort(fallback.begin(), fallback.end(),
                [&](const Fragment& x, const Fragment& y) { return order_[x.face] < order_[y.face]; });
      fragments.swap(fallback);
    }
    while (!fragments.empty()) {
      // Dart throwing, area-weighted over the remaining fragments.
      cumulative.resize(fragments.size());
      // Darts go only into fragments small against r: the voids of a level are thin rings
      // (about (1 - c) r wide) around the previous level's disks, so a dart in a large
      // fragment nearly always lands on covered ground; large fragments are split first.
      // (Areas in parallel, summed in order.)
      const double small2 = 0.0625 * radius2_;
      tbb::parallel_for(tbb::blocked_range<std::size_t>(0, fragments.size(), 4096),
                        [&](const tbb::blocked_range<std::size_t>& range) {
                          for (std::size_t i = range.begin(); i < range.end(); ++i) {
                            cumulative[i] = fragment_longest_edge2(fragments[i]) <= small2
                                                ? fragment_area(fragments[i])
                                                : -1.0;
                          }
                        });
      double total = 0.0;
      std::size_t dart_fragments = 0;
      for (double& c : cumulative) {
        if (c >= 0.0) {
          total += c;
          ++dart_fragments;
        }
        c = total;
      }
      const std::size_t n_darts = total > 0.0 ? dart_fragments : 0;
      // The darts of the round, drawn in order (three numbers each, whatever happens to
      // them), ...
      draw_darts(n_darts, total, rng, darts);
      // ... placed, and those landing in a ball registered before the round rejected, in
      // parallel (the balls only grow, so the sequential pass would reject them too), ...
      // The fragment of a dart is the first whose cumulative area exceeds its pick (as
      // std::upper_bound finds it), looked up from a guide table: guide[j] is the first
      // fragment whose cumulative area exceeds the threshold j total / n, a lower bound for
      // every pick at or above that threshold.
      const std::size_t n_guide = cumulative.size();
      const auto threshold = [&](std::size_t j) {
        return total * static_cast<double>(j) / static_cast<double>(n_guide);
      };
      guide.resize(n_guide);
      for (std::size_t j = 0, i = 0; j < n_guide; ++j) {
        const double t = threshold(j);
        while (i < n_guide && !(t < cumulative[i])) ++i;
        guide[j] = static_cast<std::uint32_t>(i);
      }
      tbb::parallel_for(tbb::blocked_range<std::size_t>(0, darts.size(), 1024),
                        [&](const tbb::blocked_range<std::size_t>& range) {
                          // Placed first, then checked with the face data fetched ahead.
                          for (std::size_t k = range.begin(); k < range.end(); ++k) {
                            Dart& dart = darts[k];
                            auto j = std::min(n_guide - 1, static_cast<std::size_t>(dart.pick / total *
                                                                                    static_cast<double>(n_guide)));
                            while (j > 0 && threshold(j) > dart.pick) --j;
                            std::size_t i = guide[j];
                            while (i < n_guide && !(dart.pick < cumulative[i])) ++i;
                            i = std::min(i, fragments.size() - 1);
                            const Fragment& frag = fragments[i];
                            dart.where.face = frag.face;
                            dart.where.u = frag.u[0] + dart.r1 * (frag.u[1] - frag.u[0]) +
                                           dart.r2 * (frag.u[2] - frag.u[0]);
                            dart.where.v = frag.v[0] + dart.r1 * (frag.v[1] - frag.v[0]) +
                                           dart.r2 * (frag.v[2] - frag.v[0]);
                          }
                        });
      try_darts(darts, level, info);
      // Void refinement: drop covered fragments, split the others. No sample is added
      // meanwhile, so the fragments are refined in parallel by fixed chunks kept in order.
      ++info.rounds;
      info.fragments += fragments.size();
      // (Small chunks when there are few fragments: those left to the refinement by the
      // void filling are mostly blocked ones, whose tests flood far. The chunks are
      // concatenated in order, so their size does not change the result.)
      const std::size_t frag_chunk = std::clamp<std::size_t>(fragments.size() / 16, 1, 512);
      const std::size_t n_frag_chunks = (fragments.size() + frag_chunk - 1) / frag_chunk;
      refined.resize(std::max(refined.size(), n_frag_chunks));
      tbb::parallel_for(std::size_t{0}, n_frag_chunks, [&](std::size_t c) {
        Refined& out = refined[c];
        out.clear();
        NeighborhoodQuery& query = queries_.local();
        const std::size_t end = std::min(fragments.size(), (c + 1) * frag_chunk);
        for (std::size_t i = c * frag_chunk; i < end; ++i) {
          // The fragments are in the mesh's face order, scattered over the sampler's arrays:
          // fetch a later fragment's face data ahead.
          if (i + 16 < end) __builtin_prefetch(&disks_[fragments[i + 16].face]);
          if (i + 8 < end) prefetch_face(fragments[i + 8].face);
          refine(fragments[i], query, out);
        }
      });
      next.clear();
      for (std::size_t c = 0; c < n_frag_chunks; ++c) {
        const Refined& out = refined[c];
        next.insert(next.end(), out.kept.begin(), out.kept.end());
        info.blocked_fragments += out.blocked;
        info.unresolved_fragments += out.unresolved;
        info.asymmetric_rejections += out.asymmetric;
        blocked_cover_ = std::max(blocked_cover_, out.cover);
      }
      fragments.swap(next);
      report_progress(options_.progress, "sampling",
                      (static_cast<double>(level - 1) + 0.5) / static_cast<double>(n_levels));
    }
    tbb::parallel_sort(touched_.begin(), touched_.end());
    // The grading reads the lists of the touched faces: without the entries no later use
    // needs, as a pass over every face would have left them.
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, touched_.size(), 1024),
                      [&](const tbb::blocked_range<std::size_t>& r) {
                        for (std::size_t i = r.begin(); i != r.end(); ++i) {
                          std::erase_if(disks_[touched_[i]], stale);
                        }
                      });
    info.covering_radius = std::max(radius, blocked_cover_);
    info.total = samples_.size();
    info.added = samples_.size() - before;
    info.seconds = seconds_since(t0);
    return info;
  }

 private:
  struct Dart {
    double pick;  // in [0, total area of the small fragments)
    double r1, r2;
    SurfacePoint where;
    std::uint32_t target;  // the void it went to, in the exact void filling
    bool rejected;
  };

  // The darts of a round: n of them, three numbers each, drawn in order whatever happens to
  // them: a pick in [0, total) of the cumulative areas and (r1, r2) with r1 + r2 <= 1.
  static void draw_darts(std::size_t n, double total, Random& rng, std::vector<Dart>& darts) {
    darts.resize(n);
    for (Dart& dart : darts) {
      dart.pick = rng.uniform() * total;
      double r1 = rng.uniform();
      double r2 = rng.uniform();
      if (r1 + r2 > 1.0) {
        r1 = 1.0 - r1;
        r2 = 1.0 - r2;
      }
      dart.r1 = r1;
      dart.r2 = r2;
    }
  }

  // The fragment of a whole face.
  static Fragment whole_face(std::uint32_t f) { return {f, 0, {0.0, 1.0, 0.0}, {0.0, 0.0, 1.0}}; }

  // A face's uncovered part, held by a convex polygon of the face (its corners by their
  // barycentric (u, v)), with the polygon's area.
  static constexpr std::size_t max_void_vertices = 12;
  // Rounds in which a void's face takes darts but no sample (its list unchanged) before it is
  // refined instead.
  static constexpr std::uint32_t kIdleRounds = 3;
  // Rounds of the exact void filling in a level at most.
  static constexpr std::size_t kMaxVoidRounds = 256;
  struct Void {
    std::uint32_t face = 0;
    std::uint32_t checked = 0;  // size of the face's list of balls when the polygon was found
    std::uint32_t idle = 0;     // rounds since
    std::uint32_t n = 0;        // polygon corners
    bool partial = false;       // the face may have an uncovered piece held by no void
    double area = 0.0;
    std::array<double, max_void_vertices> u{};
    std::array<double, max_void_vertices> v{};
  };
  struct VoidRound {
    std::vector<Void> kept;
    std::vector<Fragment> fallback;
    void clear() {
      kept.clear();
      fallback.clear();
    }
  };

  // The chunks' voids into `voids` (replaced) and their fragments after `fallback`, in order.
  static void merge_parts(std::span<const VoidRound> parts, std::vector<Void>& voids,
                          std::vector<Fragment>& fallback) {
    std::size_t n = 0;
    for (const VoidRound& part : parts) n += part.kept.size();
    voids.clear();
    voids.reserve(n);
    for (const VoidRound& part : parts) {
      voids.insert(voids.end(), part.kept.begin(), part.kept.end());
      fallback.insert(fallback.end(), part.fallback.begin(), part.fallback.end());
    }
  }

  enum class VoidChange { none, gone, some };
  // What the balls added to a face's list since a void was found do to it: nothing (none of
  // them meets its polygon), away (one holds the polygon's corners, and so the polygon), or
  // something else.
  [[nodiscard]] VoidChange void_change(const Void& item, std::span<const Ball> balls) const {
    std::array<Vec3, max_void_vertices> corners;
    Vec3 mid{};
    for (std::uint32_t k = 0; k < item.n; ++k) {
      corners[k] = point(item.face, item.u[k], item.v[k]);
      mid += corners[k];
    }
    mid *= 1.0 / static_cast<double>(item.n);
    double big_r2 = 0.0;
    for (std::uint32_t k = 0; k < item.n; ++k) big_r2 = std::max(big_r2, squared_distance(mid, corners[k]));
    const double reach = (radius_ + std::sqrt(big_r2)) * (1.0 + 1e-9);
    bool touched = false;
    for (std::size_t b = item.checked; b < balls.size(); ++b) {
      const Ball& ball = balls[b];
      if (!(ball.enter < radius_)) continue;
      if (!(squared_distance(ball.p, mid) < reach * reach)) continue;
      touched = true;
      bool all = true;
      for (std::uint32_t k = 0; k < item.n && all; ++k) all = squared_distance(ball.p, corners[k]) < radius2_;
      if (all) return VoidChange::gone;
    }
    return touched ? VoidChange::some : VoidChange::none;
  }

  // What find_voids found: voids, none (the face is covered), or uncovered points without
  // area (the caller certifies the face with covered()).
  enum class VoidSearch { found, covered, degenerate };
  // The uncovered part of face f, the face minus the balls of its list (a ball meets the
  // face's plane in a disc, and N_r(s) holds the whole disc ∩ face when it enters the face),
  // as voids appended to `out`: the polygons of UncoveredPieces, a polygon of more than
  // max_void_vertices corners replaced by the whole face.
  VoidSearch find_voids(std::uint32_t f, std::span<const Ball> balls, std::vector<Void>& out) const {
    const FaceGeometry& g = geometry_[f];
    const double lab = norm(g.ab);
    const Vec3 e1 = g.ab * (1.0 / lab);
    const Vec3 normal = normalized(cross(g.ab, g.ac));
    const Vec3 e2 = cross(normal, e1);
    // The face in its plane: (0, 0), (lab, 0), (cx, cy).
    const double cx = dot(g.ac, e1);
    const double cy = dot(g.ac, e2);
    const double mx = (lab + cx) / 3.0;
    const double my = cy / 3.0;
    const double big_r = std::sqrt(std::max({mx * mx + my * my, (mx - lab) * (mx - lab) + my * my,
                                             (mx - cx) * (mx - cx) + (my - cy) * (my - cy)}));
    thread_local std::vector<PlaneDisc> discs;
    thread_local UncoveredPieces pieces;
    discs.clear();
    for (const Ball& ball : balls) {
      if (!(ball.enter < radius_)) continue;
      const Vec3 d = ball.p - g.a;
      const double h = dot(d, normal);
      const double r2 = radius2_ - h * h;
      if (!(r2 > 0.0)) continue;
      const double x = dot(d, e1);
      const double y = dot(d, e2);
      // Only the discs that may meet the face.
      const double reach = std::sqrt(r2) + big_r;
      if (!((x - mx) * (x - mx) + (y - my) * (y - my) < reach * reach * (1.0 + 1e-9))) continue;
      discs.push_back({x, y, r2});
    }
    Void item;
    item.face = f;
    item.checked = static_cast<std::uint32_t>(balls.size());
    switch (pieces.find(lab, cx, cy, discs)) {
      case UncoveredResult::covered:
        return VoidSearch::covered;
      case UncoveredResult::degenerate:
        return VoidSearch::degenerate;
      case UncoveredResult::pieces:
        break;
    }
    item.partial = pieces.dropped() > 0;
    for (std::size_t k = 0; k < pieces.size(); ++k) {
      const auto polygon = pieces.polygon(k);
      if (polygon.size() > max_void_vertices) {
        // A polygon of many corners: the whole face holds it too.
        item.n = 3;
        item.u = {0.0, 1.0, 0.0};
        item.v = {0.0, 0.0, 1.0};
        item.area = g.area;
      } else {
        item.n = static_cast<std::uint32_t>(polygon.size());
        for (std::size_t i = 0; i < polygon.size(); ++i) {
          item.u[i] = polygon[i][0];
          item.v[i] = polygon[i][1];
        }
        item.area = pieces.twice_area(k) * g.area;
      }
      out.push_back(item);
    }
    return VoidSearch::found;
  }

  // The point of a void's polygon at `rest` in [0, area) of a fan of triangles from its first
  // corner, placed in that triangle by (r1, r2), r1 + r2 <= 1.
  [[nodiscard]] SurfacePoint void_point(const Void& item, double rest, double r1, double r2) const {
    const double target = rest / item.area;  // a share of the polygon
    double twice_area = 0.0;
    std::array<double, max_void_vertices> cumulative{};
    for (std::uint32_t i = 1; i + 1 < item.n; ++i) {
      twice_area += (item.u[i] - item.u[0]) * (item.v[i + 1] - item.v[0]) -
                    (item.v[i] - item.v[0]) * (item.u[i + 1] - item.u[0]);
      cumulative[i] = twice_area;
    }
    std::uint32_t t = 1;
    while (t + 2 < item.n && !(target * twice_area < cumulative[t])) ++t;
    SurfacePoint where;
    where.face = item.face;
    where.u = item.u[0] + r1 * (item.u[t] - item.u[0]) + r2 * (item.u[t + 1] - item.u[0]);
    where.v = item.v[0] + r1 * (item.v[t] - item.v[0]) + r2 * (item.v[t + 1] - item.v[0]);
    return where;
  }

  // Tries the placed darts of a round: those landing in a ball registered before the round
  // are rejected in parallel (the balls only grow, so the sequential pass would reject them
  // too), ...
  void try_darts(std::vector<Dart>& darts, std::uint32_t level, SamplingLevel& info) {
    std::vector<std::uint32_t>& batch = buffers_.batch;
    std::vector<std::uint32_t>& dependent = buffers_.dependent;
    std::vector<Vec3>& batch_points = buffers_.batch_points;
    const std::size_t flood_batch = flood_batch_;
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, darts.size(), 1024),
                      [&](const tbb::blocked_range<std::size_t>& range) {
                        for (std::size_t k = range.begin(); k < range.end(); ++k) {
                          if (k + 16 < range.end()) __builtin_prefetch(&disks_[darts[k + 16].where.face]);
                          if (k + 8 < range.end()) prefetch_face(darts[k + 8].where.face);
                          darts[k].rejected = in_some_ball(darts[k].where);
                        }
                      });
    // ... and the others tried in order, in batches whose floods run in parallel ahead
    // (a flood depends on the mesh only). A batch takes the next darts that are in no
    // ball now; its size keeps the speculative flood work small when the floods are large.
    // (A dart not rejected before the round can only be in the balls of the round's
    // samples, and one taken into a batch only in those of the samples added since.)
    const auto round_first = static_cast<std::uint32_t>(samples_.size());
    for (std::size_t k = 0; k < darts.size();) {
      batch.clear();
      dependent.clear();
      const auto batch_first = static_cast<std::uint32_t>(samples_.size());
      std::size_t j = k;
      batch_points.clear();
      for (; j < darts.size() && batch.size() < flood_batch && dependent.size() < flood_batch; ++j) {
        if (!darts[j].rejected && !in_some_ball(darts[j].where, round_first)) {
          // A dart closer than r to an earlier candidate of the batch depends on whether
          // that one is taken (it is then nearly always in its ball): it is tried in its
          // turn, flooding only if it is still free. The others are no closer than r to any
          // earlier candidate, so none of those changes their tests: they flood ahead.
          const SurfacePoint& w = darts[j].where;
          const Vec3 q = point(w.face, w.u, w.v);
          if (std::any_of(batch_points.begin(), batch_points.end(),
                          [&](const Vec3& x) { return squared_distance(x, q) < radius2_; })) {
            dependent.push_back(static_cast<std::uint32_t>(j));
          } else {
            batch.push_back(static_cast<std::uint32_t>(j));
          }
          batch_points.push_back(q);
        }
      }
      flood_batch_of(darts, batch);
      for (std::size_t b = 0, e = 0; k < j; ++k) {
        ++info.darts;
        if (b < batch.size() && batch[b] == k) {
          if (!try_insert(darts[k].where, floods_[b], held_[b] != 0, batch_first, level, info)) {
            ++info.rejected_darts;
          }
          ++b;
        } else if (e < dependent.size() && dependent[e] == k) {
          ++e;
          const SurfacePoint& w = darts[k].where;
          if (in_some_ball(w, batch_first)) {
            ++info.rejected_darts;
            continue;
          }
          const Vec3 q = point(w.face, w.u, w.v);
          const auto& reach = queries_.local().entry_radii(q, w.face, flood_limit_);
          if (!try_insert(w, reach, holds_sample(q, reach), batch_first, level, info)) {
            ++info.rejected_darts;
          }
        } else {
          ++info.rejected_darts;
        }
      }
    }
  }

  // The entry radii up to the flood limit of the darts batch[b] into floods_[b].
  template <class Darts>
  void flood_batch_of(const Darts& darts, const std::vector<std::uint32_t>& batch) {
    if (floods_.size() < batch.size()) floods_.resize(batch.size());
    held_.resize(batch.size());
    const auto flood = [&](std::size_t b, NeighborhoodQuery& query) {
      const SurfacePoint& where = darts[batch[b]].where;
      const Vec3 q = point(where.face, where.u, where.v);
      const auto& reach = query.entry_radii(q, where.face, flood_limit_);
      floods_[b].assign(reach.begin(), reach.end());
      held_[b] = holds_sample(q, reach) ? 1 : 0;
    };
    if (batch.size() <= 1) {
      for (std::size_t b = 0; b < batch.size(); ++b) flood(b, queries_.local());
      return;
    }
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, batch.size(), 1),
                      [&](const tbb::blocked_range<std::size_t>& range) {
                        NeighborhoodQuery& query = queries_.local();
                        for (std::size_t b = range.begin(); b < range.end(); ++b) flood(b, query);
                      });
  }

  // What the refinement of one chunk of fragments produced.
  struct Refined {
    std::vector<Fragment> kept;
    std::vector<Ball> near;            // scratch: the balls meeting the fragment being refined
    std::vector<std::uint8_t> masks;  // scratch: which of its corners and midpoints each holds
    std::size_t blocked = 0;
    std::size_t unresolved = 0;
    std::size_t asymmetric = 0;
    double cover = 0.0;  // covering radius needed by the blocked fragments
    void clear() {
      kept.clear();
      blocked = unresolved = asymmetric = 0;
      cover = 0.0;
    }
  };

  // Drops a covered fragment, or a blocked one, or keeps its uncovered children.
  void refine(const Fragment& frag, NeighborhoodQuery& query, Refined& out) const {
    // Only the balls meeting the fragment matter, for it and its children: a ball whose
    // centre is at least r + R from the centroid (R: the fragment's circumradius about it)
    // holds no point of it.
    const std::vector<Ball>& all_balls = disks_[frag.face];
    {
      const Vec3 c0 = point(frag.face, frag.u[0], frag.v[0]);
      const Vec3 c1 = point(frag.face, frag.u[1], frag.v[1]);
      const Vec3 c2 = point(frag.face, frag.u[2], frag.v[2]);
      const Vec3 mid = (c0 + c1 + c2) * (1.0 / 3.0);
      const double big_r =
          std::sqrt(std::max({squared_distance(mid, c0), squared_distance(mid, c1), squared_distance(mid, c2)}));
      const double reach = (radius_ + big_r) * (1.0 + 1e-9);
      const double reach2 = reach * reach;
      // Every ball is copied and the count advances only for those kept: no branch to
      // mispredict on each ball.
      out.near.resize(all_balls.size());
      std::size_t n_near = 0;
      for (const Ball& ball : all_balls) {
        out.near[n_near] = ball;
        n_near += ball.enter < radius_ && squared_distance(ball.p, mid) < reach2 ? 1 : 0;
      }
      out.near.resize(n_near);
    }
    const std::span<const Ball> near(out.near);
    // The fragment's corners and edge midpoints (its children's corners), and which of them
    // each ball holds: the first stage of covered() for the fragment and its four children.
    const double mu[3] = {0.5 * (frag.u[0] + frag.u[1]), 0.5 * (frag.u[1] + frag.u[2]),
                          0.5 * (frag.u[2] + frag.u[0])};
    const double mv[3] = {0.5 * (frag.v[0] + frag.v[1]), 0.5 * (frag.v[1] + frag.v[2]),
                          0.5 * (frag.v[2] + frag.v[0])};
    const std::array<Vec3, 6> pts = {point(frag.face, frag.u[0], frag.v[0]), point(frag.face, frag.u[1], frag.v[1]),
                                     point(frag.face, frag.u[2], frag.v[2]), point(frag.face, mu[0], mv[0]),
                                     point(frag.face, mu[1], mv[1]),         point(frag.face, mu[2], mv[2])};
    out.masks.clear();
    for (const Ball& ball : near) {
      unsigned mask = 0;
      for (unsigned k = 0; k < 6; ++k) mask |= squared_distance(ball.p, pts[k]) < radius2_ ? 1U << k : 0U;
      out.masks.push_back(static_cast<std::uint8_t>(mask));
    }
    // covered() of the sub-triangle with corners pts[a], pts[b], pts[c].
    const auto covered_by = [&](unsigned a, unsigned b, unsigned c) {
      const unsigned bits = (1U << a) | (1U << b) | (1U << c);
      unsigned held = 0;
      for (const std::uint8_t m : out.masks) {
        if ((m & bits) == bits) return true;
        held |= m;
      }
      return (held & bits) == bits && covered_clipped(pts[a], pts[b], pts[c], near, nullptr);
    };
    if (frag.checked != all_balls.size() && covered_by(0, 1, 2)) return;
    if (static_cast<int>(frag.depth) >= options_.max_fragment_depth) {
      if (blocked(frag, near, true, query, out.cover)) {
        ++out.blocked;
      } else {
        ++out.unresolved;
      }
      return;
    }
    if (frag.depth >= 2 && blocked(frag, near, false, query, out.cover)) {
      ++out.blocked;
      ++out.asymmetric;
      return;
    }
    const std::uint32_t d = frag.depth + 1;
    Fragment children[4] = {
        {frag.face, d, {frag.u[0], mu[0], mu[2]}, {frag.v[0], mv[0], mv[2]}},
        {frag.face, d, {mu[0], frag.u[1], mu[1]}, {mv[0], frag.v[1], mv[1]}},
        {frag.face, d, {mu[2], mu[1], frag.u[2]}, {mv[2], mv[1], frag.v[2]}},
        {frag.face, d, {mu[0], mu[1], mu[2]}, {mv[0], mv[1], mv[2]}},
    };
    // The children's corners in pts, in their corner order.
    constexpr std::array<std::array<unsigned, 3>, 4> corners = {{{0, 3, 5}, {3, 1, 4}, {5, 4, 2}, {3, 4, 5}}};
    for (std::size_t i = 0; i < 4; ++i) {
      if (!covered_by(corners[i][0], corners[i][1], corners[i][2])) {
        children[i].checked = static_cast<std::uint32_t>(all_balls.size());
        out.kept.push_back(children[i]);
      }
    }
  }

  // The first level after `level` at which a face with this bound is due (bound at or above
  // the level's radius), or due_.size() when none is.
  [[nodiscard]] std::uint32_t due_level(double bound, std::uint32_t level) const {
    auto w = static_cast<std::uint32_t>(level + 1);
    while (w < radii_.size() && bound < radii_[w] * (1.0 - 1e-9)) ++w;
    return w < radii_.size() ? w : static_cast<std::uint32_t>(due_.size());
  }

  // Starts loading face f's geometry and list of balls (a hint: no effect on the result).
  void prefetch_face(std::uint32_t f) const {
    __builtin_prefetch(&geometry_[f]);
    const std::vector<Ball>& balls = disks_[f];
    if (!balls.empty()) {
      __builtin_prefetch(balls.data());
      __builtin_prefetch(reinterpret_cast<const char*>(balls.data()) + 64);
    }
  }

  [[gnu::always_inline]] Vec3 point(std::uint32_t face, double u, double v) const {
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

  // True when the open balls of the samples whose neighbourhood reaches the face cover the
  // whole fragment. All balls of a level have the radius r, so their union is the union over
  // i of (ball i ∩ Voronoi cell i of the centres): the fragment is covered exactly when, for
  // every i, the part of the fragment closer to centre i than to the other centres (a convex
  // polygon: the triangle clipped by the bisector planes) lies in ball i, i.e. its vertices
  // do. One ball holding the three corners is the quick case.
  //
  // With `bound`, a covered fragment also gets an upper bound on the localized distance
  // from its points to the nearest sample, max(enter, |x - centre|) over the ball of a point
  // x's cell (its clipped polygon's vertices bound |x - centre|, the polygon being convex),
  // or over the best single ball holding the corners. It stays valid as samples are added.
  static constexpr std::size_t max_vertices = 40;
  struct ClipScratch {
    std::array<Vec3, max_vertices> balls;
    std::array<double, max_vertices> enters;
    std::array<Vec3, max_vertices> poly;
    std::array<Vec3, max_vertices> clipped;
    std::array<double, max_vertices> dist2;
    std::array<double, max_vertices> clipped_dist2;
    std::array<double, max_vertices> side;
    std::array<std::pair<double, std::uint32_t>, max_vertices> order;
    std::array<double, max_vertices> norm2;                              // |x_i|^2
    std::array<std::array<double, max_vertices>, max_vertices> between;  // |x_i - x_j|^2, i < j
  };

  // `all_balls` holds at least the balls of the face's list that meet the fragment.
  bool covered(const Fragment& f, std::span<const Ball> all_balls, double* bound = nullptr) const {
    const Vec3 c0 = point(f.face, f.u[0], f.v[0]);
    const Vec3 c1 = point(f.face, f.u[1], f.v[1]);
    const Vec3 c2 = point(f.face, f.u[2], f.v[2]);
    bool held0 = false;
    bool held1 = false;
    bool held2 = false;
    double single = kInf;  // best single-ball bound, with `bound`
    for (const Ball& ball : all_balls) {
      if (!(ball.enter < radius_)) continue;
      const Vec3& p = ball.p;
      const double d0 = squared_distance(p, c0);
      const double d1 = squared_distance(p, c1);
      const double d2 = squared_distance(p, c2);
      const bool in0 = d0 < radius2_;
      const bool in1 = d1 < radius2_;
      const bool in2 = d2 < radius2_;
      if (in0 && in1 && in2) {
        if (bound == nullptr) return true;
        single = std::min(single, std::max(ball.enter, std::sqrt(std::max({d0, d1, d2}))));
        continue;
      }
      held0 = held0 || in0;
      held1 = held1 || in1;
      held2 = held2 || in2;
    }
    if (single < kInf) {
      *bound = single;
      return true;
    }
    // A corner in no ball is an uncovered point (this also settles fewer than two balls).
    if (!(held0 && held1 && held2)) return false;
    return covered_clipped(c0, c1, c2, all_balls, bound);
  }

  // The rest of covered() for a fragment with corners c0, c1, c2, each in some ball, none of
  // the balls holding all three.
  bool covered_clipped(const Vec3& c0, const Vec3& c1, const Vec3& c2, std::span<const Ball> all_balls,
                       double* bound) const {
    // Only the balls meeting the fragment matter: dropping a ball that holds no point of
    // the fragment leaves the union over the fragment unchanged. A ball whose centre is at
    // least r + R from the centroid (R: the fragment's circumradius about it) holds none.
    const Vec3 mid = (c0 + c1 + c2) * (1.0 / 3.0);
    const double big_r =
        std::sqrt(std::max({squared_distance(mid, c0), squared_distance(mid, c1), squared_distance(mid, c2)}));
    const double reach = (radius_ + big_r) * (1.0 + 1e-9);
    const double reach2 = reach * reach;
    // Per-thread scratch arrays: Vec3 zero-initializes, and these would be cleared on
    // every call otherwise.
    thread_local ClipScratch scratch;
    std::array<Vec3, max_vertices>& balls = scratch.balls;
    std::array<double, max_vertices>& enters = scratch.enters;
    std::size_t n_balls = 0;
    bool held_m = false;
    for (const Ball& ball : all_balls) {
      if (!(ball.enter < radius_)) continue;
      const double d2 = squared_distance(ball.p, mid);
      if (!(d2 < reach2)) continue;
      held_m = held_m || d2 < radius2_;
      if (n_balls + 3 >= max_vertices) return false;  // never seen; fall back to splitting
      enters[n_balls] = ball.enter;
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
    std::array<std::pair<double, std::uint32_t>, max_vertices>& order = scratch.order;
    for (std::size_t bi = 0; bi < n_balls; ++bi) scratch.norm2[bi] = squared_norm(balls[bi]);
    double worst = 0.0;  // largest squared distance from a cell's vertex to its centre
    double worst_enter = 0.0;
    for (std::size_t bi = 0; bi < n_balls; ++bi) {
      const Vec3& xi = balls[bi];
      // The other centres by distance to xi (ties by index): the nearest bisectors cut the
      // most, so the clipped polygon soon lies in ball i (clipping only shrinks it) or
      // vanishes. The distances to the earlier centres were found for those (the squared
      // distance is symmetric, bit for bit); the order by insertion, the lists being short.
      std::size_t n_order = 0;
      for (std::size_t bj = 0; bj < n_balls; ++bj) {
        if (bj == bi) continue;
        double d2;
        if (bj < bi) {
          d2 = scratch.between[bj][bi];
        } else {
          d2 = squared_distance(balls[bj], xi);
          scratch.between[bi][bj] = d2;
        }
        const std::pair<double, std::uint32_t> item{d2, static_cast<std::uint32_t>(bj)};
        std::size_t at = n_order++;
        for (; at > 0 && item < order[at - 1]; --at) order[at] = order[at - 1];
        order[at] = item;
      }
      // The polygon, with each vertex's squared distance to xi and signed distance to
      // the current bisector, in two buffers swapped after each cut.
      Vec3* poly = scratch.poly.data();
      Vec3* clipped = scratch.clipped.data();
      double* dist2 = scratch.dist2.data();
      double* clipped_dist2 = scratch.clipped_dist2.data();
      double* side = scratch.side.data();
      std::size_t n = 3;
      poly[0] = c0;
      poly[1] = c1;
      poly[2] = c2;
      std::size_t outside = 0;  // vertices not in ball i
      for (std::size_t k = 0; k < 3; ++k) {
        dist2[k] = squared_distance(poly[k], xi);
        outside += dist2[k] < radius2_ ? 0 : 1;
      }
      bool inside = false;
      for (std::size_t oj = 0; oj < n_order && n > 0; ++oj) {
        const Vec3& xj = balls[order[oj].second];
        // Keep |x - xi|^2 <= |x - xj|^2, i.e. 2 x.(xj - xi) <= |xj|^2 - |xi|^2.
        const Vec3 normal = (xj - xi) * 2.0;
        const double offset = scratch.norm2[order[oj].second] - scratch.norm2[bi];
        bool cut = false;
        for (std::size_t k = 0; k < n; ++k) {
          side[k] = dot(poly[k], normal) - offset;
          cut = cut || side[k] > 0.0;
        }
        if (!cut) continue;  // the polygon is unchanged
        std::size_t m = 0;
        outside = 0;
        for (std::size_t k = 0; k < n; ++k) {
          const std::size_t k1 = k + 1 == n ? 0 : k + 1;
          const double da = side[k];
          const double db = side[k1];
          if (da <= 0.0) {
            clipped_dist2[m] = dist2[k];
            outside += dist2[k] < radius2_ ? 0 : 1;
            clipped[m++] = poly[k];
          }
          if ((da < 0.0 && db > 0.0) || (da > 0.0 && db < 0.0)) {
            const Vec3& a = poly[k];
            const Vec3& b = poly[k1];
            clipped[m] = a + (b - a) * (da / (da - db));
            clipped_dist2[m] = squared_distance(clipped[m], xi);
            outside += clipped_dist2[m] < radius2_ ? 0 : 1;
            ++m;
          }
        }
        n = m;
        std::swap(poly, clipped);
        std::swap(dist2, clipped_dist2);
        inside = outside == 0;
        // Further clipping keeps it inside ball i. For a bound, the cell is clipped in full:
        // the bound is then the face's exact covering distance (up to the enter radii), and
        // at the later levels more faces skip their test.
        if (inside && bound == nullptr) break;
      }
      if (!inside && outside > 0 && n > 0) return false;
      if (bound != nullptr && n > 0) {
        // The polygon (the cell, or a part of the triangle holding it) lies in ball i.
        for (std::size_t k = 0; k < n; ++k) worst = std::max(worst, dist2[k]);
        worst_enter = std::max(worst_enter, enters[bi]);
      }
    }
    if (bound != nullptr) *bound = std::max(worst_enter, std::sqrt(worst));
    return true;
  }

  // The first of `balls` (in sample order) whose N_r holds x, a point of their face.
  std::uint32_t disk_holding(std::span<const Ball> balls, const Vec3& x) const {
    for (const Ball& ball : balls) {
      if (ball.enter < radius_ && squared_distance(ball.p, x) < radius2_) return ball.id;
    }
    return Vertex::invalid_index;
  }

  // A sample inside N_r(x), or invalid when x could take a sample.
  std::uint32_t blocking_sample(std::uint32_t face, const Vec3& x, NeighborhoodQuery& query) const {
    // N_r(x) lies in the ball B(x, r): without a sample there, no flood is needed.
    if (!grid_.any_within(x, radius_, pos_)) return Vertex::invalid_index;
    // The first such sample of faces_within's order, the flood ending there.
    std::uint32_t found = Vertex::invalid_index;
    query.first_within(x, face, radius_, [&](std::uint32_t g) {
      for (std::uint32_t s : samples_in_face_[g]) {
        if (squared_distance(samples_[s].position, x) < radius2_) {
          found = s;
          return true;
        }
      }
      return false;
    });
    return found;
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
  // `near`: the balls of the face's list meeting the fragment, in list order (a ball holding
  // a probe, a point of the fragment, is one of them).
  bool blocked(const Fragment& f, std::span<const Ball> near, bool at_depth_limit, NeighborhoodQuery& query,
               double& cover) const {
    const double cu = (f.u[0] + f.u[1] + f.u[2]) / 3.0;
    const double cv = (f.v[0] + f.v[1] + f.v[2]) / 3.0;
    // The centre first: in a void it is the likeliest free probe, which ends the test (the
    // outcome and the bound do not depend on the order).
    const std::array<std::pair<double, double>, 4> probes = {
        {{cu, cv}, {f.u[0], f.v[0]}, {f.u[1], f.v[1]}, {f.u[2], f.v[2]}}};
    std::array<std::uint32_t, 8> candidates{};
    std::size_t n_candidates = 0;
    bool asymmetric = false;
    for (const auto& [u, v] : probes) {
      const Vec3 x = point(f.face, u, v);
      const std::uint32_t holder = disk_holding(near, x);
      if (holder != Vertex::invalid_index) {
        candidates[n_candidates++] = holder;
        continue;
      }
      const std::uint32_t t = blocking_sample(f.face, x, query);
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
      const double enter = query.entry_radius(s.position, s.where.face, f.face, std::min(best, 4.0 * radius_));
      if (enter < kInf) best = std::min(best, std::max(enter, far));
    }
    if (!std::isfinite(best)) return false;
    // A hair above the bound: the neighbourhoods are open balls.
    cover = std::max(cover, best * (1.0 + 1e-12));
    return true;
  }

  // True when the point lies in a registered neighbourhood N_r, of a sample `since` or later
  // (the lists are in sample order, so those are at their ends).
  bool in_some_ball(const SurfacePoint& where, std::uint32_t since = 0) const {
    const Vec3 q = point(where.face, where.u, where.v);
    const std::vector<Ball>& balls = disks_[where.face];
    for (auto it = balls.rbegin(); it != balls.rend() && it->id >= since; ++it) {
      if (it->enter < radius_ && squared_distance(it->p, q) < radius2_) return true;
    }
    return false;
  }

  // `reach`: the entry radii of the point's neighbourhood up to the flood limit (for the
  // later levels and the grading), as entry_radii gives them.
  // `since`: the point lies in no neighbourhood of the samples before it.
  // True when N_r(q) holds a sample: the faces of N_r(q) are those of `reach` entered
  // below r (in no particular order in the list).
  bool holds_sample(const Vec3& q, std::span<const std::pair<std::uint32_t, double>> reach) const {
    for (const auto& [g, enter] : reach) {
      if (!(enter < radius_)) continue;
      for (std::uint32_t s : samples_in_face_[g]) {
        if (squared_distance(pos_[s], q) < radius2_) return true;
      }
    }
    return false;
  }

  // `held`: holds_sample(q, reach) over the samples before `since`; a batch's darts that
  // flood ahead are no closer than r to the samples since then, which change neither test.
  bool try_insert(const SurfacePoint& where, std::span<const std::pair<std::uint32_t, double>> reach,
                  bool held, std::uint32_t since, std::uint32_t level, SamplingLevel& info) {
    const Vec3 q = point(where.face, where.u, where.v);
    // q must lie in no existing sample's neighbourhood ...
    if (in_some_ball(where, since)) return false;
    // ... and its own neighbourhood must hold no sample.
    if (held) {
      ++info.asymmetric_rejections;
      return false;
    }
    const auto id = static_cast<std::uint32_t>(samples_.size());
    Sample smp;
    smp.where = where;
    smp.position = q;
    smp.level = level;
    smp.radius = radius_;
    samples_.push_back(smp);
    pos_.push_back(q);
    grid_.insert(id, q);
    samples_in_face_[where.face].push_back(id);
    for (const auto& [g, enter] : reach) {
      disks_[g].push_back({q, enter, id});
      if (touched_level_[g] != level) {
        touched_level_[g] = level;
        touched_.push_back(g);
      }
    }
    return true;
  }

  struct Buffers {
    std::vector<Fragment> fragments;
    std::vector<std::vector<Fragment>> open;
    std::vector<double> cumulative;
    std::vector<std::uint32_t> guide;
    std::vector<Fragment> next;
    std::vector<Refined> refined;
    std::vector<Dart> darts;
    std::vector<std::uint32_t> batch;      // the darts of a batch that flood ahead
    std::vector<std::uint32_t> dependent;  // the others, tried in their turn
    std::vector<Vec3> batch_points;
    std::vector<Void> voids;
    std::vector<Void> next_voids;
    std::vector<Fragment> fallback;
    std::vector<VoidRound> void_parts;
    std::vector<char> hit;  // per void of a round: a dart went there
  };

  const TriangleMesh& mesh_;
  Buffers buffers_;
  std::vector<Sample>& samples_;
  std::vector<std::vector<std::uint32_t>>& samples_in_face_;
  const std::vector<FaceGeometry>& geometry_;
  const std::vector<std::uint32_t>& order_;
  const std::vector<double>& radii_;  // radii_[w]: the radius of level w, radii_[0] = r_1 / c
  const SamplingOptions& options_;
  std::shared_ptr<const FaceAdjacency> adjacency_;
  tbb::enumerable_thread_specific<NeighborhoodQuery> queries_;
  std::vector<std::vector<Ball>> disks_;
  std::vector<std::uint32_t> touched_level_;  // per face, the last level that added to its list
  std::vector<std::uint32_t> touched_;        // the faces it did so for, this level
  std::vector<std::vector<std::pair<std::uint32_t, double>>> floods_;  // of a dart batch
  std::vector<char> held_;  // of a dart batch: N_r(dart) holds a sample from before the batch
  double total_area_ = 0.0;
  // Per face, an upper bound on the localized distance from its points to the nearest
  // sample, from the last coverage test of the whole face (+inf: unknown).
  std::vector<double> bound_;
  std::vector<std::vector<std::uint32_t>> due_;  // due_[w]: the faces to test at level w
  std::vector<Vec3> pos_;  // samples_[s].position, contiguous
  SampleGrid grid_;       // of pos_
  double radius_ = 0.0;
  double radius2_ = 0.0;
  double flood_limit_ = 0.0;
  double blocked_cover_ = 0.0;
  std::size_t flood_batch_ = 1;  // darts per flood batch, for the level
};

// A grading conflict: the inflating neighbourhood of `keeper` reaches `victim` (or the
// reverse, the victim being the new sample of the pair) at radius d.
struct Conflict {
  double d;
  std::uint32_t victim, keeper;
};

// The removal process of §6.3 over the conflicts of one level (any order: they are sorted
// here by (d, victim, keeper), a total order), setting alpha; returns the graded order.
std::vector<std::uint32_t> order_by_conflicts(std::vector<Conflict>& conflicts, std::vector<Sample>& samples,
                                              std::uint32_t begin, std::uint32_t end, double limit, bool coarsest,
                                              std::size_t& ungraded) {
  const auto is_new = [&](std::uint32_t s) { return s >= begin && s < end; };
  // The order compares every field, so equal conflicts are indistinguishable and any sort
  // (here a parallel one) gives the same sequence.
  tbb::parallel_sort(conflicts.begin(), conflicts.end(), [](const Conflict& x, const Conflict& y) {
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

// Orders the new samples [begin, end) of one level by the inflating-neighbourhood process
// of §6.3 and sets their alpha. Returns the permutation (indices into samples) in graded
// order and counts the samples no conflict removed (alpha set to the limit).
std::vector<std::uint32_t> grade_level(const TriangleMesh& mesh, const std::shared_ptr<const FaceAdjacency>& adjacency,
                                       std::vector<Sample>& samples,
                                       const std::vector<std::vector<std::uint32_t>>& samples_in_face,
                                       std::uint32_t begin, std::uint32_t end, double limit, bool coarsest,
                                       std::size_t& ungraded) {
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
  // (Few samples flood far: level 1's floods cover the whole mesh, one per chunk then.)
  const std::uint32_t chunk = end - begin < 64 ? 1 : 256;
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
  return order_by_conflicts(conflicts, samples, begin, end, limit, coarsest, ungraded);
}

// The same grading from the neighbourhood lists the sampler keeps, when they hold every
// entry below the limit (limit <= the flood limit of the level's samples): the conflicts are
// the pairs (a, b) of P_w, one of them new, with b in a face g whose list holds a with
// entry e, and d = max(e, |a - b|) < limit. Only faces whose list holds a new sample (each
// new sample is in its own face's list, entry 0) can have one. The conflict set is the one
// grade_level finds by flooding from every sample. `faces` lists those faces, each once.
std::vector<std::uint32_t> grade_level_from_lists(std::vector<Sample>& samples, const std::vector<Vec3>& positions,
                                                  const std::vector<std::vector<std::uint32_t>>& samples_in_face,
                                                  const std::vector<std::vector<Ball>>& disks,
                                                  const std::vector<std::uint32_t>& faces, std::uint32_t begin,
                                                  std::uint32_t end, double limit, std::size_t& ungraded) {
  const auto is_new = [&](std::uint32_t s) { return s >= begin && s < end; };
  const double limit2_margin = limit * limit * (1.0 + 1e-9);
  const auto n_faces = static_cast<std::uint32_t>(faces.size());
  constexpr std::uint32_t chunk = 1024;
  const std::uint32_t n_chunks = (n_faces + chunk - 1) / chunk;
  std::vector<std::vector<Conflict>> found(n_chunks);
  tbb::parallel_for(std::uint32_t{0}, n_chunks, [&](std::uint32_t c) {
    std::vector<Conflict>& out = found[c];
    for (std::uint32_t i = c * chunk; i < std::min(n_faces, (c + 1) * chunk); ++i) {
      const std::uint32_t g = faces[i];
      const std::vector<Ball>& balls = disks[g];
      for (const Ball& ball : balls) {
        if (!(ball.enter < limit)) continue;
        const std::uint32_t a = ball.id;
        for (std::uint32_t b : samples_in_face[g]) {
          if (b >= end) break;
          if (b == a) continue;
          if (!is_new(a) && !is_new(b)) continue;
          const double d2 = squared_distance(ball.p, positions[b]);
          if (!(d2 < limit2_margin)) continue;
          const double d = std::max(ball.enter, std::sqrt(d2));
          if (!(d < limit)) continue;
          const std::uint32_t victim = is_new(b) ? b : a;
          out.push_back({d, victim, victim == b ? a : b});
        }
      }
    }
  });
  std::vector<Conflict> conflicts;
  for (auto& f : found) conflicts.insert(conflicts.end(), f.begin(), f.end());
  return order_by_conflicts(conflicts, samples, begin, end, limit, false, ungraded);
}

// Pairs of samples closer than alpha in space, kept from level to level: the pairs of P_w
// closer than r_w are those of P_{w-1} closer than r_{w-1} that still are, and those with a
// new sample, found in the sampler's grid of all samples (its cells are at least 2 r_w, so
// that the ball B(p, r_w) meets about 2 x 2 x 2 of them).
class ClosePairs {
 public:
  using Pairs = std::vector<std::pair<std::uint32_t, std::uint32_t>>;
  const Pairs& update(const std::vector<Vec3>& positions, const SampleGrid& grid, std::uint32_t begin,
                      double alpha) {
    const double alpha2 = alpha * alpha;
    const auto end = static_cast<std::uint32_t>(positions.size());
    std::erase_if(pairs_, [&](const Pairs::value_type& p) {
      return !(squared_distance(positions[p.first], positions[p.second]) < alpha2);
    });
    // The new samples' pairs, found in parallel by fixed chunks (the pairs are sorted below).
    constexpr std::uint32_t chunk = 1024;
    const std::uint32_t n_chunks = (end - begin + chunk - 1) / chunk;
    found_.resize(std::max<std::size_t>(found_.size(), n_chunks));
    tbb::parallel_for(std::uint32_t{0}, n_chunks, [&](std::uint32_t c) {
      Pairs& out = found_[c];
      out.clear();
      for (std::uint32_t j = begin + c * chunk; j < std::min(end, begin + (c + 1) * chunk); ++j) {
        const Vec3& pj = positions[j];
        grid.for_each_within(pj, alpha, positions, [&](std::uint32_t i) {
          if (i < j) out.emplace_back(i, j);
        });
      }
    });
    for (std::uint32_t c = 0; c < n_chunks; ++c) pairs_.insert(pairs_.end(), found_[c].begin(), found_[c].end());
    std::sort(pairs_.begin(), pairs_.end());
    return pairs_;
  }

 private:
  Pairs pairs_;
  std::vector<Pairs> found_;
};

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

  // The sampler numbers the faces along a space-filling curve (face order[i] is its face i),
  // so that the floods and the per-face lists of nearby faces share the cache; the samples
  // get the mesh's face numbers back at the end. That numbering, the face geometry and the
  // adjacency are made while the local feature size is estimated (it needs none of them).
  std::vector<std::uint32_t> order;
  std::vector<FaceGeometry> geometry(mesh.n_faces());
  std::shared_ptr<const FaceAdjacency> adjacency;
  double area = 0.0;
  double finest = options.finest_radius;
  tbb::parallel_invoke(
      [&] {
        order = spatial_face_order(mesh);
        for (Face f : mesh.faces()) {
          const auto v = mesh.vertices(f);
          const Vec3 a = mesh.position(v[0]);
          area += 0.5 * norm(cross(mesh.position(v[1]) - a, mesh.position(v[2]) - a));
        }
        for (std::uint32_t i = 0; i < mesh.n_faces(); ++i) {
          const auto v = mesh.vertices(Face(order[i]));
          FaceGeometry& g = geometry[i];
          g.a = mesh.position(v[0]);
          g.ab = mesh.position(v[1]) - g.a;
          g.ac = mesh.position(v[2]) - g.a;
          g.area = 0.5 * norm(cross(g.ab, g.ac));
        }
        adjacency = std::make_shared<const FaceAdjacency>(mesh, order);
      },
      [&] {
        if (finest > 0.0) return;
        const auto t0 = Clock::now();
        report_progress(options.progress, "local feature size", 0.0);
        const LfsEstimate lfs = estimate_local_feature_size(mesh);
        result.lfs_min = lfs.min;
        result.lfs_median = lfs.median;
        result.seconds_lfs = seconds_since(t0);
        finest = lfs.min;
      });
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
  std::vector<std::uint32_t> graded;
  {
    const auto t0 = Clock::now();
    double grading = 0.0;
    // radii[w] = r_w; the new samples of level w flood up to the previous level's radius
    // r_{w-1} (r_0 = r_1 / c): the grading of this level and of the later ones reads no farther.
    std::vector<double> radii(n_levels + 1);
    for (std::uint32_t w = 0; w <= n_levels; ++w) {
      radii[w] = finest * std::pow(options.ratio, -static_cast<double>(n_levels - w));
    }
    LevelSampler sampler(mesh, samples, samples_in_face, geometry, adjacency, order, radii, options);
    ClosePairs close_pairs;
    MisplacedPairCounter misplaced(mesh);
    for (std::uint32_t w = 1; w <= n_levels; ++w) {
      const double r = radii[w];
      const double flood_limit = radii[w - 1];
      const auto begin = static_cast<std::uint32_t>(samples.size());
      result.levels.push_back(sampler.run(w));
      SamplingLevel& info = result.levels.back();
      if (options.count_misplaced_pairs) {
        const auto& candidates = close_pairs.update(sampler.positions(), sampler.grid(), begin, r);
        if (!candidates.empty()) {
          std::vector<SurfacePoint> where;
          where.reserve(samples.size());
          for (const Sample& smp : samples) where.push_back({order[smp.where.face], smp.where.u, smp.where.v});
          const MisplacedPairs mp = misplaced.count(where, candidates, info.covering_radius);
          info.close_pairs = mp.candidates;
          info.misplaced_pairs = mp.misplaced;
        }
      }
      report_progress(options.progress, "sampling", static_cast<double>(w) / n_levels);

      // Grading (§6.3), right after the level: the neighbourhood lists still hold every
      // entry below r_{w-1}.
      const auto tg = Clock::now();
      // Level 1 has no previous level to bound the conflicts: pairs farther than four
      // radii are left unordered, and the samples surviving them get alpha = 4 r_1 (the
      // prefix they end is conflict-free at that radius) and beta = +inf.
      const double limit = w == 1 ? 4.0 * info.covering_radius : result.levels[w - 2].covering_radius;
      const auto end = static_cast<std::uint32_t>(samples.size());
      const std::vector<std::uint32_t> graded_level =
          w > 1 && limit <= flood_limit
              ? grade_level_from_lists(samples, sampler.positions(), samples_in_face, sampler.disks(),
                                       sampler.touched(), begin, end, limit, info.ungraded)
              : grade_level(mesh, adjacency, samples, samples_in_face, begin, end, limit, w == 1, info.ungraded);
      const double beta = w == 1 ? std::numeric_limits<double>::infinity() : limit;
      for (std::uint32_t s = begin; s < end; ++s) samples[s].beta = beta;
      graded.insert(graded.end(), graded_level.begin(), graded_level.end());
      grading += seconds_since(tg);
    }
    result.seconds_grading = grading;
    result.seconds_sampling = seconds_since(t0) - grading;
  }
  {
    const auto t0 = Clock::now();
    result.samples.reserve(samples.size());
    for (std::uint32_t s : graded) {
      result.samples.push_back(samples[s]);
      result.samples.back().where.face = order[samples[s].where.face];
    }
    result.seconds_grading += seconds_since(t0);
  }
  (void)t_start;
  return result;
}

}  // namespace hpdsmt
