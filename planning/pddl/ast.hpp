// The typed PDDL model (2.1, with PDDL 2.2 derived predicates and PDDL 3
// preferences and constraints): what the parser produces, the printer writes,
// and the knowledge base, validator and planner read.
//
// Value types throughout (trees hold their children in std::vector), so a
// model can be copied, compared with == (the round-trip tests rely on it) and
// handed to another thread without sharing. All names are lower case: PDDL is
// case-insensitive and the parser folds names once, here, so that nothing
// downstream compares names case-blind.
#pragma once

#include <map>
#include <optional>
#include <string>
#include <vector>

namespace plansim::pddl {

using Name = std::string;

struct SourceLocation {
    std::string file;
    int line = 0;
    int column = 0;
    bool operator==(const SourceLocation&) const = default;
};

// A variable ("?x", stored with its '?') or an object/constant name.
struct Term {
    Name name;
    bool is_variable() const { return !name.empty() && name.front() == '?'; }
    auto operator<=>(const Term&) const = default;
};

// A name with its type; `types` has one entry, or several for (either a b).
// For an object or constant, several entries mean it belongs to each of them:
// IPC problems declare one object twice ("kiln0 - kiln8 kiln0 - kiln20", tms)
// and the reference tools let it fill slots of either type; the parser merges
// such declarations into one TypedName.
struct TypedName {
    Name name;
    std::vector<Name> types{"object"};
    bool operator==(const TypedName&) const = default;
};

// (predicate t1 ... tn), or a fluent head (function t1 ... tn).
struct Atom {
    Name name;
    std::vector<Term> args;
    auto operator<=>(const Atom&) const = default;  // ordered: ground atoms key sets and maps
};

struct NumericExpr {
    enum class Kind {
        Number,    // value
        Fluent,    // head: a function applied to terms (total-time is one too)
        Duration,  // ?duration
        Add,
        Subtract,
        Multiply,
        Divide,      // children: two operands
        Negate,      // children: one operand
        IsViolated,  // head.name: a preference; how often it is violated (PDDL 3 metrics)
    };
    Kind kind = Kind::Number;
    double value = 0.0;
    Atom head;
    std::vector<NumericExpr> children;

    static NumericExpr number(double v) { return {Kind::Number, v, {}, {}}; }
    static NumericExpr fluent(Atom a) { return {Kind::Fluent, 0.0, std::move(a), {}}; }
    bool operator==(const NumericExpr&) const = default;
};

enum class Comparison { Less, LessEqual, Equal, GreaterEqual, Greater };

// When, within a durative action, a condition is checked or an effect happens.
enum class TimeSpec { AtStart, OverAll, AtEnd };

// A goal description. Durative actions put their conditions under Timed nodes;
// everywhere else no Timed node appears.
struct Condition {
    enum class Kind {
        And,
        Or,
        Not,
        Imply,  // children (Imply: antecedent, consequent)
        Exists,
        Forall,    // variables, children: one body
        Atom,      // atom
        Equality,  // atom.args: the two terms of (= t1 t2)
        Compare,   // comparison over the two expressions
        Timed,     // time, children: one body; in constraints only `at end`
        // PDDL 3. A preference is soft: the plan may violate it at a cost
        // (is-violated in the metric). `preference` is its name, empty when
        // unnamed; children: one body.
        Preference,
        // PDDL 3 state-trajectory constraints (:constraints), over the states
        // a plan passes through; children: one body, two for SometimeAfter,
        // SometimeBefore and AlwaysWithin; `bounds` the times they take.
        Always,
        Sometime,
        Within,  // bounds: deadline
        AtMostOnce,
        SometimeAfter,
        SometimeBefore,
        AlwaysWithin,  // bounds: delay
        HoldDuring,    // bounds: from, to
        HoldAfter,     // bounds: from
    };
    Kind kind = Kind::And;  // an empty And is the trivially true condition
    pddl::Atom atom;
    Name preference;
    std::vector<double> bounds;
    Comparison comparison = Comparison::Equal;
    std::vector<NumericExpr> operands;  // Compare: lhs, rhs
    std::vector<TypedName> variables;
    TimeSpec time = TimeSpec::AtStart;
    std::vector<Condition> children;

    bool is_true() const { return kind == Kind::And && children.empty(); }
    bool operator==(const Condition&) const = default;
};

enum class AssignOp { Assign, Increase, Decrease, ScaleUp, ScaleDown };

struct Effect {
    enum class Kind {
        And,      // children
        Add,      // atom
        Delete,   // atom
        Forall,   // variables, children: one body
        When,     // condition, children: one body
        Numeric,  // op applied to fluent `target` with `value`
        Timed,    // time (AtStart or AtEnd), children: one body
    };
    Kind kind = Kind::And;  // an empty And is no effect
    Atom atom;
    std::vector<TypedName> variables;
    std::vector<Condition> condition;  // When: exactly one
    AssignOp op = AssignOp::Assign;
    Atom target;
    std::vector<NumericExpr> value;  // Numeric: exactly one
    TimeSpec time = TimeSpec::AtStart;
    std::vector<Effect> children;

