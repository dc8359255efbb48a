#include "planning/grounding/grounder.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <functional>
#include <map>
#include <optional>
#include <set>
#include <unordered_map>
#include <unordered_set>

#include "planning/grounding/constraint_compilation.hpp"

namespace plansim::grounding {
namespace {

using pddl::Condition;
using pddl::Effect;
using pddl::Name;
using pddl::NumericExpr;

std::string pddl_feature(const Condition& c) {
    const std::string what = pddl::first_pddl3_construct(c);
    return what.empty() ? "a PDDL 3 condition" : what;
}

// What the parser reads but this planner cannot plan for is refused by name
// before any work: planning around it would give plans that are wrong.
void reject_unplannable(const pddl::Domain& d, const pddl::Problem& p) {
    auto refuse = [](const Condition& c, const std::string& where) {
        const std::string what = pddl::first_pddl3_construct(c);
        if (!what.empty()) throw UnsupportedFeature("PDDL 3 " + what + " in " + where);
    };
    refuse(d.constraints, "the domain's :constraints");
    for (const pddl::Action& a : d.actions) refuse(a.precondition, "the precondition of " + a.name);
    for (const pddl::DurativeAction& a : d.durative_actions)
        refuse(a.condition, "the condition of " + a.name);
    for (const pddl::DerivedPredicate& r : d.derived) refuse(r.body, "the rule of " + r.predicate);
    refuse(p.goal, "the goal");
    refuse(p.constraints, "the problem's :constraints");
}

// A ground atom as [predicate or function index, object indices...].
using Tuple = std::vector<int>;

struct TupleHash {
    size_t operator()(const Tuple& t) const {
        size_t h = 1469598103934665603ull;
        for (int x : t) h = (h ^ static_cast<size_t>(x)) * 1099511628211ull;
        return h;
    }
};
using TupleSet = std::unordered_set<Tuple, TupleHash>;

// A lifted schema, durative or not, seen uniformly; a derived predicate's
// rule is one too, whose only effect is its head.
struct Schema {
    const Name* name;
    const std::vector<pddl::TypedName>* parameters;
    const Condition* condition;
    const Effect* effect;                                   // null for a rule
    const std::vector<pddl::DurationConstraint>* duration;  // null: instantaneous
    std::optional<pddl::Atom> head;                         // a rule's: (p ?x ?y)
};

// A positive atom of a schema's conjunctive condition, used to prune bindings
// as soon as the parameters it mentions are bound.
struct PruneAtom {
    int predicate = 0;
    std::vector<int> slot_param;   // per argument: parameter index, or -1 for a constant
    std::vector<int> slot_object;  // per argument: the constant's object index
    int ready_depth = -1;          // the last parameter it mentions (-1: constants only)
};

// Variable scope while grounding: parameters and quantified variables.
using Scope = std::vector<std::pair<Name, int>>;

// Time labels of literals: which part of a durative action they belong to.
enum Time { kNone = -1, kStart = 0, kOverAll = 1, kEnd = 2 };

struct Literal {
    int time = kNone;
    bool numeric = false;
    FactId fact = -1;
    bool positive = true;
    NumericCondition condition;
};
using Clause = std::vector<Literal>;  // a conjunction
using Dnf = std::vector<Clause>;      // empty: false; one empty clause: true

// Up to this many, the disjuncts of a condition are split into ground
// actions of their own, which the relaxed graph sees one by one; a
// disjunction that would take a condition past it becomes a derived fact.
constexpr size_t kMaxDisjuncts = 256;

int to_time(pddl::TimeSpec t) {
    switch (t) {
        case pddl::TimeSpec::AtStart: return kStart;
        case pddl::TimeSpec::OverAll: return kOverAll;
        case pddl::TimeSpec::AtEnd: return kEnd;
    }
    return kNone;
}

pddl::Comparison negate(pddl::Comparison c) {
    switch (c) {
        case pddl::Comparison::Less: return pddl::Comparison::GreaterEqual;
        case pddl::Comparison::LessEqual: return pddl::Comparison::Greater;
        case pddl::Comparison::GreaterEqual: return pddl::Comparison::Less;
        case pddl::Comparison::Greater: return pddl::Comparison::LessEqual;
        case pddl::Comparison::Equal: return pddl::Comparison::Equal;  // handled by caller
    }
    return c;
}

Dnf dnf_true() { return Dnf{Clause{}}; }

bool is_true(const Dnf& d) {
    return std::any_of(d.begin(), d.end(), [](const Clause& c) { return c.empty(); });
}

Dnf dnf_or(Dnf a, const Dnf& b) {
    // A disjunction with a true disjunct is true: keeping the others would
    // only multiply ground actions.
    if (is_true(a) || is_true(b)) return dnf_true();
    a.insert(a.end(), b.begin(), b.end());
    return a;
}

Dnf dnf_and(const Dnf& a, const Dnf& b) {
    Dnf out;
    for (const auto& x : a)
        for (const auto& y : b) {
            Clause c = x;
            c.insert(c.end(), y.begin(), y.end());
            out.push_back(std::move(c));
        }
    return out;
}

// Drops clauses that require a fact both true and false at the same time.
Dnf drop_contradictions(Dnf d) {
    std::erase_if(d, [](const Clause& c) {
        for (const auto& l : c)
            for (const auto& m : c)
                if (!l.numeric && !m.numeric && l.fact == m.fact && l.positive != m.positive &&
                    l.time == m.time)
                    return true;
        return false;
    });
    return d;
}

class Grounder {
public:
    Grounder(const pddl::Domain& d, const pddl::Problem& p, const std::set<Name>& internal)
        : domain_(d), problem_(p), internal_(internal) {}

