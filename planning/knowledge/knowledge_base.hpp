// The knowledge base of a mission: the ROSPlan knowledge-base services
// (rosplan_knowledge_base) as a C++ API over the typed PDDL model.
//
// It holds one domain (fixed for its lifetime) and the changing part of a
// problem: instances, facts, fluent values, timed initial literals, goals and
// the metric. Unlike ROSPlan, which stores whatever it is sent, every update is
// checked against the domain first; an update that fails throws a
// KnowledgeError and changes nothing, and a batch applies all or nothing.
//
// Thread-safety: any number of readers (the HTTP thread) and writers (the
// mission thread) may call it at once. Readers get copies. Observers are told
// of each applied change after it is visible to readers, in order; an observer
// may read the knowledge base but must not update it or (un)subscribe.
#pragma once

#include <cstdint>
#include <functional>
#include <map>
#include <mutex>
#include <optional>
#include <shared_mutex>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "planning/pddl/ast.hpp"
#include "planning/state/state.hpp"

namespace plansim::knowledge {

using pddl::Name;

// The one error of the knowledge base; code() lets the web API pick a status
// and an error code without parsing the message.
class KnowledgeError : public std::runtime_error {
public:
    enum class Code {
        // PDDL text the parser rejected, for any reason (syntax, an unknown
        // name, a wrong type...); the message is the parser's, "item:LINE:COL: ...".
        Pddl,
        UnknownType,
        UnknownPredicate,
        UnknownFunction,
        UnknownOperator,
        UnknownObject,
        WrongArity,
        WrongType,  // an object of the wrong type for its slot
        DuplicateInstance,
        NotGround,  // a variable where an object is required
        Invalid,    // anything else: bad name, non-finite number, undefined fluent...
    };
    KnowledgeError(Code code, const std::string& message) : std::runtime_error(message), code_(code) {}
    Code code() const { return code_; }

private:
    Code code_;
};

// "unknown_predicate", ...: stable identifiers for error codes in JSON.
std::string_view code_name(KnowledgeError::Code code);

// --- Answers of the domain services ---------------------------------------

struct TypeInfo {  // GetDomainTypeService: a type and its direct supertypes
    Name name;
    std::vector<Name> supertypes;
    bool operator==(const TypeInfo&) const = default;
};

// The conditions of one time point of an operator, split as ROSPlan's
// DomainOperator message splits them, plus the parts ROSPlan drops.
struct ConditionSet {
    std::vector<pddl::Atom> positive;          // simple conditions
    std::vector<pddl::Atom> negative;          // (not (p ...))
    std::vector<pddl::Condition> comparisons;  // numeric comparisons
    std::vector<pddl::Condition> other;        // or, imply, quantifiers, equality
    bool empty() const {
        return positive.empty() && negative.empty() && comparisons.empty() && other.empty();
    }
};

struct EffectSet {
    std::vector<pddl::Atom> add;
    std::vector<pddl::Atom> del;
    std::vector<pddl::Effect> numeric;  // assign/increase/decrease/scale-up/scale-down
    std::vector<pddl::Effect> other;    // forall and when effects, whole
    bool empty() const { return add.empty() && del.empty() && numeric.empty() && other.empty(); }
};

// GetDomainOperatorDetailsService. A plain (instantaneous) action reports its
// precondition as at start and its effect as at end: the effects of an action
// are applied once it has succeeded, as an action interface does.
struct OperatorDetails {
    Name name;
    std::vector<pddl::TypedName> parameters;
    bool durative = false;
    std::vector<pddl::DurationConstraint> duration;
    ConditionSet at_start_conditions, over_all_conditions, at_end_conditions;
    EffectSet at_start_effects, at_end_effects;
};

// KnowledgeQueryService: results[i] says whether items[i] holds.
struct QueryResult {
    bool all_true = true;
    std::vector<bool> results;
    std::vector<pddl::Condition> false_items;
};

// --- Updates and the change log -------------------------------------------

// One update of KnowledgeUpdateService(Array). Build it with the factories.
struct Update {
    enum class Kind {
        AddInstance,
        RemoveInstance,
        AddFact,
        RemoveFact,
        SetFluent,
        RemoveFluent,
        AddGoal,
        RemoveGoal,
        SetMetric,
        RemoveMetric,
        AddTimedLiteral,
        RemoveTimedLiteral,
        ClearFacts,  // facts, fluents and timed literals
        ClearGoals,
        ClearAll,  // everything but the domain: ROSPlan's clear service
    };
    Kind kind = Kind::AddFact;
    pddl::TypedName instance;                    // instances (types used when adding)
    pddl::Atom atom;                             // a fact, or a fluent's head
    pddl::AssignOp op = pddl::AssignOp::Assign;  // SetFluent
    double value = 0.0;                          // SetFluent
    pddl::Condition goal;                        // goals (an And adds/removes each conjunct)
    pddl::Metric metric;                         // SetMetric
    pddl::TimedLiteral timed;                    // timed literals

