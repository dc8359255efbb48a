// Inside the knowledge base: checking what arrives against the domain, and
// applying checked updates to a model. Kept apart from the services so each
// file reads on its own; not meant for use outside planning/knowledge/.
#pragma once

#include <set>
#include <vector>

#include "planning/knowledge/knowledge_base.hpp"

namespace plansim::knowledge::detail {

// PDDL names are case-insensitive and the model keeps them lower case, so
// everything a caller hands in is folded before it is compared.
Name folded(Name n);
void fold_case(pddl::Atom& a);
void fold_case(pddl::NumericExpr& e);
void fold_case(pddl::Condition& c);

// The conjuncts of a goal: nested Ands flattened, the empty And giving none.
std::vector<pddl::Condition> conjuncts(const pddl::Condition& c);

bool mentions(const pddl::Atom& a, const Name& object);
bool mentions(const pddl::Condition& c, const Name& object);
bool mentions(const pddl::NumericExpr& e, const Name& object);

std::string type_text(const std::vector<Name>& types);

// Checks against the domain and the model's objects (and the domain's
// constants); each check throws KnowledgeError on the first misfit.
class Checker {
public:
    using Scope = std::set<Name>;  // variables bound by enclosing quantifiers

    Checker(const pddl::Domain& domain, const Model& model) : domain_(domain), model_(model) {}

    // An instance or a domain constant, or nullptr.
    const pddl::TypedName* object(const Name& name) const;
    void type(const Name& type) const;
    void fact(const pddl::Atom& fact) const;    // a ground atom of a declared predicate
    void fluent(const pddl::Atom& head) const;  // a ground head of a declared function
    // A goal or query item: no timed parts, no free variables.
    void condition(const pddl::Condition& c, const Scope& scope = {}) const;
    void metric(const pddl::Metric& m) const;

private:
    void expression(const pddl::NumericExpr& e, const Scope& scope, bool total_time) const;
    void term(const pddl::Term& t, const Scope& scope, const std::string& context) const;
    void arguments(const pddl::Atom& a, const std::vector<pddl::TypedName>& parameters,
                   const Scope& scope) const;

    const pddl::Domain& domain_;
    const Model& model_;
};

// Checks `u` against `model` as it is and applies it there, appending the
// changes it made (each with the model's new revision) to `changes`. On a
// KnowledgeError `model` may be half-updated: callers work on a copy.
void apply_update(const pddl::Domain& domain, Model& model, const Update& u, std::vector<Change>& changes);

}  // namespace plansim::knowledge::detail
