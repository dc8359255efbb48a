#include "planning/grounding/task.hpp"

#include <cmath>
#include <utility>

namespace plansim::grounding {

double Expr::eval(const std::vector<double>& values, double duration) const {
    switch (kind) {
        case Kind::Number: return value;
        case Kind::Var: return values[var];
        case Kind::Duration: return duration;
        case Kind::Negate: return -children[0].eval(values, duration);
        default: break;
    }
    const double l = children[0].eval(values, duration);
    const double r = children[1].eval(values, duration);
    switch (kind) {
        case Kind::Add: return l + r;
        case Kind::Subtract: return l - r;
        case Kind::Multiply: return l * r;
        case Kind::Divide: return r == 0.0 ? std::nan("") : l / r;
        default: return std::nan("");
    }
}

void Expr::collect_vars(std::vector<VarId>& out) const {
    if (kind == Kind::Var) out.push_back(var);
    for (const auto& c : children) c.collect_vars(out);
}

bool Expr::mentions_duration() const {
    if (kind == Kind::Duration) return true;
    for (const auto& c : children)
        if (c.mentions_duration()) return true;
    return false;
}

bool NumericCondition::holds(const std::vector<double>& values, double duration) const {
    const double l = lhs.eval(values, duration);
    const double r = rhs.eval(values, duration);
    if (std::isnan(l) || std::isnan(r)) return false;  // undefined never satisfies
    switch (comparison) {
        case pddl::Comparison::Less: return l < r;
        case pddl::Comparison::LessEqual: return l <= r;
        case pddl::Comparison::Equal: return std::abs(l - r) <= 1e-9 * std::max(1.0, std::abs(l));
        case pddl::Comparison::GreaterEqual: return l >= r;
        case pddl::Comparison::Greater: return l > r;
    }
    return false;
}

std::vector<char> variables_read(const Task& task) {
    std::vector<VarId> read;
    auto conditions = [&](const ConditionSet& c) {
        for (const auto& n : c.numeric) {
            n.lhs.collect_vars(read);
            n.rhs.collect_vars(read);
        }
    };
    auto effect_conditions = [&](const EffectSet& e) {
        for (const auto& c : e.conditional) conditions(c.condition);
    };
    conditions(task.goal);
    for (const auto& a : task.axioms) conditions(a.body);
    for (const auto& a : task.actions) {
        for (const auto* c : {&a.at_start, &a.over_all, &a.at_end}) conditions(*c);
        for (const auto* e : {&a.start_effects, &a.end_effects}) effect_conditions(*e);
        a.duration.min.collect_vars(read);
        a.duration.max.collect_vars(read);
    }
    std::vector<char> is_read(task.variables.size(), 0);
    for (auto v : read) is_read[v] = 1;
    for (bool grew = true; grew;) {
        grew = false;
        auto effects = [&](const std::vector<NumericEffect>& list) {
            for (const auto& n : list) {
                if (!is_read[n.var]) continue;
                read.clear();
                n.value.collect_vars(read);
                for (auto v : read) grew |= !std::exchange(is_read[v], 1);
            }
        };
        for (const auto& a : task.actions)
            for (const auto* e : {&a.start_effects, &a.end_effects}) {
                effects(e->numeric);
                for (const auto& c : e->conditional) effects(c.numeric);
            }
    }
    return is_read;
}

std::string GroundAction::text() const {
    std::string s = "(" + schema;
    for (const auto& a : args) s += " " + a;
    return s + ")";
}

std::string Task::fact_text(FactId f) const {
    const auto& a = facts[f];
    std::string s = "(" + a.name;
    for (const auto& t : a.args) s += " " + t.name;
    return s + ")";
}

}  // namespace plansim::grounding
