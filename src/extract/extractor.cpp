// SPDX-License-Identifier: GPL-3.0-or-later
#include "hpdsmt/extract/extractor.h"

#include <algorithm>
#include <bit>
#include <functional>
#include <optional>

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
  for (std::uint32_t j = 0; j < graph.n_nodes(); ++j) state_[j] = applied_[j] != 0 ? applied_bit : 0;
  test_all(filter);  // sets the needed bits; the front is already the static one
  alive_ = std::move(e.triangles);
  alive_pos_.assign(graph.mt().triangles.size(), none);
  for (std::uint32_t i = 0; i < alive_.size(); ++i) alive_pos_[alive_[i]] = i;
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
  graph_->prefetch_record(node);
  queue_first_ = std::min(queue_first_, word);
  queue_last_ = std::max(queue_last_, word);
}

// Evaluates the needed state of every node under `next` and queues those that changed (none
// in the constructor: the queue does not exist yet).
void DynamicExtractor::test_all(const ExtractionFilter& next) {
  ExtractionFilter outside = next;
  outside.lens.reset();
  for (std::uint32_t j = 1; j < graph_->drain(); ++j) {
    std::uint8_t& s = state_[j];
    const bool needed_outside = is_needed(outside, *graph_, j);
    const bool needed =
        needed_outside || (next.lens && lens_needs(*next.lens, graph_->position(j), graph_->radius(j)));
    s = static_cast<std::uint8_t>((s & ~needed_outside_lens_bit) |
                                  (needed_outside ? needed_outside_lens_bit : 0));
    if (needed == ((s & needed_bit) != 0)) continue;
    s ^= needed_bit;
    if (!queue_.empty()) push(j);
  }
  last_.nodes_tested = graph_->drain() - 1;
}

// Only the lens changed: a node's needed state can change only where it is in focus before
// or after, i.e. where its disk meets the old or the new region, and only when the rest of
// the filter does not need it anyway.
void DynamicExtractor::test_near_lenses(const ExtractionFilter& next) {
  std::optional<MtGraph::ReachBox> boxes[2];
  const std::optional<Lens>* lenses[2] = {&filter_.lens, &next.lens};
  for (int i = 0; i < 2; ++i) {
    if (const std::optional<Lens>& l = *lenses[i]; l && (i == 0 || l != filter_.lens)) {
      boxes[i] = MtGraph::ReachBox{
          .lo = l->bounds_min(), .hi = l->bounds_max(), .min_radius = l->radius * (1.0 - radius_tolerance)};
    }
  }
  last_.nodes_tested = 0;
  if (!boxes[0] && !boxes[1]) return;
  const MtGraph::ReachBox& first = boxes[0] ? *boxes[0] : *boxes[1];
  const MtGraph::ReachBox* second = boxes[0] && boxes[1] ? &*boxes[1] : nullptr;
  std::uint8_t* state = state_.data();
  std::size_t tested = 0;
  graph_->visit_nodes_near(first, second, [&](std::uint32_t j, const Vec3& p, double r) {
    ++tested;
    const std::uint8_t s = state[j];
    if ((s & needed_outside_lens_bit) != 0) return;
    const bool needed = next.lens && lens_needs(*next.lens, p, r);
    if (needed == ((s & needed_bit) != 0)) return;
    state[j] = s ^ needed_bit;
    push(j);
  });
  last_.nodes_tested = tested;
}

const DynamicExtractor::Update& DynamicExtractor::update(const ExtractionFilter& filter) {
  validate_filter(filter, graph_->mt());
  last_.added.clear();
  last_.removed.clear();
  last_.nodes_applied = last_.nodes_unapplied = 0;
  last_.full_scan = !(filter.uniform_radius == filter_.uniform_radius &&
                      filter.sample_radius == filter_.sample_radius && filter.view == filter_.view);
  if (last_.full_scan) {
    test_all(filter);
  } else {
    test_near_lenses(filter);
  }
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
  // The walk is bound by cache misses on the nodes' blocks: `ahead` runs a few queued nodes
  // in front of the one evaluated and prefetches their blocks.
  constexpr int lookahead = 4;
  std::size_t ahead = queue_first_ * 64;
  const auto advance = [&] {
    const std::size_t q = ahead + 1;
    std::size_t w = q >> 6;
    if (w > queue_last_) return;
    std::uint64_t bits = queue_[w] & (~std::uint64_t{0} << (q & 63));
    while (bits == 0) {
      if (++w > queue_last_) return;
      bits = queue_[w];
    }
    ahead = w * 64 + static_cast<std::size_t>(std::countr_zero(bits));
    graph_->prefetch_links(static_cast<std::uint32_t>(ahead));
  };
  if (queue_first_ < queue_.size()) {
    graph_->prefetch_links(static_cast<std::uint32_t>(ahead));
    for (int i = 0; i < lookahead; ++i) advance();
  }
  for (std::size_t w = queue_first_; w <= queue_last_ && w < queue_.size(); ++w) {
    while (queue_[w] != 0) {
      const auto j =
          static_cast<std::uint32_t>(w * 64 + static_cast<std::size_t>(std::countr_zero(queue_[w])));
      queue_[w] &= queue_[w] - 1;
      ahead = std::max<std::size_t>(ahead, j);
      advance();
      bool now = (state[j] & needed_bit) == 0;
      if (now) {
        for (std::uint32_t p : graph_->block_predecessors(j)) {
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
  // Bound by cache misses: the blocks of the nodes a few places ahead are prefetched, and
  // the states of the nodes at the other ends of their triangles closer ahead.
  constexpr std::size_t block_ahead = 8, state_ahead = 4;
  const auto prefetch_states = [&](std::uint32_t j) {
    for (std::uint32_t d : graph_->created_destroyers(j)) __builtin_prefetch(state + d);
    for (std::uint32_t c : graph_->floor_creators(j)) __builtin_prefetch(state + c);
  };
  for (std::size_t f = 0; f < std::min(state_ahead, flipped_.size()); ++f) prefetch_states(flipped_[f]);
  for (std::size_t f = 0; f < flipped_.size(); ++f) {
    if (f + block_ahead < flipped_.size()) graph_->prefetch_links(flipped_[f + block_ahead]);
    if (f + state_ahead < flipped_.size()) prefetch_states(flipped_[f + state_ahead]);
    const std::uint32_t j = flipped_[f];
    const bool now_j = (state[j] & applied_bit) != 0;
    const std::span<const std::uint32_t> created = graph_->created(j),
                                         destroyers = graph_->created_destroyers(j);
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
