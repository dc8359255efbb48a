#include "planning/knowledge/knowledge_base.hpp"

#include <algorithm>

#include "planning/knowledge/model_update.hpp"
#include "planning/pddl/error.hpp"
#include "planning/pddl/parser.hpp"
#include "planning/pddl/printer.hpp"
#include "planning/state/axioms.hpp"

namespace plansim::knowledge {

using pddl::Atom;
using pddl::Condition;
using pddl::Effect;
using Code = KnowledgeError::Code;

std::string_view code_name(Code code) {
    switch (code) {
        case Code::Pddl: return "pddl_error";
        case Code::UnknownType: return "unknown_type";
        case Code::UnknownPredicate: return "unknown_predicate";
        case Code::UnknownFunction: return "unknown_function";
        case Code::UnknownOperator: return "unknown_operator";
        case Code::UnknownObject: return "unknown_object";
        case Code::WrongArity: return "wrong_arity";
        case Code::WrongType: return "wrong_type";
        case Code::DuplicateInstance: return "duplicate_instance";
        case Code::NotGround: return "not_ground";
        case Code::Invalid: return "invalid";
    }
    return "invalid";
}

// --- Updates and changes ----------------------------------------------------

namespace {

Update make(Update::Kind kind) {
    Update u;
    u.kind = kind;
    return u;
}

}  // namespace

Update Update::add_instance(Name name, Name type) {
    Update u = make(Kind::AddInstance);
    u.instance = {std::move(name), {std::move(type)}};
    return u;
}
Update Update::remove_instance(Name name) {
    Update u = make(Kind::RemoveInstance);
    u.instance.name = std::move(name);
    return u;
}
Update Update::add_fact(Atom fact) {
    Update u = make(Kind::AddFact);
    u.atom = std::move(fact);
    return u;
}
Update Update::remove_fact(Atom fact) {
    Update u = make(Kind::RemoveFact);
    u.atom = std::move(fact);
    return u;
}
Update Update::set_fluent(Atom head, double value, pddl::AssignOp op) {
    Update u = make(Kind::SetFluent);
    u.atom = std::move(head);
    u.value = value;
    u.op = op;
    return u;
}
Update Update::remove_fluent(Atom head) {
    Update u = make(Kind::RemoveFluent);
    u.atom = std::move(head);
    return u;
}
Update Update::add_goal(Condition goal) {
    Update u = make(Kind::AddGoal);
    u.goal = std::move(goal);
    return u;
}
Update Update::remove_goal(Condition goal) {
    Update u = make(Kind::RemoveGoal);
    u.goal = std::move(goal);
    return u;
}
Update Update::set_metric(pddl::Metric metric) {
    Update u = make(Kind::SetMetric);
    u.metric = std::move(metric);
    return u;
}
Update Update::remove_metric() { return make(Kind::RemoveMetric); }
Update Update::add_timed_literal(pddl::TimedLiteral til) {
    Update u = make(Kind::AddTimedLiteral);
    u.timed = std::move(til);
    return u;
}
Update Update::remove_timed_literal(pddl::TimedLiteral til) {
    Update u = make(Kind::RemoveTimedLiteral);
    u.timed = std::move(til);
    return u;
}
Update Update::clear_facts() { return make(Kind::ClearFacts); }
Update Update::clear_goals() { return make(Kind::ClearGoals); }
Update Update::clear_all() { return make(Kind::ClearAll); }

std::string_view kind_name(Change::Kind kind) {
    using K = Change::Kind;
    switch (kind) {
        case K::InstanceAdded: return "instance_added";
        case K::InstanceRemoved: return "instance_removed";
        case K::FactAdded: return "fact_added";
        case K::FactRemoved: return "fact_removed";
        case K::FluentSet: return "fluent_set";
        case K::FluentRemoved: return "fluent_removed";
        case K::GoalAdded: return "goal_added";
        case K::GoalRemoved: return "goal_removed";
        case K::MetricSet: return "metric_set";
        case K::MetricRemoved: return "metric_removed";
        case K::TimedLiteralAdded: return "timed_literal_added";
        case K::TimedLiteralRemoved: return "timed_literal_removed";
    }
    return "change";
}

namespace {

std::string metric_text(const pddl::Metric& m) {
    return std::string(m.minimize ? "(minimize " : "(maximize ") + pddl::to_pddl(m.expression) + ")";
}

}  // namespace

std::string Change::describe() const {
    using K = Change::Kind;
    std::string what(kind_name(kind));
    std::replace(what.begin(), what.end(), '_', ' ');
    switch (kind) {
        case K::InstanceAdded:
        case K::InstanceRemoved:
            return what + " " + instance.name + " - " + detail::type_text(instance.types);
        case K::FactAdded:
        case K::FactRemoved:
        case K::FluentRemoved: return what + " " + pddl::to_pddl(atom);
        case K::FluentSet:
            return what + " (= " + pddl::to_pddl(atom) + " " + pddl::format_number(value) + ")";
        case K::GoalAdded:
        case K::GoalRemoved: return what + " " + pddl::to_pddl(goal);
        case K::MetricSet:
        case K::MetricRemoved: return what + " " + metric_text(metric);
        case K::TimedLiteralAdded:
        case K::TimedLiteralRemoved: return what + " " + pddl::to_pddl(timed);
    }
    return what;
}

// --- Construction -----------------------------------------------------------

namespace {

// Derived predicates must be answerable in every state: rules that negate
// themselves are refused when the knowledge base is made, not at a query.
void check_stratified(const pddl::Domain& domain) {
    const std::vector<pddl::TypedName> none;
    const state::Evaluator eval(domain, none);
    try {
        state::Axioms(domain, eval);
    } catch (const std::invalid_argument& e) {
        throw KnowledgeError(KnowledgeError::Code::Invalid, e.what());
    }
}

}  // namespace

KnowledgeBase::KnowledgeBase(pddl::Domain domain) : domain_(std::move(domain)) { check_stratified(domain_); }

KnowledgeBase::KnowledgeBase(pddl::Domain domain, const pddl::Problem& problem) : domain_(std::move(domain)) {
    check_stratified(domain_);
    model_.problem_name = problem.name;
    model_.constraints = problem.constraints;
    model_.requirements = problem.requirements;
    // The problem goes in as updates, so that it is checked exactly as later
    // updates are; the load itself is revision 0.
    std::vector<Update> load;
    for (const auto& o : problem.objects) {
        if (domain_.find_constant(o.name)) continue;  // a constant repeated as an object
        Update u = Update::add_instance(o.name, "object");
        u.instance.types = o.types;
        load.push_back(std::move(u));
    }
    for (const auto& f : problem.init) load.push_back(Update::add_fact(f));
    for (const auto& f : problem.init_fluents) load.push_back(Update::set_fluent(f.head, f.value));
    for (const auto& t : problem.timed_literals) load.push_back(Update::add_timed_literal(t));
    load.push_back(Update::add_goal(problem.goal));
    if (problem.metric) load.push_back(Update::set_metric(*problem.metric));
    std::vector<Change> ignored;
    try {
        for (const auto& u : load) detail::apply_update(domain_, model_, u, ignored);
    } catch (const KnowledgeError& e) {
        throw KnowledgeError(e.code(), "problem " + problem.name + ": " + e.what());
    }
    model_.revision = 0;
}

// --- Domain services --------------------------------------------------------

std::vector<TypeInfo> KnowledgeBase::types() const {
    std::vector<TypeInfo> out;
    for (const auto& t : domain_.types) out.push_back({t.name, t.supertypes});
    return out;
}

pddl::PredicateDecl KnowledgeBase::predicate_details(const Name& predicate) const {
    if (const auto* p = domain_.find_predicate(detail::folded(predicate))) return *p;
    throw KnowledgeError(Code::UnknownPredicate, "unknown predicate '" + predicate + "'");
}

std::vector<Name> KnowledgeBase::operators() const {
    std::vector<Name> out;
    for (const auto& a : domain_.actions) out.push_back(a.name);
    for (const auto& a : domain_.durative_actions) out.push_back(a.name);
    return out;
}

namespace {

// Sorts an operator's conditions and effects by time point.
class OperatorSplitter {
public:
    explicit OperatorSplitter(OperatorDetails& d) : d_(d) {}

