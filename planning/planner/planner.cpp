#include "planning/planner/planner.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <new>

#include "planning/grounding/grounder.hpp"
#include "planning/planner/soft_goals.hpp"
#include "planning/search/search.hpp"
#include "planning/validation/validator.hpp"

namespace plansim::planner {
namespace {

using Clock = std::chrono::steady_clock;

double round_ms(double t) { return std::round(t * 1000.0) / 1000.0; }

// The plan as it will be written: times and durations in milliseconds.
plan::Plan to_plan(const grounding::Task& task, const search::FoundPlan& found) {
    plan::Plan p;
    for (const auto& a : found.actions) {
        const auto& ground = task.actions[a.action];
        plan::PlanStep step;
        step.time = round_ms(a.start);
        step.action.name = ground.schema;
        for (const auto& arg : ground.args) step.action.args.push_back({arg});
        if (ground.durative) step.duration = round_ms(a.duration);
        p.steps.push_back(std::move(step));
    }
    return p;
}

PlanStatus status_of(search::SearchOutcome o) {
    switch (o) {
        case search::SearchOutcome::Solved: return PlanStatus::SolvedSatisficing;
        case search::SearchOutcome::ProvenUnsolvable: return PlanStatus::UnsolvableProven;
        case search::SearchOutcome::Exhausted: return PlanStatus::UnsolvableIncompletely;
        case search::SearchOutcome::Timeout: return PlanStatus::Timeout;
        case search::SearchOutcome::OutOfMemory: return PlanStatus::MemoryOut;
        case search::SearchOutcome::Cancelled: return PlanStatus::Cancelled;
    }
    return PlanStatus::InternalError;
}

std::string describe(PlanStatus s) {
    switch (s) {
        case PlanStatus::UnsolvableProven: return "the goal is unreachable even ignoring deletes";
        case PlanStatus::UnsolvableIncompletely: return "search space exhausted without a plan";
        case PlanStatus::Timeout: return "time limit reached before a plan was found";
        case PlanStatus::MemoryOut: return "memory limit reached before a plan was found";
        case PlanStatus::Cancelled: return "cancelled";
        default: return "";
    }
}

// One search on `planned` (the domain and problem as planned for), until
// `deadline`; every plan is judged on the original `domain` and `problem`.
PlanResult attempt(const pddl::Domain& planned_domain, const pddl::Problem& planned,
                   const pddl::Domain& domain, const pddl::Problem& problem, const PlannerOptions& options,
                   Clock::time_point t0, Clock::time_point deadline) {
    PlanResult result;
    grounding::GroundingStats gs;
    const grounding::Task task = grounding::ground(planned_domain, planned, &gs);
    result.stats.grounding_seconds = gs.seconds;
    result.stats.facts = gs.reachable_facts;
    result.stats.actions = gs.actions;

    search::SearchLimits limits;
    limits.deadline = deadline;
    limits.memory_limit_bytes = options.memory_limit_mb << 20;
    limits.cancel = options.cancel;
    limits.seed = options.seed;
    limits.improve = options.anytime;
    // Every plan passes the validator before it counts: a plan it refuses is a
    // planner bug, counted and dropped, never returned.
    auto accept = [&](const search::FoundPlan& found) {
        plan::Plan p = to_plan(task, found);
        const auto verdict = validation::validate(domain, problem, p);
        if (!verdict.valid) {
            ++result.stats.rejected_plans;
            result.message = "a plan was rejected by the validator: " + verdict.reason;
            return false;
        }
        result.plan = std::move(p);
        result.makespan = verdict.makespan;
        result.metric = verdict.metric;
        result.stats.plan_makespans.push_back(verdict.makespan);
        result.stats.plan_seconds.push_back(std::chrono::duration<double>(Clock::now() - t0).count());
        return true;
    };
    const search::SearchResult sr = search::find_plan(task, limits, accept);
    result.stats.search_seconds = std::chrono::duration<double>(Clock::now() - t0).count() - gs.seconds;
    result.stats.evaluated = sr.stats.evaluated;
    result.stats.expanded = sr.stats.expanded;
    result.stats.generated = sr.stats.generated;
    result.stats.used_best_first = sr.stats.used_best_first;
    result.status = status_of(sr.outcome);
    if (result.plan) result.status = PlanStatus::SolvedSatisficing;
    if (!result.plan && result.message.empty()) result.message = describe(result.status);
    return result;
}

bool better(const PlanResult& candidate, const PlanResult& best, bool minimize) {
    if (!candidate.plan || !candidate.metric) return false;
    if (!best.metric) return true;
    return minimize ? *candidate.metric < *best.metric : *candidate.metric > *best.metric;
}

// Preferences: a plan for the hard goals first, then each soft goal in turn
// made hard with an equal share of the time left, kept when the plan it gives
// has a better metric (violations counted), as OPTIC improves a first plan.
PlanResult run(const pddl::Domain& domain, const pddl::Problem& problem, const PlannerOptions& options) {
    const auto t0 = Clock::now();
    const auto deadline =
        t0 + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(options.time_limit_s));
    if (!has_preferences(domain, problem))
        return attempt(domain, problem, domain, problem, options, t0, deadline);
    const pddl::Domain hard = without_preferences(domain);
    std::vector<size_t> enforced;
    PlanResult best =
        attempt(hard, with_soft_goals(problem, enforced), domain, problem, options, t0, deadline);
    const size_t soft = soft_goals(problem).size();
    if (!best.plan || !options.anytime || !problem.metric) return best;
    for (size_t i = 0; i < soft && Clock::now() < deadline; ++i) {
        const auto share = (deadline - Clock::now()) / static_cast<long>(soft - i);
        enforced.push_back(i);
        PlanResult r = attempt(hard, with_soft_goals(problem, enforced), domain, problem, options, t0,
                               Clock::now() + share);
        if (better(r, best, problem.metric->minimize))
            best = std::move(r);
        else
            enforced.pop_back();
    }
    return best;
}

}  // namespace

