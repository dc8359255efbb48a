// Derived predicates for the planner: each atom of a non-recursive derived
// predicate is replaced, before grounding, by the disjunction of its rules'
// bodies (the rule's parameters bound to the atom's arguments, its own
// quantified variables renamed apart). The conditions then say what the
// predicate means in base facts, so grounding, search and the relaxed graph
// see through it exactly, with no axiom evaluation per state. Recursive rules
// (a predicate that reaches itself, as a transitive closure) have no finite
// unfolding: they are refused by name (UnsupportedFeature).
#pragma once

#include "planning/pddl/ast.hpp"

namespace plansim::grounding {

// The domain with no derived atom left in a condition and no :derived rule;
// throws UnsupportedFeature for a recursive derived predicate.
pddl::Domain unfold_derived(const pddl::Domain& domain);

// A condition (a goal) of `domain` with its derived atoms unfolded.
pddl::Condition unfold_derived(const pddl::Domain& domain, const pddl::Condition& condition);

}  // namespace plansim::grounding
