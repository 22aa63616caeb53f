// SPDX-License-Identifier: GPL-3.0-or-later
// Property tests of the hierarchical localized restricted Poisson disk sampling.
#include "hpdsmt/sampling/poisson_disk.h"

#include <array>

#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <cmath>
#include <limits>

#include "hpdsmt/mesh/exceptions.h"
#include "hpdsmt/mesh/procedural.h"
#include "hpdsmt/sampling/localized_neighborhood.h"
#include "hpdsmt/sampling/misplaced_pairs.h"
#include "hpdsmt/sampling/sample_checks.h"
#include "hpdsmt/io/load_surface.h"
#include "test_paths.h"

using namespace hpdsmt;

namespace {

// A plate 0.04 thick, where localized and Euclidean neighbourhoods of radius 0.1 differ.
TriangleMesh thin_plate() { return TriangleMesh::from_soup(box({1.0, 1.0, 0.04}, 0.05)); }

std::vector<SurfacePoint> where_of(const std::vector<Sample>& samples, std::size_t count) {
  std::vector<SurfacePoint> out;
  for (std::size_t i = 0; i < count; ++i) out.push_back(samples[i].where);
  return out;
}

// Checks nesting, radii, P1 and P2 per level and per graded prefix.
void check_hierarchy(const TriangleMesh& mesh, const SamplingResult& r, std::size_t test_points,
                     std::size_t prefixes_per_level) {
  ASSERT_FALSE(r.samples.empty());
  ASSERT_FALSE(r.levels.empty());
  const auto dense = dense_test_points(mesh, test_points, 99);
  const double c = r.ratio;
  // Radii form the geometric progression r_w = r_1 c^(w-1) and levels are graded coarse to fine.
  for (std::size_t w = 0; w < r.levels.size(); ++w) {
    EXPECT_EQ(r.levels[w].level, w + 1);
    EXPECT_NEAR(r.levels[w].radius, r.coarsest_radius * std::pow(c, static_cast<double>(w)),
                1e-9 * r.coarsest_radius);
    EXPECT_EQ(r.levels[w].unresolved_fragments, 0u) << "level " << w + 1;
  }
  EXPECT_NEAR(r.levels.back().radius, r.finest_radius, 1e-12 * r.finest_radius);
  std::size_t end = 0;
  for (std::size_t w = 0; w < r.levels.size(); ++w) {
    const std::size_t begin = end;
    while (end < r.samples.size() && r.samples[end].level == w + 1) ++end;
    ASSERT_EQ(end, r.levels[w].total) << "samples of level " << w + 1 << " are not contiguous";
    const double rw = r.levels[w].radius;
    // Whole level: LR-PDS with alpha = beta = r_w.
    const auto level_points = where_of(r.samples, end);
    EXPECT_EQ(check_conflict_free(mesh, level_points, rw).violations, 0u) << "P2 fails on level " << w + 1;
    // P1 at the certified covering radius: r_w unless the radius exceeds the feature size.
    EXPECT_GE(r.levels[w].covering_radius, rw);
    const CoverageCheck cover = check_coverage(mesh, level_points, r.levels[w].covering_radius, dense);
    EXPECT_EQ(cover.uncovered, 0u) << "P1 fails on level " << w + 1 << " of " << r.levels.size() << ": r "
                                   << rw << ", covering radius " << r.levels[w].covering_radius
                                   << ", blocked fragments " << r.levels[w].blocked_fragments;
    // Graded prefixes inside the level: alpha >= r_w, non-increasing, beta = r_{w-1}.
    for (std::size_t i = begin; i < end; ++i) {
      EXPECT_GE(r.samples[i].alpha, rw * (1 - 1e-12));
      EXPECT_DOUBLE_EQ(r.samples[i].radius, rw);
      if (i > begin) {
        EXPECT_LE(r.samples[i].alpha, r.samples[i - 1].alpha);
      }
      if (w > 0) {
        EXPECT_DOUBLE_EQ(r.samples[i].beta, r.levels[w - 1].covering_radius);
      }
    }
    if (w == 0 || end == begin) continue;
    const double beta = r.levels[w - 1].covering_radius;
    for (std::size_t k = 1; k <= prefixes_per_level; ++k) {
      const std::size_t last = begin + (end - begin - 1) * k / prefixes_per_level;
      const auto prefix = where_of(r.samples, last + 1);
      EXPECT_EQ(check_conflict_free(mesh, prefix, r.samples[last].alpha).violations, 0u)
          << "graded prefix ending at " << last << " of level " << w + 1;
      EXPECT_EQ(check_coverage(mesh, prefix, beta, dense).uncovered, 0u);
    }
  }
  EXPECT_EQ(end, r.samples.size());
}

}  // namespace

