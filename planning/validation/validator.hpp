// The plan validator: does a timed plan, executed from a problem's initial
// state, respect the domain and reach the goals? PDDL 2.1 semantics, as the
// reference validator VAL (`Validate -t 0.001`) applies them:
//
//   - each durative action is a start and an end snap action (the end at start
//     + duration); the duration must satisfy the action's constraints, judged
//     in the state before the start (the end's own ones before the end);
//   - snap actions, instantaneous actions and timed initial literals that fall
//     within tolerance/10 of one another form one happening: their conditions
//     are judged in the state before it, their effects computed there and then
//     applied together (deletes, then adds, then numeric updates);
//   - two snap actions of one happening must not interfere: one may not add or
//     delete what the other requires, adds or deletes, nor write a fluent the
//     other reads or writes (two increases/decreases of one fluent commute);
//   - an over-all condition must hold in every state strictly inside its
//     action: after the start happening and after every happening before the
//     end one;
//   - the goals must hold in the final state;
//   - derived predicates (PDDL 2.2) hold in each state as their stratified
//     fixpoint (state::Axioms); the mutual-exclusion check sees the atoms a
//     condition reads, not the base facts a derived one rests on;
//   - PDDL 3: hard constraints are judged on the states the plan passes
//     through (validation/trajectory.hpp), and preferences of goals,
//     preconditions and constraints counted for (is-violated NAME) in the
//     metric; a preference over all of a durative action is not counted.
//
// The first failure is reported: which step (and line), which condition,
// grounded, or which goal, at what time, and why.
#pragma once

#include <cstddef>
#include <optional>
#include <string>

#include "planning/pddl/ast.hpp"
#include "planning/plan/plan.hpp"
#include "planning/state/state.hpp"

namespace plansim::validation {

struct ValidationOptions {
    // As VAL's -t: snap actions closer than tolerance/10 form one happening,
    // and a duration may miss its (= ?duration e) by less than this.
    double tolerance = 0.001;
};

struct ValidationResult {
    bool valid = false;
    // The time of the last happening of the plan's own actions (timed initial
    // literals after it do not count); also set for an invalid plan whose
    // steps could all be scheduled.
    double makespan = 0.0;
    // The problem's :metric, evaluated at the end of the plan with total-time
    // = makespan; none without a metric, or when the plan is invalid.
    std::optional<double> metric;
    // Empty when valid; otherwise one sentence naming the failure.
    std::string reason;
    std::optional<std::size_t> step;  // index into plan.steps of the step at fault
    std::optional<double> time;       // when the failure happens
    std::string action;               // the step at fault as "(name args)", if any
    std::string condition;            // the false condition or goal, grounded, if any
    state::State final_state;         // the state the plan reached (up to the failure)
};

// Never throws on a well-formed model (domain and problem as the parser gives
// them); a plan that cannot be executed at all (unknown action, wrong arity,
// unknown object or one of the wrong type, a durative action without a
// duration) is invalid, with the reason naming the step.
ValidationResult validate(const pddl::Domain& domain, const pddl::Problem& problem, const plan::Plan& plan,
                          const ValidationOptions& options = {});

}  // namespace plansim::validation
