#include "search/completeness.h"

#include <algorithm>
#include <chrono>

namespace chop::search {

namespace {

bool found_none(const SearchResult& r) { return r.plans.empty() && r.plans_found == 0; }

void add_stats(SearchStats& into, const SearchStats& s) {
  into.nodes += s.nodes;
  into.backtracks += s.backtracks;
  into.satisfier_checks += s.satisfier_checks;
  into.max_depth = std::max(into.max_depth, s.max_depth);
  into.goal_rejections += s.goal_rejections;
  into.pruned += s.pruned;
  into.bound_improvements += s.bound_improvements;
  into.loops_pruned += s.loops_pruned;
  into.unreachable_pruned += s.unreachable_pruned;
  into.iterations += s.iterations;
  into.task_repeats_pruned += s.task_repeats_pruned;
  into.scope_limited += s.scope_limited;
  into.researches += s.researches;
}

}  // namespace

bool proves_no_plan(const SearchResult& r) { return r.stats.task_repeats_pruned == 0 && r.stats.scope_limited == 0; }

SearchResult search_completing(const SearchLimits& limits, const std::function<SearchResult(const SearchLimits&)>& pass) {
  const auto start = std::chrono::steady_clock::now();
  SearchResult first = pass(limits);
  if (first.status != SearchStatus::COMPLETE || !found_none(first) || proves_no_plan(first)) return first;
  const bool bounded = limits.time_limit_seconds > 0 || limits.node_limit > 0;
  if (!(limits.research_if_incomplete && bounded && first.stats.task_repeats_pruned > 0 && limits.prune_task_repeats.value_or(false))) {
    first.status = SearchStatus::INCOMPLETE;
    return first;
  }
  SearchLimits again = limits;
  again.prune_task_repeats = false;
  if (limits.time_limit_seconds > 0) {
    const double used = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (used >= limits.time_limit_seconds) {
      first.status = SearchStatus::TIME_LIMIT;
      return first;
    }
    again.time_limit_seconds = limits.time_limit_seconds - used;
  }
  if (limits.node_limit > 0) {
    if (first.stats.nodes >= limits.node_limit) {
      first.status = SearchStatus::NODE_LIMIT;
      return first;
    }
    again.node_limit = limits.node_limit - first.stats.nodes;
  }
  SearchResult second = pass(again);
  // The second search's own cuts decide what its ending proves.
  if (second.status == SearchStatus::COMPLETE && found_none(second) && !proves_no_plan(second)) second.status = SearchStatus::INCOMPLETE;
  SearchStats total = first.stats;
  add_stats(total, second.stats);
  ++total.researches;
  total.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  second.stats = total;
  return second;
}

}  // namespace chop::search