    Task run(GroundingStats* stats) {
        const auto t0 = std::chrono::steady_clock::now();
        index_objects();
        collect_schemas();
        find_static_symbols();
        index_initial_state();
        compute_reachability();
        assign_fact_ids();
        instantiate_axioms();
        instantiate_actions();
        ground_initial_state();
        ground_goal();
        ground_metric();
        std::stable_sort(task_.axioms.begin(), task_.axioms.end(),
                         [](const Axiom& a, const Axiom& b) { return a.layer < b.layer; });
        if (stats) {
            stats->reachable_facts = task_.facts.size();
            stats->actions = task_.actions.size();
            stats->pruned_static = pruned_;
            stats->rounds = rounds_;
            stats->seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        }
        return std::move(task_);
    }

private:
    // ---- indexing ----------------------------------------------------------

    void index_objects() {
        auto add = [&](const pddl::TypedName& o) {
            if (object_index_.count(o.name)) return;
            object_index_[o.name] = static_cast<int>(objects_.size());
            objects_.push_back(o);
        };
        for (const auto& o : problem_.objects) add(o);
        for (const auto& c : domain_.constants) add(c);
        for (size_t i = 0; i < domain_.predicates.size(); ++i)
            predicate_index_[domain_.predicates[i].name] = static_cast<int>(i);
        for (size_t i = 0; i < domain_.functions.size(); ++i)
            function_index_[domain_.functions[i].name] = static_cast<int>(i);
    }

    const std::vector<int>& objects_of(const std::vector<Name>& types) {
        std::string key;
        for (const auto& t : types) key += t + " ";
        auto [it, fresh] = type_cache_.try_emplace(key);
        if (fresh)
            for (size_t i = 0; i < objects_.size(); ++i)
                if (domain_.fits(objects_[i].types, types)) it->second.push_back(static_cast<int>(i));
        return it->second;
    }

    void collect_schemas() {
        for (const auto& a : domain_.actions)
            schemas_.push_back({&a.name, &a.parameters, &a.precondition, &a.effect, nullptr, {}});
        for (const auto& a : domain_.durative_actions)
            schemas_.push_back({&a.name, &a.parameters, &a.condition, &a.effect, &a.duration, {}});
        for (const auto& r : domain_.derived) {
            pddl::Atom head{r.predicate, {}};
            for (const auto& p : r.parameters) head.args.push_back({p.name});
            schemas_.push_back({&r.predicate, &r.parameters, &r.body, nullptr, nullptr, std::move(head)});
        }
    }

    void find_static_symbols() {
        fluent_predicates_.assign(domain_.predicates.size(), false);
        fluent_functions_.assign(domain_.functions.size(), false);
        std::function<void(const Effect&)> visit = [&](const Effect& e) {
            if (e.kind == Effect::Kind::Add || e.kind == Effect::Kind::Delete)
                fluent_predicates_[predicate_index_.at(e.atom.name)] = true;
            if (e.kind == Effect::Kind::Numeric) fluent_functions_[function_index_.at(e.target.name)] = true;
            for (const auto& c : e.children) visit(c);
        };
        for (const auto& s : schemas_) {
            if (s.head) fluent_predicates_[predicate_index_.at(s.head->name)] = true;
            if (s.effect) visit(*s.effect);
        }
        for (const auto& til : problem_.timed_literals)
            fluent_predicates_[predicate_index_.at(til.atom.name)] = true;
    }

    Tuple ground_tuple(const pddl::Atom& a, int symbol, const Scope& scope) const {
        Tuple t{symbol};
        t.reserve(a.args.size() + 1);
        for (const auto& term : a.args) t.push_back(lookup(term, scope));
        return t;
    }

    int lookup(const pddl::Term& term, const Scope& scope) const {
        if (term.is_variable()) {
            for (auto it = scope.rbegin(); it != scope.rend(); ++it)
                if (it->first == term.name) return it->second;
            throw UnsupportedFeature("unbound variable " + term.name);
        }
        auto it = object_index_.find(term.name);
        if (it == object_index_.end()) throw UnsupportedFeature("unknown object " + term.name);
        return it->second;
    }

    Tuple atom_tuple(const pddl::Atom& a) const { return ground_tuple(a, predicate_index_.at(a.name), {}); }

