#include "server/mission/plan_monitor.hpp"

#include <algorithm>

#include "planning/knowledge/problem_generator.hpp"

namespace plansim::mission {

validation::ValidationResult validate_rest(KnowledgeWriter& knowledge, double now,
                                           const std::vector<plan::PlanStep>& remaining,
                                           const std::vector<PendingEnd>& pending,
                                           const pddl::Condition& goal) {
    knowledge::GeneratorOptions options;
    options.now = now;
    const pddl::Domain& domain = knowledge.domain();
    pddl::Problem problem = knowledge::generate_problem(domain, knowledge.kb().problem(), options);
    problem.goal = goal;

    const state::State s = knowledge.kb().state();
    for (const PendingEnd& end : pending) {
        const state::Changes changes =
            end.action->action().effects(knowledge.evaluator(), s, pddl::TimeSpec::AtEnd, &s);
        const double at = std::max(end.time - now, 0.0);
        for (const auto& d : changes.deletes) problem.timed_literals.push_back({at, d, false});
        for (const auto& a : changes.adds) problem.timed_literals.push_back({at, a, true});
        // A numeric effect has no timed-literal form: count it as done already.
        for (const auto& u : changes.numeric) {
            auto it = std::find_if(problem.init_fluents.begin(), problem.init_fluents.end(),
                                   [&](const pddl::FluentValue& f) { return f.head == u.fluent; });
            if (it == problem.init_fluents.end()) continue;
            state::State one;
            one.fluents[u.fluent] = it->value;
            state::apply(state::Changes{{}, {}, {u}}, one);
            it->value = one.fluents[u.fluent];
        }
    }
    // The Dispatcher starts a step late when what it waits for ran long, and
    // its successors as late: the rest keeps its spacing, shifted by that delay.
    double earliest = now;
    for (const plan::PlanStep& step : remaining) earliest = std::min(earliest, step.time);
    const double delay = now - earliest;
    plan::Plan rest;
    for (plan::PlanStep step : remaining) {
        step.time = std::max(step.time + delay - now, 0.0);
        rest.steps.push_back(std::move(step));
    }
    return validation::validate(domain, problem, rest);
}

}  // namespace plansim::mission