TEST(LocalizedNeighborhood, OnASphereItIsTheEuclideanCap) {
  // B_r(p) ∩ sphere is a connected cap, so N_r(p) must equal it.
  const TriangleMesh mesh = TriangleMesh::from_soup(icosphere(4));
  NeighborhoodQuery query(mesh);
  const auto pts = dense_test_points(mesh, 3000, 5);
  std::vector<std::vector<std::uint32_t>> by_face(mesh.n_faces());
  for (std::uint32_t i = 0; i < pts.size(); ++i) by_face[pts[i].face].push_back(i);
  for (const double r : {0.05, 0.3, 1.0, 1.9}) {
    for (std::uint32_t k = 0; k < 20; ++k) {
      const SurfacePoint p = pts[k * 97];
      const Vec3 c = position(mesh, p);
      std::vector<char> reached(mesh.n_faces(), 0);
      for (std::uint32_t f : query.faces_within(c, p.face, r)) reached[f] = 1;
      for (std::uint32_t i = 0; i < pts.size(); ++i) {
        const bool euclid = distance(position(mesh, pts[i]), c) < r;
        const bool local = euclid && reached[pts[i].face];
        ASSERT_EQ(euclid, local) << "r " << r << " point " << i;
      }
    }
  }
}

TEST(LocalizedNeighborhood, ThinWallSeparatesTheTwoSides) {
  // A 1 x 1 x 0.04 plate: from the middle of the top face, a ball of radius 0.1 reaches the
  // bottom face in space but not through the surface.
  const TriangleMesh mesh = thin_plate();
  NeighborhoodQuery query(mesh);
  std::uint32_t top = 0;
  double best = std::numeric_limits<double>::infinity();
  for (Face f : mesh.faces()) {
    const Vec3 c = face_centroid(mesh, f);
    const double d = std::abs(c.x - 0.5) + std::abs(c.y - 0.5) + std::abs(c.z - 0.04);
    if (d < best) {
      best = d;
      top = f.idx;
    }
  }
  const Vec3 p = face_centroid(mesh, Face(top));
  ASSERT_NEAR(p.z, 0.04, 1e-12);
  std::size_t euclidean_bottom = 0;
  for (Face f : mesh.faces()) {
    if (face_centroid(mesh, f).z < 1e-12 && distance(face_centroid(mesh, f), p) < 0.1) ++euclidean_bottom;
  }
  EXPECT_GT(euclidean_bottom, 0u);
  for (std::uint32_t f : query.faces_within(p, top, 0.1)) {
    EXPECT_GT(face_centroid(mesh, Face(f)).z, 1e-12) << "the flood crossed to the bottom side";
  }
  // The entry radius of a bottom face is at least the distance around the rim.
  for (const auto& [f, enter] : query.entry_radii(p, top, 2.0)) {
    if (face_centroid(mesh, Face(f)).z < 1e-12) {
      EXPECT_GT(enter, 0.45);
    }
  }
}