    static Update add_instance(Name name, Name type);
    static Update remove_instance(Name name);
    static Update add_fact(pddl::Atom fact);
    static Update remove_fact(pddl::Atom fact);
    static Update set_fluent(pddl::Atom head, double value, pddl::AssignOp op = pddl::AssignOp::Assign);
    static Update remove_fluent(pddl::Atom head);
    static Update add_goal(pddl::Condition goal);
    static Update remove_goal(pddl::Condition goal);
    static Update set_metric(pddl::Metric metric);
    static Update remove_metric();
    static Update add_timed_literal(pddl::TimedLiteral til);
    static Update remove_timed_literal(pddl::TimedLiteral til);
    static Update clear_facts();
    static Update clear_goals();
    static Update clear_all();
};

// One change the knowledge base made; an update yields zero (adding a fact that
// holds already) or more (removing an instance) of them.
struct Change {
    enum class Kind {
        InstanceAdded,
        InstanceRemoved,
        FactAdded,
        FactRemoved,
        FluentSet,
        FluentRemoved,
        GoalAdded,
        GoalRemoved,
        MetricSet,
        MetricRemoved,
        TimedLiteralAdded,
        TimedLiteralRemoved,
    };
    Kind kind = Kind::FactAdded;
    pddl::TypedName instance;    // instances
    pddl::Atom atom;             // facts, fluents (head)
    double value = 0.0;          // FluentSet: the new value
    pddl::Condition goal;        // goals
    pddl::Metric metric;         // MetricSet
    pddl::TimedLiteral timed;    // timed literals
    std::uint64_t revision = 0;  // the knowledge base's revision once this change is made

    // One line for logs, the HUD and events: "fact added (robot_at kenny wp1)".
    std::string describe() const;
};

std::string_view kind_name(Change::Kind kind);  // "fact_added", ...

// --- The knowledge base ----------------------------------------------------

namespace detail {
// The changeable part of a knowledge base; its helpers in the .cpp take it.
struct Model {
    Name problem_name = "problem";
    std::vector<Name> requirements;
    std::vector<pddl::TypedName> objects;  // declaration order; domain constants not listed
    std::map<Name, size_t> object_index;   // name -> position in objects
    state::State state;
    std::vector<pddl::Condition> goals;  // conjuncts, in order
    std::optional<pddl::Metric> metric;
    std::vector<pddl::TimedLiteral> timed;
    pddl::Condition constraints;  // the loaded problem's PDDL 3 :constraints, kept for planning
    std::uint64_t revision = 0;
};
}  // namespace detail

class KnowledgeBase {
public:
    using Observer = std::function<void(const Change&)>;

    // Loads the problem's objects, init, timed literals, goal and metric,
    // checked as updates are (a KnowledgeError when one does not fit).
    KnowledgeBase(pddl::Domain domain, const pddl::Problem& problem);
    explicit KnowledgeBase(pddl::Domain domain);

    KnowledgeBase(const KnowledgeBase&) = delete;
    KnowledgeBase& operator=(const KnowledgeBase&) = delete;

