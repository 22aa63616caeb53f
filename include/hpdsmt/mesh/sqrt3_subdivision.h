// SPDX-License-Identifier: GPL-3.0-or-later
// Kobbelt's sqrt3 subdivision (SIGGRAPH 2000) without the smoothing of the old vertices,
// uniform or restricted to a set of faces. The HPDS-MT builds its dense mesh M_d with two
// uniform steps (§6.4.2) and refines clusters M_i of M_d with adaptive steps (§6.4.1).
//
// No smoothing: old vertices keep their positions and every new vertex is the centroid of
// the old face it was inserted in, so every vertex of the result lies on the surface before
// the step. The flipped edges, however, join the centroids of two old faces across their
// shared edge, so a flipped triangle cuts across that edge and lies on the old surface only
// where the two faces are coplanar: |M'| approximates |M|, it is not equal to it.
// See docs/sqrt3-subdivision.md.
#pragma once

#include <array>
#include <cstddef>
#include <vector>

#include "hpdsmt/mesh/triangle_mesh.h"

namespace hpdsmt {

struct Sqrt3Result {
  /// One vertex per refined face, at its centroid, in the order the faces were refined
  /// (face index order for sqrt3_subdivide, the order of `faces` for sqrt3_refine).
  /// New vertices are appended, so they are a contiguous index range after the old ones.
  std::vector<Vertex> new_vertices;
  /// vertex_face[i]: the face of the mesh before the step whose centroid new_vertices[i] is;
  /// its barycentric coordinates there are (1/3, 1/3, 1/3).
  std::vector<Face> vertex_face;
  /// For every face of the mesh after the step, the faces of the mesh before the step that it
  /// overlaps: {f, invalid} when it lies inside old face f (an unrefined face, or a refined
  /// face's third next to an edge that was not flipped), {f, g} when it is a flipped triangle
  /// joining the centroids of f and g (f < g) and one end of their shared edge, so it
  /// straddles that edge. Unrefined faces keep their index.
  std::vector<std::array<Face, 2>> parent_faces;
  /// Old edges flipped: those with both sides refined.
  std::size_t flipped_edges = 0;
  /// Old edges with both sides refined that could not be flipped because the flip would
  /// duplicate an edge (only in degenerate inputs, such as two triangles glued along two edges).
  std::size_t unflipped_edges = 0;
};

/// One uniform sqrt3 step without smoothing on a closed or open mesh: every face is split at
/// its centroid, then every old interior edge is flipped (boundary edges are not flipped, and
/// unlike Kobbelt's scheme the boundary is not trisected every second step). Old vertices
/// keep their positions and valences; on a closed mesh every new vertex has valence 6.
/// V -> V + F, E -> E + 3F, F -> 3F. `record_parents` = false leaves `parent_faces` empty
/// (an O(F) pass and array that a caller keeping only the mesh does not need).
Sqrt3Result sqrt3_subdivide(TriangleMesh& mesh, bool record_parents = true);

/// Adaptive step on a face subset (the cluster refinement of §6.4.1): splits the given faces
/// at their centroids, then flips the old edges whose two sides were both refined. Edges
/// between a refined and an unrefined face are left alone, so the result stays conforming:
/// split is 1-to-3, so no T-junction appears, and unrefined faces keep their index and
/// vertices. With r faces: V -> V + r, E -> E + 3r, F -> F + 2r.
/// The step costs O(r) but for one O(F) bit vector; `record_parents` = false skips
/// `parent_faces` (O(F)), for callers that refine many small patches.
/// Throws InvalidArgument when a face is out of range or listed twice.
Sqrt3Result sqrt3_refine(TriangleMesh& mesh, const std::vector<Face>& faces, bool record_parents = true);

}  // namespace hpdsmt