// first_within stops at the first face of faces_within's order that passes its test, and
// says so when none does: the blocked test's early stop must find the sample the whole
// neighbourhood's scan would.
TEST(LocalizedNeighborhood, FirstWithinIsTheFirstOfFacesWithin) {
  const TriangleMesh mesh = TriangleMesh::from_soup(icosphere(3));
  NeighborhoodQuery query(mesh);
  NeighborhoodQuery other(mesh);
  const auto pts = dense_test_points(mesh, 200, 11);
  std::size_t found = 0;
  std::size_t none = 0;
  for (const double r : {0.05, 0.4, 1.5}) {
    for (std::uint32_t k = 0; k < pts.size(); ++k) {
      const SurfacePoint p = pts[k];
      const Vec3 c = position(mesh, p);
      const std::vector<std::uint32_t> all = query.faces_within(c, p.face, r);
      // Faces whose index has residue k mod 7 "pass"; now and then none of N_r(c) does.
      const auto pass = [&](std::uint32_t f) { return f % 7 == k % 7; };
      std::uint32_t expected = Face::invalid_index;
      for (const std::uint32_t f : all) {
        if (pass(f)) {
          expected = f;
          break;
        }
      }
      std::size_t visited = 0;
      const std::uint32_t got = other.first_within(c, p.face, r, [&](std::uint32_t f) {
        ++visited;
        return pass(f);
      });
      ASSERT_EQ(got, expected) << "r " << r << " point " << k;
      if (got == Face::invalid_index) {
        EXPECT_EQ(visited, all.size());
        ++none;
      } else {
        // The faces visited are faces_within's up to the one found.
        EXPECT_EQ(all[visited - 1], got);
        ++found;
      }
    }
  }
  EXPECT_GT(found, 0u);
  EXPECT_GT(none, 0u);
}

// The entry radii against a plain Bellman-Ford relaxation of their definition: e(start) = 0,
// e(g) = min over neighbours f of max(e(f), distance from the centre to the shared edge),
// kept below the limit. min and max round nothing, so the values must agree bit for bit, as
// must entry_radius() (a Dijkstra-like flood to one face).
TEST(LocalizedNeighborhood, EntryRadiiAreTheBottleneckDistances) {
  const std::vector<TriangleMesh> meshes = {thin_plate(),
                                            TriangleMesh::from_soup(double_torus(3, 10)),
                                            TriangleMesh::from_soup(torus(1.0, 0.2, 40, 12))};
  for (const TriangleMesh& mesh : meshes) {
    NeighborhoodQuery query(mesh);
    // (dense_test_points adds every vertex and face centre: a dozen of all of them.)
    const auto all = dense_test_points(mesh, 40, 17);
    std::vector<SurfacePoint> pts;
    for (std::size_t i = 0; i < all.size(); i += all.size() / 12) pts.push_back(all[i]);
    for (const double limit : {0.05, 0.3, 1.5}) {
      for (const SurfacePoint& p : pts) {
        const Vec3 c = position(mesh, p);
        std::vector<double> e(mesh.n_faces(), std::numeric_limits<double>::infinity());
        e[p.face] = 0.0;
        for (bool changed = true; changed;) {
          changed = false;
          for (Face f : mesh.faces()) {
            if (!(e[f.idx] < limit)) continue;
            Halfedge h = mesh.halfedge(f);
            for (int k = 0; k < 3; ++k, h = mesh.next(h)) {
              const Face g = mesh.face(TriangleMesh::opposite(h));
              const double d = point_segment_distance(c, mesh.position(mesh.from_vertex(h)),
                                                      mesh.position(mesh.to_vertex(h)));
              const double enter = std::max(e[f.idx], d);
              if (enter < limit && enter < e[g.idx]) {
                e[g.idx] = enter;
                changed = true;
              }
            }
          }
        }
        std::vector<char> listed(mesh.n_faces(), 0);
        const auto& entries = query.entry_radii(c, p.face, limit);
        ASSERT_FALSE(entries.empty());
        EXPECT_EQ(entries.front().first, p.face);
        EXPECT_EQ(entries.front().second, 0.0);
        for (const auto& [f, enter] : entries) {
          ASSERT_EQ(listed[f], 0) << "face " << f << " listed twice";
          listed[f] = 1;
          EXPECT_EQ(enter, e[f]) << "face " << f << ", limit " << limit;
        }
        std::vector<std::pair<std::uint32_t, double>> copy(entries.begin(), entries.end());
        for (std::uint32_t f = 0; f < mesh.n_faces(); ++f) {
          if (listed[f] == 0) {
            EXPECT_FALSE(e[f] < limit) << "face " << f << " missing, limit " << limit;
          }
        }
        // Every tenth face, and every listed one near the start, through entry_radius().
        for (std::size_t i = 0; i < copy.size(); i += copy.size() < 50 ? 1 : 10) {
          EXPECT_EQ(query.entry_radius(c, p.face, copy[i].first, limit), copy[i].second);
        }
      }
    }
  }
}