    // Domain services. The domain never changes, so a reference is safe.
    const pddl::Domain& domain() const { return domain_; }
    std::string domain_name() const { return domain_.name; }
    std::vector<TypeInfo> types() const;
    std::vector<pddl::PredicateDecl> predicates() const { return domain_.predicates; }
    pddl::PredicateDecl predicate_details(const Name& predicate) const;
    std::vector<pddl::FunctionDecl> functions() const { return domain_.functions; }
    std::vector<Name> operators() const;
    OperatorDetails operator_details(const Name& op) const;

    // State services.
    // The objects of `type` or a subtype, problem instances then domain constants.
    std::vector<Name> instances(const Name& type = "object") const;
    // Facts of `predicate` ("" for all) whose arguments match `args`: an empty
    // string or "_" matches anything, and missing trailing arguments do too.
    // Facts of derived predicates (domain().is_derived) are among them, as
    // their rules give them now; they are read-only: an update to one is
    // refused (KnowledgeError::Code::Invalid, saying why).
    std::vector<pddl::Atom> propositions(const Name& predicate = "",
                                         const std::vector<Name>& args = {}) const;
    // Defined fluents, selected the same way.
    std::vector<pddl::FluentValue> function_values(const Name& function = "",
                                                   const std::vector<Name>& args = {}) const;
    // Goals as conjuncts; a soft goal is a (preference NAME ...) conjunct.
    std::vector<pddl::Condition> goals() const;
    // Goals false in the current state; a soft goal is never open (it may be left unmet).
    std::vector<pddl::Condition> goals_open() const;
    std::optional<pddl::Metric> metric() const;
    std::vector<pddl::TimedLiteral> timed_knowledge() const;

    // Each item is a goal description (a fact, (not fact), a comparison, ...),
    // judged with the derived facts included.
    QueryResult query_state(const std::vector<pddl::Condition>& items) const;
    QueryResult query_state(const std::vector<std::string>& items) const;

    state::State state() const;  // the stored facts: derived ones are not stored
    // A consistent snapshot of everything above as a problem (all goals, as
    // one conjunction), for the problem generator.
    pddl::Problem problem() const;
    // Counts applied changes; equal revisions mean equal contents.
    std::uint64_t revision() const;

    // PDDL text against the domain and the current instances.
    pddl::Condition parse_condition(std::string_view text) const;
    pddl::Atom parse_fact(std::string_view text) const;

    // Updates. Each throws KnowledgeError and changes nothing when it does not
    // fit the domain; update_array applies all of `updates` or none.
    void update(const Update& u) { update_array({u}); }
    void update_array(const std::vector<Update>& updates);

    void add_instance(const Name& name, const Name& type);
    // Also removes every fact, fluent, goal, timed literal (and a metric) that mentions it.
    void remove_instance(const Name& name);
    void add_fact(const pddl::Atom& fact);
    void add_fact(std::string_view text);
    void remove_fact(const pddl::Atom& fact);
    void remove_fact(std::string_view text);
    void set_fluent(const pddl::Atom& head, double value);
    void remove_fluent(const pddl::Atom& head);
    void add_goal(const pddl::Condition& goal);
    void add_goal(std::string_view text);
    void remove_goal(const pddl::Condition& goal);
    void remove_goal(std::string_view text);
    void set_metric(const pddl::Metric& metric);
    void remove_metric();
    void add_timed_literal(const pddl::TimedLiteral& til);
    void remove_timed_literal(const pddl::TimedLiteral& til);
    void clear_facts();
    void clear_goals();
    void clear();

    // The effects of a happening, as the Evaluator computed them: deletes,
    // then adds, then numeric updates (PDDL 2.1 order), atomically.
    void apply(const state::Changes& changes);

    // The change log hook. Returns an id for unsubscribe.
    int subscribe(Observer observer);
    void unsubscribe(int id);

private:
    template <class F>
    auto read(F&& f) const {
        std::shared_lock lock(mutex_);
        return f(model_);
    }

    const pddl::Domain domain_;
    mutable std::shared_mutex mutex_;  // guards model_
    detail::Model model_;
    // Serialises writers, so that changes reach observers in the order they
    // were made; held while observers run (readers are not blocked).
    std::mutex write_mutex_;
    std::map<int, Observer> observers_;  // guarded by write_mutex_
    int next_observer_ = 1;
};

}  // namespace plansim::knowledge
