// PDDL 2.2 derived predicates in a state: the facts their rules give, as the
// least fixpoint stratum by stratum, so that a predicate read under a negation
// is complete before any rule reads it (stratified semantics, as VAL and Fast
// Downward apply them). The validator closes each state of a plan with it and
// the knowledge base answers derived facts through it.
#pragma once

#include <set>
#include <vector>

#include "planning/pddl/ast.hpp"
#include "planning/state/state.hpp"

namespace plansim::state {

class Axioms {
public:
    // Throws std::invalid_argument when the rules are not stratifiable (a
    // derived predicate depends on its own negation). `evaluator` judges the
    // rule bodies and must outlive this object.
    Axioms(const pddl::Domain& domain, const Evaluator& evaluator);

    bool empty() const { return strata_.empty(); }

    // Replaces the derived facts of `s` by those its other facts give.
    void close(State& s) const;

private:
    const Evaluator& ev_;
    std::set<pddl::Name> derived_;
    std::vector<std::vector<const pddl::DerivedPredicate*>> strata_;
};

}  // namespace plansim::state
