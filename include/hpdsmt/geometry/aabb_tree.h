// SPDX-License-Identifier: GPL-3.0-or-later
// A bounding volume hierarchy of axis-aligned boxes over the triangles of a soup, for exact
// closest-point queries and ball queries. Used by the metrics (Hausdorff distance) and by
// the Poisson disk sampler.
//
// Layout: a 4-wide tree in flat arrays, collapsed from a binary tree (SAH or median
// splits). Every internal node stores the boxes of its four children (so one 128-byte node
// is read per level and the children are compared without touching them), in single
// precision rounded outwards, so box tests stay conservative. Triangles are copied into
// leaf order with their corner coordinates, so a leaf is one contiguous run of memory.
// Building is sequential and deterministic: the same input and options give the same tree.
// All queries are const and touch no shared mutable state, so any number of threads may
// query one tree at the same time.
//
// Speed (75k-triangle torus, one core of a 2.1 GHz EPYC VM): build 20-40 ms; 1M
// closest-point queries near the surface in about 0.5 s (about 2.3x faster than CGAL's
// AABB_tree on the same queries), 0.8 s in random order.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <span>
#include <type_traits>
#include <utility>
#include <vector>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

#include "hpdsmt/geometry/aabb.h"
#include "hpdsmt/geometry/closest_point.h"
#include "hpdsmt/mesh/triangle_soup.h"
#include "hpdsmt/mesh/vec3.h"

namespace hpdsmt {

/// The answer to a closest-point query. `face` indexes the triangles the tree was built from.
struct ClosestHit {
  static constexpr std::uint32_t no_face = std::numeric_limits<std::uint32_t>::max();

  std::uint32_t face = no_face;  ///< no_face when nothing was found (empty tree, or nothing within the bound)
  Vec3 point;                    ///< the closest point, on triangle `face`
  double squared_distance = std::numeric_limits<double>::infinity();
  std::array<double, 3> barycentric{0.0, 0.0,
                                    0.0};  ///< of `point` w.r.t. the corners of `face`, in soup order

  [[nodiscard]] bool found() const { return face != no_face; }
};

/// How the tree chooses the split of a node.
enum class AabbSplit {
  median,  ///< median of the triangle centroids along the widest axis of their bounds
  sah,     ///< binned surface area heuristic over the three axes (default; builds in twice the time,
           ///< queries about 1.8x faster than median on the benchmark torus)
};

struct AabbTreeOptions {
  AabbSplit split = AabbSplit::sah;
  std::uint32_t max_leaf_size = 4;  ///< triangles per leaf, at most; 1..255
  std::uint32_t sah_bins = 16;      ///< centroid bins per axis for AabbSplit::sah; 2..256
};

struct ClosestPointOptions {
  /// A face likely to be near the query (e.g. the previous answer of a coherent sequence of
  /// queries): its distance bounds the search from the start. Does not change the answer.
  std::uint32_t hint_face = ClosestHit::no_face;
  /// Only triangles at squared distance <= this are considered; when there is none the
  /// result has found() == false. A tight bound makes the query faster.
  double max_squared_distance = std::numeric_limits<double>::infinity();
};

class TriangleAabbTree {
 public:
  /// An empty tree: closest_point finds nothing, ball queries report nothing.
  TriangleAabbTree() = default;

  /// Builds the tree over every triangle of soup (unused points are ignored).
  /// Throws InvalidArgument when a triangle refers to a missing point or uses a
  /// non-finite coordinate, or when options are out of range. Zero-area triangles are fine.
  explicit TriangleAabbTree(const TriangleSoup& soup, const AabbTreeOptions& options = {});
  TriangleAabbTree(std::span<const Vec3> points, std::span<const Triangle> triangles,
                   const AabbTreeOptions& options = {});

  [[nodiscard]] std::size_t size() const { return triangles_.size(); }  ///< number of triangles
  [[nodiscard]] bool empty() const { return triangles_.empty(); }
  [[nodiscard]] const Aabb& bounds() const { return bounds_; }  ///< of all triangles (empty box if none)
  [[nodiscard]] std::size_t node_count() const { return nodes_.size(); }
  [[nodiscard]] std::uint32_t depth() const { return depth_; }  ///< levels of (4-wide) internal nodes

  /// Corners of triangle `face` (an index into the input triangles).
  [[nodiscard]] std::array<Vec3, 3> triangle(std::uint32_t face) const;

  /// The closest point to q over all triangles. Among triangles at exactly the same
  /// distance the one with the smallest face index wins, so the answer does not depend on
  /// the tree's shape, options or hint.
  [[nodiscard]] ClosestHit closest_point(const Vec3& q, const ClosestPointOptions& options = {}) const;

  /// Calls callback(face) for every triangle that meets the closed ball of the given
  /// center and radius (squared distance from center to the triangle <= radius^2): the
  /// boxes prune, an exact closest-point test decides. Each face is reported once, in an
  /// order fixed by the tree (use triangles_in_ball for sorted output). When the callback
  /// returns bool, returning false stops the traversal. A negative or NaN radius reports
  /// nothing.
  template <class Callback>
  void for_each_triangle_in_ball(const Vec3& center, double radius, Callback&& callback) const;