    // A derived atom written in :init or as a timed literal is left out: its
    // rules alone decide it, as the validator has it.
    void index_initial_state() {
        for (const auto& a : problem_.init) {
            if (domain_.is_derived(a.name)) continue;
            Tuple t = atom_tuple(a);
            (fluent_predicates_[t[0]] ? reachable_ : static_true_).insert(t);
        }
        for (const auto& til : problem_.timed_literals)
            if (til.positive && !domain_.is_derived(til.atom.name)) reachable_.insert(atom_tuple(til.atom));
        for (const auto& f : problem_.init_fluents)
            initial_values_[ground_tuple(f.head, function_index_.at(f.head.name), {})] = f.value;
    }

    // ---- reachability ------------------------------------------------------

    std::vector<PruneAtom> prune_atoms(const Schema& s) const {
        std::vector<PruneAtom> out;
        std::function<void(const Condition&)> visit = [&](const Condition& c) {
            if (c.kind == Condition::Kind::And)
                for (const auto& x : c.children) visit(x);
            if (c.kind == Condition::Kind::Timed && c.time != pddl::TimeSpec::AtEnd) visit(c.children[0]);
            if (c.kind == Condition::Kind::Atom) add_prune_atom(s, c.atom, out);
        };
        visit(*s.condition);
        return out;
    }

    void add_prune_atom(const Schema& s, const pddl::Atom& a, std::vector<PruneAtom>& out) const {
        PruneAtom p;
        p.predicate = predicate_index_.at(a.name);
        for (const auto& term : a.args) {
            int param = -1, object = -1;
            if (term.is_variable()) {
                for (size_t i = 0; i < s.parameters->size(); ++i)
                    if ((*s.parameters)[i].name == term.name) param = static_cast<int>(i);
                if (param < 0) return;  // a quantified variable: cannot prune on it
            } else {
                object = object_index_.at(term.name);
            }
            p.slot_param.push_back(param);
            p.slot_object.push_back(object);
            p.ready_depth = std::max(p.ready_depth, param);
        }
        out.push_back(std::move(p));
    }

    bool atom_possible(const PruneAtom& p, const std::vector<int>& binding) const {
        Tuple t{p.predicate};
        for (size_t i = 0; i < p.slot_param.size(); ++i)
            t.push_back(p.slot_param[i] >= 0 ? binding[p.slot_param[i]] : p.slot_object[i]);
        return fluent_predicates_[p.predicate] ? reachable_.count(t) != 0 : static_true_.count(t) != 0;
    }

    // The order to bind a schema's parameters in: greedily the one that
    // completes the most pruning atoms, so that static conditions such as
    // (move-dir ?from ?to ?dir) cut the enumeration as early as possible.
    std::vector<size_t> binding_order(const Schema& s, const std::vector<PruneAtom>& prune) {
        const size_t n = s.parameters->size();
        std::vector<size_t> order;
        std::vector<bool> chosen(n, false);
        auto completes = [&](size_t candidate) {
            int count = 0;
            for (const auto& p : prune) {
                bool mentions = false, complete = true;
                for (int q : p.slot_param) {
                    if (q < 0) continue;
                    mentions |= static_cast<size_t>(q) == candidate;
                    complete &= chosen[q] || static_cast<size_t>(q) == candidate;
                }
                count += mentions && complete;
            }
            return count;
        };
        while (order.size() < n) {
            size_t best = n;
            int best_score = -1;
            size_t best_size = 0;
            for (size_t q = 0; q < n; ++q) {
                if (chosen[q]) continue;
                const int score = completes(q);
                const size_t size = objects_of((*s.parameters)[q].types).size();
                if (score > best_score || (score == best_score && size < best_size)) {
                    best = q;
                    best_score = score;
                    best_size = size;
                }
            }
            chosen[best] = true;
            order.push_back(best);
        }
        return order;
    }

    // Calls `visit` for every binding whose pruning atoms are all possible.
    void enumerate(const Schema& s, const std::vector<PruneAtom>& prune,
                   const std::function<void(const std::vector<int>&)>& visit) {
        const size_t n = s.parameters->size();
        const std::vector<size_t> order = binding_order(s, prune);
        std::vector<size_t> position(n);
        for (size_t i = 0; i < n; ++i) position[order[i]] = i;
        // Each atom is checked at the position where its last parameter is bound.
        std::vector<std::vector<const PruneAtom*>> checks(n);
        for (const auto& p : prune) {
            if (p.ready_depth < 0) continue;
            size_t at = 0;
            for (int q : p.slot_param)
                if (q >= 0) at = std::max(at, position[q]);
            checks[at].push_back(&p);
        }
        std::vector<const std::vector<int>*> candidates;
        for (size_t i = 0; i < n; ++i) candidates.push_back(&objects_of((*s.parameters)[order[i]].types));
        std::vector<int> binding(n, -1);
        std::function<void(size_t)> extend = [&](size_t depth) {
            if (depth == n) return visit(binding);
            for (int o : *candidates[depth]) {
                binding[order[depth]] = o;
                const bool ok = std::all_of(checks[depth].begin(), checks[depth].end(),
                                            [&](const PruneAtom* p) { return atom_possible(*p, binding); });
                if (ok) extend(depth + 1);
            }
        };
        // Atoms over constants only are checked once, up front.
        for (const auto& p : prune)
            if (p.ready_depth < 0 && !atom_possible(p, binding)) return;
        extend(0);
    }

