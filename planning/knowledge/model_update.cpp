#include "planning/knowledge/model_update.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>

#include "planning/pddl/printer.hpp"

namespace plansim::knowledge::detail {

using pddl::Atom;
using pddl::Condition;
using pddl::NumericExpr;
using Code = KnowledgeError::Code;

// --- Case folding and small walks -------------------------------------------

Name folded(Name n) {
    for (char& ch : n) ch = static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
    return n;
}

void fold_case(Atom& a) {
    a.name = folded(std::move(a.name));
    for (auto& t : a.args) t.name = folded(std::move(t.name));
}

void fold_case(NumericExpr& e) {
    fold_case(e.head);
    for (auto& child : e.children) fold_case(child);
}

void fold_case(Condition& c) {
    fold_case(c.atom);
    for (auto& e : c.operands) fold_case(e);
    for (auto& v : c.variables) {
        v.name = folded(std::move(v.name));
        for (auto& t : v.types) t = folded(std::move(t));
    }
    for (auto& child : c.children) fold_case(child);
}

namespace {

void collect_conjuncts(const Condition& c, std::vector<Condition>& out) {
    if (c.kind != Condition::Kind::And) {
        out.push_back(c);
        return;
    }
    for (const auto& child : c.children) collect_conjuncts(child, out);
}

}  // namespace

std::vector<Condition> conjuncts(const Condition& c) {
    std::vector<Condition> out;
    collect_conjuncts(c, out);
    return out;
}

bool mentions(const Atom& a, const Name& object) {
    return std::any_of(a.args.begin(), a.args.end(), [&](const pddl::Term& t) { return t.name == object; });
}

bool mentions(const NumericExpr& e, const Name& object) {
    return mentions(e.head, object) || std::any_of(e.children.begin(), e.children.end(),
                                                   [&](const NumericExpr& x) { return mentions(x, object); });
}

bool mentions(const Condition& c, const Name& object) {
    return mentions(c.atom, object) ||
           std::any_of(c.operands.begin(), c.operands.end(),
                       [&](const NumericExpr& x) { return mentions(x, object); }) ||
           std::any_of(c.children.begin(), c.children.end(),
                       [&](const Condition& x) { return mentions(x, object); });
}

std::string type_text(const std::vector<Name>& types) {
    if (types.size() == 1) return types.front();
    std::string s = "(either";
    for (const auto& t : types) s += " " + t;
    return s + ")";
}

// --- Checker ----------------------------------------------------------------

const pddl::TypedName* Checker::object(const Name& name) const {
    if (auto it = model_.object_index.find(name); it != model_.object_index.end())
        return &model_.objects[it->second];
    return domain_.find_constant(name);
}

void Checker::type(const Name& t) const {
    if (t != "object" && !domain_.find_type(t))
        throw KnowledgeError(Code::UnknownType, "unknown type '" + t + "'");
}

void Checker::term(const pddl::Term& t, const Scope& scope, const std::string& context) const {
    if (t.is_variable()) {
        if (!scope.count(t.name))
            throw KnowledgeError(Code::NotGround, "variable " + t.name + " is not bound in " + context);
        return;
    }
    if (!object(t.name))
        throw KnowledgeError(Code::UnknownObject, "unknown object '" + t.name + "' in " + context);
}

void Checker::arguments(const Atom& a, const std::vector<pddl::TypedName>& parameters,
                        const Scope& scope) const {
    const std::string context = pddl::to_pddl(a);
    if (a.args.size() != parameters.size())
        throw KnowledgeError(Code::WrongArity, "'" + a.name + "' takes " + std::to_string(parameters.size()) +
                                                   " argument(s), not " + std::to_string(a.args.size()) +
                                                   ", in " + context);
    for (size_t i = 0; i < a.args.size(); ++i) {
        term(a.args[i], scope, context);
        // A bound variable's type was checked where the goal was parsed; an
        // object's is checked here, since it may come from anywhere.
        if (a.args[i].is_variable()) continue;
        const pddl::TypedName* o = object(a.args[i].name);
        if (!domain_.fits(o->types, parameters[i].types))
            throw KnowledgeError(Code::WrongType, "'" + o->name + "' is a " + type_text(o->types) +
                                                      ", not a " + type_text(parameters[i].types) + ", in " +
                                                      context);
    }
}

void Checker::fact(const Atom& f) const {
    const pddl::PredicateDecl* p = domain_.find_predicate(f.name);
    if (!p) throw KnowledgeError(Code::UnknownPredicate, "unknown predicate '" + f.name + "'");
    arguments(f, p->parameters, {});
}

void Checker::fluent(const Atom& head) const {
    const pddl::FunctionDecl* f = domain_.find_function(head.name);
    if (!f) throw KnowledgeError(Code::UnknownFunction, "unknown function '" + head.name + "'");
    arguments(head, f->parameters, {});
}

void Checker::expression(const NumericExpr& e, const Scope& scope, bool total_time) const {
    using K = NumericExpr::Kind;
    switch (e.kind) {
        case K::Number:
            if (!std::isfinite(e.value)) throw KnowledgeError(Code::Invalid, "a number must be finite");
            return;
        case K::Duration: throw KnowledgeError(Code::Invalid, "?duration belongs in a durative action");
        case K::Fluent: {
            if (total_time && e.head.name == "total-time" && e.head.args.empty()) return;
            const pddl::FunctionDecl* f = domain_.find_function(e.head.name);
            if (!f) throw KnowledgeError(Code::UnknownFunction, "unknown function '" + e.head.name + "'");
            arguments(e.head, f->parameters, scope);
            return;
        }
        default:
            for (const auto& child : e.children) expression(child, scope, total_time);
    }
}

void Checker::condition(const Condition& c, const Scope& scope) const {
    using K = Condition::Kind;
    switch (c.kind) {
        case K::Atom: {
            const pddl::PredicateDecl* p = domain_.find_predicate(c.atom.name);
            if (!p) throw KnowledgeError(Code::UnknownPredicate, "unknown predicate '" + c.atom.name + "'");
            arguments(c.atom, p->parameters, scope);
            return;
        }
        case K::Equality:
            for (const auto& t : c.atom.args) term(t, scope, pddl::to_pddl(c));
            return;
        case K::Compare:
            for (const auto& e : c.operands) expression(e, scope, false);
            return;
        case K::Exists:
        case K::Forall: {
            Scope inner = scope;
            for (const auto& v : c.variables) {
                for (const auto& t : v.types) type(t);
                inner.insert(v.name);
            }
            for (const auto& child : c.children) condition(child, inner);
            return;
        }
        case K::Timed:
            throw KnowledgeError(Code::Invalid, "at start / over all / at end belong in an action, not in " +
                                                    pddl::to_pddl(c));
        default:  // And, Or, Not, Imply
            for (const auto& child : c.children) condition(child, scope);
    }
}

void Checker::metric(const pddl::Metric& m) const { expression(m.expression, {}, true); }

// --- Applying updates -------------------------------------------------------

namespace {

using UK = Update::Kind;
using CK = Change::Kind;

// PDDL's name syntax (a letter, then letters, digits, '-' and '_'): anything
// else would not survive printing the problem and reading it back.
bool is_pddl_name(const Name& n) {
    if (n.empty() || !std::isalpha(static_cast<unsigned char>(n.front()))) return false;
    return std::all_of(n.begin(), n.end(), [](char ch) {
        return std::isalnum(static_cast<unsigned char>(ch)) || ch == '-' || ch == '_';
    });
}

class Mutator {
public:
    Mutator(const pddl::Domain& d, Model& m, std::vector<Change>& out)
        : domain_(d), model_(m), check_(d, m), out_(out) {}

