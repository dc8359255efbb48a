// One plan step bound to its operator: the conditions to check and the effects
// to apply at each of its time points. A plain (instantaneous) action has its
// precondition at start and its effect at end, as an action interface applies
// the effects of an action once it has succeeded.
#pragma once

#include <set>
#include <string>

#include "planning/pddl/ast.hpp"
#include "planning/plan/plan.hpp"
#include "planning/state/state.hpp"

namespace plansim::mission {

// What a condition or effect at one time point touches, ground.
struct Footprint {
    std::set<pddl::Atom> need_true, need_false;  // literals it requires
    std::set<pddl::Atom> adds, deletes;
    std::set<pddl::Atom> reads, writes;  // fluents (and atoms under or/imply/quantifiers)
};

class GroundAction {
public:
    // Throws std::invalid_argument naming the step when its operator is
    // unknown or its arguments do not fit the parameters.
    GroundAction(const pddl::Domain& domain, const plan::PlanStep& step);

    const std::string& text() const { return text_; }
    const pddl::Name& op() const { return op_; }
    const state::Bindings& bindings() const { return bindings_; }
    const std::vector<pddl::Name>& arguments() const { return arguments_; }
    bool durative() const { return durative_ != nullptr; }
    double duration() const { return duration_; }

    // The first false condition of time point `t` ("(robot_at kenny wp1)"), or "" if all hold.
    std::string first_false(const state::Evaluator& evaluator, const state::State& s, pddl::TimeSpec t) const;
    // The effects of time point `t` (over-all has none), computed in `s`.
    // `start_state` is the state at the action's start, for (when (at start c) (at end e)).
    state::Changes effects(const state::Evaluator& evaluator, const state::State& s, pddl::TimeSpec t,
                           const state::State* start_state = nullptr) const;
    // What time point `t` needs and does, for the plan graph; `changes` are
    // its effects as they happened.
    Footprint footprint(pddl::TimeSpec t, const state::Changes& changes) const;

private:
    const pddl::Condition* condition(pddl::TimeSpec t) const;
    state::Phase phase(pddl::TimeSpec t, const state::State* start_state = nullptr) const;

    const pddl::DurativeAction* durative_ = nullptr;
    const pddl::Action* plain_ = nullptr;
    pddl::Name op_;
    state::Bindings bindings_;
    std::vector<pddl::Name> arguments_;
    double duration_ = 0;
    std::string text_;
};

}  // namespace plansim::mission
