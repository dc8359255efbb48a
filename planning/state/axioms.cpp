#include "planning/state/axioms.hpp"

#include <functional>
#include <map>
#include <stdexcept>

namespace plansim::state {
namespace {

using pddl::Condition;

// Calls `use(predicate, negated)` for each atom of `c`; an implication's
// antecedent is read negated, as (or (not a) b).
void each_use(const Condition& c, bool negated, const std::function<void(const pddl::Name&, bool)>& use) {
    switch (c.kind) {
        case Condition::Kind::Atom: use(c.atom.name, negated); return;
        case Condition::Kind::Not: each_use(c.children.at(0), !negated, use); return;
        case Condition::Kind::Imply:
            each_use(c.children.at(0), !negated, use);
            each_use(c.children.at(1), negated, use);
            return;
        default:
            for (const Condition& child : c.children) each_use(child, negated, use);
    }
}

}  // namespace

Axioms::Axioms(const pddl::Domain& domain, const Evaluator& evaluator) : ev_(evaluator) {
    for (const auto& r : domain.derived) derived_.insert(r.predicate);
    // A rule's head sits at least as high as what it reads, and above what it
    // reads negated; past one level per predicate, there is a negative cycle.
    std::map<pddl::Name, size_t> level;
    const size_t limit = derived_.size();
    for (bool changed = true; changed;) {
        changed = false;
        for (const auto& r : domain.derived)
            each_use(r.body, false, [&](const pddl::Name& used, bool negated) {
                if (!derived_.count(used)) return;
                const size_t need = level[used] + (negated ? 1 : 0);
                if (level[r.predicate] >= need) return;
                if (need > limit)
                    throw std::invalid_argument(
                        "derived predicate " + r.predicate +
                        " depends on its own negation (the rules are not stratified)");
                level[r.predicate] = need;
                changed = true;
            });
    }
    for (const auto& r : domain.derived) {
        const size_t l = level[r.predicate];
        if (strata_.size() <= l) strata_.resize(l + 1);
        strata_[l].push_back(&r);
    }
}

void Axioms::close(State& s) const {
    if (strata_.empty()) return;
    std::erase_if(s.facts, [&](const pddl::Atom& a) { return derived_.count(a.name) != 0; });
    for (const auto& stratum : strata_)
        for (bool changed = true; changed;) {
            changed = false;
            for (const pddl::DerivedPredicate* r : stratum) {
                pddl::Atom head{r->predicate, {}};
                for (const auto& p : r->parameters) head.args.push_back({p.name});
                ev_.each_binding(r->parameters, {}, [&](const Bindings& b) {
                    pddl::Atom fact = ev_.ground(head, b);
                    if (!s.holds(fact) && ev_.holds(r->body, s, b)) {
                        s.facts.insert(std::move(fact));
                        changed = true;
                    }
                    return true;
                });
            }
        }
}

}  // namespace plansim::state