std::string to_string(PlanStatus s) {
    switch (s) {
        case PlanStatus::SolvedSatisficing: return "solved_satisficing";
        case PlanStatus::SolvedOptimally: return "solved_optimally";
        case PlanStatus::UnsolvableProven: return "unsolvable_proven";
        case PlanStatus::UnsolvableIncompletely: return "unsolvable_incompletely";
        case PlanStatus::Timeout: return "timeout";
        case PlanStatus::MemoryOut: return "memout";
        case PlanStatus::Cancelled: return "cancelled";
        case PlanStatus::UnsupportedProblem: return "unsupported_problem";
        case PlanStatus::InternalError: return "internal_error";
    }
    return "internal_error";
}

bool is_solved(PlanStatus s) {
    return s == PlanStatus::SolvedSatisficing || s == PlanStatus::SolvedOptimally;
}

PlanResult solve(const pddl::Domain& domain, const pddl::Problem& problem, const PlannerOptions& options) {
    try {
        return run(domain, problem, options);
    } catch (const grounding::UnsupportedFeature& e) {
        PlanResult r;
        r.status = PlanStatus::UnsupportedProblem;
        r.message = e.what();
        return r;
    } catch (const std::bad_alloc&) {
        PlanResult r;
        r.status = PlanStatus::MemoryOut;
        r.message = "out of memory";
        return r;
    } catch (const std::exception& e) {
        PlanResult r;
        r.status = PlanStatus::InternalError;
        r.message = e.what();
        return r;
    }
}

std::string format_result(const PlanResult& r) {
    char line[256];
    std::string out = "; status: " + to_string(r.status) + "\n";
    if (!r.message.empty()) out += "; message: " + r.message + "\n";
    const auto& s = r.stats;
    std::snprintf(line, sizeof line,
                  "; grounding: %.3f s, %zu facts, %zu actions\n"
                  "; search: %.3f s, %zu states evaluated, %zu expanded, %zu generated%s\n",
                  s.grounding_seconds, s.facts, s.actions, s.search_seconds, s.evaluated, s.expanded,
                  s.generated, s.used_best_first ? " (best-first)" : "");
    out += line;
    for (size_t i = 0; i < s.plan_makespans.size(); ++i) {
        std::snprintf(line, sizeof line, "; plan %zu: makespan %.3f after %.3f s\n", i + 1,
                      s.plan_makespans[i], s.plan_seconds[i]);
        out += line;
    }
    if (!r.plan) return out;
    std::snprintf(line, sizeof line, "; makespan: %.3f\n", r.makespan);
    out += line;
    if (r.metric) {
        std::snprintf(line, sizeof line, "; metric: %.3f\n", *r.metric);
        out += line;
    }
    return out + plan::to_text(*r.plan);
}

}  // namespace plansim::planner
