#include "planning/pddl/printer.hpp"

#include <charconv>
#include <cmath>

namespace plansim::pddl {
namespace {

std::string type_text(const std::vector<Name>& types) {
    if (types.size() == 1) return types[0];
    std::string s = "(either";
    for (const Name& t : types) s += " " + t;
    return s + ")";
}

const char* comparison_text(Comparison c) {
    switch (c) {
        case Comparison::Less: return "<";
        case Comparison::LessEqual: return "<=";
        case Comparison::Equal: return "=";
        case Comparison::GreaterEqual: return ">=";
        case Comparison::Greater: return ">";
    }
    return "=";
}

const char* time_text(TimeSpec t) {
    switch (t) {
        case TimeSpec::AtStart: return "at start";
        case TimeSpec::OverAll: return "over all";
        case TimeSpec::AtEnd: return "at end";
    }
    return "at start";
}

const char* assign_text(AssignOp op) {
    switch (op) {
        case AssignOp::Assign: return "assign";
        case AssignOp::Increase: return "increase";
        case AssignOp::Decrease: return "decrease";
        case AssignOp::ScaleUp: return "scale-up";
        case AssignOp::ScaleDown: return "scale-down";
    }
    return "assign";
}

const char* operator_text(NumericExpr::Kind k) {
    switch (k) {
        case NumericExpr::Kind::Add: return "+";
        case NumericExpr::Kind::Subtract: return "-";
        case NumericExpr::Kind::Multiply: return "*";
        case NumericExpr::Kind::Divide: return "/";
        default: return "-";
    }
}

// Consecutive entries of one type share a "- type". An untyped entry needs an
// explicit "- object" unless nothing follows it: else the next type would
// claim it.
std::vector<std::string> typed_groups(const std::vector<TypedName>& items, bool always_typed) {
    std::vector<std::string> groups;
    for (size_t i = 0; i < items.size();) {
        size_t j = i;
        std::string g;
        for (; j < items.size() && items[j].types == items[i].types; ++j)
            g += (g.empty() ? "" : " ") + items[j].name;
        const bool untyped = items[i].types == std::vector<Name>{"object"};
        if (always_typed || !untyped || j < items.size()) g += " - " + type_text(items[i].types);
        groups.push_back(std::move(g));
        i = j;
    }
    return groups;
}

// Objects and constants: one of several types (see TypedName) goes in the
// grouped list, each further one on a line of its own, as IPC problems write it.
std::vector<std::string> object_lines(const std::vector<TypedName>& objects) {
    std::vector<TypedName> first;
    std::vector<std::string> more;
    for (const TypedName& o : objects) {
        first.push_back({o.name, {o.types.empty() ? Name("object") : o.types[0]}});
        for (size_t k = 1; k < o.types.size(); ++k) more.push_back(o.name + " - " + o.types[k]);
    }
    std::vector<std::string> lines = typed_groups(first, !more.empty());
    lines.insert(lines.end(), more.begin(), more.end());
    return lines;
}

// (+ (+ (+ a b) c) d) prints as (+ a b c d): the parser folds n-ary sums and
// products to the left, so this reads back as the same tree, and a long sum
// does not come out nested deeper than any reader takes.
std::string flat_operation(const NumericExpr& e) {
    std::vector<const NumericExpr*> rights;
    const NumericExpr* left = &e;
    while (left->kind == e.kind && left->children.size() == 2) {
        rights.push_back(&left->children[1]);
        left = &left->children[0];
    }
    std::string out = std::string("(") + operator_text(e.kind) + " " + to_pddl(*left);
    for (auto it = rights.rbegin(); it != rights.rend(); ++it) out += " " + to_pddl(**it);
    return out + ")";
}

std::string join(const std::vector<std::string>& parts, const std::string& sep) {
    std::string out;
    for (const std::string& p : parts) out += (out.empty() ? "" : sep) + p;
    return out;
}

// Writes conditions and effects either on one line or indented, one part of
// a conjunction per line.
class Writer {
public:
    explicit Writer(bool multiline) : multiline_(multiline) {}

