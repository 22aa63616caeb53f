// SPDX-License-Identifier: GPL-3.0-or-later
// MTs of procedural shapes built once per test executable, and the checks every extracted
// front must pass (closed manifold of the input's genus, shape bounds of the ratio).
#pragma once

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "hpdsmt/extract/filter.h"
#include "hpdsmt/extract/front.h"
#include "hpdsmt/extract/shape_search.h"
#include "hpdsmt/geometry/aabb_tree.h"
#include "hpdsmt/io/load_surface.h"
#include "hpdsmt/mesh/procedural.h"
#include "hpdsmt/mesh/triangle_mesh.h"
#include "hpdsmt/mesh/validation.h"
#include "hpdsmt/metrics/hausdorff.h"
#include "hpdsmt/metrics/triangle_quality.h"
#include "hpdsmt/mt/build_mt.h"

namespace hpdsmt::test {

struct MtFixture {
  std::string name;
  TriangleMesh mesh;
  SamplingResult sampling;
  MultiTriangulation mt;
  long long genus = 0;
  std::unique_ptr<MtGraph> graph;
};

inline std::unique_ptr<MtFixture> make_fixture(const std::string& name, const TriangleSoup& soup,
                                               double finest_radius, long long genus) {
  auto f = std::make_unique<MtFixture>();
  f->name = name;
  f->mesh = TriangleMesh::from_soup(soup);
  SamplingOptions opt;
  opt.finest_radius = finest_radius;
  f->sampling = sample_hierarchy(f->mesh, opt);
  f->mt = build_mt(f->mesh, f->sampling).mt;
  f->genus = genus;
  f->graph = std::make_unique<MtGraph>(f->mt);
  return f;
}

// Radii as in tests/mt/build_mt_test.cpp: small enough to be interesting, fast to build.
inline const MtFixture& sphere_mt() {
  static const auto f = make_fixture("sphere", icosphere(4), 0.12, 0);
  return *f;
}
inline const MtFixture& torus_mt() {
  static const auto f = make_fixture("torus", torus(2.0, 0.7, 64, 32), 0.15, 1);
  return *f;
}

// Kitten's MT at the default radius, built once per test executable (the tests that use it
// skip first when the shared data is absent).
inline const MtFixture& kitten_mt(const std::filesystem::path& path) {
  static const auto f = [&] {
    auto out = std::make_unique<MtFixture>();
    out->name = "kitten";
    out->mesh = load_closed_surface(path).mesh;
    out->sampling = sample_hierarchy(out->mesh, {});
    out->mt = build_mt(out->mesh, out->sampling).mt;
    out->genus = 1;
    out->graph = std::make_unique<MtGraph>(out->mt);
    return out;
  }();
  return *f;
}

inline std::vector<std::uint32_t> sorted(std::vector<std::uint32_t> v) {
  std::sort(v.begin(), v.end());
  return v;
}

/// The front's triangles by the definition (creator applied, destroyer not), ascending.
inline std::vector<std::uint32_t> front_by_definition(const MultiTriangulation& mt,
                                                      const std::vector<std::uint8_t>& applied) {
  std::vector<std::uint32_t> out;
  for (std::uint32_t t = 0; t < mt.triangles.size(); ++t) {
    if (applied[mt.triangles[t].creator] != 0 && applied[mt.triangles[t].destroyer] == 0) out.push_back(t);
  }
  return out;
}

/// Every extracted mesh: closed, connected, oriented manifold of the genus, every triangle
/// within the shape bounds of the ratio.
inline void expect_good_front(const MtFixture& f, std::span<const std::uint32_t> triangles,
                              const std::string& what) {
  const FrontMesh m = front_mesh(f.mt, triangles);
  const TopologyReport t = analyze_topology(m.mesh);
  EXPECT_TRUE(t.is_closed_connected_oriented_manifold()) << f.name << " " << what;
  EXPECT_EQ(t.genus, f.genus) << f.name << " " << what;
  EXPECT_EQ(t.euler_characteristic, 2 - 2 * f.genus) << f.name << " " << what;
  const BoundViolations v = count_bound_violations(m.mesh, f.sampling.ratio);
  EXPECT_EQ(v.violating_triangles, 0u) << f.name << " " << what;
}

/// `count` triangle budgets evenly between the drain's count and `share` of the way to the
/// root's.
inline std::vector<std::size_t> budgets_between_drain_and_root(const MtGraph& g, int count, double share) {
  const std::vector<UniformFront> fronts = uniform_fronts(g);
  const double coarse = static_cast<double>(fronts.front().triangles);
  const double fine = static_cast<double>(fronts.back().triangles);
  std::vector<std::size_t> out;
  for (int i = 1; i <= count; ++i) {
    out.push_back(static_cast<std::size_t>(coarse + (fine - coarse) * share * i / (count + 1)));
  }
  return out;
}

/// The measures of a front, computed from its mesh as the front searches define them
/// (two-sided sampled distance: from the front with its vertices and edges, to it by area).
inline ShapeSearchMeasures measure(const MtGraph& g, const std::vector<std::uint8_t>& applied,
                                   const TriangleSoup& reference, const HausdorffOptions& options) {
  const FrontMesh m = front_mesh(g.mt(), front_by_definition(g.mt(), applied));
  const QualityStats q = triangle_quality(m.mesh);
  HausdorffOptions area_only = options;
  area_only.include_vertices = false;
  area_only.include_edges = false;
  const double from_front = one_sided_hausdorff_distance(m.mesh, TriangleAabbTree(reference), options).max;
  const double to_front = one_sided_hausdorff_distance(reference, m.mesh, area_only).max;
  return {m.mesh.triangles.size(), q.min_angle.min, q.aspect_ratio.max, std::max(from_front, to_front)};
}

}  // namespace hpdsmt::test
