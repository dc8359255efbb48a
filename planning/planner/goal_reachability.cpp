#include "planning/planner/goal_reachability.hpp"

#include <algorithm>
#include <map>

#include "planning/grounding/grounder.hpp"

namespace plansim::planner {
namespace {

// The facts some sequence of actions can make true, ignoring deletes, a
// durative action's end counted once its start's conditions and its own
// over-all and end conditions are reached, a derived fact once a body of its
// rules is.
std::vector<char> reachable_facts(const grounding::Task& task) {
    std::vector<char> reached(task.facts.size(), 0);
    for (grounding::FactId f : task.initial_facts) reached[f] = 1;
    for (const grounding::TimedLiteral& til : task.timed_literals)
        if (til.positive) reached[til.fact] = 1;
    auto holds = [&](const std::vector<grounding::FactId>& facts) {
        return std::all_of(facts.begin(), facts.end(), [&](grounding::FactId f) { return reached[f] != 0; });
    };
    auto add = [&](const grounding::EffectSet& e) {
        bool grew = false;
        auto set = [&](const std::vector<grounding::FactId>& facts) {
            for (grounding::FactId f : facts) grew |= !reached[f], reached[f] = 1;
        };
        set(e.adds);
        for (const grounding::ConditionalEffect& c : e.conditional)
            if (holds(c.condition.positive)) set(c.adds);
        return grew;
    };
    std::vector<char> started(task.actions.size(), 0), ended(task.actions.size(), 0);
    for (bool grew = true; grew;) {
        grew = false;
        for (std::size_t i = 0; i < task.actions.size(); ++i) {
            const grounding::GroundAction& a = task.actions[i];
            if (!started[i] && holds(a.at_start.positive)) {
                started[i] = 1;
                grew |= add(a.start_effects);
            }
            // Conditional effects may fire later, once their conditions are reached: look again.
            if (started[i] && !a.start_effects.conditional.empty()) grew |= add(a.start_effects);
            if (a.durative && started[i] && !ended[i] && holds(a.over_all.positive) &&
                holds(a.at_end.positive)) {
                ended[i] = 1;
                grew |= add(a.end_effects);
            }
            if (ended[i] && !a.end_effects.conditional.empty()) grew |= add(a.end_effects);
        }
        for (const grounding::Axiom& a : task.axioms)
            if (!reached[a.head] && holds(a.body.positive)) {
                reached[a.head] = 1;
                grew = true;
            }
    }
    return reached;
}

bool goal_reached(const grounding::Task& task, const std::vector<char>& reached) {
    return std::all_of(task.goal.positive.begin(), task.goal.positive.end(),
                       [&](grounding::FactId f) { return reached[f] != 0; });
}

pddl::Problem with_goal(const pddl::Problem& problem, std::vector<pddl::Condition> goals) {
    pddl::Problem out = problem;
    out.goal = pddl::Condition{};
    out.goal.children = std::move(goals);
    out.metric.reset();
    return out;
}

}  // namespace

std::vector<bool> relaxed_reachable(const pddl::Domain& domain, const pddl::Problem& problem,
                                    const std::vector<pddl::Condition>& goals) {
    // One grounding answers every goal that is a single fact (the usual case,
    // and the one that matters for hundreds of goals); a compound goal is
    // grounded on its own.
    const grounding::Task all = grounding::ground(domain, with_goal(problem, goals));
    const std::vector<char> reached = reachable_facts(all);
    std::map<pddl::Atom, grounding::FactId> fact_of;
    for (std::size_t f = 0; f < all.facts.size(); ++f) fact_of.emplace(all.facts[f], static_cast<int>(f));
    std::vector<bool> out;
    for (const pddl::Condition& goal : goals) {
        if (goal.kind == pddl::Condition::Kind::Atom) {
            const auto it = fact_of.find(goal.atom);
            // Grounding compiles static facts away: such a goal holds from the start or never.
            out.push_back(it != fact_of.end() ? reached[it->second] != 0
                                              : std::find(problem.init.begin(), problem.init.end(),
                                                          goal.atom) != problem.init.end());
            continue;
        }
        const grounding::Task one = grounding::ground(domain, with_goal(problem, {goal}));
        out.push_back(goal_reached(one, reachable_facts(one)));
    }
    return out;
}

}  // namespace plansim::planner
