// SPDX-License-Identifier: GPL-3.0-or-later
#include "hpdsmt/mt/build_mt.h"

#include <algorithm>
#include <atomic>
#include <bit>
#include <chrono>
#include <cmath>
#include <limits>
#include <numbers>
#include <numeric>
#include <queue>
#include <span>
#include <sstream>
#include <tuple>

#include <tbb/blocked_range.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_sort.h>
#include <tbb/task_arena.h>

#include "hpdsmt/mesh/exceptions.h"
#include "hpdsmt/mesh/sqrt3_subdivision.h"
#include "hpdsmt/metrics/quality_bounds.h"
#include "hpdsmt/metrics/triangle_quality.h"
#include "hpdsmt/mesh/validation.h"
#include "hpdsmt/mt/restricted_delaunay.h"
#include "hpdsmt/mt/topology_recovery.h"
#include "hpdsmt/util/memory.h"

namespace hpdsmt {

namespace {

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

constexpr std::uint32_t none = MultiTriangulation::invalid;

using Tri = std::array<std::uint32_t, 3>;

// Rotation with the smallest index first: one key per oriented triangle.
Tri canonical(Tri t) {
  while (t[0] > t[1] || t[0] > t[2]) t = {t[1], t[2], t[0]};
  return t;
}

// The current combination C: each alive triangle (canonical) listed at its three vertices.
// Stars are short, so a lookup scans the list of the triangle's first (smallest) vertex,
// which holds the vertices too: no hash map, no indirection. An entry names its triangle by
// the step that made it and its place among that step's new triangles, so that a removal
// can change C before its node and MT indices exist (side by side with others, see
// build_mt); the MT index follows once the step has its node.
class Combination {
 public:
  struct Entry {
    std::uint32_t creator;  // p_w's index, or root
    std::uint32_t k;        // the place among its creator's new triangles
    Tri t;
  };
  static constexpr std::uint32_t root = none;  // the creator of T_0's triangles

  explicit Combination(std::size_t n_samples) : incident_(n_samples), first_id_(n_samples, none) {}

  void add_root(MultiTriangulation& mt, const Tri& t) {
    const auto k = static_cast<std::uint32_t>(mt.triangles.size());
    mt.triangles.push_back({t, 0, none});
    for (std::uint32_t v : t) incident_[v].push_back({root, k, t});
  }

  /// Replaces St(p_w) by `added`, the new triangles of p_w's removal; the MT indices of the
  /// star's triangles go to `star_ids`. Reads and changes the lists of p_w and of its link
  /// only.
  void replace_star(std::uint32_t w, const std::vector<Tri>& added, std::vector<std::uint32_t>& star_ids) {
    star_ids.clear();
    std::vector<Entry>& at_w = incident_[w];
    for (const Entry& e : at_w) {
      star_ids.push_back(id(e));
      for (std::uint32_t v : e.t) {
        if (v == w) continue;
        std::vector<Entry>& list = incident_[v];
        list.erase(std::find_if(list.begin(), list.end(),
                                [&](const Entry& x) { return x.creator == e.creator && x.k == e.k; }));
      }
    }
    at_w.clear();
    for (std::uint32_t k = 0; k < added.size(); ++k) {
      for (std::uint32_t v : added[k]) incident_[v].push_back({w, k, added[k]});
    }
  }

  /// p_w's removal, whose replace_star gave `star_ids`, as MT node `node`: its new triangles
  /// get their indices (in order), the star's triangles their destroyer.
  void record(MultiTriangulation& mt, std::uint32_t w, const std::vector<Tri>& added,
              const std::vector<std::uint32_t>& star_ids, std::uint32_t node) {
    first_id_[w] = static_cast<std::uint32_t>(mt.triangles.size());
    for (const Tri& t : added) mt.triangles.push_back({t, node, none});
    for (std::uint32_t id : star_ids) mt.triangles[id].destroyer = node;
  }

  /// Whether the canonical triangle t is alive.
  [[nodiscard]] bool contains(const Tri& t) const {
    const auto& list = incident_[t[0]];
    return std::any_of(list.begin(), list.end(), [&](const Entry& e) { return e.t == t; });
  }
  [[nodiscard]] const std::vector<Entry>& incident(std::uint32_t v) const { return incident_[v]; }

 private:
  // The MT index of an entry's triangle (its creator is in the MT already: a step whose
  // triangles another removes comes before it, in the MT too).
  [[nodiscard]] std::uint32_t id(const Entry& e) const {
    return e.creator == root ? e.k : first_id_[e.creator] + e.k;
  }

  std::vector<std::vector<Entry>> incident_;
  std::vector<std::uint32_t> first_id_;  // MT index of the first new triangle of p_w's removal
};

// Morton codes (21 bits per axis) of points in their bounding box.
std::vector<std::uint64_t> morton_codes(const std::vector<Vec3>& points) {
  Vec3 lo = points.front(), hi = lo;
  for (const Vec3& p : points) {
    lo = {std::min(lo.x, p.x), std::min(lo.y, p.y), std::min(lo.z, p.z)};
    hi = {std::max(hi.x, p.x), std::max(hi.y, p.y), std::max(hi.z, p.z)};
  }
  const double extent = std::max({hi.x - lo.x, hi.y - lo.y, hi.z - lo.z, 1e-300});
  const auto spread = [](std::uint64_t v) {  // 21 bits -> every third of 63
    v &= 0x1fffffULL;
    v = (v | v << 32U) & 0x1f00000000ffffULL;
    v = (v | v << 16U) & 0x1f0000ff0000ffULL;
    v = (v | v << 8U) & 0x100f00f00f00f00fULL;
    v = (v | v << 4U) & 0x10c30c30c30c30c3ULL;
    v = (v | v << 2U) & 0x1249249249249249ULL;
    return v;
  };
  const auto q = [&](double x, double l) {
    return static_cast<std::uint64_t>(std::clamp((x - l) / extent, 0.0, 1.0) * 2097151.0);
  };
  std::vector<std::uint64_t> codes(points.size());
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, points.size(), 16384),
                    [&](const tbb::blocked_range<std::size_t>& r) {
                      for (std::size_t i = r.begin(); i != r.end(); ++i) {
                        const Vec3& c = points[i];
                        codes[i] =
                            spread(q(c.x, lo.x)) | spread(q(c.y, lo.y)) << 1U | spread(q(c.z, lo.z)) << 2U;
                      }
                    });
  return codes;
}

// The permutation putting the items in the order of their codes (ties by index):
// new_index[old] = new.
std::vector<std::uint32_t> order_by(const std::vector<std::uint64_t>& codes) {
  std::vector<std::uint32_t> order(codes.size());
  for (std::uint32_t i = 0; i < order.size(); ++i) order[i] = i;
  // A total order: any sort, the parallel one too, gives the same permutation.
  tbb::parallel_sort(order.begin(), order.end(), [&](std::uint32_t a, std::uint32_t b) {
    return std::tie(codes[a], a) < std::tie(codes[b], b);
  });
  std::vector<std::uint32_t> new_index(codes.size());
  for (std::uint32_t i = 0; i < order.size(); ++i) new_index[order[i]] = i;
  return new_index;
}

// The soup with its triangles in Morton order of their centroids, so that M_d's faces (and
// the halfedges sqrt3 appends in face order) sit near their neighbours in memory.
TriangleSoup spatially_sorted(const TriangleSoup& soup) {
  std::vector<Vec3> centroids;
  centroids.reserve(soup.triangles.size());
  for (const Triangle& t : soup.triangles) {
    centroids.push_back((soup.points[t[0]] + soup.points[t[1]] + soup.points[t[2]]) / 3.0);
  }
  const std::vector<std::uint32_t> new_index = order_by(morton_codes(centroids));
  TriangleSoup out;
  out.points = soup.points;
  out.triangles.resize(soup.triangles.size());
  for (std::uint32_t i = 0; i < soup.triangles.size(); ++i) out.triangles[new_index[i]] = soup.triangles[i];
  return out;
}

// The discrete LRVD on the dense mesh M_d (§6.4.1): each dense vertex carries the index of
// its proxy. The clustering owns M_d, since cluster refinement subdivides it locally.
class Clustering {
  struct Seed;

 public:
  /// proxy_vertex[p]: the dense vertex of proxy p (sample p).
  Clustering(TriangleMesh dense, const std::vector<std::uint32_t>& proxy_vertex)
      : dense_(std::move(dense)), members_(proxy_vertex.size()) {
    // Room for the vertices cluster refinement adds, as build_mt reserves M_d's arrays:
    // address space only until written, and no copy of these arrays in the decimation.
    const std::size_t room = 2 * std::size_t{dense_.n_vertices()};
    label_.reserve(room);
    label_.assign(dense_.n_vertices(), none);
    best_.reserve(room);
    best_.assign(dense_.n_vertices(), none);
    ring_span_.reserve(room);
    build_rings();
    std::vector<Seed> seeds;
    proxy_position_.reserve(proxy_vertex.size());
    for (std::uint32_t p = 0; p < proxy_vertex.size(); ++p) {
      seeds.push_back({0.0, proxy_vertex[p], p});
      proxy_position_.push_back(dense_.position(Vertex(proxy_vertex[p])));
    }
    SeedQueue queue(/*binned=*/true);
    DirectAccess access{*this, nullptr};
    grow_with(seeds, queue, access);
    // The member lists in one pass, in vertex order, rather than ~10^5 lists grown one
    // vertex at a time in the growth's global order.
    std::vector<std::uint32_t> size(members_.size(), 0);
    for (std::uint32_t l : label_) ++size[l];
    for (std::uint32_t p = 0; p < members_.size(); ++p) members_[p].reserve(size[p]);
    for (std::uint32_t v = 0; v < label_.size(); ++v) members_[label_[v]].push_back(v);
  }

