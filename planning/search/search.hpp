// Search for a temporal plan over snap actions: enforced hill-climbing with
// helpful actions first (fast on most domains), then a complete greedy
// best-first search with duplicate detection when hill-climbing gets stuck
// (deferred evaluation, as LAMA's, where the task has no time in it);
// after the first plan, the remaining budget goes to plans of shorter
// makespan (or better metric), found by best-first search bounded by the
// best plan so far.
#pragma once

#include <atomic>
#include <chrono>
#include <cstdint>
#include <functional>
#include <optional>
#include <vector>

#include "planning/grounding/task.hpp"
#include "planning/temporal/temporal_state.hpp"

namespace plansim::search {

struct SearchLimits {
    std::chrono::steady_clock::time_point deadline = std::chrono::steady_clock::time_point::max();
    size_t memory_limit_bytes = size_t{4} << 30;
    const std::atomic<bool>* cancel = nullptr;
    uint64_t seed = 1;
    bool improve = true;  // keep searching for a better plan after the first
    // The improvement phase evaluates at most this many times the states the
    // first plan took (and 300 more): bounded by work rather than by the
    // clock, so that the same input and seed give the same plan on any
    // machine (unless the time limit stops it first).
    double improvement_effort = 3.0;
};

enum class SearchOutcome {
    Solved,            // at least one plan
    ProvenUnsolvable,  // the relaxation shows the goal unreachable
    Exhausted,         // every state searched under pruning, no plan
    Timeout,
    OutOfMemory,
    Cancelled,
};

struct FoundPlan {
    std::vector<temporal::ScheduledAction> actions;
    double makespan = 0.0;
    double metric = 0.0;   // the task's metric, or the makespan without one
    double seconds = 0.0;  // since the search began
};

struct SearchStatistics {
    size_t evaluated = 0;
    size_t expanded = 0;
    size_t generated = 0;
    size_t dead_ends = 0;
    bool used_best_first = false;
};

struct SearchResult {
    SearchOutcome outcome = SearchOutcome::Exhausted;
    std::vector<FoundPlan> plans;  // in the order found, each better than the last
    SearchStatistics stats;
};

// `accept` sees each plan before it counts (the planner validates there); a
// plan it rejects is dropped and the search goes on.
SearchResult find_plan(const grounding::Task& task, const SearchLimits& limits,
                       const std::function<bool(const FoundPlan&)>& accept);

}  // namespace plansim::search
