// Hard PDDL 3 constraints the planner plans for, compiled into the lifted
// model before grounding (the monitor constructions of the PDDL 3 literature,
// in their simplest form):
//   (always φ)    φ becomes a condition of every action (at start, over all
//                 and at end of a durative one) and of the goal, so each state
//                 the plan passes through, the last included, is checked;
//   (sometime φ)  a goal (plansim-sometime-N) that an internal action, never
//                 written in the plan, reaches when φ holds.
// Under and, and forall around always. Any other operator (within,
// at-most-once, sometime-before...) throws UnsupportedFeature naming it.
// The validator judges every plan on the original constraints.
#pragma once

#include <set>

#include "planning/pddl/ast.hpp"

namespace plansim::grounding {

struct CompiledConstraints {
    pddl::Domain domain;
    pddl::Problem problem;
    std::set<pddl::Name> internal_actions;  // the monitors' actions: never in a plan
};

CompiledConstraints compile_constraints(const pddl::Domain& domain, const pddl::Problem& problem);

}  // namespace plansim::grounding
