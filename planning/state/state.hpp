// A moment of a planning task — the facts that hold and the values of the
// fluents — and the evaluation of the lifted model (conditions, expressions,
// effects) against it. The validator, the knowledge base and the dispatcher
// all judge conditions and apply effects through this one module, so they
// cannot disagree about what PDDL means.
#pragma once

#include <functional>
#include <map>
#include <optional>
#include <set>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "planning/pddl/ast.hpp"

namespace plansim::state {

// Closed world for facts; a fluent absent from `fluents` is undefined.
struct State {
    std::set<pddl::Atom> facts;
    std::map<pddl::Atom, double> fluents;

    bool holds(const pddl::Atom& ground) const { return facts.count(ground) != 0; }
    std::optional<double> value(const pddl::Atom& head) const;
    bool operator==(const State&) const = default;
};

using Bindings = std::map<pddl::Name, pddl::Name>;  // "?var" -> object

struct NumericUpdate {
    pddl::Atom fluent;
    pddl::AssignOp op = pddl::AssignOp::Assign;
    double value = 0.0;  // the right-hand side, already evaluated in the pre-state
    bool operator==(const NumericUpdate&) const = default;
};

// What one happening does, computed against the state before it (all effects
// of a happening read the same pre-state, as PDDL 2.1 requires).
struct Changes {
    std::vector<pddl::Atom> deletes;
    std::vector<pddl::Atom> adds;
    std::vector<NumericUpdate> numeric;

    bool empty() const { return deletes.empty() && adds.empty() && numeric.empty(); }
    void append(const Changes& other);
};

// Applies deletes, then adds (an atom both deleted and added ends up true, as
// in PDDL 2.1 and VAL), then numeric updates in order. Throws EvalError when an
// update reads an undefined fluent.
void apply(const Changes& changes, State& state);

// An expression that cannot be evaluated: an undefined fluent, a division by
// zero, an unbound variable.
class EvalError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

// Which part of a durative action is being judged. The conditions and effects
// under a Timed node take part only in their own phase.
struct Phase {
    std::optional<pddl::TimeSpec> time;  // none: a plain action, goal or query
    std::optional<double> duration;      // the value of ?duration, when known
    const State* start_state = nullptr;  // for (when (at start c) (at end e)) at the end
};

// What computing an effect read, for a caller that must know (the validator's
// mutual-exclusion check): the conditions of the conditional effects that
// contributed changes, and the right-hand side of each numeric update, each
// with the bindings it was read under. expressions[i] belongs to numeric[i] of
// the Changes computed with it.
struct EffectReads {
    std::vector<std::pair<const pddl::Condition*, Bindings>> conditions;
    std::vector<std::pair<const pddl::NumericExpr*, Bindings>> expressions;
};

class Evaluator {
public:
    // `objects` is the universe for quantifiers: the problem's objects and the
    // domain's constants. Both must outlive the evaluator.
    //
    // `comparison_tolerance` > 0 judges numeric comparisons as VAL does, so
    // that rounding in fluent arithmetic does not flip them: with d = lhs - rhs
    // and t the tolerance, (> d -t), (>= d -t), (< d t), (<= d t), (= |d| t).
    // VAL uses 0.0001. The default, 0, compares exactly.
    Evaluator(const pddl::Domain& domain, const std::vector<pddl::TypedName>& objects,
              double comparison_tolerance = 0.0);

    bool holds(const pddl::Condition& c, const State& s, const Bindings& b, const Phase& phase = {}) const;

    // The first part of `c` that is false in `s`, printed as PDDL; empty when `c` holds.
    std::string first_failure(const pddl::Condition& c, const State& s, const Bindings& b,
                              const Phase& phase = {}) const;

    // Throws EvalError when the expression cannot be evaluated.
    double value(const pddl::NumericExpr& e, const State& s, const Bindings& b,
                 const Phase& phase = {}) const;

    // `reads`, when given, receives what the effect read (see EffectReads).
    Changes effects(const pddl::Effect& e, const State& pre, const Bindings& b, const Phase& phase = {},
                    EffectReads* reads = nullptr) const;

    pddl::Atom ground(const pddl::Atom& a, const Bindings& b) const;
    std::vector<pddl::Name> objects_of_type(const std::vector<pddl::Name>& types) const;
    // Calls `visit` with `b` extended by each binding of `vars` to objects of
    // their types, until it returns false.
    void each_binding(const std::vector<pddl::TypedName>& vars, const Bindings& b,
                      const std::function<bool(const Bindings&)>& visit) const;

private:
    enum class Mode { OwnPhase, EachAtItsTime };
    bool holds(const pddl::Condition& c, const State& s, const Bindings& b, const Phase& phase,
               Mode mode) const;
    bool holds_quantified(const pddl::Condition& c, const State& s, const Bindings& b, const Phase& phase,
                          Mode mode) const;
    void collect_effects(const pddl::Effect& e, const State& pre, const Bindings& b, const Phase& phase,
                         Changes& out, EffectReads* reads) const;
    void collect_when(const pddl::Effect& e, const State& pre, const Bindings& b, const Phase& phase,
                      Changes& out, EffectReads* reads) const;
    template <class Visit>
    bool for_each_binding(const std::vector<pddl::TypedName>& vars, const Bindings& b, Visit&& visit) const;
    pddl::Name resolve(const pddl::Term& t, const Bindings& b) const;

    const pddl::Domain& domain_;
    const std::vector<pddl::TypedName>& objects_;
    double comparison_tolerance_ = 0.0;
};

// The universe of a problem: its objects followed by the domain's constants.
std::vector<pddl::TypedName> universe(const pddl::Domain& domain, const pddl::Problem& problem);

// The initial state of a problem (facts and fluents; timed literals not applied).
State initial_state(const pddl::Problem& problem);

}  // namespace plansim::state