    void conditions(const Condition& c, pddl::TimeSpec time) {
        using K = Condition::Kind;
        switch (c.kind) {
            case K::And:
                for (const auto& child : c.children) conditions(child, time);
                return;
            case K::Timed: return conditions(c.children.at(0), c.time);
            case K::Atom: return at(time).positive.push_back(c.atom);
            case K::Not:
                if (c.children.at(0).kind == K::Atom) return at(time).negative.push_back(c.children[0].atom);
                break;
            case K::Compare: return at(time).comparisons.push_back(c);
            default: break;
        }
        at(time).other.push_back(c);
    }

    void effects(const Effect& e, pddl::TimeSpec time) {
        using K = Effect::Kind;
        switch (e.kind) {
            case K::And:
                for (const auto& child : e.children) effects(child, time);
                return;
            case K::Timed: return effects(e.children.at(0), e.time);
            case K::Add: return at_effect(time).add.push_back(e.atom);
            case K::Delete: return at_effect(time).del.push_back(e.atom);
            case K::Numeric: return at_effect(time).numeric.push_back(e);
            default: return at_effect(time).other.push_back(e);
        }
    }

private:
    ConditionSet& at(pddl::TimeSpec t) {
        switch (t) {
            case pddl::TimeSpec::AtStart: return d_.at_start_conditions;
            case pddl::TimeSpec::OverAll: return d_.over_all_conditions;
            case pddl::TimeSpec::AtEnd: break;
        }
        return d_.at_end_conditions;
    }
    EffectSet& at_effect(pddl::TimeSpec t) {
        return t == pddl::TimeSpec::AtStart ? d_.at_start_effects : d_.at_end_effects;
    }
    OperatorDetails& d_;
};

}  // namespace

OperatorDetails KnowledgeBase::operator_details(const Name& op) const {
    const Name name = detail::folded(op);
    OperatorDetails d;
    OperatorSplitter split(d);
    if (const auto* a = domain_.find_durative_action(name)) {
        d.name = a->name;
        d.parameters = a->parameters;
        d.durative = true;
        d.duration = a->duration;
        // Untimed parts cannot occur in a parsed durative action; were one
        // built by hand, at start is the least surprising place for it.
        split.conditions(a->condition, pddl::TimeSpec::AtStart);
        split.effects(a->effect, pddl::TimeSpec::AtStart);
        return d;
    }
    if (const auto* a = domain_.find_action(name)) {
        d.name = a->name;
        d.parameters = a->parameters;
        split.conditions(a->precondition, pddl::TimeSpec::AtStart);
        split.effects(a->effect, pddl::TimeSpec::AtEnd);
        return d;
    }
    throw KnowledgeError(Code::UnknownOperator, "unknown operator '" + op + "'");
}

// --- State services ---------------------------------------------------------

namespace {

// What quantifiers range over: the instances and the domain's constants.
std::vector<pddl::TypedName> universe(const pddl::Domain& domain, const detail::Model& m) {
    std::vector<pddl::TypedName> all = m.objects;
    for (const auto& c : domain.constants)
        if (!m.object_index.count(c.name)) all.push_back(c);
    return all;
}

// The stored facts with the derived ones their rules give.
state::State closed_state(const pddl::Domain& domain, const detail::Model& m, const state::Evaluator& eval) {
    state::State s = m.state;
    state::Axioms(domain, eval).close(s);
    return s;
}

}  // namespace

std::vector<Name> KnowledgeBase::instances(const Name& type) const {
    const Name t = detail::folded(type);
    return read([&](const detail::Model& m) {
        detail::Checker(domain_, m).type(t);
        std::vector<Name> out;
        for (const auto& o : m.objects)
            if (domain_.fits(o.types, {t})) out.push_back(o.name);
        for (const auto& c : domain_.constants)
            if (domain_.fits(c.types, {t})) out.push_back(c.name);
        return out;
    });
}

namespace {

// A wildcard selection of atoms: predicate or function name ("" for any) and
// arguments ("" or "_" for any, missing trailing ones too).
struct Selector {
    Name name;
    std::vector<Name> args;

