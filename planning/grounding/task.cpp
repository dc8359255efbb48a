#include "planning/grounding/task.hpp"

#include <cmath>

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
