// SPDX-License-Identifier: GPL-3.0-or-later
// Procedural closed meshes for tests, benchmarks and the default run: every shape is a
// closed, consistently oriented (outward) 2-manifold of known genus.
#pragma once

#include <array>
#include <vector>

#include "hpdsmt/mesh/triangle_soup.h"

namespace hpdsmt {

/// Icosahedron subdivided `subdivisions` times (4-to-1), projected to the sphere. Genus 0.
/// 20 * 4^s triangles.
TriangleSoup icosphere(int subdivisions, double radius = 1.0);

/// Torus of major radius R and minor radius r, nu x nv quads split in two. Genus 1.
TriangleSoup torus(double major_radius, double minor_radius, int nu, int nv);

/// Surface of a union of unit voxels (cells given by integer coordinates), each voxel face
/// split into `subdivisions` x `subdivisions` quads, scaled by `cell_size`. The voxel set must
/// not touch itself along an edge or a vertex only (the surface would be non-manifold).
TriangleSoup voxel_surface(const std::vector<std::array<int, 3>>& cells, int subdivisions,
                           const Vec3& cell_size = {1.0, 1.0, 1.0});

/// Taubin's lambda|mu smoothing (no shrinkage) of the vertex positions, connectivity unchanged.
void taubin_smooth(TriangleSoup& soup, int iterations, double lambda = 0.5, double mu = -0.53);

/// A smooth genus-2 surface: a 5x3 slab of voxels with two holes, subdivided and smoothed.
TriangleSoup double_torus(int subdivisions = 4, int smoothing_iterations = 30);

/// An axis-aligned box [0,sx]x[0,sy]x[0,sz] whose faces are grids of about `cell` sized
/// squares: with a small sz it is a thin-walled shape whose two large sides are close in
/// space but far apart on the surface.
TriangleSoup box(const Vec3& size, double cell);

}  // namespace hpdsmt