    Scope scope_of(const Schema& s, const std::vector<int>& binding) const {
        Scope scope;
        for (size_t i = 0; i < binding.size(); ++i) scope.emplace_back((*s.parameters)[i].name, binding[i]);
        return scope;
    }

    // Adds every atom the effect may add (conditions ignored: a relaxation).
    bool add_relaxed_effects(const Effect& e, Scope& scope) {
        bool grew = false;
        switch (e.kind) {
            case Effect::Kind::Add:
                grew =
                    reachable_.insert(ground_tuple(e.atom, predicate_index_.at(e.atom.name), scope)).second;
                break;
            case Effect::Kind::Forall:
                for_each_quantified(e.variables, scope,
                                    [&] { grew |= add_relaxed_effects(e.children[0], scope); });
                break;
            default:
                for (const auto& c : e.children) grew |= add_relaxed_effects(c, scope);
        }
        return grew;
    }

    template <class F>
    void for_each_quantified(const std::vector<pddl::TypedName>& vars, Scope& scope, F&& body) {
        std::function<void(size_t)> bind = [&](size_t i) {
            if (i == vars.size()) return body();
            for (int o : objects_of(vars[i].types)) {
                scope.emplace_back(vars[i].name, o);
                bind(i + 1);
                scope.pop_back();
            }
        };
        bind(0);
    }

    void compute_reachability() {
        std::vector<std::vector<PruneAtom>> prune;
        for (const auto& s : schemas_) prune.push_back(prune_atoms(s));
        bindings_.assign(schemas_.size(), {});
        std::vector<std::set<std::vector<int>>> seen(schemas_.size());
        for (bool grew = true; grew;) {
            grew = false;
            ++rounds_;
            for (size_t i = 0; i < schemas_.size(); ++i)
                enumerate(schemas_[i], prune[i], [&](const std::vector<int>& b) {
                    if (!seen[i].insert(b).second) return;
                    bindings_[i].push_back(b);
                    Scope scope = scope_of(schemas_[i], b);
                    const Schema& s = schemas_[i];
                    grew |=
                        s.head ? reachable_.insert(ground_tuple(*s.head, predicate_index_.at(*s.name), scope))
                                     .second
                               : add_relaxed_effects(*s.effect, scope);
                });
        }
    }

    void assign_fact_ids() {
        std::vector<Tuple> sorted(reachable_.begin(), reachable_.end());
        std::sort(sorted.begin(), sorted.end());
        for (const auto& t : sorted) {
            fact_ids_[t] = static_cast<FactId>(task_.facts.size());
            task_.facts.push_back(to_atom(t, domain_.predicates[t[0]].name));
        }
    }

    pddl::Atom to_atom(const Tuple& t, const Name& symbol) const {
        pddl::Atom a{symbol, {}};
        for (size_t i = 1; i < t.size(); ++i) a.args.push_back({objects_[t[i]].name});
        return a;
    }

    // ---- expressions -------------------------------------------------------

    VarId variable(const Tuple& t) {
        auto [it, fresh] = var_ids_.try_emplace(t, static_cast<VarId>(task_.variables.size()));
        if (fresh) {
            task_.variables.push_back(to_atom(t, domain_.functions[t[0]].name));
            auto v = initial_values_.find(t);
            task_.initial_values.push_back(v == initial_values_.end() ? std::nan("") : v->second);
        }
        return it->second;
    }

    VarId total_time() {
        if (task_.total_time_var < 0) {
            task_.total_time_var = static_cast<VarId>(task_.variables.size());
            task_.variables.push_back({"total-time", {}});
            task_.initial_values.push_back(0.0);
        }
        return task_.total_time_var;
    }

    // nullopt: a static fluent without a value, so the expression is undefined.
    std::optional<Expr> ground_expr(const NumericExpr& e, const Scope& scope) {
        using K = NumericExpr::Kind;
        switch (e.kind) {
            case K::Number: return Expr{Expr::Kind::Number, e.value, -1, {}};
            case K::Duration: return Expr{Expr::Kind::Duration, 0.0, -1, {}};
            case K::Fluent: return ground_fluent(e.head, scope);
            case K::IsViolated: throw UnsupportedFeature("preferences (is-violated " + e.head.name + ")");
            default: break;
        }
        Expr out;
        out.kind = e.kind == K::Add        ? Expr::Kind::Add
                   : e.kind == K::Subtract ? Expr::Kind::Subtract
                   : e.kind == K::Multiply ? Expr::Kind::Multiply
                   : e.kind == K::Divide   ? Expr::Kind::Divide
                                           : Expr::Kind::Negate;
        for (const auto& c : e.children) {
            auto g = ground_expr(c, scope);
            if (!g) return std::nullopt;
            out.children.push_back(std::move(*g));
        }
        const bool constant = std::all_of(out.children.begin(), out.children.end(),
                                          [](const Expr& c) { return c.is_constant(); });
        if (constant) {
            const double v = out.eval({});
            if (std::isnan(v)) return std::nullopt;
            return Expr{Expr::Kind::Number, v, -1, {}};
        }
        return out;
    }