  [[nodiscard]] const TriangleMesh& mesh() const { return dense_; }
  [[nodiscard]] std::uint32_t label(std::uint32_t v) const { return label_[v]; }
  /// The neighbours of dense vertex v in rotation order: the faces at v are
  /// (v, ring[i], ring[i + 1]), cyclically (M_d is closed).
  [[nodiscard]] std::span<const std::uint32_t> ring(std::uint32_t v) const {
    const RingSpan r = ring_span_[v];
    return {ring_.data() + r.begin, r.size};
  }

  /// V_p, in no particular order (every reader sorts what it derives from it). The lists
  /// are exact: growth appends the vertices it assigns and restore() takes them back.
  [[nodiscard]] const std::vector<std::uint32_t>& members(std::uint32_t p) const { return members_[p]; }

  /// St(p, D): the Delaunay triangles at p read from the faces around V_p (Fig. 7), sorted.
  /// The same pass notes the seeds that remove(p) starts from, while the clusters stay as
  /// they are.
  /// (The result is a per-thread buffer, valid until the thread's next star().)
  const std::vector<Tri>& star(std::uint32_t p) {
    const std::vector<Tri>& out = star_into(p, own_.seeds, nullptr);
    seeds_of_ = p;
    return out;
  }

  /// A removal run beside others (see "Side-by-side removals" in docs/build-mt.md): its own
  /// seeds, old cell and undo record, so that removals whose touch sets (below) are disjoint
  /// can run at the same time, each in one thread with its own queues.
  struct Removal {
    std::vector<Seed> seeds;              // noted by star(p, removal, touch)
    std::vector<std::uint32_t> moved;     // V_p, while p is removed
    std::vector<std::uint32_t> assigned;  // the proxy of each vertex the growth assigned, in order
  };
  class Queues;

  /// star(p, touch) noting the seeds of a removal of p in `r`, not in the clustering; `touch`
  /// (not optional here) is p and the labels next to V_p, sorted: what a removal of p reads
  /// and changes. Changes nothing.
  const std::vector<Tri>& star(std::uint32_t p, Removal& r, std::vector<std::uint32_t>& touch) const {
    return star_into(p, r.seeds, &touch);
  }

  /// remove(p) from the seeds star(p, r, touch) noted, with the undo record in `r`: safe beside
  /// other such removals (and nothing else) whose touch sets do not meet p's. The old cell is
  /// r.moved; restore(p, r) undoes it.
  void remove(std::uint32_t p, Removal& r, Queues& q) {
    r.moved = std::move(members_[p]);
    members_[p] = {};
    for (std::uint32_t v : r.moved) label_[v] = none;
    r.assigned.clear();
    DirectAccess access{*this, &r.assigned};  // recorded, for restore()
    grow_with(r.seeds, r.moved.size() >= binned_from ? q.binned_ : q.heap_, access);
  }
  void restore(std::uint32_t p, Removal& r) {
    for (auto it = r.assigned.rbegin(); it != r.assigned.rend(); ++it) members_[*it].pop_back();
    r.assigned.clear();
    for (std::uint32_t v : r.moved) label_[v] = p;
    members_[p] = std::move(r.moved);
    r.moved = {};
  }
  /// Before removals run side by side: the clustering's own noted seeds no longer hold after
  /// them, and the pending-seed table must not grow while they run.
  void prepare_side_by_side() {
    seeds_of_ = none;
    if (best_.size() < label_.size()) best_.resize(label_.size(), none);
  }

  /// Removes proxy p: its vertices go to the neighbouring clusters by region growing (from
  /// the seeds star(p) noted, unless the clusters changed since). Returns the vertices that
  /// changed (the old V_p), valid until the next remove() or restore().
  const std::vector<std::uint32_t>& remove(std::uint32_t p) {
    if (seeds_of_ != p) (void)star_into(p, own_.seeds, nullptr);
    seeds_of_ = none;
    if (best_.size() < label_.size()) best_.resize(label_.size(), none);
    remove(p, own_, own_queues_);
    return own_.moved;
  }
  /// Undoes remove(p): the vertices it returned go back to p, and the member lists of the
  /// clusters that took them drop them again (growth only appended to them).
  void restore(std::uint32_t p) {
    seeds_of_ = none;
    restore(p, own_);
  }

 private:
  const std::vector<Tri>& star_into(std::uint32_t p, std::vector<Seed>& seeds,
                                    std::vector<std::uint32_t>* touch) const {
    thread_local std::vector<Tri> out;
    out.clear();
    seeds.clear();
    if (touch != nullptr) touch->assign(1, p);
    for (std::uint32_t v : members_[p]) {
      const std::span<const std::uint32_t> r = ring(v);
      if (r.empty()) continue;
      const Vec3& x = dense_.position(Vertex(v));
      std::uint32_t la = label_[r.back()];
      for (std::uint32_t b : r) {
        // The face (v, a, b), a the neighbour before b in the rotation; v is in V_p.
        const std::uint32_t lb = label_[b];
        if (lb != p) {
          seeds.push_back({squared_distance(proxy_position_[lb], x), v, lb});
          if (touch != nullptr) touch->push_back(lb);
        }
        if (la != p && lb != p && la != lb) out.push_back(canonical({p, la, lb}));
        la = lb;
      }
    }
    std::sort(out.begin(), out.end());
    out.erase(std::unique(out.begin(), out.end()), out.end());
    if (touch != nullptr) {
      std::sort(touch->begin(), touch->end());
      touch->erase(std::unique(touch->begin(), touch->end()), touch->end());
    }
    return out;
  }

 public:
  /// Cluster refinement (§6.4.1, step 2): one adaptive sqrt3 step without smoothing on M_p,
  /// the faces with a vertex whose proxy is p; the new vertices (centroids of those faces)
  /// get proxy p, as the paper resets V_p to p before refining. That keeps D exactly as it
  /// was (every face of M_p has a p vertex, and a centroid labelled p turns a face with
  /// proxies {p, a, b} into thirds that still hold the triangle {p, a, b} once and no other),
  /// so C and D stay in step; only the D_{w-1} read after removing p gets the finer mesh.
  /// Returns the number of faces refined.
  std::size_t refine(std::uint32_t p) {
    seeds_of_ = none;
    // The patch and its vertices, each once (sorted: a patch has a few dozen faces; no
    // per-face or per-vertex marks over the whole mesh).
    std::vector<Face> patch;
    for (std::uint32_t v : members(p)) {
      dense_.for_each_outgoing(Vertex(v), [&](Halfedge h) {
        if (const Face f = dense_.face(h); f.is_valid()) patch.push_back(f);
      });
    }
    std::sort(patch.begin(), patch.end());
    patch.erase(std::unique(patch.begin(), patch.end()), patch.end());
    // The vertices of the patch, whose rings change: V_p and its neighbours (read from the
    // rings, which cost fewer cache misses than the halfedges).
    std::vector<std::uint32_t> changed(members(p).begin(), members(p).end());
    for (std::uint32_t v : members(p)) {
      for (std::uint32_t u : ring(v)) changed.push_back(u);
    }
    std::sort(changed.begin(), changed.end());
    changed.erase(std::unique(changed.begin(), changed.end()), changed.end());
    const Sqrt3Result step = sqrt3_refine(dense_, patch, /*record_parents=*/false);
    label_.resize(dense_.n_vertices(), p);
    ring_span_.resize(dense_.n_vertices());
    for (Vertex v : step.new_vertices) {
      members_[p].push_back(v.idx);
      changed.push_back(v.idx);
    }
    for (std::uint32_t v : changed) {
      ring_span_[v] = {static_cast<std::uint32_t>(ring_.size()), 0};
      dense_.for_each_outgoing(Vertex(v), [&](Halfedge h) { ring_.push_back(dense_.to_vertex(h).idx); });
      ring_span_[v].size = static_cast<std::uint32_t>(ring_.size()) - ring_span_[v].begin;
    }
    return patch.size();
  }

 private:
  struct Seed {
    double d;  // squared Euclidean distance to the proxy (same order as the distance)
    std::uint32_t vertex, proxy;
    // Lexicographic on (d, vertex, proxy), spelled out for the hot heap.
    bool operator>(const Seed& o) const {
      if (d != o.d) return d > o.d;
      if (vertex != o.vertex) return vertex > o.vertex;
      return proxy > o.proxy;
    }
  };
  struct RingSpan {
    std::uint32_t begin, size;
  };