  /// Faces meeting the closed ball, sorted by index.
  [[nodiscard]] std::vector<std::uint32_t> triangles_in_ball(const Vec3& center, double radius) const;

 private:
  static constexpr std::uint32_t no_index = std::numeric_limits<std::uint32_t>::max();

  /// Children per node: a 4-wide tree has half the depth of a binary one, and the four
  /// box distances of a node are computed together (SIMD-friendly, few branches).
  static constexpr unsigned width = 4;

  /// Internal node: the boxes of its children, structure-of-arrays (lo[axis][child]).
  /// count[i] > 0: child i is a leaf holding triangle slots [index[i], index[i] + count[i]);
  /// count[i] == 0: child i is node index[i], or no child when index[i] == no_index (its
  /// box is then empty, so every distance to it is +infinity).
  struct alignas(64) Node {
    float lo[3][width];
    float hi[3][width];
    std::uint32_t index[width];
    std::uint32_t count[width];
  };
  struct TriangleRecord {
    Vec3 a, b, c;
    std::uint32_t face;
    bool sliver;  // is_sliver_triangle(a, b, c), precomputed
  };
  /// A child to visit, with the squared distance from the query to its box.
  struct StackEntry {
    double squared_distance;
    std::uint32_t index;
    std::uint32_t count;
  };
  /// Traversal stack: inline storage for every reasonable tree, heap beyond.
  class Stack {
   public:
    explicit Stack(std::uint32_t depth) {
      const std::size_t capacity = std::size_t{width} * depth + width;
      if (capacity > inline_capacity) heap_.resize(capacity);
      data_ = heap_.empty() ? inline_.data() : heap_.data();
    }
    Stack(const Stack&) = delete;
    Stack& operator=(const Stack&) = delete;
    void push(const StackEntry& e) { data_[size_++] = e; }
    StackEntry pop() { return data_[--size_]; }
    [[nodiscard]] bool empty() const { return size_ == 0; }

   private:
    static constexpr std::size_t inline_capacity = 128;
    std::array<StackEntry, inline_capacity> inline_;
    std::vector<StackEntry> heap_;
    StackEntry* data_ = nullptr;
    std::size_t size_ = 0;
  };

  /// max(x, 0) without a branch: compilers turn std::max into a conditional jump here,
  /// which mispredicts half the time. (Not (x + |x|) / 2, which is NaN for x = -inf, as
  /// happens with coordinates beyond the float range.)
  static double positive_part(double x) {
#if defined(__SSE2__)
    return _mm_cvtsd_f64(_mm_max_sd(_mm_set_sd(x), _mm_setzero_pd()));
#else
    return x > 0.0 ? x : 0.0;
#endif
  }

  /// Squared distances from q to the children's boxes (+infinity for missing children).
  /// Per axis at most one of below/above is positive, so their positive parts add up to
  /// the distance along that axis.
  static void child_squared_distances(const Node& n, const Vec3& q, double (&d2)[width]) {
    for (unsigned k = 0; k < width; ++k) {
      double sum = 0.0;
      for (unsigned axis = 0; axis < 3; ++axis) {
        const double d = positive_part(static_cast<double>(n.lo[axis][k]) - q[axis]) +
                         positive_part(q[axis] - static_cast<double>(n.hi[axis][k]));
        sum += d * d;
      }
      d2[k] = sum;
    }
  }

  void build(std::span<const Vec3> points, std::span<const Triangle> triangles,
             const AabbTreeOptions& options);

  std::vector<Node> nodes_;
  std::vector<TriangleRecord> triangles_;  // in leaf order
  std::vector<std::uint32_t> slot_of_face_;
  Aabb bounds_;
  std::uint32_t depth_ = 0;
};

template <class Callback>
void TriangleAabbTree::for_each_triangle_in_ball(const Vec3& center, double radius,
                                                 Callback&& callback) const {
  if (nodes_.empty() || !(radius >= 0.0)) return;
  const double r2 = radius * radius;
  Stack stack(depth_);
  std::uint32_t node = 0;
  for (;;) {
    const Node& n = nodes_[node];
    double d2[width];
    child_squared_distances(n, center, d2);
    for (unsigned i = 0; i < width; ++i) {
      if (!(d2[i] <= r2) || n.index[i] == no_index) continue;
      if (n.count[i] == 0) {
        stack.push({d2[i], n.index[i], 0});
        continue;
      }
      const std::uint32_t end = n.index[i] + n.count[i];
      for (std::uint32_t s = n.index[i]; s < end; ++s) {
        const TriangleRecord& t = triangles_[s];
        if (detail::closest_point_on_triangle(center, t.a, t.b, t.c, t.sliver).squared_distance <= r2) {
          if constexpr (std::is_same_v<std::invoke_result_t<Callback&, std::uint32_t>, bool>) {
            if (!callback(t.face)) return;
          } else {
            callback(t.face);
          }
        }
      }
    }
    if (stack.empty()) return;
    node = stack.pop().index;
  }
}

}  // namespace hpdsmt