    std::optional<Expr> ground_fluent(const pddl::Atom& head, const Scope& scope) {
        if (head.name == "total-time" && !function_index_.count(head.name))
            return Expr{Expr::Kind::Var, 0.0, total_time(), {}};
        const int f = function_index_.at(head.name);
        Tuple t = ground_tuple(head, f, scope);
        if (fluent_functions_[f]) return Expr{Expr::Kind::Var, 0.0, variable(t), {}};
        auto v = initial_values_.find(t);
        if (v == initial_values_.end()) return std::nullopt;
        return Expr{Expr::Kind::Number, v->second, -1, {}};
    }

    // ---- conditions --------------------------------------------------------

    Dnf ground_condition(const Condition& c, Scope& scope, bool negated, int time) {
        using K = Condition::Kind;
        switch (c.kind) {
            case K::And:
            case K::Or: {
                std::vector<Dnf> parts;
                for (const auto& x : c.children) parts.push_back(ground_condition(x, scope, negated, time));
                return combine(std::move(parts), (c.kind == K::And) != negated);
            }
            case K::Not: return ground_condition(c.children[0], scope, !negated, time);
            case K::Imply: {
                // a -> b is (not a) or b; its negation is a and (not b).
                Dnf a = ground_condition(c.children[0], scope, !negated, time);
                Dnf b = ground_condition(c.children[1], scope, negated, time);
                return combine({std::move(a), std::move(b)}, negated);
            }
            case K::Exists:
            case K::Forall: return ground_quantified(c, scope, negated, time);
            case K::Atom: return ground_atom_condition(c.atom, scope, negated, time);
            case K::Equality: {
                const bool same = lookup(c.atom.args[0], scope) == lookup(c.atom.args[1], scope);
                return same != negated ? dnf_true() : Dnf{};
            }
            case K::Compare: return ground_comparison(c, scope, negated, time);
            case K::Timed: return ground_condition(c.children[0], scope, negated, to_time(c.time));
            default: break;  // PDDL 3: refused before grounding (reject_unplannable)
        }
        throw UnsupportedFeature(pddl_feature(c));
    }

    // The parts' conjunction or disjunction, split into disjuncts. Past
    // kMaxDisjuncts, the disjunction, or each part of the conjunction that
    // has several disjuncts, becomes a derived fact of its own (as_derived):
    // "every parcel in the truck is packed" is then one fact a parcel.
    Dnf combine(std::vector<Dnf> parts, bool conjunction) {
        if (!conjunction) {
            Dnf any;
            for (const Dnf& p : parts) any = dnf_or(std::move(any), p);
            return any.size() > kMaxDisjuncts ? as_derived(any) : any;
        }
        if (std::optional<Dnf> all = conjoin(parts)) return *all;
        for (Dnf& p : parts) p = as_derived(p);
        return *conjoin(parts);  // one disjunct at most a part now
    }

    // nullopt when the product would have more than kMaxDisjuncts disjuncts.
    static std::optional<Dnf> conjoin(const std::vector<Dnf>& parts) {
        Dnf all = dnf_true();
        for (const Dnf& p : parts) {
            if (all.size() * p.size() > kMaxDisjuncts) return std::nullopt;
            all = drop_contradictions(dnf_and(all, p));
        }
        return all;
    }

    // The disjunction as one literal of a derived fact of its own, with an
    // axiom per disjunct (as Fast Downward's translator does): a condition
    // then reads one literal where it would have multiplied into thousands
    // of actions ("no parcel in the truck is in transit" over every parcel).
    // Its layer is above every derived fact the disjuncts read.
    Dnf as_derived(const Dnf& d) {
        if (d.size() <= 1 || d[0].empty()) return d;
        const int time = d[0][0].time;
        std::string key;  // the disjuncts: the same disjunction is one fact
        int layer = 0;
        for (const Clause& c : d) {
            for (const Literal& l : c) {
                if (l.time != time)
                    throw UnsupportedFeature("a disjunctive condition of more than " +
                                             std::to_string(kMaxDisjuncts) +
                                             " disjuncts whose parts are at different times");
                if (l.numeric) {
                    key += std::to_string(static_cast<int>(l.condition.comparison)) +
                           expr_key(l.condition.lhs) + expr_key(l.condition.rhs) + " ";
                    continue;
                }
                if (const int below = derived_layer(l.fact); below >= 0)
                    layer = std::max(layer, below + (l.positive ? 0 : 1));
                key += std::to_string(l.fact) + (l.positive ? "+ " : "- ");
            }
            key += "| ";
        }
        auto known = compiled_.find(key);
        FactId head = known != compiled_.end() ? known->second : -1;
        if (head < 0) {
            head = synthetic_fact("plansim-condition-" + std::to_string(compiled_count_++));
            derived_layer_.resize(task_.facts.size(), -1);
            derived_layer_[head] = layer;
            for (const Clause& c : d) {
                Axiom axiom{head, {}, layer};
                for (const Literal& l : c) add_literal(axiom.body, l);
                task_.axioms.push_back(std::move(axiom));
            }
            compiled_.emplace(std::move(key), head);
        }
        Literal l;
        l.time = time;
        l.fact = head;
        return Dnf{Clause{l}};
    }

