// SPDX-License-Identifier: GPL-3.0-or-later
// The local defects topology recovery looks for, on hand-made soups.
#include "hpdsmt/mt/topology_recovery.h"

#include <gtest/gtest.h>

#include <map>
#include <random>
#include <set>

#include "hpdsmt/mesh/procedural.h"

using namespace hpdsmt;

namespace {
TriangleSoup tetrahedron() {
  TriangleSoup s;
  s.points = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  s.triangles = {{0, 2, 1}, {0, 1, 3}, {1, 2, 3}, {0, 3, 2}};
  return s;
}
}  // namespace

TEST(TopologicalDefects, ClosedSurfacesHaveNone) {
  EXPECT_TRUE(topological_defect_vertices(tetrahedron()).empty());
  EXPECT_TRUE(topological_defect_vertices(icosphere(2)).empty());
  EXPECT_TRUE(topological_defect_vertices(torus(2.0, 0.5, 16, 8)).empty());
}

TEST(TopologicalDefects, BoundaryAndUnusedVertices) {
  TriangleSoup s = tetrahedron();
  s.triangles.pop_back();  // open: the edges of face {0, 3, 2} are boundary
  s.points.push_back({5, 5, 5});  // unused
  EXPECT_EQ(topological_defect_vertices(s), (std::vector<std::uint32_t>{0, 2, 3, 4}));
}

TEST(TopologicalDefects, FlippedTriangleAndNonManifoldEdge) {
  TriangleSoup s = tetrahedron();
  s.triangles[2] = {1, 3, 2};  // inconsistent orientation: its edges run the wrong way
  const auto flipped = topological_defect_vertices(s);
  EXPECT_FALSE(flipped.empty());
  TriangleSoup t = tetrahedron();
  t.points.push_back({1, 1, 1});
  t.triangles.push_back({0, 1, 4});  // a third triangle on edge 0-1
  const auto d = topological_defect_vertices(t);
  EXPECT_NE(std::find(d.begin(), d.end(), 0u), d.end());
  EXPECT_NE(std::find(d.begin(), d.end(), 1u), d.end());
}

TEST(TopologicalDefects, TwoFansAtAVertex) {
  // Two tetrahedra sharing only vertex 0: a non-manifold vertex, every edge fine.
  TriangleSoup s = tetrahedron();
  s.points.push_back({0, 0, -1});
  s.points.push_back({-1, 0, 0});
  s.points.push_back({0, -1, 0});
  for (const Triangle& t : tetrahedron().triangles) {
    Triangle u = t;
    for (auto& i : u) {
      if (i != 0) i += 3;
    }
    s.triangles.push_back(u);
  }
  EXPECT_EQ(topological_defect_vertices(s), (std::vector<std::uint32_t>{0}));
}

// On damaged tori (triangles deleted, flipped, duplicated, glued onto another vertex), the
// defects are exactly the vertices a direct reading of the definitions finds: unused, on a
// directed edge used other than once with its reverse once, or with a fan that is not one
// cycle (checked by walking the wedges around the vertex).
TEST(TopologicalDefects, DamagedToriMatchTheDefinition) {
  const auto by_definition = [](const TriangleSoup& s) {
    std::map<std::pair<std::uint32_t, std::uint32_t>, int> uses;
    std::vector<std::vector<std::pair<std::uint32_t, std::uint32_t>>> fan(s.points.size());
    for (const Triangle& t : s.triangles) {
      for (int i = 0; i < 3; ++i) {
        ++uses[{t[i], t[(i + 1) % 3]}];
        fan[t[i]].push_back({t[(i + 1) % 3], t[(i + 2) % 3]});
      }
    }
    std::set<std::uint32_t> bad;
    for (const auto& [e, n] : uses) {
      const auto rev = uses.find({e.second, e.first});
      if (n != 1 || rev == uses.end() || rev->second != 1) bad.insert({e.first, e.second});
    }
    for (std::uint32_t v = 0; v < s.points.size(); ++v) {
      if (fan[v].empty()) {
        bad.insert(v);
        continue;
      }
      // One cycle: following "the wedge that starts where this one ends" from the first
      // wedge visits every wedge once and comes back.
      std::vector<bool> visited(fan[v].size(), false);
      std::size_t at = 0;
      std::size_t steps = 0;
      bool ok = true;
      while (true) {
        visited[at] = true;
        ++steps;
        std::size_t found = fan[v].size();
        std::size_t matches = 0;
        for (std::size_t k = 0; k < fan[v].size(); ++k) {
          if (fan[v][k].first == fan[v][at].second) {
            found = k;
            ++matches;
          }
        }
        if (matches != 1) {
          ok = false;
          break;
        }
        if (found == 0) break;
        if (visited[found]) {
          ok = false;
          break;
        }
        at = found;
      }
      if (!ok || steps != fan[v].size()) bad.insert(v);
    }
    return std::vector<std::uint32_t>(bad.begin(), bad.end());
  };
  std::mt19937 rng(12345);
  std::size_t damaged_total = 0;
  for (int trial = 0; trial < 40; ++trial) {
    TriangleSoup s = torus(2.0, 0.6, 12 + trial % 5, 8 + trial % 3);
    const int damage = 1 + trial % 4;
    for (int d = 0; d < damage; ++d) {
      std::uniform_int_distribution<std::size_t> pick(0, s.triangles.size() - 1);
      const std::size_t i = pick(rng);
      switch ((trial + d) % 4) {
        case 0:
          s.triangles.erase(s.triangles.begin() + static_cast<std::ptrdiff_t>(i));
          break;
        case 1:
          std::swap(s.triangles[i][1], s.triangles[i][2]);
          break;
        case 2:
          s.triangles.push_back(s.triangles[i]);
          break;
        default:
          s.triangles[i][0] = s.triangles[pick(rng)][1];  // glued elsewhere (may be degenerate)
          break;
      }
    }
    s.points.push_back({9, 9, 9});  // unused
    const std::vector<std::uint32_t> expected = by_definition(s);
    EXPECT_EQ(topological_defect_vertices(s), expected) << "trial " << trial;
    damaged_total += expected.size();
  }
  EXPECT_GT(damaged_total, 40u);  // every trial has at least the unused point, most far more
}
