// SPDX-License-Identifier: GPL-3.0-or-later
// Topological validation of a triangle soup: everything `hpdsmt info` reports, and the
// input contract of the HPDS-MT (§3 of the paper: a connected, compact, orientable
// 2-manifold without boundary).
#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "hpdsmt/mesh/triangle_soup.h"

namespace hpdsmt {

struct TopologyReport {
  std::size_t vertices = 0;           ///< points in the soup
  std::size_t used_vertices = 0;      ///< points used by at least one triangle
  std::size_t isolated_vertices = 0;  ///< points used by no triangle
  std::size_t triangles = 0;
  std::size_t edges = 0;              ///< distinct undirected edges
  std::size_t components = 0;         ///< connected components (triangles sharing a vertex)
  std::size_t boundary_edges = 0;     ///< edges of exactly one triangle
  std::size_t boundary_loops = 0;     ///< connected components of the boundary edges
  std::size_t non_manifold_edges = 0;     ///< edges of three or more triangles
  std::size_t non_manifold_vertices = 0;  ///< vertices whose triangles form several fans
  std::size_t degenerate_triangles = 0;   ///< repeated index or zero area
  std::size_t duplicate_triangles = 0;    ///< same vertex set as an earlier triangle
  std::size_t inconsistent_edges = 0;     ///< two-triangle edges used twice in one direction
  std::size_t out_of_range_indices = 0;   ///< indices >= vertices (such triangles are ignored)
  bool consistently_oriented = true;
  long long euler_characteristic = 0;     ///< used vertices - edges + triangles
  bool closed = false;    ///< no boundary edges, at least one triangle
  bool manifold = false;  ///< no non-manifold edges or vertices, no degenerate or duplicate triangles
  std::optional<long long> genus;  ///< when closed, manifold, oriented and connected
  Vec3 bbox_min, bbox_max;
  double bbox_diagonal = 0.0;
  double mean_edge_length = 0.0;

  // Where the first problem of each kind is, for messages: vertex or triangle indices.
  std::optional<std::size_t> first_boundary_vertex;
  std::optional<std::size_t> first_non_manifold_edge_vertex;
  std::optional<std::size_t> first_non_manifold_vertex;
  std::optional<std::size_t> first_degenerate_triangle;
  std::optional<std::size_t> first_duplicate_triangle;
  std::optional<std::size_t> first_inconsistent_edge_vertex;

  /// True when the soup meets the HPDS-MT contract. Isolated vertices are allowed: stages
  /// that need the contract drop them (see remove_isolated_vertices).
  [[nodiscard]] bool is_closed_connected_oriented_manifold() const {
    return closed && manifold && consistently_oriented && components == 1 && out_of_range_indices == 0;
  }
  /// Human-readable list of what breaks the contract (empty when it holds), e.g.
  /// "12 boundary edges in 1 loop, first at vertex 4711".
  [[nodiscard]] std::vector<std::string> contract_violations() const;
  /// True when the only breach of the contract is a boundary: holes that hole filling
  /// (mesh/hole_filling.h, `--fill-holes`) can close.
  [[nodiscard]] bool only_holes_violate() const { return boundary_edges > 0 && contract_violations().size() == 1; }
};

/// Analyzes any soup (non-manifold, open, inconsistent); never throws on bad topology.
[[nodiscard]] TopologyReport analyze_topology(const TriangleSoup& soup);

/// Drops the points no triangle uses and renumbers the triangles; returns how many went.
std::size_t remove_isolated_vertices(TriangleSoup& soup);

/// Orients a soup whose every edge has exactly two triangles consistently, flipping as few
/// triangles as possible per connected component (the majority keeps its orientation; ties
/// keep the orientation of the component's first triangle). Returns the number of triangles
/// flipped, or nullopt, leaving the soup untouched, when an edge has another number of
/// triangles or a component is not orientable.
[[nodiscard]] std::optional<std::size_t> orient_consistently(TriangleSoup& soup);

/// Throws TopologyError naming `what` (e.g. the file) and every contract violation when the
/// soup is not a closed, connected, consistently oriented 2-manifold; a non-empty `hint` (how
/// to go on) ends the message in parentheses.
void require_closed_manifold(const TopologyReport& report, const std::string& what, const std::string& hint = {});

}  // namespace hpdsmt
