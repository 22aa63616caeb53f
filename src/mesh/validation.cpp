// SPDX-License-Identifier: GPL-3.0-or-later
#include "hpdsmt/mesh/validation.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <functional>
#include <numeric>
#include <optional>
#include <sstream>
#include <tuple>
#include <vector>

#include "hpdsmt/mesh/exceptions.h"
#include "hpdsmt/mesh/union_find.h"

namespace hpdsmt {

namespace {

struct EdgeUse {
  std::uint32_t lo, hi;
  std::uint32_t corner;  // 3 * triangle + local index i of the directed edge t[i] -> t[i+1]
  bool forward;          // t[i] == lo
};

// Sorts `items` by `less`, whose first criterion is key(item) in [0, n_keys): a counting sort on
// the key, then a sort of each run of equal keys (a handful of items per vertex here), so the
// result is that of std::sort with `less` when `less` is a total order. Linear in the items
// plus n_keys, against n log n for one sort over hundreds of thousands of items.
template <class T, class Key, class Less>
void sort_by_leading_key(std::vector<T>& items, std::uint32_t n_keys, Key key, Less less) {
  std::vector<std::uint32_t> begin(static_cast<std::size_t>(n_keys) + 1, 0);
  for (const T& item : items) ++begin[key(item) + 1];
  std::partial_sum(begin.begin(), begin.end(), begin.begin());
  std::vector<T> sorted(items.size());
  {
    std::vector<std::uint32_t> next(begin.begin(), begin.end() - 1);
    for (const T& item : items) sorted[next[key(item)]++] = item;
  }
  for (std::uint32_t k = 0; k < n_keys; ++k) {
    const auto first = sorted.begin() + begin[k];
    const auto last = sorted.begin() + begin[k + 1];
    if (last - first > 1) std::sort(first, last, less);
  }
  items.swap(sorted);
}

std::string plural(std::size_t n, const char* one, const char* many) {
  std::ostringstream s;
  s << n << ' ' << (n == 1 ? one : many);
  return s.str();
}

}  // namespace

TopologyReport analyze_topology(const TriangleSoup& soup) {
  TopologyReport r;
  r.vertices = soup.points.size();
  const auto nv = static_cast<std::uint32_t>(soup.points.size());

  // Triangles that can take part in the topology: indices in range, three distinct vertices.
  std::vector<std::uint32_t> valid;
  valid.reserve(soup.triangles.size());
  for (std::size_t f = 0; f < soup.triangles.size(); ++f) {
    const Triangle& t = soup.triangles[f];
    if (t[0] >= nv || t[1] >= nv || t[2] >= nv) {
      ++r.out_of_range_indices;
      continue;
    }
    if (t[0] == t[1] || t[1] == t[2] || t[0] == t[2]) {
      ++r.degenerate_triangles;
      if (!r.first_degenerate_triangle) r.first_degenerate_triangle = f;
      continue;
    }
    const Vec3& a = soup.points[t[0]];
    const Vec3& b = soup.points[t[1]];
    const Vec3& c = soup.points[t[2]];
    const double longest2 = std::max({squared_distance(a, b), squared_distance(b, c), squared_distance(c, a)});
    const double twice_area = norm(cross(b - a, c - a));
    if (!(twice_area > 1e-12 * longest2)) {
      ++r.degenerate_triangles;
      if (!r.first_degenerate_triangle) r.first_degenerate_triangle = f;
    }
    valid.push_back(static_cast<std::uint32_t>(f));
  }
  r.triangles = soup.triangles.size();

  // Duplicates: same vertex set.
  {
    std::vector<std::pair<Triangle, std::uint32_t>> keys;
    keys.reserve(valid.size());
    for (std::uint32_t f : valid) {
      Triangle k = soup.triangles[f];
      std::sort(k.begin(), k.end());
      keys.emplace_back(k, f);
    }
    // Distinct pairs: the order is total.
    sort_by_leading_key(keys, nv, [](const std::pair<Triangle, std::uint32_t>& k) { return k.first[0]; },
                        std::less<>());
    for (std::size_t i = 1; i < keys.size(); ++i) {
      if (keys[i].first == keys[i - 1].first) {
        ++r.duplicate_triangles;
        if (!r.first_duplicate_triangle || keys[i].second < *r.first_duplicate_triangle) {
          r.first_duplicate_triangle = keys[i].second;
        }
      }
    }
  }

  // Used vertices, bounding box, components.
  std::vector<char> used(nv, 0);
  UnionFind vertex_sets(nv);
  for (std::uint32_t f : valid) {
    const Triangle& t = soup.triangles[f];
    for (unsigned i = 0; i < 3; ++i) used[t[i]] = 1;
    vertex_sets.unite(t[0], t[1]);
    vertex_sets.unite(t[0], t[2]);
  }
  bool first_point = true;
  for (std::uint32_t v = 0; v < nv; ++v) {
    if (!used[v]) {
      ++r.isolated_vertices;
      continue;
    }
    ++r.used_vertices;
    const Vec3& p = soup.points[v];
    if (first_point) {
      r.bbox_min = r.bbox_max = p;
      first_point = false;
    } else {
      r.bbox_min = component_min(r.bbox_min, p);
      r.bbox_max = component_max(r.bbox_max, p);
    }
    if (vertex_sets.find(v) == v) ++r.components;
  }
  r.bbox_diagonal = distance(r.bbox_min, r.bbox_max);

  // Edges.
  std::vector<EdgeUse> uses;
  uses.reserve(valid.size() * 3);
  for (std::uint32_t f : valid) {
    const Triangle& t = soup.triangles[f];
    for (unsigned i = 0; i < 3; ++i) {
      const std::uint32_t a = t[i];
      const std::uint32_t b = t[(i + 1) % 3];
      uses.push_back({std::min(a, b), std::max(a, b), 3 * f + i, a < b});
    }
  }
  // Corners are distinct: a total order, the same result from the parallel sort.
  const auto edge_key = [](const EdgeUse& u) { return u.lo; };
  sort_by_leading_key(uses, nv, edge_key, [](const EdgeUse& x, const EdgeUse& y) {
    return std::tie(x.lo, x.hi, x.corner) < std::tie(y.lo, y.hi, y.corner);
  });

  // Fans: corners of a vertex joined through the edges at that vertex.
  // Corner id = 3 * triangle + local index of the vertex in the triangle.
  UnionFind corner_sets(3 * soup.triangles.size());
  UnionFind boundary_sets(nv);
  std::vector<char> on_boundary(nv, 0);
  double edge_length_sum = 0.0;
  const auto corner_of = [&](std::uint32_t corner_edge, std::uint32_t vertex) {
    const std::uint32_t f = corner_edge / 3;
    const Triangle& t = soup.triangles[f];
    const std::uint32_t local = t[0] == vertex ? 0U : (t[1] == vertex ? 1U : 2U);
    return 3 * f + local;
  };
  for (std::size_t i = 0; i < uses.size();) {
    std::size_t j = i + 1;
    while (j < uses.size() && uses[j].lo == uses[i].lo && uses[j].hi == uses[i].hi) ++j;
    const std::size_t k = j - i;
    ++r.edges;
    edge_length_sum += distance(soup.points[uses[i].lo], soup.points[uses[i].hi]);
    if (k == 1) {
      ++r.boundary_edges;
      boundary_sets.unite(uses[i].lo, uses[i].hi);
      on_boundary[uses[i].lo] = on_boundary[uses[i].hi] = 1;
      const std::size_t v = std::min(uses[i].lo, uses[i].hi);
      if (!r.first_boundary_vertex || v < *r.first_boundary_vertex) r.first_boundary_vertex = v;
    } else if (k == 2) {
      if (uses[i].forward == uses[i + 1].forward) {
        ++r.inconsistent_edges;
        if (!r.first_inconsistent_edge_vertex || uses[i].lo < *r.first_inconsistent_edge_vertex) {
          r.first_inconsistent_edge_vertex = uses[i].lo;
        }
      }
    } else {
      ++r.non_manifold_edges;
      if (!r.first_non_manifold_edge_vertex || uses[i].lo < *r.first_non_manifold_edge_vertex) {
        r.first_non_manifold_edge_vertex = uses[i].lo;
      }
    }
    if (k <= 2) {
      for (std::size_t m = i + 1; m < j; ++m) {
        for (std::uint32_t endpoint : {uses[i].lo, uses[i].hi}) {
          corner_sets.unite(corner_of(uses[i].corner, endpoint), corner_of(uses[m].corner, endpoint));
        }
      }
    }
    i = j;
  }
  r.mean_edge_length = r.edges > 0 ? edge_length_sum / static_cast<double>(r.edges) : 0.0;
  r.consistently_oriented = r.inconsistent_edges == 0;
  for (std::uint32_t v = 0; v < nv; ++v) {
    if (on_boundary[v] && boundary_sets.find(v) == v) ++r.boundary_loops;
  }

  // Count fans per vertex.
  {
    std::vector<std::uint32_t> fans(nv, 0);
    for (std::uint32_t f : valid) {
      for (std::uint32_t local = 0; local < 3; ++local) {
        const std::uint32_t c = 3 * f + local;
        if (corner_sets.find(c) == c) ++fans[soup.triangles[f][local]];
      }
    }
    for (std::uint32_t v = 0; v < nv; ++v) {
      if (fans[v] > 1) {
        ++r.non_manifold_vertices;
        if (!r.first_non_manifold_vertex) r.first_non_manifold_vertex = v;
      }
    }
  }

  r.euler_characteristic = static_cast<long long>(r.used_vertices) - static_cast<long long>(r.edges) +
                           static_cast<long long>(valid.size());
  r.closed = r.boundary_edges == 0 && !valid.empty();
  r.manifold = r.non_manifold_edges == 0 && r.non_manifold_vertices == 0 && r.degenerate_triangles == 0 &&
               r.duplicate_triangles == 0 && r.out_of_range_indices == 0;
  if (r.closed && r.manifold && r.consistently_oriented && r.components == 1 &&
      r.euler_characteristic % 2 == 0 && r.euler_characteristic <= 2) {
    r.genus = (2 - r.euler_characteristic) / 2;
  }
  return r;
}

std::vector<std::string> TopologyReport::contract_violations() const {
  std::vector<std::string> out;
  const auto at = [](const char* what, const std::optional<std::size_t>& where) {
    std::ostringstream s;
    if (where) s << ", first at " << what << ' ' << *where;
    return s.str();
  };
  if (triangles == 0) out.emplace_back("no triangles");
  if (out_of_range_indices > 0) out.push_back(plural(out_of_range_indices, "triangle refers", "triangles refer") +
                                              " to vertices that do not exist");
  if (boundary_edges > 0) {
    out.push_back(plural(boundary_edges, "boundary edge", "boundary edges") + " in " +
                  plural(boundary_loops, "loop", "loops") + at("vertex", first_boundary_vertex) +
                  " (the surface is not closed)");
  }
  if (non_manifold_edges > 0) {
    out.push_back(plural(non_manifold_edges, "non-manifold edge", "non-manifold edges") +
                  " (shared by three or more triangles)" + at("vertex", first_non_manifold_edge_vertex));
  }
  if (non_manifold_vertices > 0) {
    out.push_back(plural(non_manifold_vertices, "non-manifold vertex", "non-manifold vertices") +
                  " (triangles forming several fans)" + at("vertex", first_non_manifold_vertex));
  }
  if (degenerate_triangles > 0) {
    out.push_back(plural(degenerate_triangles, "degenerate triangle", "degenerate triangles") +
                  at("triangle", first_degenerate_triangle));
  }
  if (duplicate_triangles > 0) {
    out.push_back(plural(duplicate_triangles, "duplicate triangle", "duplicate triangles") +
                  at("triangle", first_duplicate_triangle));
  }
  if (inconsistent_edges > 0) {
    out.push_back(plural(inconsistent_edges, "edge is", "edges are") +
                  " used twice in the same direction (inconsistent orientation)" +
                  at("vertex", first_inconsistent_edge_vertex));
  }
  if (components > 1) out.push_back(plural(components, "connected component", "connected components") +
                                    " (one is required)");
  return out;
}

std::optional<std::size_t> orient_consistently(TriangleSoup& soup) {
  const std::size_t nt = soup.triangles.size();
  // Every undirected edge with its two triangles, by sorting the 3F half-edges.
  struct HalfEdge {
    std::uint32_t lo, hi, triangle;
    bool forward;  // lo -> hi in the triangle's order
  };
  std::vector<HalfEdge> half;
  half.reserve(3 * nt);
  for (std::uint32_t t = 0; t < nt; ++t) {
    const Triangle& tri = soup.triangles[t];
    for (int k = 0; k < 3; ++k) {
      const std::uint32_t a = tri[static_cast<std::size_t>(k)], b = tri[static_cast<std::size_t>((k + 1) % 3)];
      half.push_back({std::min(a, b), std::max(a, b), t, a < b});
    }
  }
  std::sort(half.begin(), half.end(), [](const HalfEdge& x, const HalfEdge& y) {
    return std::tie(x.lo, x.hi, x.triangle) < std::tie(y.lo, y.hi, y.triangle);
  });
  // Across each edge: the other triangle, and whether the two must differ in flip state
  // (they traverse the edge in the same direction).
  std::vector<std::array<std::pair<std::uint32_t, bool>, 3>> across(nt);
  std::vector<std::uint8_t> filled(nt, 0);
  for (std::size_t i = 0; i < half.size();) {
    std::size_t j = i;
    while (j < half.size() && half[j].lo == half[i].lo && half[j].hi == half[i].hi) ++j;
    if (j - i != 2) return std::nullopt;
    const HalfEdge& x = half[i];
    const HalfEdge& y = half[i + 1];
    const bool differ = x.forward == y.forward;
    across[x.triangle][filled[x.triangle]++] = {y.triangle, differ};
    across[y.triangle][filled[y.triangle]++] = {x.triangle, differ};
    i = j;
  }
  // Two-colouring by breadth-first search per component; then the smaller colour flips.
  constexpr std::uint8_t unset = 2;
  std::vector<std::uint8_t> flip(nt, unset);
  std::vector<std::uint32_t> queue;
  std::vector<std::uint32_t> component;
  std::size_t flipped = 0;
  for (std::uint32_t seed = 0; seed < nt; ++seed) {
    if (flip[seed] != unset) continue;
    flip[seed] = 0;
    queue.assign(1, seed);
    component.clear();
    std::size_t ones = 0;
    for (std::size_t q = 0; q < queue.size(); ++q) {
      const std::uint32_t t = queue[q];
      component.push_back(t);
      ones += flip[t];
      for (std::uint8_t k = 0; k < filled[t]; ++k) {
        const auto [u, differ] = across[t][k];
        const auto want = static_cast<std::uint8_t>(flip[t] ^ (differ ? 1 : 0));
        if (flip[u] == unset) {
          flip[u] = want;
          queue.push_back(u);
        } else if (flip[u] != want) {
          return std::nullopt;  // not orientable
        }
      }
    }
    const bool invert = 2 * ones > component.size();
    for (std::uint32_t t : component) {
      flip[t] = static_cast<std::uint8_t>(flip[t] ^ (invert ? 1 : 0));
      flipped += flip[t];
    }
  }
  for (std::uint32_t t = 0; t < nt; ++t) {
    if (flip[t] != 0) std::swap(soup.triangles[t][1], soup.triangles[t][2]);
  }
  return flipped;
}

std::size_t remove_isolated_vertices(TriangleSoup& soup) {
  const std::size_t nv = soup.points.size();
  std::vector<std::uint32_t> remap(nv, 0);
  std::vector<char> used(nv, 0);
  for (const Triangle& t : soup.triangles) {
    for (std::uint32_t v : t) {
      if (v < nv) used[v] = 1;
    }
  }
  std::uint32_t next = 0;
  for (std::size_t v = 0; v < nv; ++v) {
    if (used[v]) {
      remap[v] = next;
      soup.points[next] = soup.points[v];
      ++next;
    }
  }
  soup.points.resize(next);
  for (Triangle& t : soup.triangles) {
    for (std::uint32_t& v : t) {
      if (v < nv) v = remap[v];
    }
  }
  return nv - next;
}

void require_closed_manifold(const TopologyReport& report, const std::string& what, const std::string& hint) {
  const std::vector<std::string> problems = report.contract_violations();
  if (problems.empty()) return;
  std::ostringstream msg;
  msg << what << ": not a closed, connected, oriented 2-manifold: ";
  for (std::size_t i = 0; i < problems.size(); ++i) msg << (i > 0 ? "; " : "") << problems[i];
  if (!hint.empty()) msg << " (" << hint << ")";
  throw TopologyError(msg.str());
}

}  // namespace hpdsmt