TEST(PoissonDisk, SphereHierarchyHasAllProperties) {
  const TriangleMesh mesh = TriangleMesh::from_soup(icosphere(3));
  SamplingOptions opt;
  opt.finest_radius = 0.25;
  opt.coarsest_samples = 6;
  opt.ratio = 0.9;
  opt.seed = 3;
  const SamplingResult r = sample_hierarchy(mesh, opt);
  EXPECT_GE(r.levels.size(), 5u);
  check_hierarchy(mesh, r, 20000, 3);
}

TEST(PoissonDisk, TorusHierarchyHasAllProperties) {
  const TriangleMesh mesh = TriangleMesh::from_soup(torus(2.0, 0.7, 48, 24));
  SamplingOptions opt;
  opt.finest_radius = 0.3;
  opt.ratio = 0.95;
  opt.seed = 11;
  const SamplingResult r = sample_hierarchy(mesh, opt);
  check_hierarchy(mesh, r, 20000, 2);
}

// The finest level (radius 0.1) of a sampling of the plate 0.04 thick of thin_plate_sampling:
// a Euclidean Poisson disk sampler could never put two samples facing each other across the
// wall; the localized one must. Near the rim no sample can take some points (their own
// neighbourhood wraps round the rim onto a sample); they are covered at the certified radius,
// a little above r.
void check_thin_plate(const TriangleMesh& mesh, const SamplingResult& r) {
  const auto pts = where_of(r.samples, r.samples.size());
  const ConflictCheck conflicts = check_conflict_free(mesh, pts, 0.1);
  EXPECT_EQ(conflicts.violations, 0u);
  EXPECT_GT(conflicts.euclidean_closer, 10u);
  const double cover = r.levels.back().covering_radius;
  EXPECT_LT(cover, 0.15);
  EXPECT_EQ(check_coverage(mesh, pts, cover, dense_test_points(mesh, 20000, 1)).uncovered, 0u);
}

TEST(PoissonDisk, ThinPlateUsesLocalizedNeighbourhoods) {
  // Two levels: level 1 is filled by the fragments (no balls yet), level 2 by exact voids (the
  // default), where the rim's points that no sample can take are.
  const TriangleMesh mesh = thin_plate();
  SamplingOptions opt;
  opt.finest_radius = 0.1;
  opt.coarsest_radius = 0.1 / 0.95;
  opt.seed = 2;
  const SamplingResult r = sample_hierarchy(mesh, opt);
  ASSERT_EQ(r.levels.size(), 2u);
  check_thin_plate(mesh, r);
}

TEST(PoissonDisk, SmoothShapesNeedNoLargerCoveringRadius) {
  // On a sphere neighbourhoods are symmetric: every level covers at exactly r_w.
  const TriangleMesh mesh = TriangleMesh::from_soup(icosphere(3));
  SamplingOptions opt;
  opt.finest_radius = 0.2;
  const SamplingResult r = sample_hierarchy(mesh, opt);
  for (const SamplingLevel& l : r.levels) {
    EXPECT_EQ(l.covering_radius, l.radius) << "level " << l.level;
    EXPECT_EQ(l.blocked_fragments, 0u);
  }
}

TEST(PoissonDisk, DeterministicForASeed) {
  const TriangleMesh mesh = TriangleMesh::from_soup(icosphere(2));
  SamplingOptions opt;
  opt.finest_radius = 0.3;
  opt.seed = 5;
  const SamplingResult a = sample_hierarchy(mesh, opt);
  const SamplingResult b = sample_hierarchy(mesh, opt);
  ASSERT_EQ(a.samples.size(), b.samples.size());
  for (std::size_t i = 0; i < a.samples.size(); ++i) {
    EXPECT_EQ(a.samples[i].position, b.samples[i].position);
    EXPECT_EQ(a.samples[i].alpha, b.samples[i].alpha);
  }
  opt.seed = 6;
  const SamplingResult c = sample_hierarchy(mesh, opt);
  EXPECT_FALSE(c.samples.size() == a.samples.size() && c.samples.back().position == a.samples.back().position);
}

