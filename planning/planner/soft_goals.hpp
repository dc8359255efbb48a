// PDDL 3 preferences for the planner, in OPTIC's spirit: a plan for the hard
// part first (every preference dropped: a soft goal may be left unmet, a soft
// precondition never blocks an action), then soft goals made hard one at a
// time, keeping each that a plan with a better metric can meet. Plans are
// always judged against the original problem, so the metric counts every
// violation (is-violated).
#pragma once

#include <cstddef>
#include <vector>

#include "planning/pddl/ast.hpp"

namespace plansim::planner {

// True when the domain or problem has a preference anywhere.
bool has_preferences(const pddl::Domain& domain, const pddl::Problem& problem);

// The domain with the preferences of its preconditions and constraints dropped.
pddl::Domain without_preferences(const pddl::Domain& domain);

// The goal conjuncts that hold a preference (a soft goal, perhaps under forall).
std::vector<pddl::Condition> soft_goals(const pddl::Problem& problem);

// The problem with its preferences dropped, except that the soft goals at
// `enforced` (indices into soft_goals()) become hard goals.
pddl::Problem with_soft_goals(const pddl::Problem& problem, const std::vector<size_t>& enforced);

}  // namespace plansim::planner
