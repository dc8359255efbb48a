#include "planning/pddl/ast.hpp"

#include <algorithm>
#include <functional>
#include <stdexcept>

namespace plansim::pddl {
namespace {

template <class T>
const T* find_named(const std::vector<T>& items, const Name& n) {
    auto it = std::find_if(items.begin(), items.end(), [&](const T& x) { return x.name == n; });
    return it == items.end() ? nullptr : &*it;
}

// Calls `use(predicate, negated)` for each atom of `c`; an implication's
// antecedent is read negated, as (or (not a) b).
void each_use(const Condition& c, bool negated, const std::function<void(const Name&, bool)>& use) {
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

std::map<Name, size_t> derived_strata(const Domain& d) {
    std::map<Name, size_t> level;
    for (const auto& r : d.derived) level[r.predicate] = 0;
    // Past one level per predicate, there is a negative cycle.
    const size_t limit = level.size();
    for (bool changed = true; changed;) {
        changed = false;
        for (const auto& r : d.derived)
            each_use(r.body, false, [&](const Name& used, bool negated) {
                auto it = level.find(used);
                if (it == level.end()) return;
                const size_t need = it->second + (negated ? 1 : 0);
                if (level[r.predicate] >= need) return;
                if (need > limit)
                    throw std::invalid_argument(
                        "derived predicate " + r.predicate +
                        " depends on its own negation (the rules are not stratified)");
                level[r.predicate] = need;
                changed = true;
            });
    }
    return level;
}

const char* modal_keyword(Condition::Kind k) {
    switch (k) {
        case Condition::Kind::Always: return "always";
        case Condition::Kind::Sometime: return "sometime";
        case Condition::Kind::Within: return "within";
        case Condition::Kind::AtMostOnce: return "at-most-once";
        case Condition::Kind::SometimeAfter: return "sometime-after";
        case Condition::Kind::SometimeBefore: return "sometime-before";
        case Condition::Kind::AlwaysWithin: return "always-within";
        case Condition::Kind::HoldDuring: return "hold-during";
        case Condition::Kind::HoldAfter: return "hold-after";
        default: return nullptr;
    }
}

std::string first_pddl3_construct(const Condition& c) {
    if (c.kind == Condition::Kind::Preference)
        return c.preference.empty() ? "preference (unnamed)" : "preference " + c.preference;
    if (const char* m = modal_keyword(c.kind)) return std::string("constraint (") + m + " ...)";
    for (const Condition& child : c.children) {
        std::string found = first_pddl3_construct(child);
        if (!found.empty()) return found;
    }
    return "";
}

const TypeDecl* Domain::find_type(const Name& n) const { return find_named(types, n); }
const PredicateDecl* Domain::find_predicate(const Name& n) const { return find_named(predicates, n); }
const FunctionDecl* Domain::find_function(const Name& n) const { return find_named(functions, n); }
const Action* Domain::find_action(const Name& n) const { return find_named(actions, n); }
const DurativeAction* Domain::find_durative_action(const Name& n) const {
    return find_named(durative_actions, n);
}
const TypedName* Domain::find_constant(const Name& n) const { return find_named(constants, n); }
const TypedName* Problem::find_object(const Name& n) const { return find_named(objects, n); }

bool Domain::has_requirement(const Name& r) const {
    return std::find(requirements.begin(), requirements.end(), r) != requirements.end();
}

bool Domain::is_derived(const Name& predicate) const {
    return std::any_of(derived.begin(), derived.end(),
                       [&](const DerivedPredicate& d) { return d.predicate == predicate; });
}

bool Domain::is_subtype(const Name& type, const Name& ancestor) const {
    if (type == ancestor || ancestor == "object") return true;
    // Walk up the hierarchy; the parser rejects cycles, and the visit bound
    // keeps a hand-built model with one from looping.
    std::vector<Name> frontier{type};
    for (size_t steps = 0; !frontier.empty() && steps <= types.size() * types.size(); ++steps) {
        const Name t = frontier.back();
        frontier.pop_back();
        if (t == ancestor) return true;
        if (const TypeDecl* d = find_type(t))
            for (const Name& s : d->supertypes) frontier.push_back(s);
    }
    return false;
}

bool Domain::fits(const std::vector<Name>& object_types, const std::vector<Name>& slot_types) const {
    // An object declared with several types belongs to each (see TypedName), so
    // one fitting type is enough.
    return std::any_of(object_types.begin(), object_types.end(), [&](const Name& ot) {
        return std::any_of(slot_types.begin(), slot_types.end(),
                           [&](const Name& st) { return is_subtype(ot, st); });
    });
}

}  // namespace plansim::pddl
