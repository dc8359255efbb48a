#include "planning/state/state.hpp"

#include <algorithm>
#include <cmath>

#include "planning/pddl/printer.hpp"

namespace plansim::state {

using pddl::Condition;
using pddl::Effect;
using pddl::NumericExpr;

std::optional<double> State::value(const pddl::Atom& head) const {
    auto it = fluents.find(head);
    if (it == fluents.end()) return std::nullopt;
    return it->second;
}

void Changes::append(const Changes& other) {
    deletes.insert(deletes.end(), other.deletes.begin(), other.deletes.end());
    adds.insert(adds.end(), other.adds.begin(), other.adds.end());
    numeric.insert(numeric.end(), other.numeric.begin(), other.numeric.end());
}

void apply(const Changes& changes, State& state) {
    for (const auto& a : changes.deletes) state.facts.erase(a);
    for (const auto& a : changes.adds) state.facts.insert(a);
    for (const auto& u : changes.numeric) {
        if (u.op == pddl::AssignOp::Assign) {
            state.fluents[u.fluent] = u.value;
            continue;
        }
        auto it = state.fluents.find(u.fluent);
        if (it == state.fluents.end())
            throw EvalError("update of undefined fluent " + pddl::to_pddl(u.fluent));
        switch (u.op) {
            case pddl::AssignOp::Increase: it->second += u.value; break;
            case pddl::AssignOp::Decrease: it->second -= u.value; break;
            case pddl::AssignOp::ScaleUp: it->second *= u.value; break;
            case pddl::AssignOp::ScaleDown: it->second /= u.value; break;
            case pddl::AssignOp::Assign: break;
        }
    }
}

Evaluator::Evaluator(const pddl::Domain& domain, const std::vector<pddl::TypedName>& objects,
                     double comparison_tolerance)
    : domain_(domain), objects_(objects), comparison_tolerance_(comparison_tolerance) {}

pddl::Name Evaluator::resolve(const pddl::Term& t, const Bindings& b) const {
    if (!t.is_variable()) return t.name;
    auto it = b.find(t.name);
    if (it == b.end()) throw EvalError("unbound variable " + t.name);
    return it->second;
}

pddl::Atom Evaluator::ground(const pddl::Atom& a, const Bindings& b) const {
    pddl::Atom g{a.name, {}};
    g.args.reserve(a.args.size());
    for (const auto& t : a.args) g.args.push_back({resolve(t, b)});
    return g;
}

std::vector<pddl::Name> Evaluator::objects_of_type(const std::vector<pddl::Name>& types) const {
    std::vector<pddl::Name> out;
    for (const auto& o : objects_)
        if (domain_.fits(o.types, types)) out.push_back(o.name);
    return out;
}

template <class Visit>
bool Evaluator::for_each_binding(const std::vector<pddl::TypedName>& vars, const Bindings& b,
                                 Visit&& visit) const {
    // Enumerates the cross product of the variables' objects; `visit` returns
    // false to stop early, and so does this function then.
    std::vector<std::vector<pddl::Name>> domains;
    for (const auto& v : vars) {
        domains.push_back(objects_of_type(v.types));
        if (domains.back().empty()) return true;
    }
    std::vector<size_t> index(vars.size(), 0);
    Bindings inner = b;
    while (true) {
        for (size_t i = 0; i < vars.size(); ++i) inner[vars[i].name] = domains[i][index[i]];
        if (!visit(inner)) return false;
        size_t i = 0;
        while (i < vars.size() && ++index[i] == domains[i].size()) index[i++] = 0;
        if (i == vars.size()) return true;
    }
}

void Evaluator::each_binding(const std::vector<pddl::TypedName>& vars, const Bindings& b,
                             const std::function<bool(const Bindings&)>& visit) const {
    for_each_binding(vars, b, visit);
}

namespace {

bool compare(pddl::Comparison op, double l, double r, double tolerance) {
    if (tolerance > 0.0) {
        const double d = l - r;
        switch (op) {
            case pddl::Comparison::Less: return d < tolerance;
            case pddl::Comparison::LessEqual: return d <= tolerance;
            case pddl::Comparison::Equal: return d < tolerance && d > -tolerance;
            case pddl::Comparison::GreaterEqual: return d >= -tolerance;
            case pddl::Comparison::Greater: return d > -tolerance;
        }
        return false;
    }
    switch (op) {
        case pddl::Comparison::Less: return l < r;
        case pddl::Comparison::LessEqual: return l <= r;
        case pddl::Comparison::Equal: return l == r;
        case pddl::Comparison::GreaterEqual: return l >= r;
        case pddl::Comparison::Greater: return l > r;
    }
    return false;
}

}  // namespace

double Evaluator::value(const NumericExpr& e, const State& s, const Bindings& b, const Phase& phase) const {
    using K = NumericExpr::Kind;
    switch (e.kind) {
        case K::Number: return e.value;
        case K::Duration:
            if (!phase.duration) throw EvalError("?duration used outside a durative action");
            return *phase.duration;
        case K::Fluent: {
            const pddl::Atom head = ground(e.head, b);
            if (auto v = s.value(head)) return *v;
            throw EvalError("undefined fluent " + pddl::to_pddl(head));
        }
        case K::Negate: return -value(e.children.at(0), s, b, phase);
        case K::IsViolated:
            throw EvalError("(is-violated " + e.head.name +
                            ") counts a plan's violations, not a state's value");
        default: break;
    }
    const double l = value(e.children.at(0), s, b, phase);
    const double r = value(e.children.at(1), s, b, phase);
    switch (e.kind) {
        case K::Add: return l + r;
        case K::Subtract: return l - r;
        case K::Multiply: return l * r;
        case K::Divide:
            if (r == 0.0) throw EvalError("division by zero in " + pddl::to_pddl(e));
            return l / r;
        default: throw EvalError("malformed expression");
    }
}

bool Evaluator::holds(const Condition& c, const State& s, const Bindings& b, const Phase& phase) const {
    return holds(c, s, b, phase, Mode::OwnPhase);
}

bool Evaluator::holds(const Condition& c, const State& s, const Bindings& b, const Phase& phase,
                      Mode mode) const {
    using K = Condition::Kind;
    switch (c.kind) {
        case K::And:
            return std::all_of(c.children.begin(), c.children.end(),
                               [&](const Condition& x) { return holds(x, s, b, phase, mode); });
        case K::Or:
            return std::any_of(c.children.begin(), c.children.end(),
                               [&](const Condition& x) { return holds(x, s, b, phase, mode); });
        case K::Not: return !holds(c.children.at(0), s, b, phase, mode);
        case K::Imply:
            return !holds(c.children.at(0), s, b, phase, mode) || holds(c.children.at(1), s, b, phase, mode);
        case K::Exists:
        case K::Forall: return holds_quantified(c, s, b, phase, mode);
        case K::Atom: return s.holds(ground(c.atom, b));
        case K::Equality: return resolve(c.atom.args.at(0), b) == resolve(c.atom.args.at(1), b);
        case K::Compare:
            // A comparison over an undefined fluent is false, not an error:
            // it simply does not hold in this state.
            try {
                return compare(c.comparison, value(c.operands.at(0), s, b, phase),
                               value(c.operands.at(1), s, b, phase), comparison_tolerance_);
            } catch (const EvalError&) {
                return false;
            }
        case K::Timed: {
            Phase inner = phase;
            inner.time.reset();
            // Without a phase every timed part is judged; with one, only its own.
            if (mode == Mode::OwnPhase)
                return (phase.time && c.time != *phase.time) || holds(c.children.at(0), s, b, inner, mode);
            // Inside a conditional effect: each timed part is judged in the
            // state of its own time point.
            const State& at =
                (c.time == pddl::TimeSpec::AtStart && phase.start_state) ? *phase.start_state : s;
            return holds(c.children.at(0), at, b, inner, mode);
        }
        // Soft: a violated preference costs in the metric (the validator
        // counts it) but never makes an action inapplicable or a goal unmet.
        case K::Preference: return true;
        default: break;
    }
    throw EvalError(pddl::first_pddl3_construct(c) + " is judged over a plan's states, not in one state");
}

bool Evaluator::holds_quantified(const Condition& c, const State& s, const Bindings& b, const Phase& phase,
                                 Mode mode) const {
    const bool universal = c.kind == Condition::Kind::Forall;
    bool found = false;
    const bool all = for_each_binding(c.variables, b, [&](const Bindings& inner) {
        const bool h = holds(c.children.at(0), s, inner, phase, mode);
        if (!universal && h) found = true;
        return universal ? h : !h;  // stop at the first counterexample / witness
    });
    return universal ? all : found;
}

namespace {

// `c` with its variables replaced by their objects, for messages.
Condition substitute(Condition c, const Bindings& b) {
    auto sub_atom = [&](pddl::Atom& a) {
        for (auto& t : a.args)
            if (auto it = b.find(t.name); t.is_variable() && it != b.end()) t.name = it->second;
    };
    std::vector<NumericExpr*> stack;
    for (auto& e : c.operands) stack.push_back(&e);
    while (!stack.empty()) {
        NumericExpr* e = stack.back();
        stack.pop_back();
        sub_atom(e->head);
        for (auto& child : e->children) stack.push_back(&child);
    }
    sub_atom(c.atom);
    for (auto& child : c.children) child = substitute(std::move(child), b);
    return c;
}

}  // namespace

std::string Evaluator::first_failure(const Condition& c, const State& s, const Bindings& b,
                                     const Phase& phase) const {
    if (holds(c, s, b, phase)) return {};
    using K = Condition::Kind;
    switch (c.kind) {
        case K::And:
            for (const auto& x : c.children)
                if (!holds(x, s, b, phase)) return first_failure(x, s, b, phase);
            break;
        case K::Timed: {
            Phase inner = phase;
            inner.time.reset();
            return first_failure(c.children.at(0), s, b, inner);
        }
        case K::Compare:
            for (const auto& operand : c.operands) try {
                    value(operand, s, b, phase);
                } catch (const EvalError& e) {
                    return pddl::to_pddl(substitute(c, b)) + " (" + e.what() + ")";
                }
            break;
        default: break;
    }
    return pddl::to_pddl(substitute(c, b));
}

Changes Evaluator::effects(const Effect& e, const State& pre, const Bindings& b, const Phase& phase,
                           EffectReads* reads) const {
    Changes out;
    collect_effects(e, pre, b, phase, out, reads);
    return out;
}

void Evaluator::collect_effects(const Effect& e, const State& pre, const Bindings& b, const Phase& phase,
                                Changes& out, EffectReads* reads) const {
    using K = Effect::Kind;
    switch (e.kind) {
        case K::And:
            for (const auto& x : e.children) collect_effects(x, pre, b, phase, out, reads);
            return;
        case K::Add: out.adds.push_back(ground(e.atom, b)); return;
        case K::Delete: out.deletes.push_back(ground(e.atom, b)); return;
        case K::Numeric:
            out.numeric.push_back({ground(e.target, b), e.op, value(e.value.at(0), pre, b, phase)});
            if (reads) reads->expressions.emplace_back(&e.value.at(0), b);
            return;
        case K::Forall:
            for_each_binding(e.variables, b, [&](const Bindings& inner) {
                collect_effects(e.children.at(0), pre, inner, phase, out, reads);
                return true;
            });
            return;
        case K::When:
            if (holds(e.condition.at(0), pre, b, phase, Mode::EachAtItsTime))
                collect_when(e, pre, b, phase, out, reads);
            return;
        case K::Timed:
            if (!phase.time || e.time == *phase.time) {
                Phase inner = phase;
                inner.time.reset();
                collect_effects(e.children.at(0), pre, b, inner, out, reads);
            }
            return;
    }
}

void Evaluator::collect_when(const Effect& e, const State& pre, const Bindings& b, const Phase& phase,
                             Changes& out, EffectReads* reads) const {
    // The condition counts as read only when its body changes something in
    // this phase: (when (at start c) (at end e)) reads nothing at the start.
    const size_t before = out.adds.size() + out.deletes.size() + out.numeric.size();
    const size_t at = reads ? reads->conditions.size() : 0;
    if (reads) reads->conditions.emplace_back(&e.condition.at(0), b);
    collect_effects(e.children.at(0), pre, b, phase, out, reads);
    const size_t after = out.adds.size() + out.deletes.size() + out.numeric.size();
    if (reads && after == before) reads->conditions.erase(reads->conditions.begin() + at);
}

std::vector<pddl::TypedName> universe(const pddl::Domain& domain, const pddl::Problem& problem) {
    std::vector<pddl::TypedName> all = problem.objects;
    for (const auto& c : domain.constants)
        if (!problem.find_object(c.name)) all.push_back(c);
    return all;
}

State initial_state(const pddl::Problem& problem) {
    State s;
    s.facts.insert(problem.init.begin(), problem.init.end());
    for (const auto& f : problem.init_fluents) s.fluents[f.head] = f.value;
    return s;
}

}  // namespace plansim::state