    std::string condition(const Condition& c, int indent) {
        switch (c.kind) {
            case Condition::Kind::And: return list("and", c.children, indent);
            case Condition::Kind::Or: return list("or", c.children, indent);
            case Condition::Kind::Not: return "(not " + condition(c.children.at(0), indent) + ")";
            case Condition::Kind::Imply:
                return "(imply" + next(indent + 2) + condition(c.children.at(0), indent + 2) +
                       next(indent + 2) + condition(c.children.at(1), indent + 2) + ")";
            case Condition::Kind::Exists:
            case Condition::Kind::Forall:
                return std::string(c.kind == Condition::Kind::Exists ? "(exists (" : "(forall (") +
                       to_pddl(c.variables) + ")" + next(indent + 2) +
                       condition(c.children.at(0), indent + 2) + ")";
            case Condition::Kind::Atom: return to_pddl(c.atom);
            case Condition::Kind::Equality:
                return "(= " + c.atom.args.at(0).name + " " + c.atom.args.at(1).name + ")";
            case Condition::Kind::Compare:
                return std::string("(") + comparison_text(c.comparison) + " " + to_pddl(c.operands.at(0)) +
                       " " + to_pddl(c.operands.at(1)) + ")";
            case Condition::Kind::Timed:
                return std::string("(") + time_text(c.time) + " " + condition(c.children.at(0), indent) + ")";
            case Condition::Kind::Preference:
                return "(preference " + (c.preference.empty() ? "" : c.preference + " ") +
                       condition(c.children.at(0), indent) + ")";
            case Condition::Kind::Always:
            case Condition::Kind::Sometime:
            case Condition::Kind::Within:
            case Condition::Kind::AtMostOnce:
            case Condition::Kind::SometimeAfter:
            case Condition::Kind::SometimeBefore:
            case Condition::Kind::AlwaysWithin:
            case Condition::Kind::HoldDuring:
            case Condition::Kind::HoldAfter: return modal(c, indent);
        }
        return "()";
    }

    std::string effect(const Effect& e, int indent) {
        switch (e.kind) {
            case Effect::Kind::And: return list("and", e.children, indent);
            case Effect::Kind::Add: return to_pddl(e.atom);
            case Effect::Kind::Delete: return "(not " + to_pddl(e.atom) + ")";
            case Effect::Kind::Forall:
                return "(forall (" + to_pddl(e.variables) + ")" + next(indent + 2) +
                       effect(e.children.at(0), indent + 2) + ")";
            case Effect::Kind::When:
                return "(when" + next(indent + 2) + condition(e.condition.at(0), indent + 2) +
                       next(indent + 2) + effect(e.children.at(0), indent + 2) + ")";
            case Effect::Kind::Numeric:
                return std::string("(") + assign_text(e.op) + " " + to_pddl(e.target) + " " +
                       to_pddl(e.value.at(0)) + ")";
            case Effect::Kind::Timed:
                return std::string("(") + time_text(e.time) + " " + effect(e.children.at(0), indent) + ")";
        }
        return "()";
    }

private:
    std::string modal(const Condition& c, int indent) {
        std::string out = std::string("(") + modal_keyword(c.kind);
        for (double b : c.bounds) out += " " + format_number(b);
        for (const Condition& child : c.children) out += " " + condition(child, indent);
        return out + ")";
    }

    std::string next(int indent) const {
        return multiline_ ? "\n" + std::string(static_cast<size_t>(indent), ' ') : " ";
    }

    template <class Part>
    std::string list(const char* op, const std::vector<Part>& parts, int indent) {
        std::string out = std::string("(") + op;
        for (const Part& p : parts) out += next(indent + 2) + part(p, indent + 2);
        return out + ")";
    }
    std::string part(const Condition& c, int indent) { return condition(c, indent); }
    std::string part(const Effect& e, int indent) { return effect(e, indent); }

