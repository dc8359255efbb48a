#include "server/mission/ground_action.hpp"

#include <algorithm>
#include <optional>
#include <stdexcept>

namespace plansim::mission {
namespace {

using pddl::Condition;
using pddl::TimeSpec;

// `a` with the action's parameters replaced; none when a variable of a
// quantifier remains (that atom has no single ground form).
std::optional<pddl::Atom> ground(const pddl::Atom& a, const state::Bindings& b) {
    pddl::Atom out = a;
    for (auto& t : out.args) {
        if (!t.is_variable()) continue;
        auto it = b.find(t.name);
        if (it == b.end()) return std::nullopt;
        t.name = it->second;
    }
    return out;
}

// Fluents an expression reads.
void collect_reads(const pddl::NumericExpr& e, const state::Bindings& b, std::set<pddl::Atom>& out) {
    if (e.kind == pddl::NumericExpr::Kind::Fluent)
        if (auto a = ground(e.head, b)) out.insert(*a);
    for (const auto& c : e.children) collect_reads(c, b, out);
}

// The literals of `c` for time point `t` (all of them when `t` is unset, as
// for a plain action), positive or negative, and under or/imply/quantifiers
// just read (they require nothing one supporter could give).
void collect(const Condition& c, const TimeSpec* t, bool within_timed, bool positive, bool exact,
             const state::Bindings& b, Footprint& out) {
    switch (c.kind) {
        case Condition::Kind::And:
            for (const auto& child : c.children) collect(child, t, within_timed, positive, exact, b, out);
            return;
        case Condition::Kind::Timed:
            if (t && c.time != *t) return;
            for (const auto& child : c.children) collect(child, t, true, positive, exact, b, out);
            return;
        case Condition::Kind::Not:
            for (const auto& child : c.children) collect(child, t, within_timed, !positive, exact, b, out);
            return;
        case Condition::Kind::Atom: {
            if (t && !within_timed) return;  // durative: only under its own Timed node
            const std::optional<pddl::Atom> a = ground(c.atom, b);
            if (!a) return;
            if (!exact)
                out.reads.insert(*a);
            else
                (positive ? out.need_true : out.need_false).insert(*a);
            return;
        }
        case Condition::Kind::Compare:
            if (t && !within_timed) return;
            for (const auto& e : c.operands) collect_reads(e, b, out.reads);
            return;
        case Condition::Kind::Equality: return;
        case Condition::Kind::Or:
        case Condition::Kind::Imply:
        case Condition::Kind::Exists:
        case Condition::Kind::Forall:
        // A preference (PDDL 3) is soft: it requires nothing, it is only read;
        // the constraint operators never stand in an action's condition.
        default:
            for (const auto& child : c.children) collect(child, t, within_timed, positive, false, b, out);
            return;
    }
}

}  // namespace

GroundAction::GroundAction(const pddl::Domain& domain, const plan::PlanStep& step)
    : op_(step.action.name), text_(plan::to_text(step.action)) {
    const std::vector<pddl::TypedName>* parameters = nullptr;
    if ((durative_ = domain.find_durative_action(op_))) {
        parameters = &durative_->parameters;
        if (!step.duration)
            throw std::invalid_argument("plan step " + text_ + " is durative but has no duration");
        duration_ = *step.duration;
    } else if ((plain_ = domain.find_action(op_))) {
        parameters = &plain_->parameters;
    } else {
        throw std::invalid_argument("plan step " + text_ + ": the domain has no operator " + op_);
    }
    if (parameters->size() != step.action.args.size())
        throw std::invalid_argument("plan step " + text_ + ": " + op_ + " takes " +
                                    std::to_string(parameters->size()) + " arguments");
    for (size_t i = 0; i < parameters->size(); ++i) {
        bindings_[(*parameters)[i].name] = step.action.args[i].name;
        arguments_.push_back(step.action.args[i].name);
    }
}

const pddl::Condition* GroundAction::condition(TimeSpec t) const {
    if (durative_) return &durative_->condition;
    return t == TimeSpec::AtStart ? &plain_->precondition : nullptr;
}

state::Phase GroundAction::phase(TimeSpec t, const state::State* start_state) const {
    if (!durative_) return {};
    return state::Phase{t, duration_, start_state};
}

std::string GroundAction::first_false(const state::Evaluator& evaluator, const state::State& s,
                                      TimeSpec t) const {
    const pddl::Condition* c = condition(t);
    if (!c) return "";
    return evaluator.first_failure(*c, s, bindings_, phase(t));
}

state::Changes GroundAction::effects(const state::Evaluator& evaluator, const state::State& s, TimeSpec t,
                                     const state::State* start_state) const {
    if (t == TimeSpec::OverAll) return {};
    if (durative_) return evaluator.effects(durative_->effect, s, bindings_, phase(t, start_state));
    if (t == TimeSpec::AtEnd) return evaluator.effects(plain_->effect, s, bindings_);
    return {};
}

Footprint GroundAction::footprint(TimeSpec t, const state::Changes& changes) const {
    Footprint out;
    if (const pddl::Condition* c = condition(t)) {
        collect(*c, durative_ ? &t : nullptr, false, true, true, bindings_, out);
    }
    out.adds.insert(changes.adds.begin(), changes.adds.end());
    out.deletes.insert(changes.deletes.begin(), changes.deletes.end());
    for (const auto& u : changes.numeric) out.writes.insert(u.fluent);
    return out;
}

}  // namespace plansim::mission
