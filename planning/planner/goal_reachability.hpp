// Which of a problem's goals the initial state can still reach, each on its
// own, with deletes, negative conditions and numeric conditions ignored: the
// first step of oversubscription planning (drop what no plan can achieve,
// then plan for the rest). The relaxation only over-approximates what can be
// reached, so a goal judged unreachable is unreachable in truth; goals judged
// reachable may still be unachievable together, which only a plan decides.
#pragma once

#include <vector>

#include "planning/pddl/ast.hpp"

namespace plansim::planner {

// One verdict per entry of `goals`, for `problem` with its goal replaced by
// them. Throws what grounding throws (grounding::UnsupportedFeature).
std::vector<bool> relaxed_reachable(const pddl::Domain& domain, const pddl::Problem& problem,
                                    const std::vector<pddl::Condition>& goals);

}  // namespace plansim::planner