    static std::string expr_key(const Expr& e) {
        std::string k = "(" + std::to_string(static_cast<int>(e.kind)) + " " +
                        (e.kind == Expr::Kind::Var ? std::to_string(e.var) : std::to_string(e.value));
        for (const Expr& c : e.children) k += expr_key(c);
        return k + ")";
    }

    int derived_layer(FactId f) const {
        return f < static_cast<FactId>(derived_layer_.size()) ? derived_layer_[f] : -1;
    }

    Dnf ground_quantified(const Condition& c, Scope& scope, bool negated, int time) {
        std::vector<Dnf> parts;
        for_each_quantified(c.variables, scope,
                            [&] { parts.push_back(ground_condition(c.children[0], scope, negated, time)); });
        return combine(std::move(parts), (c.kind == Condition::Kind::Forall) != negated);
    }

    Dnf ground_atom_condition(const pddl::Atom& a, const Scope& scope, bool negated, int time) {
        Tuple t = ground_tuple(a, predicate_index_.at(a.name), scope);
        if (!fluent_predicates_[t[0]]) return (static_true_.count(t) != 0) != negated ? dnf_true() : Dnf{};
        auto it = fact_ids_.find(t);
        if (it == fact_ids_.end()) return negated ? dnf_true() : Dnf{};  // never true
        mentioned_.emplace_back(time, it->second);
        Literal l;
        l.time = time;
        l.fact = it->second;
        l.positive = !negated;
        return Dnf{Clause{l}};
    }

    Dnf ground_comparison(const Condition& c, const Scope& scope, bool negated, int time) {
        auto lhs = ground_expr(c.operands[0], scope);
        auto rhs = ground_expr(c.operands[1], scope);
        if (!lhs || !rhs) return Dnf{};  // undefined: the comparison never holds
        auto make = [&](pddl::Comparison op) {
            Literal l;
            l.time = time;
            l.numeric = true;
            l.condition = {op, *lhs, *rhs};
            if (lhs->is_constant() && rhs->is_constant()) return l.condition.holds({}) ? dnf_true() : Dnf{};
            return Dnf{Clause{l}};
        };
        if (!negated) return make(c.comparison);
        if (c.comparison == pddl::Comparison::Equal)
            return dnf_or(make(pddl::Comparison::Less), make(pddl::Comparison::Greater));
        return make(negate(c.comparison));
    }

    static ConditionSet& slot(GroundAction& a, int time) {
        return time == kOverAll ? a.over_all : time == kEnd ? a.at_end : a.at_start;
    }

    static void add_literal(ConditionSet& set, const Literal& l) {
        if (l.numeric) {
            set.numeric.push_back(l.condition);
            return;
        }
        auto& list = l.positive ? set.positive : set.negative;
        if (std::find(list.begin(), list.end(), l.fact) == list.end()) list.push_back(l.fact);
    }

    // ---- effects -----------------------------------------------------------

    struct Effects {
        EffectSet start, end;
        bool defined = true;  // false when an effect reads an undefined static fluent
    };

    void ground_effect(const Effect& e, Scope& scope, int time, Effects& out) {
        using K = Effect::Kind;
        EffectSet& target = time == kEnd ? out.end : out.start;
        switch (e.kind) {
            case K::And:
                for (const auto& c : e.children) ground_effect(c, scope, time, out);
                return;
            case K::Timed: return ground_effect(e.children[0], scope, to_time(e.time), out);
            case K::Add:
                target.adds.push_back(
                    fact_ids_.at(ground_tuple(e.atom, predicate_index_.at(e.atom.name), scope)));
                return;
            case K::Delete: {
                auto it = fact_ids_.find(ground_tuple(e.atom, predicate_index_.at(e.atom.name), scope));
                if (it != fact_ids_.end()) target.deletes.push_back(it->second);
                return;
            }
            case K::Numeric: {
                auto value = ground_expr(e.value[0], scope);
                if (!value) {
                    out.defined = false;
                    return;
                }
                const int f = function_index_.at(e.target.name);
                target.numeric.push_back({variable(ground_tuple(e.target, f, scope)), e.op, *value});
                return;
            }
            case K::Forall:
                for_each_quantified(e.variables, scope,
                                    [&] { ground_effect(e.children[0], scope, time, out); });
                return;
            case K::When: return ground_conditional(e, scope, time, out);
        }
    }