    bool matches(const Atom& a) const {
        if (!name.empty() && a.name != name) return false;
        if (args.size() > a.args.size()) return false;
        for (size_t i = 0; i < args.size(); ++i)
            if (!args[i].empty() && args[i] != "_" && args[i] != a.args[i].name) return false;
        return true;
    }
};

Selector selector(const Name& name, const std::vector<Name>& args) {
    Selector s{detail::folded(name), {}};
    for (const auto& a : args) s.args.push_back(detail::folded(a));
    return s;
}

void check_arity(const Selector& s, size_t arity) {
    if (s.args.size() > arity)
        throw KnowledgeError(Code::WrongArity, "'" + s.name + "' takes " + std::to_string(arity) +
                                                   " argument(s), not " + std::to_string(s.args.size()));
}

}  // namespace

std::vector<Atom> KnowledgeBase::propositions(const Name& predicate, const std::vector<Name>& args) const {
    const Selector s = selector(predicate, args);
    if (!s.name.empty()) {
        const auto* p = domain_.find_predicate(s.name);
        if (!p) throw KnowledgeError(Code::UnknownPredicate, "unknown predicate '" + s.name + "'");
        check_arity(s, p->parameters.size());
    }
    return read([&](const detail::Model& m) {
        std::vector<Atom> out;
        auto select = [&](const state::State& st) {
            for (const auto& f : st.facts)
                if (s.matches(f)) out.push_back(f);
        };
        if (domain_.derived.empty()) {
            select(m.state);
        } else {
            const auto objects = universe(domain_, m);
            select(closed_state(domain_, m, state::Evaluator(domain_, objects)));
        }
        return out;
    });
}

std::vector<pddl::FluentValue> KnowledgeBase::function_values(const Name& function,
                                                              const std::vector<Name>& args) const {
    const Selector s = selector(function, args);
    if (!s.name.empty()) {
        const auto* f = domain_.find_function(s.name);
        if (!f) throw KnowledgeError(Code::UnknownFunction, "unknown function '" + s.name + "'");
        check_arity(s, f->parameters.size());
    }
    return read([&](const detail::Model& m) {
        std::vector<pddl::FluentValue> out;
        for (const auto& [head, value] : m.state.fluents)
            if (s.matches(head)) out.push_back({head, value});
        return out;
    });
}

std::vector<Condition> KnowledgeBase::goals() const {
    return read([](const detail::Model& m) { return m.goals; });
}

std::vector<Condition> KnowledgeBase::goals_open() const {
    return read([&](const detail::Model& m) {
        const auto objects = universe(domain_, m);
        const state::Evaluator eval(domain_, objects);
        const state::State now = closed_state(domain_, m, eval);
        std::vector<Condition> out;
        for (const auto& g : m.goals)
            if (!eval.holds(g, now, {})) out.push_back(g);
        return out;
    });
}

std::optional<pddl::Metric> KnowledgeBase::metric() const {
    return read([](const detail::Model& m) { return m.metric; });
}

std::vector<pddl::TimedLiteral> KnowledgeBase::timed_knowledge() const {
    return read([](const detail::Model& m) { return m.timed; });
}

QueryResult KnowledgeBase::query_state(const std::vector<Condition>& items) const {
    return read([&](const detail::Model& m) {
        const detail::Checker check(domain_, m);
        const auto objects = universe(domain_, m);
        const state::Evaluator eval(domain_, objects);
        const state::State now = closed_state(domain_, m, eval);
        QueryResult r;
        for (Condition item : items) {
            detail::fold_case(item);
            check.condition(item);
            const bool holds = eval.holds(item, now, {});
            r.results.push_back(holds);
            if (!holds) r.false_items.push_back(std::move(item));
        }
        r.all_true = r.false_items.empty();
        return r;
    });
}

QueryResult KnowledgeBase::query_state(const std::vector<std::string>& items) const {
    std::vector<Condition> parsed;
    for (const auto& text : items) parsed.push_back(parse_condition(text));
    return query_state(parsed);
}

state::State KnowledgeBase::state() const {
    return read([](const detail::Model& m) { return m.state; });
}

pddl::Problem KnowledgeBase::problem() const {
    return read([&](const detail::Model& m) {
        pddl::Problem p;
        p.name = m.problem_name;
        p.domain_name = domain_.name;
        p.requirements = m.requirements;
        p.objects = m.objects;
        p.init.assign(m.state.facts.begin(), m.state.facts.end());
        for (const auto& [head, value] : m.state.fluents) p.init_fluents.push_back({head, value});
        p.timed_literals = m.timed;
        p.goal.kind = Condition::Kind::And;
        p.goal.children = m.goals;
        p.constraints = m.constraints;
        p.metric = m.metric;
        return p;
    });
}

std::uint64_t KnowledgeBase::revision() const {
    return read([](const detail::Model& m) { return m.revision; });
}

// --- Parsing text -----------------------------------------------------------

namespace {

// The parser checks names against a problem; only its objects matter here.
template <class Parse>
auto parse_against(const pddl::Domain& domain, std::vector<pddl::TypedName> objects, Parse&& parse) {
    pddl::Problem scope;
    scope.domain_name = domain.name;
    scope.objects = std::move(objects);
    try {
        return parse(scope);
    } catch (const pddl::PddlError& e) {
        throw KnowledgeError(Code::Pddl, e.what());
    }
}

}  // namespace

Condition KnowledgeBase::parse_condition(std::string_view text) const {
    auto objects = read([](const detail::Model& m) { return m.objects; });
    return parse_against(domain_, std::move(objects), [&](const pddl::Problem& scope) {
        return pddl::parse_goal(text, "item", domain_, scope);
    });
}

Atom KnowledgeBase::parse_fact(std::string_view text) const {
    auto objects = read([](const detail::Model& m) { return m.objects; });
    return parse_against(domain_, std::move(objects), [&](const pddl::Problem& scope) {
        return pddl::parse_fact(text, "fact", domain_, scope);
    });
}

// --- Updates ----------------------------------------------------------------

void KnowledgeBase::update_array(const std::vector<Update>& updates) {
    std::lock_guard writer(write_mutex_);
    // Only writers change model_, and this one holds write_mutex_: reading it
    // unlocked is safe. The updates go to a copy that replaces the model only
    // when all of them fit, which is what makes a batch all or nothing.
    detail::Model next = model_;
    std::vector<Change> changes;
    for (size_t i = 0; i < updates.size(); ++i) {
        try {
            detail::apply_update(domain_, next, updates[i], changes);
        } catch (const KnowledgeError& e) {
            if (updates.size() == 1) throw;
            throw KnowledgeError(e.code(), "update " + std::to_string(i + 1) + " of " +
                                               std::to_string(updates.size()) + ": " + e.what());
        }
    }
    if (changes.empty()) return;
    {
        std::unique_lock lock(mutex_);
        model_ = std::move(next);
    }
    for (const auto& c : changes)
        for (const auto& [id, observer] : observers_) {
            // The change is made; an observer's failure must not undo it or
            // make the caller believe it failed.
            try {
                observer(c);
            } catch (...) {
            }
        }
}

void KnowledgeBase::add_instance(const Name& name, const Name& type) {
    update(Update::add_instance(name, type));
}
void KnowledgeBase::remove_instance(const Name& name) { update(Update::remove_instance(name)); }
void KnowledgeBase::add_fact(const Atom& fact) { update(Update::add_fact(fact)); }
void KnowledgeBase::add_fact(std::string_view text) { add_fact(parse_fact(text)); }
void KnowledgeBase::remove_fact(const Atom& fact) { update(Update::remove_fact(fact)); }
void KnowledgeBase::remove_fact(std::string_view text) { remove_fact(parse_fact(text)); }
void KnowledgeBase::set_fluent(const Atom& head, double value) { update(Update::set_fluent(head, value)); }
void KnowledgeBase::remove_fluent(const Atom& head) { update(Update::remove_fluent(head)); }
void KnowledgeBase::add_goal(const Condition& goal) { update(Update::add_goal(goal)); }
void KnowledgeBase::add_goal(std::string_view text) { add_goal(parse_condition(text)); }
void KnowledgeBase::remove_goal(const Condition& goal) { update(Update::remove_goal(goal)); }
void KnowledgeBase::remove_goal(std::string_view text) { remove_goal(parse_condition(text)); }
void KnowledgeBase::set_metric(const pddl::Metric& metric) { update(Update::set_metric(metric)); }
void KnowledgeBase::remove_metric() { update(Update::remove_metric()); }
void KnowledgeBase::add_timed_literal(const pddl::TimedLiteral& til) {
    update(Update::add_timed_literal(til));
}
void KnowledgeBase::remove_timed_literal(const pddl::TimedLiteral& til) {
    update(Update::remove_timed_literal(til));
}
void KnowledgeBase::clear_facts() { update(Update::clear_facts()); }
void KnowledgeBase::clear_goals() { update(Update::clear_goals()); }
void KnowledgeBase::clear() { update(Update::clear_all()); }

void KnowledgeBase::apply(const state::Changes& changes) {
    std::vector<Update> updates;
    for (const auto& a : changes.deletes) updates.push_back(Update::remove_fact(a));
    for (const auto& a : changes.adds) updates.push_back(Update::add_fact(a));
    for (const auto& n : changes.numeric) updates.push_back(Update::set_fluent(n.fluent, n.value, n.op));
    update_array(updates);
}

int KnowledgeBase::subscribe(Observer observer) {
    std::lock_guard writer(write_mutex_);
    observers_[next_observer_] = std::move(observer);
    return next_observer_++;
}

void KnowledgeBase::unsubscribe(int id) {
    std::lock_guard writer(write_mutex_);
    observers_.erase(id);
}

}  // namespace plansim::knowledge