// The sampler runs its floods, coverage tests and grading in parallel by fixed chunks merged
// in order: the result must not depend on the number of threads.
TEST(PoissonDisk, IndependentOfTheThreadCount) {
  HPDSMT_REQUIRE_DATA(path, "kitten.off");
  const TriangleMesh mesh = load_closed_surface(path).mesh;
  const SamplingResult many = sample_hierarchy(mesh);
  SamplingResult one;
  {
    const tbb::global_control single(tbb::global_control::max_allowed_parallelism, 1);
    one = sample_hierarchy(mesh);
  }
  ASSERT_EQ(one.samples.size(), many.samples.size());
  for (std::size_t i = 0; i < one.samples.size(); ++i) {
    const Sample& a = one.samples[i];
    const Sample& b = many.samples[i];
    ASSERT_EQ(a.where.face, b.where.face) << "sample " << i;
    EXPECT_EQ(a.where.u, b.where.u);
    EXPECT_EQ(a.where.v, b.where.v);
    EXPECT_EQ(a.level, b.level);
    EXPECT_EQ(a.alpha, b.alpha);
    EXPECT_EQ(a.beta, b.beta);
  }
  ASSERT_EQ(one.levels.size(), many.levels.size());
  for (std::size_t w = 0; w < one.levels.size(); ++w) {
    EXPECT_EQ(one.levels[w].darts, many.levels[w].darts);
    EXPECT_EQ(one.levels[w].fragments, many.levels[w].fragments);
    EXPECT_EQ(one.levels[w].covering_radius, many.levels[w].covering_radius);
    EXPECT_EQ(one.levels[w].blocked_fragments, many.levels[w].blocked_fragments);
    EXPECT_EQ(one.levels[w].close_pairs, many.levels[w].close_pairs);
    EXPECT_EQ(one.levels[w].misplaced_pairs, many.levels[w].misplaced_pairs);
  }
}

TEST(PoissonDisk, RefusesARadiusOverBudgetAndOpenMeshes) {
  const TriangleMesh mesh = TriangleMesh::from_soup(icosphere(1));
  SamplingOptions opt;
  opt.finest_radius = 1e-4;
  EXPECT_THROW((void)sample_hierarchy(mesh, opt), InvalidArgument);
  try {
    (void)sample_hierarchy(mesh, opt);
  } catch (const InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find("--finest-radius"), std::string::npos) << e.what();
  }
  TriangleSoup open = icosphere(1);
  open.triangles.pop_back();
  const TriangleMesh open_mesh = TriangleMesh::from_soup(open);
  opt.finest_radius = 0.3;
  EXPECT_THROW((void)sample_hierarchy(open_mesh, opt), TopologyError);
}

class PoissonDiskSharedMeshes : public ::testing::TestWithParam<const char*> {};

TEST_P(PoissonDiskSharedMeshes, HierarchyFromTheLocalFeatureSize) {
  HPDSMT_REQUIRE_DATA(path, GetParam());
  const LoadedSurface surface = load_closed_surface(path);
  SamplingOptions opt;  // finest radius from the poles, as §6.2
  opt.seed = 17;
  const SamplingResult r = sample_hierarchy(surface.mesh, opt);
  EXPECT_GT(r.lfs_min, 0.0);
  EXPECT_DOUBLE_EQ(r.finest_radius, r.lfs_min);
  check_hierarchy(surface.mesh, r, 30000, 1);
}

INSTANTIATE_TEST_SUITE_P(Data, PoissonDiskSharedMeshes, ::testing::Values("kitten.off", "elephant.off", "fertility.off"),
                         [](const auto& p) {
                           std::string n = p.param;
                           return n.substr(0, n.find('.'));
                         });