    void ground_conditional(const Effect& e, Scope& scope, int time, Effects& out) {
        Dnf condition = ground_condition(e.condition[0], scope, false, kNone);
        Effects body;
        ground_effect(e.children[0], scope, time, body);
        out.defined &= body.defined;
        for (const auto& clause : condition) {
            for (int part : {kStart, kEnd}) {
                const EffectSet& effects = part == kStart ? body.start : body.end;
                if (effects.empty()) continue;
                ConditionalEffect ce;
                for (const auto& l : clause) {
                    if (l.time != kNone && l.time != part)
                        throw UnsupportedFeature(
                            "conditional effect whose condition and effect are at different times");
                    add_literal(ce.condition, l);
                }
                ce.adds = effects.adds;
                ce.deletes = effects.deletes;
                ce.numeric = effects.numeric;
                (part == kStart ? out.start : out.end).conditional.push_back(std::move(ce));
            }
        }
    }

    // ---- actions -----------------------------------------------------------

    void instantiate_actions() {
        for (size_t i = 0; i < schemas_.size(); ++i)
            if (!schemas_[i].head)
                for (const auto& b : bindings_[i]) instantiate(schemas_[i], b);
    }

    // ---- axioms ------------------------------------------------------------

    // One axiom per disjunct of each reachable rule instance's body, in
    // layer order: what the evaluator and the relaxed graph read.
    void instantiate_axioms() {
        if (domain_.derived.empty()) return;
        std::map<Name, size_t> layer;
        try {
            layer = pddl::derived_strata(domain_);
        } catch (const std::invalid_argument& e) {
            throw UnsupportedFeature(e.what());
        }
        derived_layer_.assign(task_.facts.size(), -1);
        for (size_t f = 0; f < task_.facts.size(); ++f)
            if (auto it = layer.find(task_.facts[f].name); it != layer.end())
                derived_layer_[f] = static_cast<int>(it->second);
        for (size_t i = 0; i < schemas_.size(); ++i) {
            const Schema& s = schemas_[i];
            if (!s.head) continue;
            for (const auto& b : bindings_[i]) {
                Scope scope = scope_of(s, b);
                const FactId head = fact_ids_.at(ground_tuple(*s.head, predicate_index_.at(*s.name), scope));
                for (const Clause& clause : ground_condition(*s.condition, scope, false, kNone)) {
                    Axiom axiom{head, {}, derived_layer_[head]};
                    for (const Literal& l : clause) add_literal(axiom.body, l);
                    task_.axioms.push_back(std::move(axiom));
                }
            }
        }
    }

    void instantiate(const Schema& s, const std::vector<int>& binding) {
        Scope scope = scope_of(s, binding);
        mentioned_.clear();
        Dnf condition = ground_condition(*s.condition, scope, false, kNone);
        if (condition.empty()) {
            ++pruned_;
            return;
        }
        Effects effects;
        ground_effect(*s.effect, scope, s.duration ? kStart : kNone, effects);
        GroundAction base;
        base.schema = *s.name;
        base.internal = internal_.count(*s.name) != 0;
        for (int o : binding) base.args.push_back(objects_[o].name);
        base.durative = s.duration != nullptr;
        if (!effects.defined || (base.durative && !ground_duration(*s.duration, scope, base))) {
            ++pruned_;
            return;
        }
        base.start_effects = std::move(effects.start);
        base.end_effects = std::move(effects.end);
        base.effects_use_duration = uses_duration(base.start_effects) || uses_duration(base.end_effects);
        for (const auto& [time, fact] : mentioned_)
            (time == kOverAll ? base.invariant_reads
             : time == kEnd   ? base.end_reads
                              : base.start_reads)
                .push_back(fact);
        for (const auto& clause : condition) {
            GroundAction a = base;
            for (const auto& l : clause) add_literal(slot(a, l.time), l);
            task_.actions.push_back(std::move(a));
        }
    }

    static bool uses_duration(const EffectSet& e) {
        auto any = [](const std::vector<NumericEffect>& v) {
            return std::any_of(v.begin(), v.end(),
                               [](const NumericEffect& n) { return n.value.mentions_duration(); });
        };
        return any(e.numeric) || std::any_of(e.conditional.begin(), e.conditional.end(),
                                             [&](const ConditionalEffect& c) { return any(c.numeric); });
    }

