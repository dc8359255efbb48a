// The built-in temporal planner, end to end: ground the task, search for a
// plan, and return only plans the validator accepts. The result status
// follows the Unified Planning Framework's vocabulary.
#pragma once

#include <atomic>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "planning/pddl/ast.hpp"
#include "planning/plan/plan.hpp"

namespace plansim::planner {

enum class PlanStatus {
    SolvedSatisficing,
    SolvedOptimally,         // reserved: no search of ours proves optimality yet
    UnsolvableProven,        // the relaxed reachability analysis proves it
    UnsolvableIncompletely,  // search exhausted under pruning, no plan
    Timeout,
    MemoryOut,
    Cancelled,
    UnsupportedProblem,  // `message` names the feature
    InternalError,
};

std::string to_string(PlanStatus s);
bool is_solved(PlanStatus s);

struct PlannerOptions {
    double time_limit_s = 10.0;
    size_t memory_limit_mb = 4096;
    uint64_t seed = 1;
    bool anytime = true;  // after the first plan, look for shorter ones until the time limit
    const std::atomic<bool>* cancel = nullptr;
};

struct PlannerStatistics {
    double grounding_seconds = 0.0;
    double search_seconds = 0.0;
    size_t facts = 0;
    size_t actions = 0;
    size_t evaluated = 0;
    size_t expanded = 0;
    size_t generated = 0;
    size_t rejected_plans = 0;  // plans the validator refused (each one a planner bug)
    bool used_best_first = false;
    std::vector<double> plan_makespans;  // of each plan found, in order
    std::vector<double> plan_seconds;    // when each was found
};

struct PlanResult {
    PlanStatus status = PlanStatus::InternalError;
    std::optional<plan::Plan> plan;  // the best plan found; always valid
    double makespan = 0.0;
    std::optional<double> metric;
    std::string message;
    PlannerStatistics stats;
};

// Never throws.
PlanResult solve(const pddl::Domain& domain, const pddl::Problem& problem,
                 const PlannerOptions& options = {});

// The plan in IPC/POPF text, with the statistics as ';' comment lines first.
std::string format_result(const PlanResult& result);

}  // namespace plansim::planner
