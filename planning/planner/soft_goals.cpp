#include "planning/planner/soft_goals.hpp"

#include <algorithm>

#include "planning/validation/trajectory.hpp"

namespace plansim::planner {
namespace {

using pddl::Condition;

bool is_soft(const Condition& c) { return pddl::first_pddl3_construct(c).rfind("preference", 0) == 0; }

// Each preference replaced by true (dropped) or by its body (made hard).
Condition resolve(const Condition& c, bool keep_bodies) {
    if (c.kind == Condition::Kind::Preference)
        return keep_bodies ? resolve(c.children.at(0), true) : Condition{};
    Condition out = c;
    for (auto& child : out.children) child = resolve(child, keep_bodies);
    return out;
}

std::vector<Condition> conjuncts(const Condition& goal) {
    if (goal.kind == Condition::Kind::And) return goal.children;
    return {goal};
}

}  // namespace

bool has_preferences(const pddl::Domain& domain, const pddl::Problem& problem) {
    auto any = [](const Condition& c) { return is_soft(c); };
    return any(domain.constraints) || any(problem.goal) || any(problem.constraints) ||
           std::any_of(domain.actions.begin(), domain.actions.end(),
                       [&](const pddl::Action& a) { return any(a.precondition); }) ||
           std::any_of(domain.durative_actions.begin(), domain.durative_actions.end(),
                       [&](const pddl::DurativeAction& a) { return any(a.condition); });
}

pddl::Domain without_preferences(const pddl::Domain& domain) {
    pddl::Domain out = domain;
    for (auto& a : out.actions) a.precondition = resolve(a.precondition, false);
    for (auto& a : out.durative_actions) a.condition = resolve(a.condition, false);
    out.constraints = resolve(out.constraints, false);
    return out;
}

std::vector<Condition> soft_goals(const pddl::Problem& problem) {
    std::vector<Condition> out;
    for (const Condition& c : conjuncts(problem.goal))
        if (is_soft(c)) out.push_back(c);
    return out;
}

pddl::Problem with_soft_goals(const pddl::Problem& problem, const std::vector<size_t>& enforced) {
    pddl::Problem out = problem;
    out.goal = Condition{};
    size_t soft = 0;
    for (const Condition& c : conjuncts(problem.goal)) {
        if (!is_soft(c)) {
            out.goal.children.push_back(c);
            continue;
        }
        const bool hard = std::find(enforced.begin(), enforced.end(), soft++) != enforced.end();
        out.goal.children.push_back(resolve(c, hard));
    }
    out.constraints = resolve(problem.constraints, false);
    // Search sees no violations (is-violated as 0); the validator counts them
    // on the original problem, and that count decides between plans.
    if (out.metric) out.metric->expression = validation::with_violations(out.metric->expression, {});
    return out;
}

}  // namespace plansim::planner