  // The pending seeds of a growth, least first. A binary heap for the tried removals (small
  // clusters); for the initial growth (every proxy at once: a front of ~10^5 seeds that a
  // heap walks through cache misses) and the removals done in place (among them the last
  // steps, whose clusters have 10^4 vertices and more) the seeds are binned by the leading
  // bits of their distance, which for doubles >= 0 order like the distance, and only the
  // lowest bin is a heap. A seed at or below that bin is smaller than every seed of a higher
  // bin, so the pops are exactly those of one heap over all seeds.
  class SeedQueue {
   public:
    explicit SeedQueue(bool binned) : binned_(binned) {}
    [[nodiscard]] bool empty() const { return heap_.empty() && binned_count_ == 0; }
    void push(const Seed& s) {
      const std::uint64_t b = bin(s.d);
      if (!binned_ || empty()) {
        lowest_ = b;
      } else if (b > lowest_) {
        if (bins_.empty()) base_ = std::max(lowest_ + 1, b > bin_margin ? b - bin_margin : 0);
        if (b < base_) {
          bins_.insert(bins_.begin(), base_ - b, {});
          base_ = b;
        }
        if (b - base_ >= bins_.size()) bins_.resize(b - base_ + 1);
        bins_[b - base_].push_back(s);
        ++binned_count_;
        return;
      }
      heap_.push_back(s);
      std::push_heap(heap_.begin(), heap_.end(), later);
    }
    /// The vertex of the seed the next pop returns when it is already in the heap, else none.
    [[nodiscard]] std::uint32_t next_vertex() const { return heap_.empty() ? none : heap_.front().vertex; }
    /// A guess at the vertex of the pop after the next: the smaller child of the heap's root
    /// (a seed pushed meanwhile may come first).
    [[nodiscard]] std::uint32_t after_next_vertex() const {
      if (heap_.size() < 3) return heap_.size() == 2 ? heap_[1].vertex : none;
      return heap_[1] > heap_[2] ? heap_[2].vertex : heap_[1].vertex;
    }
    Seed pop() {
      if (heap_.empty()) {  // the next non-empty bin becomes the heap
        std::size_t i = lowest_ + 1 > base_ ? lowest_ + 1 - base_ : 0;
        while (bins_[i].empty()) ++i;
        lowest_ = base_ + i;
        std::swap(heap_, bins_[i]);
        binned_count_ -= heap_.size();
        std::make_heap(heap_.begin(), heap_.end(), later);
      }
      std::pop_heap(heap_.begin(), heap_.end(), later);
      const Seed s = heap_.back();
      heap_.pop_back();
      return s;
    }

   private:
    // 256 bins per octave.
    static std::uint64_t bin(double d) { return std::bit_cast<std::uint64_t>(d) >> 44U; }
    static constexpr std::uint64_t bin_margin = 4 * 256;  // room below the first bin for seeds pushed later
    static constexpr std::greater<> later{};
    bool binned_;
    std::vector<Seed> heap_;
    std::vector<std::vector<Seed>> bins_;  // bins_[i]: the seeds of bin base_ + i, unordered
    std::uint64_t base_ = 0;
    std::uint64_t lowest_ = 0;  // the bin of the heap: every seed of heap_ is at or below it
    std::size_t binned_count_ = 0;
  };

 public:
  /// The pending seeds of the removals one thread runs side by side: a heap for the small
  /// cells, binned for the large ones (from binned_from vertices).
  class Queues {
    friend class Clustering;
    SeedQueue heap_{/*binned=*/false};
    SeedQueue binned_{/*binned=*/true};
  };

 private:
  // The rings of M_d in one flat array, in vertex order. Region growing and reading D visit
  // only vertex neighbourhoods; through the halfedges each ring is spread over four arrays
  // of tens of MB, here it is one run of a few indices. Rings that refinement changes are
  // appended anew (their old slots stay unused).
  void build_rings() {
    const std::uint32_t nv = dense_.n_vertices();
    ring_span_.resize(nv);
    tbb::parallel_for(tbb::blocked_range<std::uint32_t>(0, nv, 16384),
                      [&](const tbb::blocked_range<std::uint32_t>& r) {
                        for (std::uint32_t v = r.begin(); v != r.end(); ++v)
                          ring_span_[v].size = dense_.valence(Vertex(v));
                      });
    std::size_t total = 0;
    for (RingSpan& span : ring_span_) {
      span.begin = static_cast<std::uint32_t>(std::min<std::size_t>(total, none));
      total += span.size;
    }
    if (total >= none) throw TopologyError("build_mt: the dense mesh is too large for 32-bit rings");
    ring_.reserve(2 * total);  // refinement appends rings (address space only until written)
    ring_.resize(total);
    std::atomic<bool> boundary{false};
    tbb::parallel_for(tbb::blocked_range<std::uint32_t>(0, nv, 16384),
                      [&](const tbb::blocked_range<std::uint32_t>& r) {
                        for (std::uint32_t v = r.begin(); v != r.end(); ++v) {
                          std::uint32_t* out = ring_.data() + ring_span_[v].begin;
                          dense_.for_each_outgoing(Vertex(v), [&](Halfedge h) {
                            if (dense_.is_boundary(h)) boundary.store(true, std::memory_order_relaxed);
                            *out++ = dense_.to_vertex(h).idx;
                          });
                        }
                      });
    if (boundary.load()) throw TopologyError("build_mt: the dense mesh has a boundary");
  }

  // §6.4.1: pop the nearest (vertex, proxy) pair; an unassigned vertex joins that proxy
  // and pushes its unassigned neighbours, measured to the same proxy. Ties by index.
  // A push is skipped when the vertex already has a pending seed at least as good, i.e.
  // smaller in (distance, proxy): that seed pops first, so the outcome is the same as with
  // every push kept, with far fewer heap operations. The outcome does not depend on the
  // order of the seeds (the heap orders them totally).

  // The labels and pending seeds a growth reads and writes.
  struct DirectAccess {
    Clustering& c;
    std::vector<std::uint32_t>* assigned;  // record into it and into the member lists, if set
    std::uint32_t& best(std::uint32_t v) const { return c.best_[v]; }
    /// The pending seed of v when v has no label yet, else nullptr.
    std::uint32_t* pending(std::uint32_t v) const { return c.label_[v] == none ? &c.best_[v] : nullptr; }
    void prefetch(std::uint32_t v) const { __builtin_prefetch(&c.label_[v]); }
    /// Gives v the label p when it has none yet; false (nothing done) when it has one.
    bool claim(std::uint32_t v, std::uint32_t p) const {
      if (c.label_[v] != none) return false;
      c.label_[v] = p;
      c.best_[v] = none;  // reset for the next growth that frees this vertex
      if (assigned != nullptr) {
        c.members_[p].push_back(v);
        assigned->push_back(p);
      }
      return true;
    }
  };

  template <class Access>
  void grow_with(const std::vector<Seed>& seeds, SeedQueue& queue, Access& access) {
    const std::vector<Vec3>& position = dense_.positions();
    // b: the proxy of the pending seed of s.vertex (none: no seed yet). Its distance is
    // computed again, exactly as the seed's was (a 4-byte table, not 16 bytes that miss).
    const auto offer_to = [&](std::uint32_t& b, const Seed& s) {
      if (b != none) {
        // (d, b) <= (s.d, s.proxy): the pending seed pops first.
        const double d = squared_distance(proxy_position_[b], position[s.vertex]);
        if (d < s.d || (d == s.d && b <= s.proxy)) return;
      }
      b = s.proxy;
      queue.push(s);
    };
    for (const Seed& s : seeds) offer_to(access.best(s.vertex), s);
    while (!queue.empty()) {
      const Seed s = queue.pop();
      if (!access.claim(s.vertex, s.proxy)) continue;
      // Hide the misses of the next pops, two deep: the ring of the next vertex (its span was
      // asked for one pop earlier, as the guess at the pop after the next) and the span of the
      // one after (the initial growth of bunny00: 0.30 -> 0.21 s).
      if (const std::uint32_t next = queue.next_vertex(); next != none) {
        access.prefetch(next);
        __builtin_prefetch(ring_.data() + ring_span_[next].begin);
        __builtin_prefetch(&position[next]);
      }
      if (const std::uint32_t after = queue.after_next_vertex(); after != none) {
        __builtin_prefetch(&ring_span_[after]);
      }
      const Vec3& proxy = proxy_position_[s.proxy];
      for (std::uint32_t u : ring(s.vertex)) {
        // Unlabelled u only, its label and pending seed read in one go.
        if (auto* b = access.pending(u)) offer_to(*b, {squared_distance(proxy, position[u]), u, s.proxy});
      }
    }
  }

