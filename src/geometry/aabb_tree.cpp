// SPDX-License-Identifier: GPL-3.0-or-later
#include "hpdsmt/geometry/aabb_tree.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <sstream>

#include "hpdsmt/mesh/exceptions.h"

namespace hpdsmt {

namespace {

struct BuildItem {
  std::uint32_t begin, end;  // range of `order`
  std::uint32_t parent;      // binary node whose child slot receives this range
  unsigned slot;
};

/// The binary tree built first, then collapsed into the 4-wide tree.
struct BinaryNode {
  Aabb box[2];
  std::uint32_t index[2];  // count > 0: first triangle slot of a leaf; else a binary node
  std::uint32_t count[2];
};

/// A child reference while collapsing.
struct WideChild {
  Aabb box;
  std::uint32_t index, count;
};

/// float(x) rounded towards -inf / +inf, so float boxes contain their double boxes.
/// Values beyond the float range map to the largest float or infinity (converting them
/// directly would be undefined behaviour).
constexpr double float_max = std::numeric_limits<float>::max();
float round_down(double x) {
  if (x > float_max) return std::numeric_limits<float>::max();
  if (x < -float_max) return -std::numeric_limits<float>::infinity();
  auto f = static_cast<float>(x);
  if (static_cast<double>(f) > x) f = std::nextafter(f, -std::numeric_limits<float>::infinity());
  return f;
}
float round_up(double x) {
  if (x > float_max) return std::numeric_limits<float>::infinity();
  if (x < -float_max) return -std::numeric_limits<float>::max();
  auto f = static_cast<float>(x);
  if (static_cast<double>(f) < x) f = std::nextafter(f, std::numeric_limits<float>::infinity());
  return f;
}

double half_area(const Aabb& b) {
  if (b.is_empty()) return 0.0;
  const Vec3 e = b.extent();
  return e.x * e.y + e.y * e.z + e.z * e.x;
}

class Builder {
 public:
  Builder(std::span<const Aabb> boxes, std::span<const Vec3> centroids, const AabbTreeOptions& options)
      : boxes_(boxes), centroids_(centroids), options_(options), order_(boxes.size()) {
    std::iota(order_.begin(), order_.end(), 0U);
  }

  [[nodiscard]] std::vector<std::uint32_t>& order() { return order_; }

  Aabb range_bounds(std::uint32_t begin, std::uint32_t end) const {
    Aabb b;
    for (std::uint32_t i = begin; i < end; ++i) b.expand(boxes_[order_[i]]);
    return b;
  }

  /// Reorders order_[begin, end) and returns the split position, strictly inside the range.
  std::uint32_t split(std::uint32_t begin, std::uint32_t end) {
    Aabb cb;
    for (std::uint32_t i = begin; i < end; ++i) cb.expand(centroids_[order_[i]]);
    const Vec3 extent = cb.extent();
    if (!(extent.x > 0.0 || extent.y > 0.0 || extent.z > 0.0)) {
      return begin + (end - begin) / 2;  // all centroids coincide: split by index
    }
    if (options_.split == AabbSplit::sah) {
      const std::uint32_t mid = sah_split(begin, end, cb);
      if (mid > begin && mid < end) return mid;
    }
    return median_split(begin, end, cb);
  }

 private:
  static unsigned widest_axis(const Vec3& e) {
    if (e.x >= e.y && e.x >= e.z) return 0;
    return e.y >= e.z ? 1 : 2;
  }

  std::uint32_t median_split(std::uint32_t begin, std::uint32_t end, const Aabb& cb) {
    const unsigned axis = widest_axis(cb.extent());
    const std::uint32_t mid = begin + (end - begin) / 2;
    std::nth_element(order_.begin() + begin, order_.begin() + mid, order_.begin() + end,
                     [&](std::uint32_t l, std::uint32_t r) {
                       const double cl = centroids_[l][axis];
                       const double cr = centroids_[r][axis];
                       return cl < cr || (cl == cr && l < r);
                     });
    return mid;
  }

  [[nodiscard]] unsigned bin_of(double c, double lo, double scale) const {
    const double b = (c - lo) * scale;
    const auto last = options_.sah_bins - 1;
    if (!(b > 0.0)) return 0;
    return b >= static_cast<double>(last) ? last : static_cast<unsigned>(b);
  }

