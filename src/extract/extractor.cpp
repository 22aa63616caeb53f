// SPDX-License-Identifier: GPL-3.0-or-later
#include "hpdsmt/extract/extractor.h"

#include <algorithm>
#include <functional>
#include <optional>
#include <queue>

namespace hpdsmt {

namespace {

constexpr std::uint32_t none = MultiTriangulation::invalid;

// Un-applies `seed` and every applied descendant, deepest first (decreasing index, so a
// node is un-applied only after all its successors). `mark`/`epoch` dedupe the visit.
// Appends the un-applied nodes to `flipped`; returns how many.
std::size_t unapply_descendants(const MtGraph& graph, std::uint32_t seed, std::vector<std::uint8_t>& applied,
                                std::vector<std::uint32_t>& mark, std::uint32_t epoch,
                                std::vector<std::uint32_t>& stack, std::vector<std::uint32_t>& flipped) {
  if (applied[seed] == 0 || mark[seed] == epoch) return 0;
  const std::size_t first = flipped.size();
  stack.clear();
  stack.push_back(seed);
  mark[seed] = epoch;
  while (!stack.empty()) {
    const std::uint32_t j = stack.back();
    stack.pop_back();
    flipped.push_back(j);
    for (std::uint32_t k : graph.successors(j)) {
      if (applied[k] != 0 && mark[k] != epoch) {
        mark[k] = epoch;
        stack.push_back(k);
      }
    }
  }
  std::sort(flipped.begin() + static_cast<std::ptrdiff_t>(first), flipped.end(), std::greater<>());
  for (std::size_t i = first; i < flipped.size(); ++i) applied[flipped[i]] = 0;
  return flipped.size() - first;
}

}  // namespace

Extraction extract_static(const MtGraph& graph, const ExtractionFilter& filter,
                          const StaticExtractionOptions& options) {
  validate_filter(filter, graph.mt());
  Extraction out;
  const std::uint32_t drain = graph.drain();
  out.applied.assign(graph.n_nodes(), 0);
  std::vector<std::uint8_t> needed(graph.n_nodes(), 0);
  for (std::uint32_t j = 1; j < drain; ++j) {
    needed[j] = is_needed(filter, graph, j) ? 1 : 0;
    out.needed_nodes += needed[j];
  }
  if (options.start == WalkStart::root) {
    // Coarsen from T_0: predecessors have smaller indices, so one pass in index order
    // applies exactly the nodes with no needed ancestor (or self).
    out.applied[0] = 1;
    for (std::uint32_t j = 1; j < drain; ++j) {
      if (needed[j] != 0) continue;
      bool ready = true;
      for (std::uint32_t p : graph.predecessors(j)) {
        if (out.applied[p] == 0) {
          ready = false;
          break;
        }
      }
      if (ready) {
        out.applied[j] = 1;
        ++out.node_steps;
      }
    }
  } else {
    // Refine from the drain mesh: every needed node, with its applied descendants first.
    std::fill(out.applied.begin(), out.applied.end() - 1, std::uint8_t{1});
    std::vector<std::uint32_t> mark(graph.n_nodes(), 0), stack, flipped;
    for (std::uint32_t j = drain; j-- > 1;) {
      if (needed[j] != 0)
        out.node_steps += unapply_descendants(graph, j, out.applied, mark, 1, stack, flipped);
    }
  }
  for (std::uint8_t a : out.applied) out.applied_nodes += a;
  out.triangles = front_triangles(graph, out.applied);
  return out;
}

DynamicExtractor::DynamicExtractor(const MtGraph& graph, const ExtractionFilter& filter)
    : graph_(&graph), filter_(filter) {
  Extraction e = extract_static(graph, filter);
  applied_ = std::move(e.applied);
  needed_.assign(graph.n_nodes(), 0);
  for (std::uint32_t j = 1; j < graph.drain(); ++j) needed_[j] = is_needed(filter, graph, j) ? 1 : 0;
  alive_ = std::move(e.triangles);
  alive_pos_.assign(graph.mt().triangles.size(), none);
  for (std::uint32_t i = 0; i < alive_.size(); ++i) alive_pos_[alive_[i]] = i;
  mark_.assign(graph.n_nodes(), 0);
}

std::vector<std::uint32_t> DynamicExtractor::sorted_triangles() const {
  std::vector<std::uint32_t> out(alive_.begin(), alive_.end());
  std::sort(out.begin(), out.end());
  return out;
}

void DynamicExtractor::collect_candidates(const ExtractionFilter& next, bool& full) {
  candidates_.clear();
  // Only the lens changed: a node's needed state can change only where it is in focus
  // before or after, i.e. within max_node_radius of the old or the new region.
  full = !(next.uniform_radius == filter_.uniform_radius && next.sample_radius == filter_.sample_radius &&
           next.view == filter_.view);
  if (!full) {
    const double grow = graph_->focus_radius();
    const Vec3 g{grow, grow, grow};
    for (const std::optional<Lens>& lens : {std::cref(filter_.lens), std::cref(next.lens)}) {
      if (lens) graph_->nodes_near_box(lens->bounds_min() - g, lens->bounds_max() + g, candidates_);
    }
    candidates_.insert(candidates_.end(), graph_->wide_nodes().begin(), graph_->wide_nodes().end());
    return;
  }
  for (std::uint32_t j = 1; j < graph_->drain(); ++j) candidates_.push_back(j);
}

const DynamicExtractor::Update& DynamicExtractor::update(const ExtractionFilter& filter) {
  validate_filter(filter, graph_->mt());
  last_.added.clear();
  last_.removed.clear();
  last_.nodes_applied = last_.nodes_unapplied = 0;
  collect_candidates(filter, last_.full_scan);
  filter_ = filter;

  // Needed states that change.
  newly_needed_.clear();
  newly_free_.clear();
  ++epoch_;
  last_.nodes_tested = 0;
  for (std::uint32_t j : candidates_) {
    if (mark_[j] == epoch_) continue;  // two lens boxes can list a node twice
    mark_[j] = epoch_;
    ++last_.nodes_tested;
    const std::uint8_t now = is_needed(filter_, *graph_, j) ? 1 : 0;
    if (now == needed_[j]) continue;
    needed_[j] = now;
    (now != 0 ? newly_needed_ : newly_free_).push_back(j);
  }
  flipped_.clear();
  unapply_closure();
  apply_closure();
  update_triangles();
  return last_;
}

// Refinement: the front held no needed node, so every node that must leave it descends from
// (or is) a newly needed applied node.
void DynamicExtractor::unapply_closure() {
  ++epoch_;
  for (std::uint32_t a : newly_needed_) {
    last_.nodes_unapplied += unapply_descendants(*graph_, a, applied_, mark_, epoch_, stack_, flipped_);
  }
}

// Coarsening: a node that must join the front is newly free or has a predecessor that joins
// it. Popping the smallest index first applies every predecessor before its successors.
void DynamicExtractor::apply_closure() {
  std::priority_queue<std::uint32_t, std::vector<std::uint32_t>, std::greater<>> heap(std::greater<>(),
                                                                                      std::move(newly_free_));
  while (!heap.empty()) {
    const std::uint32_t j = heap.top();
    heap.pop();
    if (applied_[j] != 0 || needed_[j] != 0) continue;
    bool ready = true;
    for (std::uint32_t p : graph_->predecessors(j)) {
      if (applied_[p] == 0) {
        ready = false;
        break;
      }
    }
    if (!ready) continue;
    applied_[j] = 1;
    flipped_.push_back(j);
    ++last_.nodes_applied;
    for (std::uint32_t k : graph_->successors(j)) {
      if (k != graph_->drain() && applied_[k] == 0 && needed_[k] == 0) heap.push(k);
    }
  }
  newly_free_ = {};
}

// The triangles whose state can change are those created or destroyed by a flipped node;
// each is set from the final node states, so the lists hold net changes only.
void DynamicExtractor::update_triangles() {
  const MultiTriangulation& mt = graph_->mt();
  const auto refresh = [&](std::uint32_t t) {
    const MtTriangle& tri = mt.triangles[t];
    const bool alive = applied_[tri.creator] != 0 && applied_[tri.destroyer] == 0;
    const bool was = alive_pos_[t] != none;
    if (alive == was) return;
    if (alive) {
      alive_pos_[t] = static_cast<std::uint32_t>(alive_.size());
      alive_.push_back(t);
      last_.added.push_back(t);
    } else {
      const std::uint32_t pos = alive_pos_[t];
      alive_[pos] = alive_.back();
      alive_pos_[alive_[pos]] = pos;
      alive_.pop_back();
      alive_pos_[t] = none;
      last_.removed.push_back(t);
    }
  };
  for (std::uint32_t j : flipped_) {
    for (std::uint32_t t : graph_->created(j)) refresh(t);
    for (std::uint32_t t : graph_->floor(j)) refresh(t);
  }
}

}  // namespace hpdsmt