    void apply(Update u);

private:
    void emit(Change c) {
        c.revision = ++model_.revision;
        out_.push_back(std::move(c));
    }
    static Change change(CK kind) {
        Change c;
        c.kind = kind;
        return c;
    }

    void add_instance(const pddl::TypedName& inst);
    void remove_instance(const Name& name);
    void drop_mentions(const Name& name);
    void drop_constraints_on(const Name& name);
    void add_fact(const Atom& f);
    void remove_fact(const Atom& f);
    void set_fluent(const Atom& head, pddl::AssignOp op, double value);
    void remove_fluent(const Atom& head);
    void add_goal(const Condition& g);
    void remove_goal(const Condition& g);
    void set_metric(const pddl::Metric& m);
    void remove_metric();
    void add_timed(const pddl::TimedLiteral& t);
    void remove_timed(const pddl::TimedLiteral& t);
    void clear_facts();
    void clear_goals();
    void reindex();

    const pddl::Domain& domain_;
    Model& model_;
    Checker check_;
    std::vector<Change>& out_;
};

void Mutator::apply(Update u) {
    fold_case(u.atom);
    fold_case(u.goal);
    fold_case(u.metric.expression);
    fold_case(u.timed.atom);
    u.instance.name = folded(std::move(u.instance.name));
    for (auto& t : u.instance.types) t = folded(std::move(t));
    switch (u.kind) {
        case UK::AddInstance: return add_instance(u.instance);
        case UK::RemoveInstance: return remove_instance(u.instance.name);
        case UK::AddFact: return add_fact(u.atom);
        case UK::RemoveFact: return remove_fact(u.atom);
        case UK::SetFluent: return set_fluent(u.atom, u.op, u.value);
        case UK::RemoveFluent: return remove_fluent(u.atom);
        case UK::AddGoal:
            for (const auto& g : conjuncts(u.goal)) add_goal(g);
            return;
        case UK::RemoveGoal:
            for (const auto& g : conjuncts(u.goal)) remove_goal(g);
            return;
        case UK::SetMetric: return set_metric(u.metric);
        case UK::RemoveMetric: return remove_metric();
        case UK::AddTimedLiteral: return add_timed(u.timed);
        case UK::RemoveTimedLiteral: return remove_timed(u.timed);
        case UK::ClearFacts: return clear_facts();
        case UK::ClearGoals: return clear_goals();
        case UK::ClearAll:
            clear_facts();
            clear_goals();
            remove_metric();
            model_.constraints = {};
            while (!model_.objects.empty()) remove_instance(model_.objects.back().name);
            return;
    }
}

void Mutator::add_instance(const pddl::TypedName& inst) {
    if (!is_pddl_name(inst.name))
        throw KnowledgeError(Code::Invalid, "'" + inst.name + "' is not a PDDL name");
    if (inst.types.empty()) throw KnowledgeError(Code::UnknownType, "an instance needs a type");
    for (const auto& t : inst.types) check_.type(t);
    if (const pddl::TypedName* old = check_.object(inst.name))
        throw KnowledgeError(Code::DuplicateInstance,
                             "duplicate instance '" + inst.name + "' (already a " + type_text(old->types) +
                                 (model_.object_index.count(inst.name) ? ")" : ", a domain constant)"));
    model_.object_index[inst.name] = model_.objects.size();
    model_.objects.push_back(inst);
    Change c = change(CK::InstanceAdded);
    c.instance = inst;
    emit(std::move(c));
}

void Mutator::remove_instance(const Name& name) {
    auto it = model_.object_index.find(name);
    if (it == model_.object_index.end()) {
        if (domain_.find_constant(name))
            throw KnowledgeError(Code::Invalid,
                                 "'" + name + "' is a constant of the domain, not an instance");
        throw KnowledgeError(Code::UnknownObject, "unknown object '" + name + "'");
    }
    drop_mentions(name);
    Change c = change(CK::InstanceRemoved);
    c.instance = model_.objects[it->second];
    model_.objects.erase(model_.objects.begin() + static_cast<std::ptrdiff_t>(it->second));
    reindex();
    emit(std::move(c));
}

// Nothing may be left that names a removed object: the generated problem
// would not parse.
void Mutator::drop_mentions(const Name& name) {
    std::vector<Atom> facts, fluents;
    for (const auto& f : model_.state.facts)
        if (mentions(f, name)) facts.push_back(f);
    for (const auto& [head, value] : model_.state.fluents)
        if (mentions(head, name)) fluents.push_back(head);
    for (const auto& f : facts) remove_fact(f);
    for (const auto& f : fluents) remove_fluent(f);
    std::vector<Condition> goals;
    for (const auto& g : model_.goals)
        if (mentions(g, name)) goals.push_back(g);
    for (const auto& g : goals) remove_goal(g);
    std::vector<pddl::TimedLiteral> timed;
    for (const auto& t : model_.timed)
        if (mentions(t.atom, name)) timed.push_back(t);
    for (const auto& t : timed) remove_timed(t);
    if (model_.metric && mentions(model_.metric->expression, name)) remove_metric();
    drop_constraints_on(name);
}

// A constraint on a removed object goes with it, as its goals do: each
// conjunct of :constraints that names it (the whole, when it is not a
// conjunction).
void Mutator::drop_constraints_on(const Name& name) {
    Condition& c = model_.constraints;
    if (!mentions(c, name)) return;
    if (c.kind != Condition::Kind::And) {
        c = {};
        return;
    }
    std::erase_if(c.children, [&](const Condition& x) { return mentions(x, name); });
}

void Mutator::reindex() {
    model_.object_index.clear();
    for (size_t i = 0; i < model_.objects.size(); ++i) model_.object_index[model_.objects[i].name] = i;
}

// A derived predicate follows from its :derived rules (PDDL 2.2): stored
// facts of it would contradict them, so it is read-only.
void refuse_derived(const pddl::Domain& domain, const Atom& f) {
    if (domain.is_derived(f.name))
        throw KnowledgeError(Code::Invalid,
                             "'" + f.name +
                                 "' is a derived predicate: it follows from its :derived rules and "
                                 "cannot be changed (read-only)");
}

void Mutator::add_fact(const Atom& f) {
    check_.fact(f);
    refuse_derived(domain_, f);
    if (!model_.state.facts.insert(f).second) return;
    Change c = change(CK::FactAdded);
    c.atom = f;
    emit(std::move(c));
}

void Mutator::remove_fact(const Atom& f) {
    check_.fact(f);
    refuse_derived(domain_, f);
    if (!model_.state.facts.erase(f)) return;
    Change c = change(CK::FactRemoved);
    c.atom = f;
    emit(std::move(c));
}

void Mutator::set_fluent(const Atom& head, pddl::AssignOp op, double value) {
    check_.fluent(head);
    if (!std::isfinite(value))
        throw KnowledgeError(Code::Invalid, "the value of " + pddl::to_pddl(head) + " must be finite");
    auto it = model_.state.fluents.find(head);
    if (op != pddl::AssignOp::Assign && it == model_.state.fluents.end())
        throw KnowledgeError(Code::Invalid, "cannot change undefined fluent " + pddl::to_pddl(head));
    // state::apply is the one definition of what the operators do.
    state::State probe;
    if (it != model_.state.fluents.end()) probe.fluents.insert(*it);
    state::apply(state::Changes{{}, {}, {state::NumericUpdate{head, op, value}}}, probe);
    const double now = probe.fluents.at(head);
    if (!std::isfinite(now))
        throw KnowledgeError(Code::Invalid, "the new value of " + pddl::to_pddl(head) + " is not finite");
    if (it != model_.state.fluents.end() && it->second == now) return;
    model_.state.fluents[head] = now;
    Change c = change(CK::FluentSet);
    c.atom = head;
    c.value = now;
    emit(std::move(c));
}

void Mutator::remove_fluent(const Atom& head) {
    check_.fluent(head);
    if (!model_.state.fluents.erase(head)) return;
    Change c = change(CK::FluentRemoved);
    c.atom = head;
    emit(std::move(c));
}

void Mutator::add_goal(const Condition& g) {
    check_.condition(g);
    if (std::find(model_.goals.begin(), model_.goals.end(), g) != model_.goals.end()) return;
    model_.goals.push_back(g);
    Change c = change(CK::GoalAdded);
    c.goal = g;
    emit(std::move(c));
}

void Mutator::remove_goal(const Condition& g) {
    check_.condition(g);
    auto it = std::find(model_.goals.begin(), model_.goals.end(), g);
    if (it == model_.goals.end()) return;
    model_.goals.erase(it);
    Change c = change(CK::GoalRemoved);
    c.goal = g;
    emit(std::move(c));
}

void Mutator::set_metric(const pddl::Metric& m) {
    check_.metric(m);
    if (model_.metric == m) return;
    model_.metric = m;
    Change c = change(CK::MetricSet);
    c.metric = m;
    emit(std::move(c));
}

void Mutator::remove_metric() {
    if (!model_.metric) return;
    Change c = change(CK::MetricRemoved);
    c.metric = *model_.metric;
    model_.metric.reset();
    emit(std::move(c));
}

void Mutator::add_timed(const pddl::TimedLiteral& t) {
    check_.fact(t.atom);
    refuse_derived(domain_, t.atom);
    if (!std::isfinite(t.time) || t.time < 0)
        throw KnowledgeError(Code::Invalid, "a timed literal needs a finite time >= 0");
    if (std::find(model_.timed.begin(), model_.timed.end(), t) != model_.timed.end()) return;
    model_.timed.push_back(t);
    Change c = change(CK::TimedLiteralAdded);
    c.timed = t;
    emit(std::move(c));
}

void Mutator::remove_timed(const pddl::TimedLiteral& t) {
    check_.fact(t.atom);
    auto it = std::find(model_.timed.begin(), model_.timed.end(), t);
    if (it == model_.timed.end()) return;
    model_.timed.erase(it);
    Change c = change(CK::TimedLiteralRemoved);
    c.timed = t;
    emit(std::move(c));
}

void Mutator::clear_facts() {
    const std::vector<Atom> facts(model_.state.facts.begin(), model_.state.facts.end());
    for (const auto& f : facts) remove_fact(f);
    std::vector<Atom> heads;
    for (const auto& [head, value] : model_.state.fluents) heads.push_back(head);
    for (const auto& h : heads) remove_fluent(h);
    const auto timed = model_.timed;
    for (const auto& t : timed) remove_timed(t);
}

void Mutator::clear_goals() {
    const auto goals = model_.goals;
    for (const auto& g : goals) remove_goal(g);
}

}  // namespace

void apply_update(const pddl::Domain& domain, Model& model, const Update& u, std::vector<Change>& changes) {
    Mutator(domain, model, changes).apply(u);
}

}  // namespace plansim::knowledge::detail
