// SPDX-License-Identifier: GPL-3.0-or-later
#include "hpdsmt/extract/extractor.h"

#include <algorithm>
#include <bit>
#include <functional>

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
  state_.assign(graph.n_nodes(), 0);
  for (std::uint32_t j = 0; j < graph.n_nodes(); ++j) {
    const bool needed = j != 0 && j != graph.drain() && is_needed(filter, graph, j);
    state_[j] = static_cast<std::uint8_t>((applied_[j] != 0 ? applied_bit : 0) | (needed ? needed_bit : 0));
  }
  alive_ = std::move(e.triangles);
  alive_pos_.assign(graph.mt().triangles.size(), none);
  for (std::uint32_t i = 0; i < alive_.size(); ++i) alive_pos_[alive_[i]] = i;
  mark_.assign(graph.n_nodes(), 0);
  queue_.assign((graph.n_nodes() + 63) / 64, 0);
  queue_first_ = queue_.size();
}

std::vector<std::uint32_t> DynamicExtractor::sorted_triangles() const {
  std::vector<std::uint32_t> out(alive_.begin(), alive_.end());
  std::sort(out.begin(), out.end());
  return out;
}

void DynamicExtractor::push(std::uint32_t node) {
  const std::size_t word = node >> 6;
  queue_[word] |= std::uint64_t{1} << (node & 63);
  queue_first_ = std::min(queue_first_, word);
  queue_last_ = std::max(queue_last_, word);
}

// Evaluates the needed state of every node that may change under `next` and queues those
// that changed.
void DynamicExtractor::test_candidates(const ExtractionFilter& next) {
  const auto test = [&](std::uint32_t j) {
    const bool now = is_needed(next, *graph_, j);
    if (now == ((state_[j] & needed_bit) != 0)) return;
    state_[j] ^= needed_bit;
    push(j);
  };
  // Only the lens changed: a node's needed state can change only where it is in focus
  // before or after, i.e. where its disk meets the old or the new region.
  last_.full_scan = !(next.uniform_radius == filter_.uniform_radius &&
                      next.sample_radius == filter_.sample_radius && next.view == filter_.view);
  last_.nodes_tested = 0;
  if (last_.full_scan) {
    for (std::uint32_t j = 1; j < graph_->drain(); ++j) test(j);
    last_.nodes_tested = graph_->drain() - 1;
    return;
  }
  candidates_.clear();
  if (filter_.lens) graph_->nodes_reaching_box(filter_.lens->bounds_min(), filter_.lens->bounds_max(), candidates_);
  if (next.lens && next.lens != filter_.lens)
    graph_->nodes_reaching_box(next.lens->bounds_min(), next.lens->bounds_max(), candidates_);
  ++epoch_;
  for (std::uint32_t j : candidates_) {
    if (mark_[j] == epoch_) continue;  // two lens boxes can list a node twice
    mark_[j] = epoch_;
    ++last_.nodes_tested;
    test(j);
  }
}

const DynamicExtractor::Update& DynamicExtractor::update(const ExtractionFilter& filter) {
  validate_filter(filter, graph_->mt());
  last_.added.clear();
  last_.removed.clear();
  last_.nodes_applied = last_.nodes_unapplied = 0;
  test_candidates(filter);
  filter_ = filter;
  flipped_.clear();
  propagate();
  update_triangles();
  for (std::uint32_t j : flipped_) state_[j] &= static_cast<std::uint8_t>(~flipped_bit);
  return last_;
}

// The new applied set: a node is applied when it is not needed and all its predecessors are
// applied. Only the queued nodes (needed state changed) and the successors of a node that
// flips can change; taking the queued nodes in increasing index order settles every
// predecessor before its successors, so each node is evaluated once, from final states. A
// node that becomes un-applied queues its applied successors (they must follow), one that
// becomes applied its un-applied, un-needed successors (they may follow); the others keep
// their state.
void DynamicExtractor::propagate() {
  const std::uint32_t drain = graph_->drain();
  std::uint8_t* state = state_.data();
  for (std::size_t w = queue_first_; w <= queue_last_ && w < queue_.size(); ++w) {
    while (queue_[w] != 0) {
      const auto j = static_cast<std::uint32_t>(w * 64 + static_cast<std::size_t>(std::countr_zero(queue_[w])));
      queue_[w] &= queue_[w] - 1;
      bool now = (state[j] & needed_bit) == 0;
      if (now) {
        for (std::uint32_t p : graph_->predecessors(j)) {
          if ((state[p] & applied_bit) == 0) {
            now = false;
            break;
          }
        }
      }
      if (now == ((state[j] & applied_bit) != 0)) continue;
      state[j] ^= applied_bit | flipped_bit;
      applied_[j] = now ? 1 : 0;
      flipped_.push_back(j);
      ++(now ? last_.nodes_applied : last_.nodes_unapplied);
      // Un-applied: its applied successors follow. Applied: its un-applied, un-needed
      // successors may.
      const std::uint8_t follow = now ? 0 : applied_bit;
      const std::uint8_t mask = now ? applied_bit | needed_bit : applied_bit;
      for (std::uint32_t k : graph_->successors(j)) {
        if (k != drain && (state[k] & mask) == follow) push(k);
      }
    }
  }
  queue_first_ = queue_.size();
  queue_last_ = 0;
}

// Only the triangles created or destroyed by a flipped node can change. Each is handled once:
// by its creator when that flipped, else by its destroyer; its state before and after comes
// from the node flags (a flipped node's old state is the opposite of its new one), so the
// lists hold net changes only and alive_pos_ is touched only for them.
void DynamicExtractor::update_triangles() {
  const std::uint8_t* state = state_.data();
  const auto set_alive = [&](std::uint32_t t, bool alive) {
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
    const bool now_j = (state[j] & applied_bit) != 0;
    const std::span<const std::uint32_t> created = graph_->created(j), destroyers = graph_->created_destroyers(j);
    for (std::size_t i = 0; i < created.size(); ++i) {
      const std::uint8_t d = state[destroyers[i]];
      const bool now_d = (d & applied_bit) != 0, old_d = now_d != ((d & flipped_bit) != 0);
      const bool was = !now_j && !old_d, alive = now_j && !now_d;
      if (was != alive) set_alive(created[i], alive);
    }
    const std::span<const std::uint32_t> floor = graph_->floor(j), creators = graph_->floor_creators(j);
    for (std::size_t i = 0; i < floor.size(); ++i) {
      // A creator that flipped too handled the triangle; one that did not keeps its state.
      if ((state[creators[i]] & (applied_bit | flipped_bit)) == applied_bit) set_alive(floor[i], !now_j);
    }
  }
}

}  // namespace hpdsmt