TEST(PoissonDisk, MisplacedPairsOnlyAcrossThinParts) {
  // On a sphere no two samples are closer than r in space: nothing to misplace.
  {
    const TriangleMesh mesh = TriangleMesh::from_soup(icosphere(3));
    SamplingOptions opt;
    opt.finest_radius = 0.2;
    const SamplingResult r = sample_hierarchy(mesh, opt);
    for (const SamplingLevel& l : r.levels) {
      EXPECT_EQ(l.close_pairs, 0u);
      EXPECT_EQ(l.misplaced_pairs, 0u);
    }
  }
  // A plate thinner than r: samples face each other across it; those near the rim may share
  // the rim between their Voronoi regions, and are misplaced; those far inside are not
  // adjacent. Whether a sampling has such a pair near the rim is chance (about half of the
  // seeds do, with either void filling), so eight seeds are sampled with each. (With exact
  // voids two levels: level 1 is always filled by the fragments.)
  {
    const TriangleMesh mesh = thin_plate();
    for (const VoidFilling filling : {VoidFilling::fragments, VoidFilling::exact}) {
      std::size_t misplaced = 0;
      for (std::uint64_t seed = 1; seed <= 8; ++seed) {
        SamplingOptions opt;
        opt.finest_radius = 0.1;
        opt.coarsest_radius = filling == VoidFilling::exact ? 0.1 / 0.95 : 0.1;
        opt.seed = seed;
        opt.void_filling = filling;
        const SamplingResult r = sample_hierarchy(mesh, opt);
        const SamplingLevel& l = r.levels.back();
        EXPECT_GT(l.close_pairs, 10u) << "seed " << seed;
        EXPECT_LT(l.misplaced_pairs, l.close_pairs) << "seed " << seed;
        misplaced += l.misplaced_pairs;
      }
      EXPECT_GT(misplaced, 0u);
    }
  }
}

// A MisplacedPairCounter reused over several samplings of one mesh (as the levels of a
// hierarchy use it) counts what a fresh count does for each: nothing it keeps between calls
// (the floods of N_beta per sample) leaks into the next sampling. Thin-plate samplings of
// eight seeds, at two betas each, through one counter.
TEST(PoissonDisk, MisplacedPairCounterReusedCountsAsFresh) {
  const TriangleMesh mesh = thin_plate();
  MisplacedPairCounter counter(mesh);
  std::size_t misplaced = 0;
  for (std::uint64_t seed = 1; seed <= 8; ++seed) {
    SamplingOptions opt;
    opt.finest_radius = 0.1;
    opt.coarsest_radius = 0.1;
    opt.seed = seed;
    opt.count_misplaced_pairs = false;
    const SamplingResult r = sample_hierarchy(mesh, opt);
    std::vector<SurfacePoint> where;
    for (const Sample& smp : r.samples) where.push_back(smp.where);
    // The pairs closer than r in space (i < j, sorted), by brute force.
    const double alpha = r.levels.back().radius;
    std::vector<std::pair<std::uint32_t, std::uint32_t>> candidates;
    for (std::uint32_t i = 0; i < r.samples.size(); ++i) {
      for (std::uint32_t j = i + 1; j < r.samples.size(); ++j) {
        if (distance(r.samples[i].position, r.samples[j].position) < alpha) candidates.emplace_back(i, j);
      }
    }
    ASSERT_GT(candidates.size(), 10u) << "seed " << seed;
    for (const double beta : {r.levels.back().covering_radius, 1.5 * r.levels.back().covering_radius}) {
      const MisplacedPairs fresh = count_misplaced_pairs(mesh, where, candidates, beta);
      const MisplacedPairs reused = counter.count(where, candidates, beta);
      EXPECT_EQ(reused.candidates, fresh.candidates) << "seed " << seed << ", beta " << beta;
      EXPECT_EQ(reused.misplaced, fresh.misplaced) << "seed " << seed << ", beta " << beta;
      EXPECT_LE(fresh.misplaced, fresh.candidates);
      misplaced += fresh.misplaced;
    }
  }
  EXPECT_GT(misplaced, 0u);  // some sampling has misplaced pairs, so the counts can differ
}