    bool multiline_;
};

std::string duration_text(const std::vector<DurationConstraint>& constraints) {
    if (constraints.empty()) return "()";
    if (constraints.size() == 1) return to_pddl(constraints[0]);
    std::string out = "(and";
    for (const DurationConstraint& d : constraints) out += " " + to_pddl(d);
    return out + ")";
}

// A section whose entries each take a line: "(:key\n    a\n    b)".
std::string section(const std::string& key, const std::vector<std::string>& lines) {
    std::string out = "  (" + key;
    for (const std::string& l : lines) out += "\n    " + l;
    return out + ")\n";
}

std::string requirements(const std::vector<Name>& reqs) {
    std::string out = "  (:requirements";
    for (const Name& r : reqs) out += " :" + r;
    return out + ")\n";
}

std::string declaration(const Name& name, const std::vector<TypedName>& params) {
    return params.empty() ? "(" + name + ")" : "(" + name + " " + to_pddl(params) + ")";
}

std::string action_text(const Action& a) {
    Writer w(true);
    return "  (:action " + a.name + "\n    :parameters (" + to_pddl(a.parameters) + ")" +
           "\n    :precondition " + w.condition(a.precondition, 4) + "\n    :effect " +
           w.effect(a.effect, 4) + ")\n";
}

std::string durative_action_text(const DurativeAction& a) {
    Writer w(true);
    return "  (:durative-action " + a.name + "\n    :parameters (" + to_pddl(a.parameters) + ")" +
           "\n    :duration " + duration_text(a.duration) + "\n    :condition " +
           w.condition(a.condition, 4) + "\n    :effect " + w.effect(a.effect, 4) + ")\n";
}

// A type of several parents is declared under its first in the grouped
// lines and once more under each other one, as IPC domains write it (the
// parser merges the declarations).
std::vector<std::string> type_lines(const std::vector<TypeDecl>& types) {
    std::vector<std::string> lines, more;
    for (size_t i = 0; i < types.size();) {
        std::string line;
        size_t j = i;
        for (; j < types.size() && types[j].supertypes.at(0) == types[i].supertypes.at(0); ++j) {
            line += (line.empty() ? "" : " ") + types[j].name;
            for (size_t k = 1; k < types[j].supertypes.size(); ++k)
                more.push_back(types[j].name + " - " + types[j].supertypes[k]);
        }
        lines.push_back(line + " - " + types[i].supertypes[0]);
        i = j;
    }
    lines.insert(lines.end(), more.begin(), more.end());
    return lines;
}

}  // namespace

std::string format_number(double value) {
    char buf[512];
    auto r = std::isfinite(value) ? std::to_chars(buf, buf + sizeof buf, value, std::chars_format::fixed)
                                  : std::to_chars(buf, buf + sizeof buf, value);
    if (r.ec != std::errc()) r = std::to_chars(buf, buf + sizeof buf, value);
    return std::string(buf, r.ptr);
}

std::string to_pddl(const std::vector<TypedName>& typed_list) {
    return join(typed_groups(typed_list, false), " ");
}

std::string to_pddl(const Atom& atom) {
    std::string out = "(" + atom.name;
    for (const Term& t : atom.args) out += " " + t.name;
    return out + ")";
}

std::string to_pddl(const NumericExpr& e) {
    switch (e.kind) {
        case NumericExpr::Kind::Number: return format_number(e.value);
        case NumericExpr::Kind::Fluent: return to_pddl(e.head);
        case NumericExpr::Kind::Duration: return "?duration";
        case NumericExpr::Kind::Negate: return "(- " + to_pddl(e.children.at(0)) + ")";
        case NumericExpr::Kind::IsViolated: return "(is-violated " + e.head.name + ")";
        case NumericExpr::Kind::Add:
        case NumericExpr::Kind::Multiply: return flat_operation(e);
        default:
            return std::string("(") + operator_text(e.kind) + " " + to_pddl(e.children.at(0)) + " " +
                   to_pddl(e.children.at(1)) + ")";
    }
}

std::string to_pddl(const Condition& condition) { return Writer(false).condition(condition, 0); }
std::string to_pddl(const Effect& effect) { return Writer(false).effect(effect, 0); }

std::string to_pddl(const DurationConstraint& d) {
    const std::string c =
        std::string("(") + comparison_text(d.comparison) + " ?duration " + to_pddl(d.value) + ")";
    return d.time ? std::string("(") + time_text(*d.time) + " " + c + ")" : c;
}

std::string to_pddl(const TimedLiteral& t) {
    const std::string atom = t.positive ? to_pddl(t.atom) : "(not " + to_pddl(t.atom) + ")";
    return "(at " + format_number(t.time) + " " + atom + ")";
}

std::string to_pddl(const Domain& d) {
    std::string out = "(define (domain " + d.name + ")\n";
    if (!d.requirements.empty()) out += requirements(d.requirements);
    if (!d.types.empty()) out += section(":types", type_lines(d.types));
    if (!d.constants.empty()) out += section(":constants", object_lines(d.constants));
    std::vector<std::string> lines;
    for (const PredicateDecl& p : d.predicates) lines.push_back(declaration(p.name, p.parameters));
    if (!lines.empty()) out += section(":predicates", lines);
    lines.clear();
    for (const FunctionDecl& f : d.functions) lines.push_back(declaration(f.name, f.parameters));
    if (!lines.empty()) out += section(":functions", lines);
    if (!d.constraints.is_true())
        out += "  (:constraints " + Writer(true).condition(d.constraints, 2) + ")\n";
    for (const Action& a : d.actions) out += action_text(a);
    for (const DurativeAction& a : d.durative_actions) out += durative_action_text(a);
    for (const DerivedPredicate& r : d.derived)
        out += "  (:derived " + declaration(r.predicate, r.parameters) + "\n    " +
               Writer(true).condition(r.body, 4) + ")\n";
    return out + ")\n";
}

std::string to_pddl(const Problem& p) {
    std::string out = "(define (problem " + p.name + ")\n  (:domain " + p.domain_name + ")\n";
    if (!p.requirements.empty()) out += requirements(p.requirements);
    if (!p.objects.empty()) out += section(":objects", object_lines(p.objects));
    std::vector<std::string> init;
    for (const Atom& a : p.init) init.push_back(to_pddl(a));
    for (const FluentValue& f : p.init_fluents)
        init.push_back("(= " + to_pddl(f.head) + " " + format_number(f.value) + ")");
    for (const TimedLiteral& t : p.timed_literals) init.push_back(to_pddl(t));
    out += section(":init", init);
    out += "  (:goal " + Writer(true).condition(p.goal, 2) + ")\n";
    if (!p.constraints.is_true())
        out += "  (:constraints " + Writer(true).condition(p.constraints, 2) + ")\n";
    if (p.metric)
        out += std::string("  (:metric ") + (p.metric->minimize ? "minimize " : "maximize ") +
               to_pddl(p.metric->expression) + ")\n";
    return out + ")\n";
}

}  // namespace plansim::pddl
