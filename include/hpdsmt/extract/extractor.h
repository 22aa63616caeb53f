// SPDX-License-Identifier: GPL-3.0-or-later
// Static and dynamic extractors (§3.2, §8 of the paper; the Multi-Tessellation library's
// terms). Both give the same front for the same filter: the coarsest valid front that keeps
// every needed sample (extract/filter.h). See docs/extraction.md.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "hpdsmt/extract/filter.h"
#include "hpdsmt/extract/front.h"

namespace hpdsmt {

/// Where the static extractor starts walking.
enum class WalkStart {
  root,   ///< from T_0 (finest): coarsen node by node, in index order, each node whose
          ///< predecessors are applied and which is not needed
  drain,  ///< from the drain mesh (coarsest): refine, in decreasing index order, each needed
          ///< node, un-applying first its applied descendants
};

struct StaticExtractionOptions {
  WalkStart start = WalkStart::root;
};

struct Extraction {
  std::vector<std::uint8_t> applied;     ///< per node: 1 when applied
  std::vector<std::uint32_t> triangles;  ///< the front's triangles, in arc order
  std::size_t applied_nodes = 0;         ///< root included
  std::size_t needed_nodes = 0;          ///< nodes the filter needs
  std::size_t node_steps = 0;            ///< nodes applied or un-applied by the walk
};

/// Throws InvalidArgument for an invalid filter (validate_filter).
[[nodiscard]] Extraction extract_static(const MtGraph& graph, const ExtractionFilter& filter,
                                        const StaticExtractionOptions& options = {});

/// Keeps a front and moves it when the filter changes, touching only what changes: only the
/// nodes whose needed state may change are tested (those whose disk can meet the old or the
/// new lens when only the lens moved; all nodes otherwise), and only the nodes whose state
/// flips and their triangles are touched. After every update the front equals
/// extract_static's for the same filter. No allocation once the scratch arrays have grown.
class DynamicExtractor {
 public:
  struct Update {
    /// Triangles in the new front and not in the old, and the reverse; each listed once, in
    /// the order of the flipped nodes (ascending index; deterministic, not sorted).
    std::vector<std::uint32_t> added;
    std::vector<std::uint32_t> removed;
    std::size_t nodes_tested = 0;     ///< nodes whose needed state was evaluated
    std::size_t nodes_applied = 0;    ///< nodes that joined the applied set (coarsening)
    std::size_t nodes_unapplied = 0;  ///< nodes that left it (refinement)
    bool full_scan = false;           ///< every node was tested (not only a lens move)
  };

  /// Starts at the front of `filter` (a full static extraction). The graph must outlive the
  /// extractor. Throws InvalidArgument for an invalid filter.
  DynamicExtractor(const MtGraph& graph, const ExtractionFilter& filter);

  /// Moves the front to the one of `filter`; the returned record lives until the next call.
  /// Throws InvalidArgument (and keeps the current front) for an invalid filter.
  const Update& update(const ExtractionFilter& filter);

  [[nodiscard]] const ExtractionFilter& filter() const { return filter_; }
  [[nodiscard]] std::span<const std::uint8_t> applied() const { return applied_; }
  /// The front's triangles, in no particular order (sorted_triangles for a canonical one).
  [[nodiscard]] std::span<const std::uint32_t> triangles() const { return alive_; }
  [[nodiscard]] std::vector<std::uint32_t> sorted_triangles() const;

 private:
  void test_all(const ExtractionFilter& next);
  void test_near_lenses(const ExtractionFilter& next);
  void push(std::uint32_t node);
  void propagate();
  void update_triangles();

  const MtGraph* graph_;
  ExtractionFilter filter_;
  std::vector<std::uint8_t> applied_;  // per node: 1 when applied (what applied() shows)
  // Per node, what the walk reads, in one byte: applied, needed, flipped by this update, and
  // needed by the filter without its lens (then a lens move cannot change it).
  static constexpr std::uint8_t applied_bit = 1, needed_bit = 2, flipped_bit = 4, needed_outside_lens_bit = 8;
  std::vector<std::uint8_t> state_;
  std::vector<std::uint32_t> alive_;      // triangles of the front
  std::vector<std::uint32_t> alive_pos_;  // per triangle: index into alive_, or invalid
  // Nodes to (re)evaluate, one bit per node: the walk only ever adds nodes above the one it
  // takes, so taking the lowest set bit is a monotone priority queue without a heap.
  std::vector<std::uint64_t> queue_;
  std::size_t queue_first_ = 0, queue_last_ = 0;  // words that may hold a bit: [first, last]
  // Scratch reused between updates.
  std::vector<std::uint32_t> flipped_;
  Update last_;
};

}  // namespace hpdsmt