// The fragment void filling (VoidFilling::fragments, the default before 2026-12-23): other
// samples, the same properties. (The tests above sample with the default, exact voids.)
TEST(PoissonDiskFragments, SphereTorusAndThinPlateHaveAllProperties) {
  {
    const TriangleMesh mesh = TriangleMesh::from_soup(icosphere(3));
    SamplingOptions opt;
    opt.finest_radius = 0.25;
    opt.coarsest_samples = 6;
    opt.ratio = 0.9;
    opt.seed = 3;
    opt.void_filling = VoidFilling::fragments;
    const SamplingResult r = sample_hierarchy(mesh, opt);
    EXPECT_GE(r.levels.size(), 5u);
    check_hierarchy(mesh, r, 20000, 3);
    for (const SamplingLevel& l : r.levels) {
      EXPECT_EQ(l.covering_radius, l.radius) << "level " << l.level;  // symmetric neighbourhoods
      EXPECT_EQ(l.blocked_fragments, 0u);
    }
  }
  {
    const TriangleMesh mesh = TriangleMesh::from_soup(torus(2.0, 0.7, 48, 24));
    SamplingOptions opt;
    opt.finest_radius = 0.3;
    opt.seed = 11;
    opt.void_filling = VoidFilling::fragments;
    check_hierarchy(mesh, sample_hierarchy(mesh, opt), 20000, 2);
  }
  {
    // One level, filled by the fragments alone, where the rim's points that no sample can take are.
    const TriangleMesh mesh = thin_plate();
    SamplingOptions opt;
    opt.finest_radius = 0.1;
    opt.coarsest_radius = 0.1;
    opt.seed = 2;
    opt.void_filling = VoidFilling::fragments;
    const SamplingResult r = sample_hierarchy(mesh, opt);
    ASSERT_EQ(r.levels.size(), 1u);
    check_thin_plate(mesh, r);
  }
}

TEST(PoissonDiskFragments, SharedMeshesFromTheLocalFeatureSize) {
  for (const char* file : {"kitten.off", "elephant.off", "fertility.off"}) {
    HPDSMT_REQUIRE_DATA(path, file);
    const LoadedSurface surface = load_closed_surface(path);
    SamplingOptions opt;
    opt.seed = 17;
    opt.void_filling = VoidFilling::fragments;
    const SamplingResult r = sample_hierarchy(surface.mesh, opt);
    EXPECT_DOUBLE_EQ(r.finest_radius, r.lfs_min) << file;
    check_hierarchy(surface.mesh, r, 30000, 1);
  }
}

TEST(PoissonDiskFragments, DeterministicAndIndependentOfTheThreadCount) {
  HPDSMT_REQUIRE_DATA(path, "kitten.off");
  const TriangleMesh mesh = load_closed_surface(path).mesh;
  SamplingOptions opt;
  opt.void_filling = VoidFilling::fragments;
  const SamplingResult many = sample_hierarchy(mesh, opt);
  const SamplingResult again = sample_hierarchy(mesh, opt);
  SamplingResult one;
  {
    const tbb::global_control single(tbb::global_control::max_allowed_parallelism, 1);
    one = sample_hierarchy(mesh, opt);
  }
  // Not the exact voids' samples (the default).
  const SamplingResult exact = sample_hierarchy(mesh);
  EXPECT_FALSE(exact.samples.size() == many.samples.size() &&
               exact.samples.back().position == many.samples.back().position);
  for (const SamplingResult* other : std::array<const SamplingResult*, 2>{&one, &again}) {
    ASSERT_EQ(other->samples.size(), many.samples.size());
    for (std::size_t i = 0; i < many.samples.size(); ++i) {
      const Sample& a = other->samples[i];
      const Sample& b = many.samples[i];
      ASSERT_EQ(a.where.face, b.where.face) << "sample " << i;
      EXPECT_EQ(a.where.u, b.where.u);
      EXPECT_EQ(a.where.v, b.where.v);
      EXPECT_EQ(a.alpha, b.alpha);
      EXPECT_EQ(a.beta, b.beta);
    }
    ASSERT_EQ(other->levels.size(), many.levels.size());
    for (std::size_t w = 0; w < many.levels.size(); ++w) {
      EXPECT_EQ(other->levels[w].darts, many.levels[w].darts);
      EXPECT_EQ(other->levels[w].covering_radius, many.levels[w].covering_radius);
      EXPECT_EQ(other->levels[w].blocked_fragments, many.levels[w].blocked_fragments);
    }
  }
}
