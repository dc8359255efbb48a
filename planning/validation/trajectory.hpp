// PDDL 3 over a plan's run: state-trajectory constraints judged on the states
// it passes through, and the count of violated preferences that (is-violated
// NAME) reads in the metric. The validator feeds it; VAL's semantics: a state
// holds from its time until the next state's.
#pragma once

#include <map>
#include <string>
#include <utility>
#include <vector>

#include "planning/pddl/ast.hpp"
#include "planning/state/state.hpp"

namespace plansim::validation {

// The initial state at time 0, then the state after each happening.
using Trajectory = std::vector<std::pair<double, state::State>>;

// How many instances of each named preference the plan violates.
using Violations = std::map<pddl::Name, double>;

// Counts the preferences of a goal or precondition `c` (under and, forall and
// the durative times of `phase`) whose body is false in `s`.
void count_preferences(const state::Evaluator& ev, const pddl::Condition& c, const state::State& s,
                       const state::Bindings& b, const state::Phase& phase, Violations& out);

// Judges (:constraints ...) on `states`: returns the first hard constraint
// violated, printed, or "" when all hold; preferences among them are counted.
std::string judge_constraints(const state::Evaluator& ev, const pddl::Condition& constraints,
                              const Trajectory& states, Violations& out);

// The metric with each (is-violated NAME) replaced by its count.
pddl::NumericExpr with_violations(pddl::NumericExpr metric, const Violations& counts);

}  // namespace plansim::validation
