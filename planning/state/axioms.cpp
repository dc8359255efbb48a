#include "planning/state/axioms.hpp"

#include <map>

namespace plansim::state {

Axioms::Axioms(const pddl::Domain& domain, const Evaluator& evaluator) : ev_(evaluator) {
    const std::map<pddl::Name, size_t> level = pddl::derived_strata(domain);
    for (const auto& r : domain.derived) {
        derived_.insert(r.predicate);
        const size_t l = level.at(r.predicate);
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
