#include "planning/grounding/derived_unfolding.hpp"

#include <functional>
#include <map>
#include <set>
#include <string>

#include "planning/grounding/grounder.hpp"

namespace plansim::grounding {
namespace {

using pddl::Condition;
using pddl::Effect;
using pddl::Name;
using Renaming = std::map<Name, Name>;

void rename_atom(pddl::Atom& a, const Renaming& r) {
    for (auto& t : a.args)
        if (auto it = r.find(t.name); it != r.end()) t.name = it->second;
}

void rename_expr(pddl::NumericExpr& e, const Renaming& r) {
    rename_atom(e.head, r);
    for (auto& c : e.children) rename_expr(c, r);
}

class Unfolder {
public:
    explicit Unfolder(const pddl::Domain& d) {
        for (const auto& rule : d.derived) rules_[rule.predicate].push_back(&rule);
        for (const auto& [name, rules] : rules_) refuse_recursion(name);
    }

    Condition condition(const Condition& c) {
        if (c.kind == Condition::Kind::Atom && rules_.count(c.atom.name)) return unfold(c.atom);
        Condition out = c;
        for (auto& child : out.children) child = condition(child);
        return out;
    }

    Effect effect(const Effect& e) {
        Effect out = e;
        for (auto& c : out.condition) c = condition(c);
        for (auto& child : out.children) child = effect(child);
        return out;
    }

private:
    // (p a b) as (or body1[a b] body2[a b] ...), bodies unfolded in turn.
    Condition unfold(const pddl::Atom& atom) {
        Condition any;
        any.kind = Condition::Kind::Or;
        for (const pddl::DerivedPredicate* rule : rules_.at(atom.name)) {
            Renaming r;
            for (size_t i = 0; i < rule->parameters.size(); ++i)
                r[rule->parameters[i].name] = atom.args.at(i).name;
            any.children.push_back(condition(renamed(rule->body, r)));
        }
        return any;
    }

    // The body with parameters replaced and bound variables made fresh, so
    // that no argument is captured by a quantifier of the body.
    Condition renamed(Condition c, Renaming r) {
        if (c.kind == Condition::Kind::Exists || c.kind == Condition::Kind::Forall)
            for (auto& v : c.variables) {
                const Name fresh = v.name + "-d" + std::to_string(++fresh_);
                r[v.name] = fresh;
                v.name = fresh;
            }
        rename_atom(c.atom, r);
        for (auto& e : c.operands) rename_expr(e, r);
        for (auto& child : c.children) child = renamed(std::move(child), r);
        return c;
    }

    void refuse_recursion(const Name& start) const {
        std::set<Name> seen;
        std::vector<Name> todo{start};
        while (!todo.empty()) {
            const Name p = todo.back();
            todo.pop_back();
            for (const auto* rule : rules_.at(p))
                each_atom(rule->body, [&](const Name& used) {
                    if (used == start)
                        throw UnsupportedFeature("recursive derived predicate " + start +
                                                 " (:derived): this planner unfolds derived predicates into "
                                                 "conditions, and recursion has no finite unfolding");
                    if (rules_.count(used) && seen.insert(used).second) todo.push_back(used);
                });
        }
    }

    static void each_atom(const Condition& c, const std::function<void(const Name&)>& f) {
        if (c.kind == Condition::Kind::Atom) f(c.atom.name);
        for (const auto& child : c.children) each_atom(child, f);
    }

    std::map<Name, std::vector<const pddl::DerivedPredicate*>> rules_;
    int fresh_ = 0;
};

}  // namespace

pddl::Domain unfold_derived(const pddl::Domain& domain) {
    Unfolder u(domain);
    pddl::Domain out = domain;
    for (auto& a : out.actions) {
        a.precondition = u.condition(a.precondition);
        a.effect = u.effect(a.effect);
    }
    for (auto& a : out.durative_actions) {
        a.condition = u.condition(a.condition);
        a.effect = u.effect(a.effect);
    }
    out.derived.clear();
    return out;
}

pddl::Condition unfold_derived(const pddl::Domain& domain, const pddl::Condition& condition) {
    return Unfolder(domain).condition(condition);
}

}  // namespace plansim::grounding