  static constexpr double inf = std::numeric_limits<double>::infinity();
  static constexpr std::size_t binned_from = 256;  // cells from this size grow with the binned queue
  TriangleMesh dense_;
  std::vector<RingSpan> ring_span_;
  std::vector<std::uint32_t> ring_;
  std::vector<Vec3> proxy_position_;
  std::vector<std::uint32_t> label_;
  std::vector<std::vector<std::uint32_t>> members_;
  Removal own_;                    // remove()'s seeds (noted by star()), old cell and undo record
  std::uint32_t seeds_of_ = none;  // the proxy whose removal own_.seeds holds
  Queues own_queues_;              // remove()'s
  // The proxy of the best pending seed of each unlabelled vertex during a growth (none
  // otherwise); the seed's distance is that of the vertex to the proxy.
  std::vector<std::uint32_t> best_;
};

// Delaunay triangles read from the dense faces around the given vertices (Fig. 7): a face
// whose three vertices have three different proxies is the triangle of those proxies.
// `label_of(v)`: the proxy of dense vertex v (the clustering's, or a tried removal's).
// The result is a per-thread buffer, valid until the thread's next call.
template <class LabelOf>
const std::vector<Tri>& delaunay_triangles_near(const Clustering& c,
                                                const std::vector<std::uint32_t>& vertices,
                                                const LabelOf& label_of) {
  thread_local std::vector<Tri> out;
  out.clear();
  for (std::uint32_t v : vertices) {
    const std::span<const std::uint32_t> ring = c.ring(v);
    if (ring.empty()) continue;
    const std::uint32_t lv = label_of(v);
    std::uint32_t la = label_of(ring.back());
    for (std::uint32_t b : ring) {
      // The face (v, a, b), a the neighbour before b in the rotation.
      const std::uint32_t lb = label_of(b);
      if (lv != la && la != lb && lv != lb) out.push_back(canonical({lv, la, lb}));
      la = lb;
    }
  }
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

// The shape bounds of Proposition 4 for a radius ratio, with the tolerances of the checks.
struct ShapeBounds {
  explicit ShapeBounds(double ratio)
      : aspect(aspect_ratio_bound(ratio) * (1.0 + 1e-9)),
        min_angle(min_angle_bound_degrees(ratio) - 1e-9),
        max_angle(max_angle_bound_degrees(ratio) + 1e-9) {}
  [[nodiscard]] bool holds(const Vec3& a, const Vec3& b, const Vec3& c) const {
    const TriangleShape s = triangle_shape(a, b, c);  // once, not once per measure
    return s.aspect_ratio <= aspect && s.min_angle_degrees >= min_angle && s.max_angle_degrees <= max_angle;
  }
  double aspect, min_angle, max_angle;
};

// The edges across which the surface turns (the angle between the two faces' normals) by
// more than `degrees`, the smallest vertex index among them and the largest turn.
struct SharpCreases {
  std::size_t edges = 0;
  std::uint32_t first_vertex = none;
  double max_turn_degrees = 0.0;
};
SharpCreases sharp_creases(const TriangleMesh& mesh, double degrees) {
  SharpCreases out;
  const double limit = std::cos(degrees * std::numbers::pi / 180.0);
  for (const Edge e : mesh.edges()) {
    const Face f = mesh.face(TriangleMesh::halfedge(e, 0));
    const Face g = mesh.face(TriangleMesh::halfedge(e, 1));
    if (!f.is_valid() || !g.is_valid()) continue;
    const double c = dot(face_normal(mesh, f), face_normal(mesh, g));
    if (!(c < limit - 1e-9)) continue;  // a right angle exactly (a box) is not counted
    ++out.edges;
    for (const Vertex v : mesh.vertices(e)) out.first_vertex = std::min(out.first_vertex, v.idx);
    out.max_turn_degrees = std::max(out.max_turn_degrees, std::acos(std::clamp(c, -1.0, 1.0)) * 180.0 / std::numbers::pi);
  }
  return out;
}

// Directed boundary edges of a triangle set: edges whose reverse is not in the set, sorted.
std::vector<std::pair<std::uint32_t, std::uint32_t>> boundary_edges(std::span<const Tri> tris) {
  using DirectedEdge = std::pair<std::uint32_t, std::uint32_t>;
  thread_local std::vector<DirectedEdge> edges;  // scratch
  edges.clear();
  for (const Tri& t : tris) {
    for (int i = 0; i < 3; ++i) edges.emplace_back(t[i], t[(i + 1) % 3]);
  }
  std::sort(edges.begin(), edges.end());
  if (std::adjacent_find(edges.begin(), edges.end()) != edges.end()) {
    return {{none, none}};  // an edge used twice in one direction: not a surface
  }
  std::vector<DirectedEdge> out;
  for (const DirectedEdge& e : edges) {
    if (!std::binary_search(edges.begin(), edges.end(), DirectedEdge{e.second, e.first})) out.push_back(e);
  }
  return out;
}

// TOPODISKPROPERTY (§6.4.4) for p_l: every edge at p_l of a triangle in (F_l - F_w) u NF_l
// is adjacent to exactly two triangles of that set.
bool topological_disk_property(std::uint32_t pl, const std::vector<Tri>& kept, const std::vector<Tri>& added) {
  thread_local std::vector<std::uint32_t> ends;  // the other endpoint of each edge at p_l, once per triangle
  ends.clear();
  const auto count = [&](const Tri& t) {
    for (int i = 0; i < 3; ++i) {
      if (t[i] == pl) {
        ends.push_back(t[(i + 1) % 3]);
        ends.push_back(t[(i + 2) % 3]);
      }
    }
  };
  for (const Tri& t : kept) count(t);
  for (const Tri& t : added) count(t);
  std::sort(ends.begin(), ends.end());
  for (std::size_t i = 0; i < ends.size(); i += 2) {
    if (i + 1 >= ends.size() || ends[i + 1] != ends[i] || (i + 2 < ends.size() && ends[i + 2] == ends[i])) {
      return false;
    }
  }
  return true;
}

}  // namespace