    bool ground_duration(const std::vector<pddl::DurationConstraint>& constraints, const Scope& scope,
                         GroundAction& a) {
        a.duration.min = Expr{Expr::Kind::Number, 0.0, -1, {}};
        a.duration.max = Expr{Expr::Kind::Number, kInfinity, -1, {}};
        for (const auto& dc : constraints) {
            auto v = ground_expr(dc.value, scope);
            if (!v) return false;
            if (dc.comparison != pddl::Comparison::LessEqual && dc.comparison != pddl::Comparison::Less)
                a.duration.min = *v;
            if (dc.comparison != pddl::Comparison::GreaterEqual && dc.comparison != pddl::Comparison::Greater)
                a.duration.max = *v;
        }
        const auto& lo = a.duration.min;
        const auto& hi = a.duration.max;
        if (lo.is_constant() && hi.is_constant() && (lo.value > hi.value || hi.value < 0)) return false;
        return true;
    }

    // ---- initial state, goal, metric ---------------------------------------

    void ground_initial_state() {
        for (const auto& a : problem_.init) {
            auto it = fact_ids_.find(atom_tuple(a));
            if (it != fact_ids_.end() && !domain_.is_derived(a.name))
                task_.initial_facts.push_back(it->second);
        }
        std::sort(task_.initial_facts.begin(), task_.initial_facts.end());
        task_.initial_facts.erase(std::unique(task_.initial_facts.begin(), task_.initial_facts.end()),
                                  task_.initial_facts.end());
        for (const auto& til : problem_.timed_literals) {
            auto it = fact_ids_.find(atom_tuple(til.atom));
            if (it == fact_ids_.end() || domain_.is_derived(til.atom.name))
                continue;  // never holds, or derived
            task_.timed_literals.push_back({til.time, it->second, til.positive});
        }
        std::stable_sort(task_.timed_literals.begin(), task_.timed_literals.end(),
                         [](const TimedLiteral& a, const TimedLiteral& b) { return a.time < b.time; });
    }

    FactId synthetic_fact(const Name& name) {
        task_.facts.push_back({name, {}});
        return static_cast<FactId>(task_.facts.size() - 1);
    }

    void ground_goal() {
        Scope scope;
        Dnf goal = ground_condition(problem_.goal, scope, false, kNone);
        if (goal.empty()) {
            task_.goal.positive.push_back(synthetic_fact("plansim-goal-is-false"));
            return;
        }
        if (goal.size() == 1) {
            for (const auto& l : goal[0]) add_literal(task_.goal, l);
            return;
        }
        // A disjunctive goal: one internal action per disjunct achieves a fresh fact.
        const FactId reached = synthetic_fact("plansim-goal-reached");
        for (const auto& clause : goal) {
            GroundAction a;
            a.schema = "plansim-reach-goal";
            a.internal = true;
            for (const auto& l : clause) add_literal(a.at_start, l);
            a.start_effects.adds.push_back(reached);
            task_.actions.push_back(std::move(a));
        }
        task_.goal.positive.push_back(reached);
    }

    void ground_metric() {
        if (!problem_.metric) return;
        auto e = ground_expr(problem_.metric->expression, {});
        if (!e) return;  // an undefined metric cannot guide search; the validator reports it
        task_.has_metric = true;
        task_.metric.minimize = problem_.metric->minimize;
        task_.metric.expression = std::move(*e);
        std::vector<VarId> vars;
        task_.metric.expression.collect_vars(vars);
        task_.metric.uses_total_time =
            std::find(vars.begin(), vars.end(), task_.total_time_var) != vars.end() &&
            task_.total_time_var >= 0;
    }

    const pddl::Domain& domain_;
    const pddl::Problem& problem_;
    const std::set<Name>& internal_;  // compiled actions (constraint monitors), never in a plan
    Task task_;

    std::vector<pddl::TypedName> objects_;
    std::unordered_map<Name, int> object_index_, predicate_index_, function_index_;
    std::map<std::string, std::vector<int>> type_cache_;
    std::vector<Schema> schemas_;
    std::vector<bool> fluent_predicates_, fluent_functions_;
    TupleSet static_true_, reachable_;
    std::map<Tuple, double> initial_values_;
    std::vector<std::vector<std::vector<int>>> bindings_;
    std::unordered_map<Tuple, FactId, TupleHash> fact_ids_;
    std::map<Tuple, VarId> var_ids_;
    std::vector<std::pair<int, FactId>> mentioned_;  // (time, fact) of the condition being ground
    std::vector<int> derived_layer_;                 // fact -> its axioms' layer, -1 when not derived
    std::map<std::string, FactId> compiled_;         // a disjunction made a derived fact (as_derived)
    int compiled_count_ = 0;
    size_t pruned_ = 0;
    int rounds_ = 0;
};

}  // namespace

Task ground(const pddl::Domain& domain, const pddl::Problem& problem, GroundingStats* stats) {
    const bool constrained = !domain.constraints.is_true() || !problem.constraints.is_true();
    if (!constrained) {
        reject_unplannable(domain, problem);
        return Grounder(domain, problem, {}).run(stats);
    }
    CompiledConstraints c = compile_constraints(domain, problem);
    reject_unplannable(c.domain, c.problem);
    return Grounder(c.domain, c.problem, c.internal_actions).run(stats);
}

}  // namespace plansim::grounding
