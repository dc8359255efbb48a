// The ground task: what the translation from PDDL hands to search, in the
// spirit of Fast Downward's SAS+ output. Facts and numeric variables are dense
// integer ids; static facts and static fluents are already compiled away;
// quantifiers are expanded and disjunctive conditions split into one ground
// action per disjunct; derived predicates stay derived, as ground axioms that
// each search state is closed under. Search and heuristics read only this.
#pragma once

#include <limits>
#include <string>
#include <vector>

#include "planning/pddl/ast.hpp"

namespace plansim::grounding {

using FactId = int;
using VarId = int;  // a numeric variable (a non-static fluent)

// A numeric expression over variable ids; static fluents are folded to numbers.
struct Expr {
    enum class Kind { Number, Var, Duration, Add, Subtract, Multiply, Divide, Negate };
    Kind kind = Kind::Number;
    double value = 0.0;
    VarId var = -1;
    std::vector<Expr> children;

    bool is_constant() const { return kind == Kind::Number; }
    // Evaluates against variable values; `duration` stands for ?duration.
    // Returns NaN on division by zero.
    double eval(const std::vector<double>& values, double duration = 0.0) const;
    void collect_vars(std::vector<VarId>& out) const;
    bool mentions_duration() const;
};

struct NumericCondition {
    pddl::Comparison comparison = pddl::Comparison::Equal;
    Expr lhs, rhs;
    bool holds(const std::vector<double>& values, double duration = 0.0) const;
};

struct NumericEffect {
    VarId var = -1;
    pddl::AssignOp op = pddl::AssignOp::Assign;
    Expr value;
};

// A conjunction of literals and numeric comparisons.
struct ConditionSet {
    std::vector<FactId> positive;
    std::vector<FactId> negative;
    std::vector<NumericCondition> numeric;
    bool empty() const { return positive.empty() && negative.empty() && numeric.empty(); }
};

struct ConditionalEffect {
    ConditionSet condition;  // judged in the pre-state of the happening
    std::vector<FactId> adds, deletes;
    std::vector<NumericEffect> numeric;
};

struct EffectSet {
    std::vector<FactId> adds, deletes;
    std::vector<NumericEffect> numeric;
    std::vector<ConditionalEffect> conditional;
    bool empty() const { return adds.empty() && deletes.empty() && numeric.empty() && conditional.empty(); }
};

struct DurationBound {
    Expr min;  // ?duration >= min
    Expr max;  // ?duration <= max (Number +inf when unbounded)
};

struct GroundAction {
    std::string schema;             // the PDDL operator's name
    std::vector<std::string> args;  // its objects
    bool durative = false;
    ConditionSet at_start, over_all, at_end;  // instantaneous actions use at_start only
    EffectSet start_effects, end_effects;     // instantaneous actions use start_effects only
    DurationBound duration;
    // True when an effect reads ?duration: the duration is then fixed when the
    // action starts rather than left to the scheduler.
    bool effects_use_duration = false;
    // Every fact the PDDL condition mentions at start, over all and at end,
    // also where grounding decided the literal away (an implication whose
    // antecedent is statically false). The reference validator counts all of
    // them as read when it judges whether two happenings interfere, so the
    // scheduler must as well.
    std::vector<FactId> start_reads, invariant_reads, end_reads;
    // Compiled in by the grounder (a disjunctive goal's achiever); never printed in a plan.
    bool internal = false;

    std::string text() const;  // "(schema arg1 arg2)"
};

// A ground PDDL 2.2 rule: `head` holds in a state where `body` does. No
// effect touches a derived fact; a state's derived facts are exactly what
// its axioms give, least fixpoint layer by layer (temporal::AxiomEvaluator).
struct Axiom {
    FactId head = -1;
    ConditionSet body;
    int layer = 0;  // a derived fact the body reads negated is of a lower layer
};

struct TimedLiteral {
    double time = 0.0;
    FactId fact = -1;
    bool positive = true;
};

struct Metric {
    bool minimize = true;
    Expr expression;  // total-time appears as the variable total_time_var
    bool uses_total_time = false;
};

struct Task {
    std::vector<pddl::Atom> facts;       // FactId -> atom
    std::vector<pddl::Atom> variables;   // VarId -> fluent head
    std::vector<FactId> initial_facts;   // derived facts not among them: axioms give those
    std::vector<double> initial_values;  // VarId -> value (NaN: undefined)
    std::vector<GroundAction> actions;
    std::vector<Axiom> axioms;                 // sorted by layer
    std::vector<TimedLiteral> timed_literals;  // sorted by time
    ConditionSet goal;
    Metric metric;
    bool has_metric = false;
    VarId total_time_var = -1;  // the variable standing for total-time, if any

    std::string fact_text(FactId f) const;
};

// The variables whose values can matter to what is reachable: those a
// condition, a rule or a duration reads, and those an effect on one of them reads
// (1 in the variable's place). The rest (total-cost, fuel-used) only feed
// the metric: the relaxed graph leaves them out, and a search for any plan
// may take two states that differ in them alone for one.
std::vector<char> variables_read(const Task& task);

inline constexpr double kInfinity = std::numeric_limits<double>::infinity();

}  // namespace plansim::grounding