  std::uint32_t sah_split(std::uint32_t begin, std::uint32_t end, const Aabb& cb) {
    const unsigned nbins = options_.sah_bins;
    std::vector<Aabb> bin_box(nbins);
    std::vector<std::uint32_t> bin_count(nbins);
    std::vector<double> left_cost(nbins);
    double best_cost = std::numeric_limits<double>::infinity();
    unsigned best_axis = 0;
    unsigned best_bin = 0;  // left side = bins [0, best_bin]
    const Vec3 extent = cb.extent();
    for (unsigned axis = 0; axis < 3; ++axis) {
      if (!(extent[axis] > 0.0)) continue;
      const double scale = static_cast<double>(nbins) / extent[axis];
      std::fill(bin_box.begin(), bin_box.end(), Aabb{});
      std::fill(bin_count.begin(), bin_count.end(), 0U);
      for (std::uint32_t i = begin; i < end; ++i) {
        const std::uint32_t t = order_[i];
        const unsigned b = bin_of(centroids_[t][axis], cb.min[axis], scale);
        bin_box[b].expand(boxes_[t]);
        ++bin_count[b];
      }
      Aabb acc;
      std::uint32_t n = 0;
      for (unsigned b = 0; b + 1 < nbins; ++b) {
        acc.expand(bin_box[b]);
        n += bin_count[b];
        left_cost[b] = half_area(acc) * n;
      }
      acc = Aabb{};
      n = 0;
      for (unsigned b = nbins - 1; b > 0; --b) {
        acc.expand(bin_box[b]);
        n += bin_count[b];
        const std::uint32_t left_n = (end - begin) - n;
        if (n == 0 || left_n == 0) continue;
        const double cost = left_cost[b - 1] + half_area(acc) * n;
        if (cost < best_cost) {  // strict: ties keep the lower axis / the first candidate
          best_cost = cost;
          best_axis = axis;
          best_bin = b - 1;
        }
      }
    }
    if (!std::isfinite(best_cost)) return begin;
    const double scale = static_cast<double>(nbins) / extent[best_axis];
    const double lo = cb.min[best_axis];
    const auto it = std::partition(order_.begin() + begin, order_.begin() + end, [&](std::uint32_t t) {
      return bin_of(centroids_[t][best_axis], lo, scale) <= best_bin;
    });
    return static_cast<std::uint32_t>(it - order_.begin());
  }

