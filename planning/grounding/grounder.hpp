// Translation from the lifted PDDL model to a ground Task: reachability
// analysis over a relaxed planning graph decides which actions exist at all,
// then each reachable action is instantiated with its static parts folded away.
#pragma once

#include <stdexcept>
#include <string>

#include "planning/grounding/task.hpp"
#include "planning/pddl/ast.hpp"

namespace plansim::grounding {

// A model the planner cannot handle, naming the feature (e.g. "conditional
// effect whose condition and effect are at different times").
class UnsupportedFeature : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

struct GroundingStats {
    size_t reachable_facts = 0;
    size_t actions = 0;
    size_t pruned_static = 0;  // instantiations dropped because a static part is false
    int rounds = 0;            // relaxed-reachability iterations
    double seconds = 0.0;
};

// Throws UnsupportedFeature. A goal that is statically false gives a Task whose
// goal contains a fact no action adds (search then proves it unsolvable).
Task ground(const pddl::Domain& domain, const pddl::Problem& problem, GroundingStats* stats = nullptr);

}  // namespace plansim::grounding
