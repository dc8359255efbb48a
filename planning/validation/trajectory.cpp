#include "planning/validation/trajectory.hpp"

#include <limits>

#include "planning/pddl/printer.hpp"

namespace plansim::validation {
namespace {

using pddl::Condition;
using K = Condition::Kind;

class ModalJudge {
public:
    ModalJudge(const state::Evaluator& ev, const Trajectory& states) : ev_(ev), states_(states) {}

    bool holds(const Condition& c, const state::Bindings& b) const {
        const size_t n = states_.size();
        auto at = [&](const Condition& x, size_t i) { return ev_.holds(x, states_[i].second, b); };
        switch (c.kind) {
            case K::Always:
                for (size_t i = 0; i < n; ++i)
                    if (!at(c.children[0], i)) return false;
                return true;
            case K::Sometime:
                for (size_t i = 0; i < n; ++i)
                    if (at(c.children[0], i)) return true;
                return false;
            case K::Within:
                for (size_t i = 0; i < n && states_[i].first <= c.bounds[0]; ++i)
                    if (at(c.children[0], i)) return true;
                return false;
            case K::AtMostOnce: {
                int runs = 0;
                for (size_t i = 0; i < n; ++i)
                    if (at(c.children[0], i) && (i == 0 || !at(c.children[0], i - 1))) ++runs;
                return runs <= 1;
            }
            case K::SometimeAfter:  // after each state of φ, ψ now or later
                for (size_t i = 0; i < n; ++i)
                    if (at(c.children[0], i) && !some(c.children[1], b, i, n, kForever)) return false;
                return true;
            case K::SometimeBefore:  // before each state of φ, ψ strictly earlier
                for (size_t i = 0; i < n; ++i)
                    if (at(c.children[0], i) && !some(c.children[1], b, 0, i, kForever)) return false;
                return true;
            case K::AlwaysWithin:
                for (size_t i = 0; i < n; ++i)
                    if (at(c.children[0], i) && !some(c.children[1], b, i, n, states_[i].first + c.bounds[0]))
                        return false;
                return true;
            case K::HoldDuring: return holds_over(c.children[0], b, c.bounds[0], c.bounds[1]);
            case K::HoldAfter: return holds_over(c.children[0], b, c.bounds[0], kForever);
            case K::Timed: return n == 0 || at(c.children[0], n - 1);  // (at end φ)
            default: return ev_.holds(c, states_.back().second, b);
        }
    }

private:
    static constexpr double kForever = std::numeric_limits<double>::infinity();

    // ψ in some state i in [from, to) whose time is at most `until`.
    bool some(const Condition& psi, const state::Bindings& b, size_t from, size_t to, double until) const {
        for (size_t i = from; i < to && states_[i].first <= until; ++i)
            if (ev_.holds(psi, states_[i].second, b)) return true;
        return false;
    }

    // φ in every state in force during part of [from, to).
    bool holds_over(const Condition& phi, const state::Bindings& b, double from, double to) const {
        for (size_t i = 0; i < states_.size(); ++i) {
            const double begins = states_[i].first;
            const double ends = i + 1 < states_.size() ? states_[i + 1].first : kForever;
            if (ends <= from || begins >= to) continue;
            if (!ev_.holds(phi, states_[i].second, b)) return false;
        }
        return true;
    }

    const state::Evaluator& ev_;
    const Trajectory& states_;
};

// Walks and, forall and preference down to each modal operator.
class ConstraintWalk {
public:
    ConstraintWalk(const state::Evaluator& ev, const Trajectory& states, Violations& out)
        : ev_(ev), judge_(ev, states), out_(out) {}

    std::string first_violation(const Condition& c, const state::Bindings& b, const pddl::Name* preference) {
        if (c.kind == K::And) {
            for (const Condition& x : c.children)
                if (std::string v = first_violation(x, b, preference); !v.empty()) return v;
            return "";
        }
        if (c.kind == K::Forall) {
            std::string found;
            ev_.each_binding(c.variables, b, [&](const state::Bindings& inner) {
                found = first_violation(c.children.at(0), inner, preference);
                return found.empty();
            });
            return found;
        }
        if (c.kind == K::Preference) {
            first_violation(c.children.at(0), b, &c.preference);
            return "";
        }
        if (judge_.holds(c, b)) return "";
        if (preference) {
            out_[*preference] += 1;
            return "";
        }
        return pddl::to_pddl(c);
    }

private:
    const state::Evaluator& ev_;
    ModalJudge judge_;
    Violations& out_;
};

}  // namespace

void count_preferences(const state::Evaluator& ev, const Condition& c, const state::State& s,
                       const state::Bindings& b, const state::Phase& phase, Violations& out) {
    switch (c.kind) {
        case K::And:
            for (const Condition& x : c.children) count_preferences(ev, x, s, b, phase, out);
            return;
        case K::Forall:
            ev.each_binding(c.variables, b, [&](const state::Bindings& inner) {
                count_preferences(ev, c.children.at(0), s, inner, phase, out);
                return true;
            });
            return;
        case K::Timed:
            if (!phase.time || c.time == *phase.time) {
                state::Phase inner = phase;
                inner.time.reset();
                count_preferences(ev, c.children.at(0), s, b, inner, out);
            }
            return;
        case K::Preference:
            if (!ev.holds(c.children.at(0), s, b, phase)) out[c.preference] += 1;
            return;
        default: return;
    }
}

std::string judge_constraints(const state::Evaluator& ev, const Condition& constraints,
                              const Trajectory& states, Violations& out) {
    if (constraints.is_true() || states.empty()) return "";
    return ConstraintWalk(ev, states, out).first_violation(constraints, {}, nullptr);
}

pddl::NumericExpr with_violations(pddl::NumericExpr metric, const Violations& counts) {
    if (metric.kind == pddl::NumericExpr::Kind::IsViolated) {
        auto it = counts.find(metric.head.name);
        return pddl::NumericExpr::number(it == counts.end() ? 0.0 : it->second);
    }
    for (auto& child : metric.children) child = with_violations(std::move(child), counts);
    return metric;
}

}  // namespace plansim::validation