BuildResult build_mt(const TriangleMesh& input, const SamplingResult& sampling, const BuildOptions& options) {
  BuildResult result;
  MultiTriangulation& mt = result.mt;
  BuildStats& stats = result.stats;
  if (sampling.samples.size() < 4) throw InvalidArgument("build_mt: at least four samples are needed");

  // T_0 = RDT(P_h) (§6.2), with topology recovery where it is not homeomorphic.
  auto t0 = Clock::now();
  (void)reset_peak_rss();
  report_progress(options.progress, "initial mesh", 0.0);
  std::vector<Vec3> points;
  points.reserve(sampling.samples.size());
  for (const Sample& s : sampling.samples) points.push_back(s.position);
  // Only facets small enough to be restricted are tested: P_h covers the surface at its
  // certified covering radius (twice that, as a margin for where the certificate is read
  // at fragment corners; see RestrictedDelaunayOptions).
  RestrictedDelaunayOptions rdt_options;
  if (!sampling.levels.empty() && std::isfinite(sampling.levels.back().covering_radius)) {
    rdt_options.max_circumradius = 2.0 * sampling.levels.back().covering_radius;
  }
  RestrictedDelaunayResult rdt = restricted_delaunay(input, points, rdt_options);
  std::vector<Sample> recovered;  // P_h plus the inserted levels, when recovery ran
  if (!rdt.homeomorphic_candidate) {
    const RestrictedDelaunayResult first = rdt;
    if (options.topology_recovery_rounds > 0) {
      report_progress(options.progress, "topology recovery", 0.0);
      const double covering = sampling.levels.empty() ? sampling.finest_radius
                                                      : sampling.levels.back().covering_radius;
      TopologyRecoveryOptions ropt;
      ropt.max_rounds = options.topology_recovery_rounds;
      ropt.rdt = rdt_options;
      TopologyRecoveryResult rec = recover_topology(input, sampling.samples, std::move(rdt), sampling.ratio,
                                                    sampling.finest_radius, covering, ropt);
      stats.recovery_rounds = static_cast<std::size_t>(rec.rounds);
      stats.recovery_inserted = rec.inserted;
      rdt = std::move(rec.rdt);
      recovered = std::move(rec.samples);
    }
    if (!rdt.homeomorphic_candidate) {
      // Every way it falls short, from the same list the input check uses.
      const auto describe = [](const RestrictedDelaunayResult& r) {
        std::vector<std::string> problems = r.topology.contract_violations();
        if (r.topology.isolated_vertices > 0) {
          problems.push_back(std::to_string(r.topology.isolated_vertices) + " samples in no triangle");
        }
        if (r.topology.euler_characteristic != r.surface_euler_characteristic) {
          problems.push_back("Euler characteristic " + std::to_string(r.topology.euler_characteristic) +
                             " instead of " + std::to_string(r.surface_euler_characteristic));
        }
        std::string text;
        for (const std::string& p : problems) text += (text.empty() ? "" : "; ") + p;
        return text;
      };
      std::ostringstream msg;
      msg << "the restricted Delaunay triangulation of the finest level (" << sampling.samples.size()
          << " samples) is not homeomorphic to the input (" << describe(first) << ")";
      if (options.topology_recovery_rounds > 0) {
        msg << " and topology recovery did not repair it in " << stats.recovery_rounds << " finer levels ("
            << stats.recovery_inserted << " points inserted; still " << describe(rdt) << ")";
      }
      msg << ": try a smaller --finest-radius";
      // The usual reason a smaller radius does not help: creases sharper than a right angle.
      if (const SharpCreases sharp = sharp_creases(input, 90.0); sharp.edges > 0) {
        msg << ". The input turns by more than 90 degrees across " << sharp.edges
            << " edges (sharp creases, first at vertex " << sharp.first_vertex << ", up to "
            << std::lround(sharp.max_turn_degrees)
            << " degrees), where the restricted Delaunay triangulation of surface samples need not be a "
               "surface at any radius: the method assumes a smooth surface (docs/build-mt.md, \"Sharp creases\"); "
               "round those creases or remesh the input";
      }
      throw TopologyError(msg.str());
    }
    points.clear();
    for (const Sample& s : recovered) points.push_back(s.position);
  }
  // Root repair: finest-level samples at which RDT(P_h) breaks the shape bounds (a sharp
  // crease, where the smooth-surface argument of Proposition 4 does not apply) are dropped,
  // while that lowers the count and keeps T_0 homeomorphic. Any set between P_{h-1} and P_h
  // is still an LR-PDS with alpha = r_h and beta = r_{h-1} (P_{h-1} covers at r_{h-1}; a
  // subset keeps the separation), i.e. what the graded prefixes of level h already are, so
  // the bounds of Propositions 4 and 6 that the MT records are unchanged.
  std::vector<Sample> repaired;  // the samples without the dropped ones, when some were
  const ShapeBounds shape_bounds(sampling.ratio);
  {
    const auto outside = [&](const RestrictedDelaunayResult& r, const std::vector<Vec3>& at) {
      std::vector<std::uint32_t> bad;
      for (std::uint32_t i = 0; i < r.triangulation.triangles.size(); ++i) {
        const Triangle& t = r.triangulation.triangles[i];
        if (!shape_bounds.holds(at[t[0]], at[t[1]], at[t[2]])) bad.push_back(i);
      }
      return bad;
    };
    std::vector<std::uint32_t> bad = outside(rdt, points);
    stats.root_outside_bounds_before = bad.size();
    const std::uint32_t finest = sampling.levels.empty() ? 0 : sampling.levels.back().level;
    // Recovery levels rest on the whole of P_h being there: no repair after a recovery.
    for (int round = 0; recovered.empty() && !bad.empty() && round < options.root_repair_rounds; ++round) {
      const std::vector<Sample>& now = repaired.empty() ? sampling.samples : repaired;
      // Each bad triangle's finest-level corner shared by most bad triangles (ties: lowest index).
      std::vector<std::uint32_t> count(now.size(), 0);
      for (const std::uint32_t i : bad) {
        for (const std::uint32_t v : rdt.triangulation.triangles[i]) {
          if (now[v].level == finest) ++count[v];
        }
      }
      std::vector<char> drop(now.size(), 0);
      std::size_t dropped = 0;
      for (const std::uint32_t i : bad) {
        const Triangle& t = rdt.triangulation.triangles[i];
        if (std::any_of(t.begin(), t.end(), [&](std::uint32_t v) { return drop[v] != 0; })) continue;
        std::uint32_t best = none;
        for (const std::uint32_t v : t) {
          if (count[v] > 0 && (best == none || count[v] > count[best] || (count[v] == count[best] && v < best))) {
            best = v;
          }
        }
        if (best != none) {
          drop[best] = 1;
          ++dropped;
        }
      }
      if (dropped == 0) break;
      std::vector<Sample> fewer;
      std::vector<Vec3> fewer_points;
      fewer.reserve(now.size() - dropped);
      fewer_points.reserve(now.size() - dropped);
      for (std::uint32_t v = 0; v < now.size(); ++v) {
        if (drop[v] != 0) continue;
        fewer.push_back(now[v]);
        fewer_points.push_back(now[v].position);
      }
      RestrictedDelaunayResult attempt = restricted_delaunay(input, fewer_points);
      std::vector<std::uint32_t> attempt_bad = outside(attempt, fewer_points);
      if (!attempt.homeomorphic_candidate || attempt_bad.size() >= bad.size()) break;
      stats.root_dropped_samples += dropped;
      repaired = std::move(fewer);
      points = std::move(fewer_points);
      rdt = std::move(attempt);
      bad = std::move(attempt_bad);
    }
    stats.root_outside_bounds_after = bad.size();
  }
  stats.reoriented_triangles = rdt.reoriented_triangles;
  const std::vector<Sample>& samples =
      !repaired.empty() ? repaired : (recovered.empty() ? sampling.samples : recovered);
  const auto n = static_cast<std::uint32_t>(samples.size());
  stats.samples = n;
  for (const Sample& s : samples) {
    mt.samples.push_back({s.position, s.where.face, s.where.u, s.where.v, s.level, s.radius, s.alpha, s.beta});
  }
  stats.seconds_initial = seconds_since(t0);
  stats.peak_bytes_initial = peak_rss_bytes();
  (void)reset_peak_rss();

  // M_d: two sqrt3 steps of T_0 (§6.4.2).
  t0 = Clock::now();
  report_progress(options.progress, "dense mesh", 0.0);
  TriangleMesh dense = TriangleMesh::from_soup(spatially_sorted(rdt.triangulation));
  {
    // Room for the uniform steps and twice as much for cluster refinement (which grew M_d by
    // 17-70 % on the data meshes): address space only until written, and no reallocation,
    // copy and page faults of the halfedge arrays in the middle of the decimation.
    std::size_t v = dense.n_vertices(), e = dense.n_edges(), f = dense.n_faces();
    for (int step = 0; step < options.dense_subdivisions; ++step) {
      v += f;
      e += 3 * f;
      f *= 3;
    }
    dense.reserve(2 * v, 2 * e, 2 * f);
  }
  for (int step = 0; step < options.dense_subdivisions; ++step) {
    (void)sqrt3_subdivide(dense, /*record_parents=*/false);
  }
  stats.dense_vertices = dense.n_vertices();
  stats.dense_triangles = dense.n_faces();
  // Dense vertices in Morton order (the samples too: proxy p is dense vertex proxy_vertex[p]),
  // so that growing a cluster touches memory near its neighbours.
  const std::vector<std::uint32_t> new_index = order_by(morton_codes(dense.positions()));
  dense.permute_vertices(new_index);
  const std::vector<std::uint32_t> proxy_vertex(new_index.begin(), new_index.begin() + n);
  Clustering clusters(std::move(dense), proxy_vertex);
  stats.seconds_dense = seconds_since(t0);
  stats.peak_bytes_dense = peak_rss_bytes();
  (void)reset_peak_rss();

  // Root node and T_0. The LRDC read from the clustering, D_h, is the paper's T_0 ("a new
  // copy of D_h", §6.4.2), isomorphic to the RDT when the dense mesh resolves the Voronoi
  // cells; where it does not, starting from D_h keeps C and D in step (cond_1) from the
  // start. It is used when it is a closed manifold with the input's topology; the RDT
  // otherwise.
  t0 = Clock::now();
  mt.nodes.push_back({none, 0, 0.0, 0.0, samples[n - 1].beta});
  Combination current(n);
  std::vector<Tri> initial;
  {
    // delaunay_triangles_near over every vertex, with each dense face read once (from its
    // smallest vertex) rather than from all three: the same set, a third of the sort. By
    // chunks of vertices in parallel; the set does not depend on the order it is gathered in.
    const std::uint32_t nv = clusters.mesh().n_vertices();
    constexpr std::uint32_t chunk = 65536;
    std::vector<std::vector<Tri>> parts((nv + chunk - 1) / chunk);
    tbb::parallel_for(std::size_t{0}, parts.size(), [&](std::size_t c) {
      const auto end = static_cast<std::uint32_t>(std::min<std::size_t>(nv, (c + 1) * chunk));
      for (auto v = static_cast<std::uint32_t>(c * chunk); v < end; ++v) {
        const std::span<const std::uint32_t> ring = clusters.ring(v);
        if (ring.empty()) continue;
        const std::uint32_t lv = clusters.label(v);
        std::uint32_t a = ring.back();
        for (std::uint32_t b : ring) {
          const std::uint32_t la = clusters.label(a);
          const std::uint32_t lb = clusters.label(b);
          if (v < a && v < b && lv != la && la != lb && lv != lb) parts[c].push_back(canonical({lv, la, lb}));
          a = b;
        }
      }
    });
    for (const std::vector<Tri>& part : parts) initial.insert(initial.end(), part.begin(), part.end());
    tbb::parallel_sort(initial.begin(), initial.end());
    initial.erase(std::unique(initial.begin(), initial.end()), initial.end());
    // Mostly D_h is the RDT itself, oriented alike (on all the data meshes): its topology is
    // then the RDT's, known already; only a D_h that differs is analysed.
    std::vector<Tri> from_rdt;  // in the RDT's order, as T_0 takes them when D_h is refused
    from_rdt.reserve(rdt.triangulation.triangles.size());
    for (const Triangle& t : rdt.triangulation.triangles) from_rdt.push_back(canonical({t[0], t[1], t[2]}));
    std::vector<Tri> rdt_set = from_rdt;
    tbb::parallel_sort(rdt_set.begin(), rdt_set.end());
    if (initial == rdt_set && rdt.triangulation.points.size() == points.size()) {
      const TopologyReport& topo = rdt.topology;
      stats.initial_from_clustering =
          topo.is_closed_connected_oriented_manifold() && topo.isolated_vertices == 0;
    } else {
      TriangleSoup dh;
      dh.points = points;
      for (const Tri& t : initial) dh.triangles.push_back(t);
      const TopologyReport topo = analyze_topology(dh);
      stats.initial_from_clustering = topo.is_closed_connected_oriented_manifold() &&
                                      topo.isolated_vertices == 0 &&
                                      topo.euler_characteristic == rdt.topology.euler_characteristic;
    }
    if (!stats.initial_from_clustering) initial = std::move(from_rdt);
  }
  for (const Tri& t : initial) current.add_root(mt, t);
  stats.root_triangles = mt.triangles.size();
  // Neither is read again: their memory goes to what the decimation allocates.
  rdt = RestrictedDelaunayResult{};
  std::vector<Tri>().swap(initial);

  const auto shape_ok = [&](const std::vector<Tri>& tris) {
    return std::all_of(tris.begin(), tris.end(),
                       [&](const Tri& t) { return shape_bounds.holds(points[t[0]], points[t[1]], points[t[2]]); });
  };
  enum class Verdict { accepted, not_disk, topology, shape };
  // The new triangles T_j = Cl(D_{w-1} - D_w) around the old cell `moved` of p_w, and the
  // checks a removal must pass once cond_1 holds.
  // `label_of`: the dense vertices' proxies after the removal.
  const auto judge = [&](std::uint32_t w, const std::vector<Tri>& star_c,
                         const std::vector<std::pair<std::uint32_t, std::uint32_t>>& hole,
                         const std::vector<std::uint32_t>& moved, std::vector<Tri>& added, const auto& label_of) {
    added.clear();
    for (const Tri& t : delaunay_triangles_near(clusters, moved, label_of)) {
      if (!current.contains(t)) added.push_back(t);
    }
    // LM1: the new triangles fill exactly the hole of the star (a disk: k - 2 triangles).
    if (added.size() + 2 != star_c.size() || boundary_edges(added) != hole) return Verdict::not_disk;
    // A new triangle whose reverse is alive would glue two triangles into a pillow (the
    // last step of a tetrahedron): not a surface of the input's topology.
    for (const Tri& t : added) {
      if (current.contains(canonical({t[0], t[2], t[1]}))) return Verdict::topology;
    }
    // cond_2: every neighbour keeps the topological disk property.
    thread_local std::vector<Tri> kept;  // scratch (judge runs in the parallel tries too)
    for (const auto& e : hole) {
      const std::uint32_t pl = e.first;
      kept.clear();
      for (const Combination::Entry& entry : current.incident(pl)) {
        const Tri& t = entry.t;
        if (t[0] != w && t[1] != w && t[2] != w) kept.push_back(t);
      }
      if (!topological_disk_property(pl, kept, added)) return Verdict::topology;
    }
    if (options.enforce_shape_bound && !shape_ok(added)) return Verdict::shape;
    return Verdict::accepted;
  };

  // Whether the hole of a star, a cycle of directed edges, has a triangulation without inner
  // vertices whose every triangle keeps the shape bounds. The new triangles of a removal are
  // one (LM1), so without it the removal is refused whatever the clustering gives, and neither
  // cluster refinement nor a retry can change that. Dynamic programming over the chords of the
  // polygon (a hole has a handful of vertices). A hole that is not one cycle, or has more than
  // 64 edges, counts as triangulable: the checks of the step decide.
  using Hole = std::vector<std::pair<std::uint32_t, std::uint32_t>>;
  const auto hole_triangulable = [&](const Hole& hole) {
    const std::size_t k = hole.size();
    if (k < 3 || k > 64) return true;
    const auto from = [&](std::uint32_t v) {  // the hole's edge leaving v, or end
      const auto e = std::lower_bound(hole.begin(), hole.end(), std::pair{v, std::uint32_t{0}});
      return e != hole.end() && e->first == v ? e : hole.end();
    };
    std::vector<std::uint32_t> cycle{hole[0].first};
    for (std::size_t i = 1; i < k; ++i) {
      const auto e = from(cycle.back());
      if (e == hole.end()) return true;
      cycle.push_back(e->second);
    }
    const auto last = from(cycle.back());
    if (last == hole.end() || last->second != cycle[0]) return true;
    // ok[i * k + j]: the chain cycle[i..j] closed by the chord (i, j) has such a triangulation.
    std::vector<char> ok(k * k, 0);
    for (std::size_t i = 0; i + 1 < k; ++i) ok[i * k + i + 1] = 1;
    for (std::size_t len = 2; len < k; ++len) {
      for (std::size_t i = 0; i + len < k; ++i) {
        const std::size_t j = i + len;
        for (std::size_t m = i + 1; m < j && ok[i * k + j] == 0; ++m) {
          const bool fits = shape_bounds.holds(points[cycle[i]], points[cycle[m]], points[cycle[j]]);
          ok[i * k + j] = static_cast<char>(ok[i * k + m] != 0 && ok[m * k + j] != 0 && fits);
        }
      }
    }
    return ok[k - 1] != 0;
  };

  // Algorithm 1: w = h down to 2, p_w = graded sample w - 1 (0-based). One step, as the
  // paper has it.
  const auto clustering_label = [&](std::uint32_t v) { return clusters.label(v); };
  std::vector<Tri> added;
  std::vector<std::uint32_t> star_ids;  // commit's scratch
  // Room for the nodes and for the triangles the removals add (k - 2 for a star of k, about
  // 1.6 per root triangle on the data meshes): no reallocation in the middle of the decimation.
  mt.nodes.reserve(std::size_t{n} + 1);
  mt.triangles.reserve(3 * mt.triangles.size());
  // The MT node of an accepted removal of p_w, once C's star of p_w went to `new_triangles`
  // (replace_star gave `star`).
  const auto record = [&](std::uint32_t w, const std::vector<Tri>& new_triangles,
                          const std::vector<std::uint32_t>& star) {
    const auto node = static_cast<std::uint32_t>(mt.nodes.size());
    const Sample& s = samples[w];
    // Proposition 6: a front with this node applied lacks p_w, so its largest complete
    // graded prefix is at most P_{w} = {p_0..p_{w-1}} and its Hausdorff bound is that
    // prefix's covering radius, the beta recorded with p_{w-1}.
    mt.nodes.push_back({w, s.level, s.alpha, s.beta, samples[w - 1].beta});
    current.record(mt, w, new_triangles, star, node);
    ++stats.removed;
  };
  const auto commit = [&](std::uint32_t w, const std::vector<Tri>& new_triangles) {
    current.replace_star(w, new_triangles, star_ids);
    record(w, new_triangles, star_ids);
  };
  // St(p_w, C), sorted (as St(p_w, D_w) is).
  const auto star_in_c = [&](std::uint32_t w) {
    std::vector<Tri> star_c;
    for (const Combination::Entry& e : current.incident(w)) star_c.push_back(e.t);
    std::sort(star_c.begin(), star_c.end());
    return star_c;
  };
  // The refused vertices, tried again after each level (BuildOptions::retry_kept): each with
  // the counter of its refusal and its star in C when it was last tried. While one is tried
  // again, `retrying` points to it and a refusal only moves its count.
  using KeptCount = std::size_t BuildStats::*;
  struct Held {
    std::uint32_t w;
    KeptCount reason;
    std::vector<Tri> star;
  };
  std::vector<Held> held;
  Held* retrying = nullptr;
  const bool retry = options.retry_kept && options.conflicts_stay_in_clustering;
  const auto keep = [&](std::uint32_t w, KeptCount reason) {
    if (retrying != nullptr) {
      --(stats.*(retrying->reason));
      ++(stats.*reason);
      retrying->reason = reason;
      return;
    }
    ++(stats.*reason);
    if (retry) held.push_back({w, reason, star_in_c(w)});
  };
  const auto count_kept = [&](std::uint32_t w, Verdict verdict) {
    if (verdict == Verdict::not_disk) keep(w, &BuildStats::kept_not_disk);
    if (verdict == Verdict::topology) keep(w, &BuildStats::kept_topology);
    if (verdict == Verdict::shape) keep(w, &BuildStats::kept_shape);
  };
  // Cluster refinement is tried for these refusals (a topological one, cond_2 or a pillow,
  // is not a resolution problem), once: not again when a refused vertex is tried again; and
  // not for a shape refusal whose hole has no triangulation within the bounds, which no
  // clustering can undo (see hole_triangulable).
  const auto refinable = [&](Verdict verdict, std::size_t cluster_size, const Hole& hole) {
    return (verdict == Verdict::shape || verdict == Verdict::not_disk) && options.refinement_levels > 0 &&
           cluster_size <= options.refinement_max_cluster && retrying == nullptr &&
           (verdict != Verdict::shape || hole_triangulable(hole));
  };
  // A hole without a triangulation within the shape bounds refuses the removal of p_w whatever
  // the clustering gives (see hole_triangulable): decided before the regrowth where the cluster
  // is large, at the coarse levels, where the regrowth moves 10^4-10^5 dense vertices only to
  // be undone (for the small clusters of the fine levels the test would cost more than the
  // regrowth it saves).
  constexpr std::size_t kDecideHoleFirst = 1024;
  const auto hopeless_before_regrowth = [&](std::uint32_t w, const Hole& hole) {
    return options.enforce_shape_bound && clusters.members(w).size() >= kDecideHoleFirst &&
           !hole_triangulable(hole);
  };
  // `tried`: the verdict this very step gave from this state, run beside others (see the
  // windows below) and undone, one that cluster refinement may undo: the step then goes
  // straight to the refinement.
  const auto step = [&](std::uint32_t w, const Verdict* tried = nullptr) {
    std::vector<Tri> star_c;
    if (tried == nullptr) {
      // St(p_w, D_w), read before the clusters change.
      const std::vector<Tri>& star_d = clusters.star(w);
      star_c = star_in_c(w);
      if (star_d != star_c || star_c.empty()) {
        keep(w, &BuildStats::kept_mismatch);
        // The paper's D moves on without p_w (§6.4.3); by default p_w stays in D as in C.
        if (!options.conflicts_stay_in_clustering) (void)clusters.remove(w);
        return;
      }
    } else {
      star_c = star_in_c(w);
    }
    const auto hole = boundary_edges(star_c);
    // (Where p_w leaves D on a refusal, the paper's variant, the regrowth is the step's
    // outcome and runs.)
    if (tried == nullptr && options.conflicts_stay_in_clustering && hopeless_before_regrowth(w, hole)) {
      count_kept(w, Verdict::shape);
      return;
    }
    // D_{w-1}, then cluster refinement (§6.4.1) while the new triangles fail a check: reset
    // V_w to p_w, refine M_w by sqrt3, regrow, up to n_r times.
    bool removed = false;  // V_w is removed (the tried verdict comes with V_w restored)
    std::size_t cluster_size = clusters.members(w).size();
    Verdict verdict = tried != nullptr ? *tried : Verdict::accepted;
    if (tried == nullptr) {
      verdict = judge(w, star_c, hole, clusters.remove(w), added, clustering_label);
      removed = true;
    }
    for (int round = 0; round < options.refinement_levels && refinable(verdict, cluster_size, hole);
         ++round) {
      if (removed) clusters.restore(w);
      stats.refined_faces += clusters.refine(w);
      ++stats.refinements;
      if (round == 0) ++stats.refined_removals;
      const std::vector<std::uint32_t>& moved = clusters.remove(w);
      removed = true;
      cluster_size = moved.size();
      verdict = judge(w, star_c, hole, moved, added, clustering_label);
      if (verdict == Verdict::accepted) ++stats.rescued_by_refinement;
    }
    if (verdict != Verdict::accepted) {
      count_kept(w, verdict);
      if (options.conflicts_stay_in_clustering && removed) clusters.restore(w);
      return;
    }
    commit(w, added);
  };

  // Side-by-side removals (docs/build-mt.md): the stars and touch sets of a window of the next
  // steps are read in parallel; every step whose touch set meets no earlier one's in the
  // window then runs in parallel on the clustering itself (a step reads and changes only the
  // proxies of its touch set); last, in order, their outcomes go into C and the MT, a refusal
  // that cluster refinement may undo goes on to the refinement (which changes M_d), and the
  // other steps run as above, one by one. The result is that of the steps one by one,
  // whatever the threads.
  struct Planned {
    enum class Kind : std::uint8_t { mismatch, refused, accepted, refine, deferred } kind = Kind::refused;
    Verdict verdict = Verdict::accepted;
    std::vector<std::uint32_t> touch;
    std::vector<Tri> star_c;
    std::vector<Tri> added;
    std::vector<std::uint32_t> star_ids;  // of an accepted step, whose star in C is replaced already
    Clustering::Removal removal;
  };
  // Read only.
  const auto plan_step = [&](std::uint32_t w, Planned& plan) {
    const std::vector<Tri>& star_d = clusters.star(w, plan.removal, plan.touch);
    plan.star_c = star_in_c(w);
    const bool mismatch = star_d != plan.star_c || plan.star_c.empty();
    plan.kind = mismatch ? Planned::Kind::mismatch : Planned::Kind::refused;
  };
  // On the clustering, beside the other steps of its run (whose touch sets are disjoint
  // from this one's); C and the MT are only read.
  const auto run_planned = [&](std::uint32_t w, Planned& plan, Clustering::Queues& queues) {
    if (plan.kind == Planned::Kind::mismatch || plan.kind == Planned::Kind::deferred) return;
    const auto hole = boundary_edges(plan.star_c);
    if (hopeless_before_regrowth(w, hole)) {  // as in step() (the runs go only where p_w stays)
      plan.verdict = Verdict::shape;
      return;
    }
    clusters.remove(w, plan.removal, queues);
    plan.verdict = judge(w, plan.star_c, hole, plan.removal.moved, plan.added, clustering_label);
    if (plan.verdict == Verdict::accepted) {
      plan.kind = Planned::Kind::accepted;
      current.replace_star(w, plan.added, plan.star_ids);  // the lists of its touch set only
      return;
    }
    if (refinable(plan.verdict, plan.removal.moved.size(), hole)) plan.kind = Planned::Kind::refine;
    clusters.restore(w, plan.removal);
  };
  const bool side_by_side =
      options.conflicts_stay_in_clustering && tbb::this_task_arena::max_concurrency() > 1;
  tbb::enumerable_thread_specific<Clustering::Queues> queues;
  std::vector<Planned> plans;
  std::vector<std::uint32_t> seen_in(n, 0);  // seen_in[p] == window: p is in a touch set of the window
  std::uint32_t window_id = 0;
  // The refused vertices whose star in C changed since they were last tried are tried again
  // (finest first, as Algorithm 1 goes), each a step like any other: a removal that now
  // passes every check becomes a node after the ones that changed its star.
  const auto retry_held = [&] {
    std::vector<Held> still;
    for (Held& h : held) {
      std::vector<Tri> star = star_in_c(h.w);
      if (star == h.star) {
        still.push_back(std::move(h));
        continue;
      }
      if (options.enforce_shape_bound && !hole_triangulable(boundary_edges(star))) {
        h.star = std::move(star);  // refused again whatever the clustering gives
        still.push_back(std::move(h));
        continue;
      }
      const std::size_t removed = stats.removed;
      retrying = &h;
      step(h.w);
      retrying = nullptr;
      if (stats.removed > removed) {
        --(stats.*(h.reason));
        ++stats.removed_on_retry;
        continue;
      }
      h.star = std::move(star);
      still.push_back(std::move(h));
    }
    held.swap(still);
  };
  // The first sample of each level (the samples are graded coarse to fine, level by level).
  std::vector<std::uint32_t> level_first(samples[n - 1].level + 2, n);
  for (std::uint32_t s = n; s-- > 0;) level_first[samples[s].level] = s;
  for (std::uint32_t w = n - 1; w >= 1;) {
    if (retry && w + 1 < n && samples[w].level != samples[w + 1].level) retry_held();
    // About 64 steps at a time where the current mesh has many vertices, fewer where few are
    // left (runs meet an earlier step's proxies sooner), two from w = 512 on.
    std::uint32_t k = !side_by_side ? 1 : std::min(w, w >= 512 ? std::min<std::uint32_t>(w / 256, 64) : 2U);
    // (A window stays within its level, so that the retries come between the levels.)
    if (retry) k = std::min(k, w - level_first[samples[w].level] + 1);
    if (k == 1) {
      if ((n - 1 - w) % 256 == 0) report_progress(options.progress, "decimation", static_cast<double>(n - 1 - w) / n);
      step(w);
      --w;
      continue;
    }
    if (plans.size() < k) plans.resize(k);
    tbb::parallel_for(tbb::blocked_range<std::uint32_t>(0, k, 1),
                      [&](const tbb::blocked_range<std::uint32_t>& r) {
                        for (std::uint32_t i = r.begin(); i < r.end(); ++i) plan_step(w - i, plans[i]);
                      });
    // A step whose touch set meets an earlier one's in the window is deferred: it runs in
    // order, after the earlier steps, and may read and change what they changed, i.e. the
    // proxies of the touch sets it meets, transitively. All those are marked, so a later step
    // whose touch set meets no mark reads nothing a deferred step changes, and the reverse.
    ++window_id;
    for (std::uint32_t i = 0; i < k; ++i) {
      const std::vector<std::uint32_t>& t = plans[i].touch;
      if (std::any_of(t.begin(), t.end(), [&](std::uint32_t p) { return seen_in[p] == window_id; })) {
        plans[i].kind = Planned::Kind::deferred;
      }
      for (std::uint32_t p : t) seen_in[p] = window_id;
    }
    clusters.prepare_side_by_side();
    tbb::parallel_for(tbb::blocked_range<std::uint32_t>(0, k, 1),
                      [&](const tbb::blocked_range<std::uint32_t>& r) {
                        Clustering::Queues& local = queues.local();
                        for (std::uint32_t i = r.begin(); i < r.end(); ++i)
                          run_planned(w - i, plans[i], local);
                      });
    for (std::uint32_t i = 0; i < k; ++i, --w) {
      if ((n - 1 - w) % 256 == 0) report_progress(options.progress, "decimation", static_cast<double>(n - 1 - w) / n);
      Planned& plan = plans[i];
      if (plan.kind == Planned::Kind::deferred) {
        ++stats.steps_deferred;
        step(w);
        continue;
      }
      ++stats.steps_side_by_side;
      switch (plan.kind) {
        case Planned::Kind::mismatch:
          keep(w, &BuildStats::kept_mismatch);
          break;
        case Planned::Kind::refused:
          count_kept(w, plan.verdict);
          break;
        case Planned::Kind::refine:
          step(w, &plan.verdict);
          break;
        case Planned::Kind::accepted:
          record(w, plan.added, plan.star_ids);
          break;
        case Planned::Kind::deferred:
          break;
      }
    }
  }
  if (retry) retry_held();
  stats.dense_vertices_final = clusters.mesh().n_vertices();
  stats.dense_triangles_final = clusters.mesh().n_faces();
  // Drain.
  const auto drain = static_cast<std::uint32_t>(mt.nodes.size());
  mt.nodes.push_back({none, 0, 0.0, 0.0, 0.0});
  for (MtTriangle& t : mt.triangles) {
    if (t.destroyer == none) {
      t.destroyer = drain;
      ++stats.drain_triangles;
    }
  }
  // Arcs: triangles grouped by (creator, destroyer), the lattice representation.
  std::vector<std::uint32_t> order(mt.triangles.size());
  for (std::uint32_t i = 0; i < order.size(); ++i) order[i] = i;
  tbb::parallel_sort(order.begin(), order.end(), [&](std::uint32_t a, std::uint32_t b) {  // a total order
    const MtTriangle& x = mt.triangles[a];
    const MtTriangle& y = mt.triangles[b];
    return std::tie(x.creator, x.destroyer, a) < std::tie(y.creator, y.destroyer, b);
  });
  for (std::uint32_t i = 0; i < order.size(); ++i) {
    const MtTriangle& t = mt.triangles[order[i]];
    if (mt.arcs.empty() || mt.arcs.back().from != t.creator || mt.arcs.back().to != t.destroyer) {
      mt.arcs.push_back({t.creator, t.destroyer, i, 0});
    }
    ++mt.arcs.back().triangle_count;
    mt.arc_triangles.push_back(order[i]);
  }
  stats.seconds_decimation = seconds_since(t0);
  stats.peak_bytes_decimation = peak_rss_bytes();
  report_progress(options.progress, "decimation", 1.0);
  return result;
}