    bool operator==(const Effect&) const = default;
};

// One constraint on ?duration: (op ?duration value), optionally at start/at end.
struct DurationConstraint {
    Comparison comparison = Comparison::Equal;
    NumericExpr value;
    std::optional<TimeSpec> time;
    bool operator==(const DurationConstraint&) const = default;
};

struct PredicateDecl {
    Name name;
    std::vector<TypedName> parameters;
    bool operator==(const PredicateDecl&) const = default;
};

struct FunctionDecl {
    Name name;
    std::vector<TypedName> parameters;
    Name type = "number";
    bool operator==(const FunctionDecl&) const = default;
};

// The first PDDL 3 construct in `c`, as a message names it ("preference
// p1", "constraint (always ...)"), or "" when there is none: what a component
// that does not handle them refuses by name.
std::string first_pddl3_construct(const Condition& c);

// "always", "within"...: the keyword of a PDDL 3 constraint operator, or
// nullptr for any other kind.
const char* modal_keyword(Condition::Kind k);

// (:derived (reachable ?a ?b) body), PDDL 2.2: the predicate holds exactly
// when some rule's body does (least fixpoint, by strata of negation). The
// predicate is declared in :predicates; no action may change it.
struct DerivedPredicate {
    Name predicate;
    std::vector<TypedName> parameters;
    Condition body;
    SourceLocation location;
    bool operator==(const DerivedPredicate& o) const {
        return predicate == o.predicate && parameters == o.parameters && body == o.body;
    }
};

struct Action {
    Name name;
    std::vector<TypedName> parameters;
    Condition precondition;
    Effect effect;
    SourceLocation location;
    bool operator==(const Action& o) const {
        return name == o.name && parameters == o.parameters && precondition == o.precondition &&
               effect == o.effect;
    }
};

struct DurativeAction {
    Name name;
    std::vector<TypedName> parameters;
    std::vector<DurationConstraint> duration;  // all must hold
    Condition condition;                       // Timed nodes under And/Forall
    Effect effect;                             // Timed nodes under And/Forall/When
    SourceLocation location;
    bool operator==(const DurativeAction& o) const {
        return name == o.name && parameters == o.parameters && duration == o.duration &&
               condition == o.condition && effect == o.effect;
    }
};

struct TypeDecl {
    Name name;
    std::vector<Name> supertypes{"object"};
    bool operator==(const TypeDecl&) const = default;
};

struct Domain {
    Name name;
    std::vector<Name> requirements;  // without the leading ':'
    std::vector<TypeDecl> types;     // in declaration order, "object" not listed
    std::vector<TypedName> constants;
    std::vector<PredicateDecl> predicates;
    std::vector<FunctionDecl> functions;
    std::vector<Action> actions;
    std::vector<DurativeAction> durative_actions;
    std::vector<DerivedPredicate> derived;
    Condition constraints;  // PDDL 3 :constraints; true when absent
    std::string file;

    const TypeDecl* find_type(const Name& n) const;
    const PredicateDecl* find_predicate(const Name& n) const;
    const FunctionDecl* find_function(const Name& n) const;
    const Action* find_action(const Name& n) const;
    const DurativeAction* find_durative_action(const Name& n) const;
    const TypedName* find_constant(const Name& n) const;
    bool has_requirement(const Name& r) const;
    bool is_derived(const Name& predicate) const;

    // True when `type` is `ancestor` or one of its (transitive) subtypes.
    bool is_subtype(const Name& type, const Name& ancestor) const;
    // True when an object of types `object_types` may fill a slot of types `slot_types`
    // (either-lists on both sides): when one of the object's types is a subtype of
    // one of the slot's.
    bool fits(const std::vector<Name>& object_types, const std::vector<Name>& slot_types) const;

    bool operator==(const Domain& o) const {
        return name == o.name && requirements == o.requirements && types == o.types &&
               constants == o.constants && predicates == o.predicates && functions == o.functions &&
               actions == o.actions && durative_actions == o.durative_actions && derived == o.derived &&
               constraints == o.constraints;
    }
};

// The stratum of each derived predicate (PDDL 2.2): a rule's head sits at
// least as high as what its body reads, and above what it reads negated, so
// that a predicate read under a negation is complete before any rule reads
// it. Throws std::invalid_argument when the rules are not stratifiable (a
// derived predicate depends on its own negation).
std::map<Name, size_t> derived_strata(const Domain& d);

// (= (f o1 o2) 3.5) in :init.
struct FluentValue {
    Atom head;
    double value = 0.0;
    bool operator==(const FluentValue&) const = default;
};

// (at 10.5 (p o)) or (at 10.5 (not (p o))) in :init.
struct TimedLiteral {
    double time = 0.0;
    Atom atom;
    bool positive = true;
    bool operator==(const TimedLiteral&) const = default;
};

struct Metric {
    bool minimize = true;
    NumericExpr expression;
    bool operator==(const Metric&) const = default;
};

struct Problem {
    Name name;
    Name domain_name;
    std::vector<Name> requirements;
    std::vector<TypedName> objects;
    std::vector<Atom> init;  // ground facts true initially
    std::vector<FluentValue> init_fluents;
    std::vector<TimedLiteral> timed_literals;
    Condition goal;
    Condition constraints;  // PDDL 3 :constraints; true when absent
    std::optional<Metric> metric;
    std::string file;

    const TypedName* find_object(const Name& n) const;

    bool operator==(const Problem& o) const {
        return name == o.name && domain_name == o.domain_name && requirements == o.requirements &&
               objects == o.objects && init == o.init && init_fluents == o.init_fluents &&
               timed_literals == o.timed_literals && goal == o.goal && constraints == o.constraints &&
               metric == o.metric;
    }
};

}  // namespace plansim::pddl