  std::span<const Aabb> boxes_;
  std::span<const Vec3> centroids_;
  AabbTreeOptions options_;
  std::vector<std::uint32_t> order_;
};

}  // namespace

TriangleAabbTree::TriangleAabbTree(const TriangleSoup& soup, const AabbTreeOptions& options) {
  build(soup.points, soup.triangles, options);
}

TriangleAabbTree::TriangleAabbTree(std::span<const Vec3> points, std::span<const Triangle> triangles,
                                   const AabbTreeOptions& options) {
  build(points, triangles, options);
}

void TriangleAabbTree::build(std::span<const Vec3> points, std::span<const Triangle> triangles,
                             const AabbTreeOptions& options) {
  if (options.max_leaf_size < 1 || options.max_leaf_size > 255) {
    throw InvalidArgument("TriangleAabbTree: max_leaf_size must be in 1..255, got " +
                          std::to_string(options.max_leaf_size));
  }
  if (options.split == AabbSplit::sah && (options.sah_bins < 2 || options.sah_bins > 256)) {
    throw InvalidArgument("TriangleAabbTree: sah_bins must be in 2..256, got " +
                          std::to_string(options.sah_bins));
  }
  if (triangles.size() >= no_index) throw InvalidArgument("TriangleAabbTree: too many triangles");
  const auto nt = static_cast<std::uint32_t>(triangles.size());

  std::vector<Aabb> boxes(nt);
  std::vector<Vec3> centroids(nt);
  for (std::uint32_t f = 0; f < nt; ++f) {
    const Triangle& t = triangles[f];
    for (unsigned k = 0; k < 3; ++k) {
      if (t[k] >= points.size()) {
        std::ostringstream msg;
        msg << "TriangleAabbTree: triangle " << f << " refers to point " << t[k] << " but there are only "
            << points.size() << " points";
        throw InvalidArgument(msg.str());
      }
      const Vec3& p = points[t[k]];
      if (!is_finite(p)) {
        std::ostringstream msg;
        msg << "TriangleAabbTree: point " << t[k] << " of triangle " << f << " has a non-finite coordinate";
        throw InvalidArgument(msg.str());
      }
      boxes[f].expand(p);
    }
    centroids[f] = (points[t[0]] + points[t[1]] + points[t[2]]) / 3.0;
    bounds_.expand(boxes[f]);
  }
  if (nt == 0) return;

  Builder builder(boxes, centroids, options);

  // 1. Binary tree over the triangle order, depth first.
  std::vector<BinaryNode> binary;
  binary.reserve(std::max<std::size_t>(1, 2 * static_cast<std::size_t>(nt) / options.max_leaf_size));
  auto new_binary = [&]() {
    binary.push_back({{Aabb{}, Aabb{}}, {no_index, no_index}, {0, 0}});
    return static_cast<std::uint32_t>(binary.size() - 1);
  };
  std::vector<BuildItem> work;
  const std::uint32_t root = new_binary();
  if (nt <= options.max_leaf_size) {
    work.push_back({0, nt, root, 0});
  } else {
    const std::uint32_t mid = builder.split(0, nt);
    work.push_back({mid, nt, root, 1});
    work.push_back({0, mid, root, 0});
  }
  while (!work.empty()) {
    const BuildItem item = work.back();
    work.pop_back();
    std::uint32_t index = item.begin;
    std::uint32_t count = item.end - item.begin;
    if (count > options.max_leaf_size) {
      const std::uint32_t node = new_binary();
      const std::uint32_t mid = builder.split(item.begin, item.end);
      work.push_back({mid, item.end, node, 1});
      work.push_back({item.begin, mid, node, 0});
      index = node;
      count = 0;
    }
    BinaryNode& parent = binary[item.parent];
    parent.box[item.slot] = builder.range_bounds(item.begin, item.end);
    parent.index[item.slot] = index;
    parent.count[item.slot] = count;
  }

  // 2. Collapse: each wide node takes a binary node's children and keeps opening its
  // largest internal child (by surface area; ties: the first) until it has `width`.
  struct CollapseItem {
    std::uint32_t binary_node;
    std::uint32_t wide_node;
    std::uint32_t depth;
  };
  auto new_wide = [&]() {
    Node n{};
    for (unsigned i = 0; i < width; ++i) {
      for (unsigned k = 0; k < 3; ++k) {
        n.lo[k][i] = std::numeric_limits<float>::infinity();
        n.hi[k][i] = -std::numeric_limits<float>::infinity();
      }
      n.index[i] = no_index;
      n.count[i] = 0;
    }
    nodes_.push_back(n);
    return static_cast<std::uint32_t>(nodes_.size() - 1);
  };
  nodes_.reserve(binary.size() / 2 + 1);
  std::vector<CollapseItem> collapse{{root, new_wide(), 1}};
  depth_ = 1;
  std::vector<WideChild> children;
  while (!collapse.empty()) {
    const CollapseItem item = collapse.back();
    collapse.pop_back();
    children.clear();
    const BinaryNode& b = binary[item.binary_node];
    for (unsigned i = 0; i < 2; ++i) {
      if (b.index[i] != no_index) children.push_back({b.box[i], b.index[i], b.count[i]});
    }
    while (children.size() < width) {
      std::size_t open = children.size();
      double open_area = -1.0;
      for (std::size_t i = 0; i < children.size(); ++i) {
        if (children[i].count == 0 && half_area(children[i].box) > open_area) {
          open = i;
          open_area = half_area(children[i].box);
        }
      }
      if (open == children.size()) break;  // only leaves left
      const BinaryNode& o = binary[children[open].index];
      children[open] = {o.box[0], o.index[0], o.count[0]};
      children.insert(children.begin() + static_cast<std::ptrdiff_t>(open) + 1,
                      {o.box[1], o.index[1], o.count[1]});
    }
    // Children are pushed in reverse so that the wide nodes come out depth first.
    std::uint32_t slots[width];
    for (std::size_t i = 0; i < children.size(); ++i) slots[i] = children[i].index;
    for (std::size_t i = children.size(); i-- > 0;) {
      if (children[i].count == 0) {
        slots[i] = new_wide();
        collapse.push_back({children[i].index, slots[i], item.depth + 1});
        depth_ = std::max(depth_, item.depth + 1);
      }
    }
    Node& n = nodes_[item.wide_node];
    for (std::size_t i = 0; i < children.size(); ++i) {
      for (unsigned k = 0; k < 3; ++k) {
        n.lo[k][i] = round_down(children[i].box.min[k]);
        n.hi[k][i] = round_up(children[i].box.max[k]);
      }
      n.index[i] = slots[i];
      n.count[i] = children[i].count;
    }
  }

  const std::vector<std::uint32_t>& order = builder.order();
  triangles_.resize(nt);
  slot_of_face_.resize(nt);
  for (std::uint32_t s = 0; s < nt; ++s) {
    const std::uint32_t f = order[s];
    const Triangle& t = triangles[f];
    const Vec3 &a = points[t[0]], &b = points[t[1]], &c = points[t[2]];
    triangles_[s] = {a, b, c, f, is_sliver_triangle(a, b, c)};
    slot_of_face_[f] = s;
  }
}

std::array<Vec3, 3> TriangleAabbTree::triangle(std::uint32_t face) const {
  if (face >= slot_of_face_.size()) {
    throw InvalidArgument("TriangleAabbTree::triangle: face " + std::to_string(face) + " out of range");
  }
  const TriangleRecord& t = triangles_[slot_of_face_[face]];
  return {t.a, t.b, t.c};
}

ClosestHit TriangleAabbTree::closest_point(const Vec3& q, const ClosestPointOptions& options) const {
  ClosestHit best;
  best.squared_distance = options.max_squared_distance;
  if (nodes_.empty() || !(best.squared_distance >= 0.0)) return best;

  std::uint32_t best_slot = no_index;
  auto consider = [&](const TriangleRecord& t) {
    const double d2 = detail::closest_point_on_triangle(q, t.a, t.b, t.c, t.sliver).squared_distance;
    if (d2 < best.squared_distance || (d2 == best.squared_distance && t.face < best.face)) {
      best.face = t.face;
      best.squared_distance = d2;
      best_slot = static_cast<std::uint32_t>(&t - triangles_.data());
    }
  };
  if (options.hint_face < slot_of_face_.size()) consider(triangles_[slot_of_face_[options.hint_face]]);

  // Of the children within the bound, the nearest is processed at once; the others wait on
  // the stack with their box distance and are dropped when popped if the best distance has
  // shrunk below it. (Picking the nearest but not sorting the rest was measured faster than
  // sorting: fewer mispredicted branches.) `<=` keeps boxes at exactly the best distance,
  // for the smallest-face-index tie rule. Only the squared distance is kept while searching;
  // the point and barycentric coordinates are computed once, for the winner.
  Stack stack(depth_);
  StackEntry current{0.0, 0, 0};
  for (;;) {
    if (current.count > 0) {
      const std::uint32_t end = current.index + current.count;
      for (std::uint32_t s = current.index; s < end; ++s) consider(triangles_[s]);
    } else {
      const Node& n = nodes_[current.index];
      double d2[width];
      child_squared_distances(n, q, d2);
      // The nearest child is processed next; the others are pushed in index order.
      unsigned nearest = width;
      double nearest_d2 = best.squared_distance;
      for (unsigned i = 0; i < width; ++i) {
        if (d2[i] <= nearest_d2 && n.index[i] != no_index) {
          nearest = i;
          nearest_d2 = d2[i];
        }
      }
      if (nearest < width) {
        for (unsigned i = 0; i < width; ++i) {
          if (i != nearest && d2[i] <= best.squared_distance && n.index[i] != no_index) {
            stack.push({d2[i], n.index[i], n.count[i]});
          }
        }
        current = {nearest_d2, n.index[nearest], n.count[nearest]};
        continue;
      }
    }
    bool found_next = false;
    while (!stack.empty()) {
      current = stack.pop();
      if (current.squared_distance <= best.squared_distance) {
        found_next = true;
        break;
      }
    }
    if (!found_next) break;
  }
  if (best_slot != no_index) {
    const TriangleRecord& t = triangles_[best_slot];
    const TriangleClosestPoint c = detail::closest_point_on_triangle(q, t.a, t.b, t.c, t.sliver);
    best.point = c.point;
    best.barycentric = c.barycentric;
  }
  return best;
}

std::vector<std::uint32_t> TriangleAabbTree::triangles_in_ball(const Vec3& center, double radius) const {
  std::vector<std::uint32_t> faces;
  for_each_triangle_in_ball(center, radius, [&](std::uint32_t f) { faces.push_back(f); });
  std::sort(faces.begin(), faces.end());
  return faces;
}

}  // namespace hpdsmt