std::string check_mt(const MultiTriangulation& mt) {
  std::ostringstream msg;
  if (mt.nodes.size() < 2) return "fewer than two nodes";
  const auto n_nodes = static_cast<std::uint32_t>(mt.nodes.size());
  const auto n_triangles = static_cast<std::uint32_t>(mt.triangles.size());
  // Every triangle but the first of its kind (same oriented triangle) gets the index of that
  // first one: the triangles sorted by (canonical triple, index), in parallel.
  std::vector<std::uint32_t> by_triangle(n_triangles);
  std::iota(by_triangle.begin(), by_triangle.end(), 0U);
  std::vector<Tri> key(n_triangles);
  tbb::parallel_for(tbb::blocked_range<std::uint32_t>(0, n_triangles, 16384),
                    [&](const tbb::blocked_range<std::uint32_t>& r) {
                      for (std::uint32_t i = r.begin(); i < r.end(); ++i) key[i] = canonical(mt.triangles[i].vertices);
                    });
  tbb::parallel_sort(by_triangle.begin(), by_triangle.end(),
                     [&](std::uint32_t a, std::uint32_t b) { return std::tie(key[a], a) < std::tie(key[b], b); });
  std::vector<std::uint32_t> first_of_kind(n_triangles, none);
  for (std::uint32_t k = 1; k < n_triangles; ++k) {
    const std::uint32_t prev = by_triangle[k - 1];
    if (key[by_triangle[k]] == key[prev]) {
      first_of_kind[by_triangle[k]] = first_of_kind[prev] == none ? prev : first_of_kind[prev];
    }
  }
  // The first triangle in index order with a bad node pair or an earlier twin.
  for (std::uint32_t i = 0; i < n_triangles; ++i) {
    const MtTriangle& t = mt.triangles[i];
    if (!(t.creator < t.destroyer) || t.destroyer >= n_nodes) {
      msg << "triangle " << i << " has creator " << t.creator << " and destroyer " << t.destroyer;
      return msg.str();
    }
    if (first_of_kind[i] != none) {
      msg << "triangle " << i << " duplicates triangle " << first_of_kind[i] << " (redundant MT)";
      return msg.str();
    }
  }
  std::size_t labelled = 0;
  for (std::size_t a = 0; a < mt.arcs.size(); ++a) {
    const MtArc& arc = mt.arcs[a];
    if (!(arc.from < arc.to)) {
      msg << "arc " << a << " goes from node " << arc.from << " to node " << arc.to << " (not acyclic by order)";
      return msg.str();
    }
    for (std::uint32_t k = 0; k < arc.triangle_count; ++k) {
      const MtTriangle& t = mt.triangles[mt.arc_triangles[arc.first_triangle + k]];
      if (t.creator != arc.from || t.destroyer != arc.to) {
        msg << "arc " << a << " is labelled by a triangle it does not carry";
        return msg.str();
      }
    }
    labelled += arc.triangle_count;
  }
  if (labelled != mt.triangles.size()) return "some triangles label no arc";
  // Each node's floor (the triangles it destroys) and modification (those it creates), grouped
  // by node in flat arrays; the nodes are checked in parallel and the first failing one named.
  const auto group_by = [&](auto node_of) {
    std::vector<std::uint32_t> begin(n_nodes + 1, 0);
    for (const MtTriangle& t : mt.triangles) ++begin[node_of(t) + 1];
    std::partial_sum(begin.begin(), begin.end(), begin.begin());
    std::vector<Tri> grouped(n_triangles);
    std::vector<std::uint32_t> next(begin.begin(), begin.end() - 1);
    for (const MtTriangle& t : mt.triangles) grouped[next[node_of(t)]++] = t.vertices;
    return std::pair{std::move(begin), std::move(grouped)};
  };
  auto [floor_begin, floor] = group_by([](const MtTriangle& t) { return t.destroyer; });
  auto [created_begin, created] = group_by([](const MtTriangle& t) { return t.creator; });
  enum : std::uint8_t { fine = 0, lm1 = 1, lm2 = 2 };
  std::vector<std::uint8_t> verdict(n_nodes, fine);
  tbb::parallel_for(tbb::blocked_range<std::uint32_t>(1, n_nodes - 1, 256), [&](const tbb::blocked_range<std::uint32_t>& r) {
    std::vector<Tri> common;
    for (std::uint32_t j = r.begin(); j < r.end(); ++j) {
      const std::span<Tri> f(floor.data() + floor_begin[j], floor_begin[j + 1] - floor_begin[j]);
      const std::span<Tri> c(created.data() + created_begin[j], created_begin[j + 1] - created_begin[j]);
      std::sort(f.begin(), f.end());
      std::sort(c.begin(), c.end());
      if (boundary_edges(f) != boundary_edges(c)) {
        verdict[j] = lm1;
        continue;
      }
      common.clear();
      std::set_intersection(f.begin(), f.end(), c.begin(), c.end(), std::back_inserter(common));
      if (!common.empty()) verdict[j] = lm2;
    }
  });
  for (std::uint32_t j = 1; j + 1 < n_nodes; ++j) {
    if (verdict[j] == lm1) {
      msg << "node " << j << ": the floor and the modification have different boundaries (LM1)";
      return msg.str();
    }
    if (verdict[j] == lm2) {
      msg << "node " << j << ": the floor and the modification share a triangle (LM2)";
      return msg.str();
    }
  }
  return {};
}

TriangleSoup mt_front_mesh(const MultiTriangulation& mt, std::uint32_t applied_nodes) {
  TriangleSoup soup;
  for (const MtSample& s : mt.samples) soup.points.push_back(s.position);
  for (const MtTriangle& t : mt.triangles) {
    if (t.creator < applied_nodes && t.destroyer >= applied_nodes) soup.triangles.push_back(t.vertices);
  }
  return soup;
}

}  // namespace hpdsmt
