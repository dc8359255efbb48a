#include "planning/pddl/parser.hpp"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <map>
#include <optional>
#include <sstream>
#include <unordered_map>
#include <unordered_set>

#include "planning/pddl/error.hpp"
#include "planning/pddl/sexpr.hpp"

namespace plansim::pddl {
namespace {

// Folding (+ a b c ...) into nested binary nodes can build trees far deeper
// than the text's nesting; this bound keeps every later recursive walk (==,
// printing, evaluation, destruction) well inside the stack.
constexpr int kMaxExpressionDepth = 4096;

// ---------------------------------------------------------------------------
// Small helpers over the s-expression tree

[[noreturn]] void fail(const SourceLocation& at, const std::string& message) { throw PddlError(at, message); }
[[noreturn]] void fail(const SExpr& at, const std::string& message) { throw PddlError(at.where, message); }

// A name as a message shows it; one from hostile input may be megabytes long.
std::string shortened(std::string_view s) {
    constexpr size_t kShown = 60;
    return s.size() > kShown ? std::string(s.substr(0, kShown)) + "..." : std::string(s);
}

std::string in_quotes(std::string_view s) { return "'" + shortened(s) + "'"; }

std::string at_line(const SExpr& e) {
    return "line " + std::to_string(e.where.line) + ", column " + std::to_string(e.where.column);
}

// How an expression is named in "... but found X" messages.
std::string describe(const SExpr& e) {
    if (e.is_symbol()) return in_quotes(e.atom);
    if (e.items.empty()) return "'()'";
    if (e.items[0].is_symbol()) return "'(" + e.items[0].atom + " ...)'";
    return "a list";
}

const SExpr& item_at(const SExpr& list, size_t i, const std::string& expected) {
    if (i >= list.items.size()) fail(list.end, "expected " + expected + " but found ')'");
    return list.items[i];
}

void expect_end(const SExpr& list, size_t n, const std::string& closing) {
    if (list.items.size() > n)
        fail(list.items[n], "expected ')' to close " + closing + " but found " + describe(list.items[n]));
}

const SExpr& expect_list(const SExpr& e, const std::string& expected) {
    if (!e.is_list) fail(e, "expected " + expected + " but found " + describe(e));
    return e;
}

// The BNF's <name>: a letter, then letters, digits, '-' and '_'. VAL reads
// no other; "(domain 42)" or an object "<script>x</script>" is refused here,
// not later where it would be shown or stored.
bool is_bnf_name(std::string_view s) {
    if (s.empty() || !std::isalpha(static_cast<unsigned char>(s[0]))) return false;
    return std::all_of(s.begin(), s.end(), [](char c) {
        return std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_';
    });
}

// A name of a type, constant, object, predicate, function or action.
const Name& expect_name(const SExpr& e, const std::string& expected) {
    if (e.is_list || e.atom.empty() || e.atom[0] == '?' || e.atom[0] == ':' || e.atom == "-")
        fail(e, "expected " + expected + " but found " + describe(e));
    if (!is_bnf_name(e.atom))
        fail(e, "expected " + expected + " but found " + describe(e) +
                    " (a name starts with a letter and has only letters, digits, '-' and '_')");
    return e.atom;
}

// The symbol at the head of a non-empty list, or "" (callers then report it).
const std::string& head_symbol(const SExpr& list) {
    static const std::string none;
    return (!list.items.empty() && list.items[0].is_symbol()) ? list.items[0].atom : none;
}

bool looks_numeric(std::string_view s) {
    size_t i = (!s.empty() && (s[0] == '-' || s[0] == '+')) ? 1 : 0;
    if (i < s.size() && s[i] == '.') ++i;
    return i < s.size() && std::isdigit(static_cast<unsigned char>(s[i]));
}

double read_number(const SExpr& e, const std::string& expected) {
    double value = 0.0;
    if (e.is_symbol() && parse_number(e.atom, value)) return value;
    if (e.is_symbol() && looks_numeric(e.atom)) fail(e, "malformed number " + in_quotes(e.atom));
    fail(e, "expected " + expected + " but found " + describe(e));
}

std::string type_text(const std::vector<Name>& types) {
    if (types.size() == 1) return types[0];
    std::string s = "(either";
    for (const Name& t : types) s += " " + t;
    return s + ")";
}

// The symbol naming `type` inside a type spec (a symbol or an either-list).
const SExpr& locate_type(const SExpr& spec, const Name& type) {
    if (spec.is_list)
        for (const SExpr& e : spec.items)
            if (e.is_symbol(type)) return e;
    return spec;
}

std::optional<Comparison> comparison_of(std::string_view op) {
    if (op == "<") return Comparison::Less;
    if (op == "<=") return Comparison::LessEqual;
    if (op == "=") return Comparison::Equal;
    if (op == ">=") return Comparison::GreaterEqual;
    if (op == ">") return Comparison::Greater;
    return std::nullopt;
}

std::optional<Condition::Kind> modal_kind(std::string_view op) {
    using K = Condition::Kind;
    static const std::map<std::string_view, K> kinds = {
        {"always", K::Always},
        {"sometime", K::Sometime},
        {"within", K::Within},
        {"at-most-once", K::AtMostOnce},
        {"sometime-after", K::SometimeAfter},
        {"sometime-before", K::SometimeBefore},
        {"always-within", K::AlwaysWithin},
        {"hold-during", K::HoldDuring},
        {"hold-after", K::HoldAfter},
    };
    auto it = kinds.find(op);
    return it == kinds.end() ? std::nullopt : std::optional<K>(it->second);
}

std::optional<AssignOp> assign_op_of(std::string_view op) {
    if (op == "assign") return AssignOp::Assign;
    if (op == "increase") return AssignOp::Increase;
    if (op == "decrease") return AssignOp::Decrease;
    if (op == "scale-up") return AssignOp::ScaleUp;
    if (op == "scale-down") return AssignOp::ScaleDown;
    return std::nullopt;
}

// (at start X), (at end X), (over all X). A 3-item list ending in a symbol is
// an atom of a predicate that happens to be called `at`.
bool is_timed_form(const SExpr& e) {
    if (e.items.size() < 2 || !e.items[1].is_symbol()) return false;
    if (e.items.size() == 3 && e.items[2].is_symbol()) return false;
    const std::string& h = head_symbol(e);
    const std::string& w = e.items[1].atom;
    return (h == "at" && (w == "start" || w == "end")) || (h == "over" && w == "all");
}

TimeSpec time_of(const SExpr& timed) {
    const std::string& w = timed.items[1].atom;
    return w == "start" ? TimeSpec::AtStart : w == "end" ? TimeSpec::AtEnd : TimeSpec::OverAll;
}

std::string timed_text(const SExpr& timed) {
    return "(" + timed.items[0].atom + " " + timed.items[1].atom + " ...)";
}

// ---------------------------------------------------------------------------
// Typed lists: "a b - t c - (either u v) d"

enum class NameKind { Variable, Object, Type };

// A name from a typed list, with where it and its type were written.
struct Declared {
    TypedName typed;
    const SExpr* name = nullptr;
    const SExpr* type = nullptr;  // nullptr when untyped (then "object")
};

void check_name_kind(const SExpr& e, NameKind kind) {
    if (kind == NameKind::Variable) {
        if (e.is_list || e.atom.size() < 2 || e.atom[0] != '?')
            fail(e, "expected a variable such as ?x but found " + describe(e));
        if (!is_bnf_name(std::string_view(e.atom).substr(1)))
            fail(e,
                 "expected a variable such as ?x but found " + describe(e) +
                     " (after '?', a name starts with a letter and has only letters, digits, '-' and '_')");
        return;
    }
    expect_name(e, kind == NameKind::Type ? "a type name" : "an object name");
}

std::vector<Name> read_type_spec(const SExpr& spec) {
    if (spec.is_symbol()) return {expect_name(spec, "a type name")};
    if (!spec.items.empty() && spec.items[0].is_symbol("either")) {
        std::vector<Name> types;
        for (size_t i = 1; i < spec.items.size(); ++i)
            types.push_back(expect_name(spec.items[i], "a type name in (either ...)"));
        if (types.empty()) fail(spec.end, "expected a type name in (either ...) but found ')'");
        return types;
    }
    fail(spec, "expected a type name or (either TYPE...) but found " + describe(spec));
}

std::vector<Declared> read_typed_list(const SExpr& list, size_t from, NameKind kind) {
    std::vector<Declared> out;
    size_t untyped_from = 0;  // the names the next "- type" applies to
    for (size_t i = from; i < list.items.size(); ++i) {
        const SExpr& e = list.items[i];
        if (!e.is_symbol("-")) {
            check_name_kind(e, kind);
            out.push_back({TypedName{e.atom, {"object"}}, &e, nullptr});
            continue;
        }
        if (out.size() == untyped_from) fail(e, "expected a name before '-' but found '-'");
        const SExpr& spec = item_at(list, ++i, "a type after '-'");
        std::vector<Name> types = read_type_spec(spec);
        for (size_t k = untyped_from; k < out.size(); ++k) {
            out[k].typed.types = types;
            out[k].type = &spec;
        }
        untyped_from = out.size();
    }
    return out;
}

void check_declared_types(const Domain& domain, const Declared& d) {
    for (const Name& t : d.typed.types)
        if (t != "object" && !domain.find_type(t))
            fail(locate_type(*d.type, t), "undeclared type " + in_quotes(t));
}

// Variables of a parameter list or quantifier: types declared, no name twice
// where the name binds something. A predicate's or function's parameters are
// placeholders, and VAL reads "(in ?obj ?obj)" (IPC 2000 logistics).
enum class Binding { Binds, Placeholder };

std::vector<TypedName> read_variables(const Domain& domain, const SExpr& list, size_t from,
                                      Binding binding = Binding::Binds) {
    std::vector<TypedName> vars;
    std::unordered_map<Name, const SExpr*> seen;
    for (const Declared& d : read_typed_list(list, from, NameKind::Variable)) {
        check_declared_types(domain, d);
        auto [it, fresh] = seen.emplace(d.typed.name, d.name);
        if (!fresh && binding == Binding::Binds)
            fail(*d.name, "variable " + shortened(d.typed.name) + " declared twice in this list (first at " +
                              at_line(*it->second) + ")");
        vars.push_back(d.typed);
    }
    return vars;
}

// Objects and constants: a name declared again adds its types (see TypedName).
class ObjectList {
public:
    explicit ObjectList(std::vector<TypedName>& out) : out_(out) {}
    void add(const TypedName& object) {
        auto [it, fresh] = index_.emplace(object.name, out_.size());
        if (fresh) {
            out_.push_back(object);
            return;
        }
        std::vector<Name>& types = out_[it->second].types;
        for (const Name& t : object.types)
            if (std::find(types.begin(), types.end(), t) == types.end()) types.push_back(t);
    }

private:
    std::vector<TypedName>& out_;
    std::unordered_map<Name, size_t> index_;
};

// ---------------------------------------------------------------------------
// Requirements

bool supported_requirement(std::string_view r) {
    static const std::unordered_set<std::string_view> known = {
        "strips", "typing", "negative-preconditions", "disjunctive-preconditions", "equality",
        "existential-preconditions", "universal-preconditions", "quantified-preconditions",
        "conditional-effects", "fluents", "numeric-fluents", "adl", "durative-actions",
        "duration-inequalities", "timed-initial-literals", "action-costs", "derived-predicates",
        "preferences", "constraints", "goal-utilities",
        // PDDL 1.2's axioms, declared by IPC 1998 logistics, which writes none.
        "domain-axioms",
        // Declared by some temporal domains that never write #t; a #t itself is rejected.
        "continuous-effects"};
    return known.count(r) > 0;
}

const char* unsupported_requirement(std::string_view r) {
    static const std::map<std::string_view, const char*> unsupported = {
        {"time", "PDDL+ processes and events"},
        {"object-fluents", "object fluents"},
    };
    auto it = unsupported.find(r);
    return it == unsupported.end() ? nullptr : it->second;
}

std::vector<Name> read_requirements(const SExpr& section) {
    std::vector<Name> out;
    for (size_t i = 1; i < section.items.size(); ++i) {
        const SExpr& e = section.items[i];
        if (e.is_list || e.atom.size() < 2 || e.atom[0] != ':')
            fail(e, "expected a requirement such as :typing but found " + describe(e));
        const std::string name = e.atom.substr(1);
        if (const char* what = unsupported_requirement(name))
            fail(e, "requirement " + in_quotes(e.atom) + " (" + what + ") is not supported");
        if (!supported_requirement(name)) fail(e, "unknown requirement " + in_quotes(e.atom));
        out.push_back(name);
    }
    return out;
}

// ---------------------------------------------------------------------------
// The names a body may use: predicates, functions, constants/objects

struct Vocabulary {
    const Domain& domain;
    std::unordered_map<Name, const PredicateDecl*> predicates;
    std::unordered_map<Name, const FunctionDecl*> functions;
    std::unordered_map<Name, const std::vector<Name>*> objects;  // name -> its types
    std::unordered_set<Name> derived;                            // predicates of :derived rules
    std::unordered_set<Name> preferences;                        // names is-violated may take
    const char* object_word = "constant";                        // "object" in a problem

    explicit Vocabulary(const Domain& d) : domain(d) {
        for (const PredicateDecl& p : d.predicates) predicates.emplace(p.name, &p);
        for (const FunctionDecl& f : d.functions) functions.emplace(f.name, &f);
        for (const TypedName& c : d.constants) objects.emplace(c.name, &c.types);
        for (const DerivedPredicate& r : d.derived) derived.insert(r.predicate);
    }
};

// A parameter of a predicate or function that an argument must fill.
struct Slot {
    const TypedName& parameter;
    const Name& owner;
};

std::string slot_text(const Slot& s) {
    return "parameter " + s.parameter.name + " - " + type_text(s.parameter.types) + " of " +
           in_quotes(s.owner);
}

// Bodies of actions, goals, init facts and metrics: conditions, effects,
// numeric expressions, atoms and terms, checked against a Vocabulary and the
// variables in scope.
class BodyReader {
public:
    // Where a condition or effect stands: an ordinary action or goal; the top of
    // a durative action's condition/effect (where each part needs a time); or
    // inside (at start ...) and the like; or PDDL 3 :constraints, where the
    // modal operators (always ...) stand over plain goal descriptions.
    enum class Ctx { Plain, DurativeTop, DurativeInner, Constraint };

    BodyReader(const Vocabulary& vocab, std::vector<TypedName> scope)
        : vocab_(vocab), scope_(std::move(scope)) {}

    void allow_duration(bool on) { allow_duration_ = on; }
    void allow_total_time(bool on) { allow_total_time_ = on; }
    void ground_only(bool on) { ground_only_ = on; }
    void allow_preferences(bool on) { allow_preferences_ = on; }

    Condition condition(const SExpr& e, Ctx ctx);
    Effect effect(const SExpr& e, Ctx ctx);
    NumericExpr numeric(const SExpr& e) {
        int depth = 0;
        return numeric(e, depth);
    }
    void duration(const SExpr& e, std::optional<TimeSpec> time, std::vector<DurationConstraint>& out);
    Atom predicate_atom(const SExpr& e);
    Atom changeable_atom(const SExpr& e);
    Atom fluent_head(const SExpr& e);

private:
    Condition conjunction(const SExpr& e, Condition::Kind kind, Ctx ctx);
    Condition negation(const SExpr& e, Ctx ctx);
    Condition implication(const SExpr& e, Ctx ctx);
    Condition quantified(const SExpr& e, Condition::Kind kind, Ctx ctx);
    Condition timed_condition(const SExpr& e, Ctx ctx);
    Condition preference(const SExpr& e, Ctx ctx);
    Condition modal(const SExpr& e, Condition::Kind kind);
    Condition comparison(const SExpr& e, Comparison c);
    bool is_term(const SExpr& e) const;

    Effect effect_list(const SExpr& e, Ctx ctx);
    Effect forall_effect(const SExpr& e, Ctx ctx);
    Effect when_effect(const SExpr& e, Ctx ctx);
    Effect timed_effect(const SExpr& e, Ctx ctx);
    Effect delete_effect(const SExpr& e);
    Effect numeric_effect(const SExpr& e, AssignOp op);

    NumericExpr numeric(const SExpr& e, int& depth);
    NumericExpr numeric_symbol(const SExpr& e);
    NumericExpr arithmetic(const SExpr& e, int& depth);
    NumericExpr is_violated(const SExpr& e);

    Term term(const SExpr& e, const Slot* slot);
    Term variable_term(const SExpr& e, const Slot* slot);
    Term object_term(const SExpr& e, const Slot* slot);
    std::vector<Term> arguments(const SExpr& e, const std::vector<TypedName>& params, const Name& owner,
                                const char* what);
    std::vector<TypedName> push_variables(const SExpr& e);

    const Vocabulary& vocab_;
    std::vector<TypedName> scope_;
    bool allow_duration_ = false;
    bool allow_total_time_ = false;
    bool ground_only_ = false;
    bool allow_preferences_ = false;
    bool in_preference_ = false;
};

// ---- conditions ----

Condition BodyReader::condition(const SExpr& e, Ctx ctx) {
    if (e.is_symbol()) fail(e, "expected a condition such as (p ?x) but found " + describe(e));
    if (e.items.empty()) return Condition{};  // "()" is the empty conjunction: true
    const SExpr& head = e.items[0];
    if (head.is_list) fail(head, "expected a predicate name or 'and', 'or', 'not'... but found a list");
    const std::string& h = head.atom;
    if (h == "and") return conjunction(e, Condition::Kind::And, ctx);
    if (is_timed_form(e)) return timed_condition(e, ctx);
    if (h == "forall") return quantified(e, Condition::Kind::Forall, ctx);
    if (h == "preference") return preference(e, ctx);
    if (ctx == Ctx::Constraint) {
        if (auto kind = modal_kind(h)) return modal(e, *kind);
        fail(e,
             "expected a constraint such as (always ...), (sometime ...) or (at-most-once ...) but found " +
                 describe(e));
    }
    if (ctx == Ctx::DurativeTop)
        fail(e,
             "expected (at start ...), (over all ...) or (at end ...) around each condition of a "
             "durative action but found " +
                 describe(e));
    if (h == "or") return conjunction(e, Condition::Kind::Or, ctx);
    if (h == "not") return negation(e, ctx);
    if (h == "imply") return implication(e, ctx);
    if (h == "exists") return quantified(e, Condition::Kind::Exists, ctx);
    if (auto c = comparison_of(h)) return comparison(e, *c);
    Condition atom;
    atom.kind = Condition::Kind::Atom;
    atom.atom = predicate_atom(e);
    return atom;
}

Condition BodyReader::conjunction(const SExpr& e, Condition::Kind kind, Ctx ctx) {
    Condition c;
    c.kind = kind;
    for (size_t i = 1; i < e.items.size(); ++i) c.children.push_back(condition(e.items[i], ctx));
    return c;
}

Condition BodyReader::negation(const SExpr& e, Ctx ctx) {
    Condition c;
    c.kind = Condition::Kind::Not;
    c.children.push_back(condition(item_at(e, 1, "a condition after 'not'"), ctx));
    expect_end(e, 2, "(not ...)");
    return c;
}

Condition BodyReader::implication(const SExpr& e, Ctx ctx) {
    Condition c;
    c.kind = Condition::Kind::Imply;
    c.children.push_back(condition(item_at(e, 1, "the antecedent of 'imply'"), ctx));
    c.children.push_back(condition(item_at(e, 2, "the consequent of 'imply'"), ctx));
    expect_end(e, 3, "(imply ...)");
    return c;
}

std::vector<TypedName> BodyReader::push_variables(const SExpr& e) {
    const SExpr& vars = expect_list(item_at(e, 1, "a variable list such as (?x - type)"),
                                    "a variable list such as (?x - type)");
    std::vector<TypedName> out = read_variables(vocab_.domain, vars, 0);
    scope_.insert(scope_.end(), out.begin(), out.end());
    return out;
}

Condition BodyReader::quantified(const SExpr& e, Condition::Kind kind, Ctx ctx) {
    const std::string what = "(" + e.items[0].atom + " ...)";
    Condition c;
    c.kind = kind;
    c.variables = push_variables(e);
    c.children.push_back(condition(item_at(e, 2, "a condition in " + what), ctx));
    expect_end(e, 3, what);
    scope_.resize(scope_.size() - c.variables.size());
    return c;
}

Condition BodyReader::timed_condition(const SExpr& e, Ctx ctx) {
    if (ctx == Ctx::Constraint) {
        if (time_of(e) != TimeSpec::AtEnd)
            fail(e, in_quotes(e.items[0].atom + " " + e.items[1].atom) +
                        " is not a constraint; (at end ...) is the only time one takes");
        Condition c;
        c.kind = Condition::Kind::Timed;
        c.time = TimeSpec::AtEnd;
        c.children.push_back(condition(item_at(e, 2, "a condition"), Ctx::Plain));
        expect_end(e, 3, timed_text(e));
        return c;
    }
    if (ctx == Ctx::Plain)
        fail(e, in_quotes(e.items[0].atom + " " + e.items[1].atom) +
                    " is only allowed in the condition of a durative action");
    if (ctx == Ctx::DurativeInner)
        fail(e, "time specifiers cannot be nested: " + in_quotes(timed_text(e)) +
                    " inside another (at start/at end/over all ...)");
    Condition c;
    c.kind = Condition::Kind::Timed;
    c.time = time_of(e);
    c.children.push_back(condition(item_at(e, 2, "a condition"), Ctx::DurativeInner));
    expect_end(e, 3, timed_text(e));
    return c;
}

// (preference NAME body) or (preference body): soft, counted by (is-violated
// NAME) in the metric. Its body stands where the preference does.
Condition BodyReader::preference(const SExpr& e, Ctx ctx) {
    if (!allow_preferences_)
        fail(e, "preferences are allowed in goals, preconditions and constraints, not here" +
                    std::string(in_preference_ ? " (one inside another)" : ""));
    Condition c;
    c.kind = Condition::Kind::Preference;
    size_t body = 1;
    if (e.items.size() == 3) {
        c.preference = expect_name(e.items[1], "a preference name");
        body = 2;
    }
    allow_preferences_ = false;
    in_preference_ = true;
    c.children.push_back(condition(item_at(e, body, "a condition in (preference ...)"), ctx));
    allow_preferences_ = true;
    in_preference_ = false;
    expect_end(e, body + 1, "(preference ...)");
    return c;
}

// (always φ), (within 10 φ), (sometime-before φ ψ), (hold-during 2 5 φ)...:
// the times first, then one or two goal descriptions.
Condition BodyReader::modal(const SExpr& e, Condition::Kind kind) {
    const std::string what = "(" + e.items[0].atom + " ...)";
    size_t times = 0, bodies = 1;
    switch (kind) {
        case Condition::Kind::Within:
        case Condition::Kind::HoldAfter: times = 1; break;
        case Condition::Kind::HoldDuring: times = 2; break;
        case Condition::Kind::AlwaysWithin:
            times = 1;
            bodies = 2;
            break;
        case Condition::Kind::SometimeAfter:
        case Condition::Kind::SometimeBefore: bodies = 2; break;
        default: break;
    }
    Condition c;
    c.kind = kind;
    for (size_t i = 1; i <= times; ++i) c.bounds.push_back(read_number(item_at(e, i, "a time"), "a time"));
    for (size_t i = times + 1; i <= times + bodies; ++i)
        c.children.push_back(condition(item_at(e, i, "a condition in " + what), Ctx::Plain));
    expect_end(e, times + bodies + 1, what);
    return c;
}

// (= a b) compares objects when both sides are names or variables; numbers and
// parenthesised expressions make it a numeric comparison.
bool BodyReader::is_term(const SExpr& e) const {
    return e.is_symbol() && !looks_numeric(e.atom) && e.atom != "?duration" && e.atom != "#t";
}

Condition BodyReader::comparison(const SExpr& e, Comparison cmp) {
    const std::string what = "(" + e.items[0].atom + " ...)";
    const SExpr& lhs = item_at(e, 1, "a first operand of " + in_quotes(e.items[0].atom));
    const SExpr& rhs = item_at(e, 2, "a second operand of " + in_quotes(e.items[0].atom));
    expect_end(e, 3, what);
    Condition c;
    if (cmp == Comparison::Equal && is_term(lhs) && is_term(rhs)) {
        c.kind = Condition::Kind::Equality;
        c.atom.args = {term(lhs, nullptr), term(rhs, nullptr)};
        return c;
    }
    c.kind = Condition::Kind::Compare;
    c.comparison = cmp;
    c.operands.push_back(numeric(lhs));
    c.operands.push_back(numeric(rhs));
    return c;
}

// ---- effects ----

Effect BodyReader::effect(const SExpr& e, Ctx ctx) {
    if (e.is_symbol()) fail(e, "expected an effect such as (p ?x) or (not (p ?x)) but found " + describe(e));
    if (e.items.empty()) return Effect{};  // "()": no effect
    const SExpr& head = e.items[0];
    if (head.is_list) fail(head, "expected a predicate name or 'and', 'not'... but found a list");
    const std::string& h = head.atom;
    if (h == "and") return effect_list(e, ctx);
    if (h == "forall") return forall_effect(e, ctx);
    if (h == "when") return when_effect(e, ctx);
    if (is_timed_form(e)) return timed_effect(e, ctx);
    if (ctx == Ctx::DurativeTop)
        fail(e,
             "expected (at start ...) or (at end ...) around each effect of a durative action "
             "but found " +
                 describe(e));
    if (h == "not") return delete_effect(e);
    if (auto op = assign_op_of(h)) return numeric_effect(e, *op);
    if (h == "or" || h == "imply" || h == "exists" || comparison_of(h))
        fail(head, "expected an effect but found the condition " + in_quotes(h));
    Effect add;
    add.kind = Effect::Kind::Add;
    add.atom = changeable_atom(e);
    return add;
}

Effect BodyReader::effect_list(const SExpr& e, Ctx ctx) {
    Effect all;
    for (size_t i = 1; i < e.items.size(); ++i) all.children.push_back(effect(e.items[i], ctx));
    return all;
}

Effect BodyReader::forall_effect(const SExpr& e, Ctx ctx) {
    Effect f;
    f.kind = Effect::Kind::Forall;
    f.variables = push_variables(e);
    f.children.push_back(effect(item_at(e, 2, "an effect in (forall ...)"), ctx));
    expect_end(e, 3, "(forall ...)");
    scope_.resize(scope_.size() - f.variables.size());
    return f;
}

// In a durative action, (when (at start c) (at end e)): the condition and the
// effect carry their own times, so both are read as at the top.
Effect BodyReader::when_effect(const SExpr& e, Ctx ctx) {
    Effect w;
    w.kind = Effect::Kind::When;
    w.condition.push_back(condition(item_at(e, 1, "a condition after 'when'"), ctx));
    w.children.push_back(effect(item_at(e, 2, "an effect in (when ...)"), ctx));
    expect_end(e, 3, "(when ...)");
    return w;
}

Effect BodyReader::timed_effect(const SExpr& e, Ctx ctx) {
    if (e.items[0].atom == "over")
        fail(e, "effects happen 'at start' or 'at end'; 'over all' is only for conditions");
    if (ctx == Ctx::Plain)
        fail(e, in_quotes(e.items[0].atom + " " + e.items[1].atom) +
                    " is only allowed in the effect of a durative action");
    if (ctx == Ctx::DurativeInner)
        fail(e, "time specifiers cannot be nested: " + in_quotes(timed_text(e)) +
                    " inside another (at start/at end ...)");
    Effect t;
    t.kind = Effect::Kind::Timed;
    t.time = time_of(e);
    t.children.push_back(effect(item_at(e, 2, "an effect"), Ctx::DurativeInner));
    expect_end(e, 3, timed_text(e));
    return t;
}

Effect BodyReader::delete_effect(const SExpr& e) {
    const SExpr& atom = expect_list(item_at(e, 1, "an atom after 'not'"), "an atom such as (p ?x)");
    expect_end(e, 2, "(not ...)");
    Effect del;
    del.kind = Effect::Kind::Delete;
    if (atom.items.empty() || !atom.items[0].is_symbol())
        fail(atom, "expected an atom such as (p ?x) but found " + describe(atom));
    del.atom = changeable_atom(atom);
    return del;
}

Effect BodyReader::numeric_effect(const SExpr& e, AssignOp op) {
    const std::string what = "(" + e.items[0].atom + " ...)";
    Effect n;
    n.kind = Effect::Kind::Numeric;
    n.op = op;
    n.target = fluent_head(item_at(e, 1, "a function such as (fuel ?v)"));
    n.value.push_back(numeric(item_at(e, 2, "a value for " + in_quotes(e.items[0].atom))));
    expect_end(e, 3, what);
    return n;
}

// ---- durations ----

void BodyReader::duration(const SExpr& e, std::optional<TimeSpec> time,
                          std::vector<DurationConstraint>& out) {
    if (e.is_symbol())
        fail(e, "expected a duration constraint such as (= ?duration 10) but found " + describe(e));
    if (e.items.empty()) return;  // "()": unconstrained
    const std::string& h = head_symbol(e);
    if (h == "and") {
        for (size_t i = 1; i < e.items.size(); ++i) duration(e.items[i], time, out);
        return;
    }
    if (!time && is_timed_form(e) && h == "at") {
        duration(item_at(e, 2, "a duration constraint"), time_of(e), out);
        expect_end(e, 3, timed_text(e));
        return;
    }
    const std::optional<Comparison> cmp = comparison_of(h);
    if (!cmp || *cmp == Comparison::Less || *cmp == Comparison::Greater)
        fail(e,
             "expected (= ?duration ...), (<= ?duration ...) or (>= ?duration ...) but found " + describe(e));
    const SExpr& var = item_at(e, 1, "?duration");
    if (!var.is_symbol("?duration")) fail(var, "expected ?duration but found " + describe(var));
    DurationConstraint dc;
    dc.comparison = *cmp;
    dc.value = numeric(item_at(e, 2, "a duration value"));
    dc.time = time;
    expect_end(e, 3, "(" + h + " ?duration ...)");
    out.push_back(std::move(dc));
}

// ---- numeric expressions ----

NumericExpr BodyReader::numeric(const SExpr& e, int& depth) {
    depth = 1;
    if (e.is_symbol()) return numeric_symbol(e);
    if (e.items.empty()) fail(e, "expected a number or a numeric expression but found '()'");
    const SExpr& head = e.items[0];
    if (head.is_list) fail(head, "expected a function name or an operator such as '+' but found a list");
    const std::string& h = head.atom;
    if (h == "+" || h == "-" || h == "*" || h == "/") return arithmetic(e, depth);
    if (h == "#t") fail(head, "continuous effects (#t) are not supported");
    if (h == "is-violated" && allow_total_time_) return is_violated(e);
    return NumericExpr::fluent(fluent_head(e));
}

// (is-violated NAME) in a metric: NAME is a preference of the domain or problem.
NumericExpr BodyReader::is_violated(const SExpr& e) {
    const SExpr& name = item_at(e, 1, "a preference name");
    expect_name(name, "a preference name");
    expect_end(e, 2, "(is-violated NAME)");
    if (!vocab_.preferences.count(name.atom)) fail(name, "no preference named " + in_quotes(name.atom));
    NumericExpr v;
    v.kind = NumericExpr::Kind::IsViolated;
    v.head.name = name.atom;
    return v;
}

NumericExpr BodyReader::numeric_symbol(const SExpr& e) {
    const std::string& s = e.atom;
    if (s == "?duration") {
        if (!allow_duration_)
            fail(e, "?duration is only available in the conditions and effects of a durative action");
        return NumericExpr{NumericExpr::Kind::Duration, 0.0, {}, {}};
    }
    if (s == "#t") fail(e, "continuous effects (#t) are not supported");
    if (s[0] == '?')
        fail(e, "expected a number or a numeric expression but found the variable " + shortened(s) +
                    " (variables stand for objects, not numbers)");
    double value = 0.0;
    if (parse_number(s, value)) return NumericExpr::number(value);
    if (looks_numeric(s)) fail(e, "malformed number " + in_quotes(s));
    // A 0-ary function written without parentheses, as some domains do.
    if ((s == "total-time" && allow_total_time_) || vocab_.functions.count(s))
        return NumericExpr::fluent(fluent_head(e));
    fail(e, "expected a number or a numeric expression such as (f ?x) but found " + in_quotes(s));
}

// Children moved in, not copied: a braced list would copy the whole subtree,
// which makes folding a long sum quadratic.
NumericExpr operation(NumericExpr::Kind kind, NumericExpr first, std::optional<NumericExpr> second) {
    NumericExpr e;
    e.kind = kind;
    e.children.reserve(second ? 2 : 1);
    e.children.push_back(std::move(first));
    if (second) e.children.push_back(std::move(*second));
    return e;
}

NumericExpr BodyReader::arithmetic(const SExpr& e, int& depth) {
    const std::string& op = e.items[0].atom;
    const size_t operands = e.items.size() - 1;
    if (operands == 0) fail(e.end, "expected an operand of " + in_quotes(op) + " but found ')'");
    const bool binary_only = op == "-" || op == "/";
    if (binary_only && operands > 2)
        fail(e.items[3], in_quotes(op) + " takes one or two operands, got " + std::to_string(operands));
    NumericExpr first = numeric(e.items[1], depth);
    if (operands == 1) {
        if (op != "-") fail(e.end, "expected a second operand of " + in_quotes(op) + " but found ')'");
        ++depth;
        return operation(NumericExpr::Kind::Negate, std::move(first), std::nullopt);
    }
    const NumericExpr::Kind kind = op == "+"   ? NumericExpr::Kind::Add
                                   : op == "-" ? NumericExpr::Kind::Subtract
                                   : op == "*" ? NumericExpr::Kind::Multiply
                                               : NumericExpr::Kind::Divide;
    // (+ a b c) folds left: (+ (+ a b) c).
    for (size_t i = 2; i < e.items.size(); ++i) {
        int rhs_depth = 0;
        NumericExpr rhs = numeric(e.items[i], rhs_depth);
        depth = std::max(depth, rhs_depth) + 1;
        if (depth > kMaxExpressionDepth)
            fail(e.items[i], "numeric expression nested deeper than " + std::to_string(kMaxExpressionDepth) +
                                 " operations");
        first = operation(kind, std::move(first), std::move(rhs));
    }
    return first;
}

// ---- atoms and terms ----

std::vector<Term> BodyReader::arguments(const SExpr& e, const std::vector<TypedName>& params,
                                        const Name& owner, const char* what) {
    const size_t given = e.is_list ? e.items.size() - 1 : 0;
    if (given != params.size())
        fail(e, std::string(what) + " " + in_quotes(owner) + " takes " + std::to_string(params.size()) +
                    (params.size() == 1 ? " argument" : " arguments") + ", got " + std::to_string(given));
    std::vector<Term> args;
    args.reserve(given);
    for (size_t i = 0; i < given; ++i) {
        const Slot slot{params[i], owner};
        args.push_back(term(e.items[i + 1], &slot));
    }
    return args;
}

Atom BodyReader::predicate_atom(const SExpr& e) {
    const SExpr& head = item_at(e, 0, "a predicate name");
    const Name& name = expect_name(head, "a predicate name");
    auto it = vocab_.predicates.find(name);
    if (it == vocab_.predicates.end()) fail(head, "undeclared predicate " + in_quotes(name));
    return Atom{name, arguments(e, it->second->parameters, name, "predicate")};
}

// An atom an effect writes: not one of a derived predicate, which follows from
// its rules alone (PDDL 2.2).
Atom BodyReader::changeable_atom(const SExpr& e) {
    Atom a = predicate_atom(e);
    if (vocab_.derived.count(a.name))
        fail(e, "derived predicate " + in_quotes(a.name) +
                    " cannot be changed by an effect: it follows from its :derived rules");
    return a;
}

Atom BodyReader::fluent_head(const SExpr& e) {
    if (e.is_list && e.items.empty()) fail(e, "expected a function such as (f ?x) but found '()'");
    const SExpr& head = e.is_list ? e.items[0] : e;
    const Name& name = expect_name(head, "a function name");
    if (name == "total-time" && allow_total_time_) {
        if (e.is_list) expect_end(e, 1, "(total-time)");
        return Atom{name, {}};
    }
    auto it = vocab_.functions.find(name);
    if (it == vocab_.functions.end()) fail(head, "undeclared function " + in_quotes(name));
    return Atom{name, arguments(e, it->second->parameters, name, "function")};
}

Term BodyReader::term(const SExpr& e, const Slot* slot) {
    if (e.is_list)
        fail(e, std::string("expected a variable or ") + (ground_only_ ? "an " : "a ") + vocab_.object_word +
                    " name but found " + describe(e));
    if (e.atom[0] == '?') return variable_term(e, slot);
    return object_term(e, slot);
}

bool compatible(const Domain& d, const std::vector<Name>& a, const std::vector<Name>& b) {
    for (const Name& x : a)
        for (const Name& y : b)
            if (d.is_subtype(x, y) || d.is_subtype(y, x)) return true;
    return false;
}

// A variable may fill a slot when some object could be both: PDDL readers
// differ on stricter rules, and real domains pass supertype variables to
// subtype slots.
Term BodyReader::variable_term(const SExpr& e, const Slot* slot) {
    if (ground_only_) fail(e, "expected an object but found the variable " + shortened(e.atom));
    auto it =
        std::find_if(scope_.rbegin(), scope_.rend(), [&](const TypedName& v) { return v.name == e.atom; });
    if (it == scope_.rend()) fail(e, "undeclared variable " + shortened(e.atom));
    if (slot && !compatible(vocab_.domain, it->types, slot->parameter.types))
        fail(e, "variable " + e.atom + " - " + type_text(it->types) + " cannot fill " + slot_text(*slot));
    return Term{e.atom};
}

Term BodyReader::object_term(const SExpr& e, const Slot* slot) {
    auto it = vocab_.objects.find(e.atom);
    if (it == vocab_.objects.end())
        fail(e, std::string(vocab_.object_word == std::string("object") ? "unknown " : "undeclared ") +
                    vocab_.object_word + " " + in_quotes(e.atom));
    if (slot && !vocab_.domain.fits(*it->second, slot->parameter.types))
        fail(e, std::string(vocab_.object_word) + " " + in_quotes(e.atom) + " of type " +
                    type_text(*it->second) + " cannot fill " + slot_text(*slot));
    return Term{e.atom};
}

// ---------------------------------------------------------------------------
// Definitions: (define (domain NAME) ...) and (define (problem NAME) ...)

const SExpr& single_definition(const std::vector<SExpr>& top, const std::string& file,
                               const std::string& kind) {
    const std::string shape = "(define (" + kind + " NAME) ...)";
    if (top.empty()) fail(SourceLocation{file, 1, 1}, "expected " + shape + " but the file is empty");
    const SExpr& def = top[0];
    const SExpr& define = item_at(def, 0, shape);
    if (!define.is_symbol("define")) fail(define, "expected " + shape + " but found " + describe(def));
    const SExpr& header = item_at(def, 1, "(" + kind + " NAME)");
    if (!header.is_list || head_symbol(header) != kind)
        fail(header, "expected (" + kind + " NAME) but found " + describe(header));
    expect_name(item_at(header, 1, "a " + kind + " name"), "a " + kind + " name");
    expect_end(header, 2, "(" + kind + " NAME)");
    if (top.size() > 1)
        fail(top[1],
             "expected the end of the file after the " + kind + " definition but found " + describe(top[1]));
    return def;
}

// The sections of a definition by keyword, each at most once (actions aside).
class Sections {
public:
    Sections(const SExpr& def, std::initializer_list<std::string_view> once,
             std::initializer_list<std::string_view> repeated, const std::string& unknown_hint)
        : once_(once), repeated_(repeated) {
        for (size_t i = 2; i < def.items.size(); ++i) add(def.items[i], unknown_hint);
    }
    const SExpr* find(std::string_view key) const {
        auto it = single_.find(std::string(key));
        return it == single_.end() ? nullptr : it->second;
    }
    const std::vector<const SExpr*>& repeated() const { return in_order_; }

private:
    void add(const SExpr& s, const std::string& hint) {
        const std::string& key = s.is_list ? head_symbol(s) : s.atom;
        if (!s.is_list || key.size() < 2 || key[0] != ':')
            fail(s, "expected a section such as (:predicates ...) but found " + describe(s));
        reject_unsupported(s.items[0]);
        if (std::find(repeated_.begin(), repeated_.end(), key) != repeated_.end()) {
            in_order_.push_back(&s);
            return;
        }
        if (std::find(once_.begin(), once_.end(), key) == once_.end())
            fail(s.items[0], "unknown section " + in_quotes(key) + "; expected " + hint);
        auto [it, fresh] = single_.emplace(key, &s);
        if (!fresh)
            fail(s.items[0],
                 "duplicate section " + in_quotes(key) + " (first at " + at_line(*it->second) + ")");
    }
    static void reject_unsupported(const SExpr& key) {
        static const std::map<std::string_view, const char*> unsupported = {
            {":process", "PDDL+ processes (:process)"},
            {":event", "PDDL+ events (:event)"},
        };
        auto it = unsupported.find(key.atom);
        if (it != unsupported.end()) fail(key, std::string(it->second) + " are not supported");
    }

    std::vector<std::string_view> once_, repeated_;
    std::map<std::string, const SExpr*> single_;
    std::vector<const SExpr*> in_order_;
};

// Action fields (:parameters X :precondition Y ...) by keyword.
std::map<std::string, const SExpr*> read_fields(const SExpr& action,
                                                std::initializer_list<std::string_view> keys,
                                                const std::string& hint) {
    std::map<std::string, const SExpr*> fields;
    for (size_t i = 2; i < action.items.size(); i += 2) {
        const SExpr& key = action.items[i];
        if (key.is_list || key.atom.empty() || key.atom[0] != ':')
            fail(key, "expected one of " + hint + " but found " + describe(key));
        if (std::find(keys.begin(), keys.end(), key.atom) == keys.end())
            fail(key, "unknown field " + in_quotes(key.atom) + "; expected " + hint);
        const SExpr& value = item_at(action, i + 1, "a value after " + in_quotes(key.atom));
        if (value.is_symbol() && !value.atom.empty() && value.atom[0] == ':')
            fail(value, "expected a value after " + in_quotes(key.atom) + " but found " + describe(value));
        auto [it, fresh] = fields.emplace(key.atom, &value);
        if (!fresh) fail(key, "duplicate field " + in_quotes(key.atom));
    }
    return fields;
}

const SExpr* field(const std::map<std::string, const SExpr*>& fields, const std::string& key) {
    auto it = fields.find(key);
    return it == fields.end() ? nullptr : it->second;
}

// ---------------------------------------------------------------------------
// Domains

Condition read_constraints(const SExpr& section, const Vocabulary& vocab);

class DomainParser {
public:
    explicit DomainParser(const std::string& file) { domain_.file = file; }

    Domain run(const std::vector<SExpr>& top) {
        const SExpr& def = single_definition(top, domain_.file, "domain");
        domain_.name = def.items[1].items[1].atom;
        const Sections s(
            def, {":requirements", ":types", ":constants", ":predicates", ":functions", ":constraints"},
            {":action", ":durative-action", ":derived"},
            ":requirements, :types, :constants, :predicates, :functions, :constraints, :action, "
            ":durative-action or :derived");
        // Declarations first, whatever their order in the text: bodies need them all.
        if (const SExpr* r = s.find(":requirements")) domain_.requirements = read_requirements(*r);
        if (const SExpr* t = s.find(":types")) read_types(*t);
        if (const SExpr* c = s.find(":constants")) read_constants(*c);
        if (const SExpr* p = s.find(":predicates")) read_predicates(*p);
        if (const SExpr* f = s.find(":functions")) read_functions(*f);
        // Rule heads before any body: effects must not write derived predicates.
        std::vector<const SExpr*> rules;
        for (const SExpr* a : s.repeated())
            if (a->items[0].is_symbol(":derived")) rules.push_back(a);
        for (const SExpr* r : rules) read_derived_head(*r);
        const Vocabulary vocab(domain_);
        for (const SExpr* a : s.repeated())
            if (!a->items[0].is_symbol(":derived")) read_action(*a, vocab);
        for (size_t i = 0; i < rules.size(); ++i) read_derived_body(*rules[i], domain_.derived[i], vocab);
        if (const SExpr* c = s.find(":constraints")) domain_.constraints = read_constraints(*c, vocab);
        return std::move(domain_);
    }

private:
    void read_types(const SExpr& section);
    bool add_parents(const Declared& d);
    void check_type_cycles() const;
    void read_constants(const SExpr& section);
    void read_predicates(const SExpr& section);
    void read_functions(const SExpr& section);
    void read_action(const SExpr& section, const Vocabulary& vocab);
    void read_instant_action(const SExpr& section, const Vocabulary& vocab);
    void read_durative_action(const SExpr& section, const Vocabulary& vocab);
    void read_derived_head(const SExpr& section);
    void read_derived_body(const SExpr& section, DerivedPredicate& rule, const Vocabulary& vocab);
    void claim(std::unordered_map<Name, const SExpr*>& seen, const SExpr& name, const char* what);

    Domain domain_;
    std::unordered_map<Name, const SExpr*> types_, predicates_, functions_, actions_;
};

void DomainParser::claim(std::unordered_map<Name, const SExpr*>& seen, const SExpr& name, const char* what) {
    auto [it, fresh] = seen.emplace(name.atom, &name);
    if (!fresh)
        fail(name, std::string(what) + " " + in_quotes(name.atom) + " declared twice (first at " +
                       at_line(*it->second) + ")");
}

void DomainParser::read_types(const SExpr& section) {
    const std::vector<Declared> decls = read_typed_list(section, 1, NameKind::Type);
    for (const Declared& d : decls) {
        if (d.typed.name == "object") {  // always there; naming it is harmless
            if (d.typed.types != std::vector<Name>{"object"})
                fail(*d.name, "type 'object' is the root of the hierarchy and cannot have a supertype");
            continue;
        }
        if (d.typed.name == "number")
            fail(*d.name, "'number' is the type of numeric fluents and cannot name a type");
        if (!types_.count(d.typed.name) || !add_parents(d)) {
            claim(types_, *d.name, "type");
            domain_.types.push_back({d.typed.name, d.typed.types});
        }
    }
    // A type named only as a supertype is declared by that use, as most PDDL
    // readers accept; it goes after the listed ones so printing keeps the order.
    for (const Declared& d : decls)
        for (const Name& super : d.typed.types)
            if (super != "object" && types_.emplace(super, &locate_type(*d.type, super)).second)
                domain_.types.push_back({super, {"object"}});
    check_type_cycles();
}

// A type declared again under other parents has them all, as VAL reads it
// ("area - object" ... "area crate - surface", IPC 2006 storage). Returns
// false when the declaration adds no parent: then it is a plain duplicate.
bool DomainParser::add_parents(const Declared& d) {
    auto decl = std::find_if(domain_.types.begin(), domain_.types.end(),
                             [&](const TypeDecl& t) { return t.name == d.typed.name; });
    bool added = false;
    for (const Name& t : d.typed.types)
        if (std::find(decl->supertypes.begin(), decl->supertypes.end(), t) == decl->supertypes.end()) {
            decl->supertypes.push_back(t);
            added = true;
        }
    return added;
}

void DomainParser::check_type_cycles() const {
    std::unordered_map<Name, const TypeDecl*> by_name;
    for (const TypeDecl& t : domain_.types) by_name.emplace(t.name, &t);
    enum State { Fresh, OnPath, Done };
    std::unordered_map<Name, State> state;
    // Iterative depth-first walk: a hostile chain of types must not recurse.
    for (const TypeDecl& root : domain_.types) {
        if (state[root.name] != Fresh) continue;
        std::vector<std::pair<const TypeDecl*, size_t>> path{{&root, 0}};
        state[root.name] = OnPath;
        while (!path.empty()) {
            auto& [decl, next] = path.back();
            if (next == decl->supertypes.size()) {
                state[decl->name] = Done;
                path.pop_back();
                continue;
            }
            const Name& super = decl->supertypes[next++];
            if (super == "object") continue;
            State& s = state[super];
            if (s == OnPath) {
                auto from = std::find_if(path.begin(), path.end(),
                                         [&](const auto& p) { return p.first->name == super; });
                std::string cycle;
                for (auto it = from; it != path.end(); ++it) cycle += it->first->name + " -> ";
                fail(*types_.at(super), "type cycle: " + cycle + super);
            }
            if (s == Fresh) {
                s = OnPath;
                path.push_back({by_name.at(super), 0});
            }
        }
    }
}

void DomainParser::read_constants(const SExpr& section) {
    ObjectList constants(domain_.constants);
    for (const Declared& d : read_typed_list(section, 1, NameKind::Object)) {
        check_declared_types(domain_, d);
        constants.add(d.typed);
    }
}

void DomainParser::read_predicates(const SExpr& section) {
    for (size_t i = 1; i < section.items.size(); ++i) {
        const SExpr& p = expect_list(section.items[i], "a predicate such as (at ?r - robot ?l - place)");
        const SExpr& name = item_at(p, 0, "a predicate name");
        expect_name(name, "a predicate name");
        claim(predicates_, name, "predicate");
        domain_.predicates.push_back({name.atom, read_variables(domain_, p, 1, Binding::Placeholder)});
    }
}

void DomainParser::read_functions(const SExpr& section) {
    size_t untyped_from = 0;  // the functions a following "- number" applies to
    for (size_t i = 1; i < section.items.size(); ++i) {
        const SExpr& e = section.items[i];
        if (e.is_symbol("-")) {
            if (untyped_from == domain_.functions.size())
                fail(e, "expected a function such as (fuel ?v - vehicle) before '-'");
            const SExpr& type = item_at(section, ++i, "'number' after '-'");
            if (!type.is_symbol("number"))
                fail(type, "expected 'number' as the type of a function but found " + describe(type) +
                               " (object fluents are not supported)");
            untyped_from = domain_.functions.size();
            continue;
        }
        const SExpr& f = expect_list(e, "a function such as (fuel ?v - vehicle)");
        const SExpr& name = item_at(f, 0, "a function name");
        expect_name(name, "a function name");
        claim(functions_, name, "function");
        domain_.functions.push_back(
            {name.atom, read_variables(domain_, f, 1, Binding::Placeholder), "number"});
    }
}

void DomainParser::read_action(const SExpr& section, const Vocabulary& vocab) {
    const SExpr& name = item_at(section, 1, "an action name");
    expect_name(name, "an action name");
    claim(actions_, name, "action");
    if (section.items[0].is_symbol(":action"))
        read_instant_action(section, vocab);
    else
        read_durative_action(section, vocab);
}

// (:derived (p ?x - t) body): p is declared in :predicates, with as many
// parameters; a predicate may have several rules.
void DomainParser::read_derived_head(const SExpr& section) {
    const SExpr& head = expect_list(item_at(section, 1, "a derived predicate such as (reachable ?a ?b)"),
                                    "a derived predicate such as (reachable ?a ?b)");
    const SExpr& name = item_at(head, 0, "a predicate name");
    expect_name(name, "a predicate name");
    const PredicateDecl* decl = domain_.find_predicate(name.atom);
    if (!decl) fail(name, "derived predicate " + in_quotes(name.atom) + " is not declared in :predicates");
    DerivedPredicate rule;
    rule.predicate = name.atom;
    rule.parameters = read_variables(domain_, head, 1);
    rule.location = section.where;
    if (rule.parameters.size() != decl->parameters.size())
        fail(head, "derived predicate " + in_quotes(name.atom) + " takes " +
                       std::to_string(decl->parameters.size()) + " arguments, its rule has " +
                       std::to_string(rule.parameters.size()));
    domain_.derived.push_back(std::move(rule));
}

void DomainParser::read_derived_body(const SExpr& section, DerivedPredicate& rule, const Vocabulary& vocab) {
    BodyReader body(vocab, rule.parameters);
    rule.body = body.condition(item_at(section, 2, "the rule's condition"), BodyReader::Ctx::Plain);
    expect_end(section, 3, "(:derived ...)");
}

// (:constraints ...) of a domain or problem: PDDL 3 modal operators, under
// and, forall and preference.
Condition read_constraints(const SExpr& section, const Vocabulary& vocab) {
    BodyReader body(vocab, {});
    body.allow_preferences(true);
    Condition c =
        body.condition(item_at(section, 1, "a constraint such as (always ...)"), BodyReader::Ctx::Constraint);
    expect_end(section, 2, "(:constraints ...)");
    return c;
}

std::vector<TypedName> read_parameters(const Domain& domain, const SExpr* params) {
    if (!params) return {};
    return read_variables(domain, expect_list(*params, "a parameter list such as (?r - robot)"), 0);
}

void DomainParser::read_instant_action(const SExpr& section, const Vocabulary& vocab) {
    const auto fields = read_fields(section, {":parameters", ":precondition", ":effect"},
                                    "':parameters', ':precondition' or ':effect'");
    Action a;
    a.name = section.items[1].atom;
    a.location = section.where;
    a.parameters = read_parameters(domain_, field(fields, ":parameters"));
    BodyReader body(vocab, a.parameters);
    body.allow_preferences(true);
    if (const SExpr* pre = field(fields, ":precondition"))
        a.precondition = body.condition(*pre, BodyReader::Ctx::Plain);
    body.allow_preferences(false);
    if (const SExpr* eff = field(fields, ":effect")) a.effect = body.effect(*eff, BodyReader::Ctx::Plain);
    domain_.actions.push_back(std::move(a));
}

void DomainParser::read_durative_action(const SExpr& section, const Vocabulary& vocab) {
    const auto fields = read_fields(section, {":parameters", ":duration", ":condition", ":effect"},
                                    "':parameters', ':duration', ':condition' or ':effect'");
    DurativeAction a;
    a.name = section.items[1].atom;
    a.location = section.where;
    a.parameters = read_parameters(domain_, field(fields, ":parameters"));
    BodyReader body(vocab, a.parameters);
    if (const SExpr* d = field(fields, ":duration")) body.duration(*d, std::nullopt, a.duration);
    body.allow_duration(true);
    body.allow_preferences(true);
    if (const SExpr* c = field(fields, ":condition"))
        a.condition = body.condition(*c, BodyReader::Ctx::DurativeTop);
    body.allow_preferences(false);
    if (const SExpr* e = field(fields, ":effect")) a.effect = body.effect(*e, BodyReader::Ctx::DurativeTop);
    domain_.durative_actions.push_back(std::move(a));
}

// ---------------------------------------------------------------------------
// Problems

// The domain's constants and the problem's objects, for bodies to check against.
Vocabulary problem_vocabulary(const Domain& domain, const Problem& problem) {
    Vocabulary v(domain);
    v.object_word = "object";
    for (const TypedName& o : problem.objects) v.objects[o.name] = &o.types;
    return v;
}

void collect_preferences(const Condition& c, std::unordered_set<Name>& out) {
    if (c.kind == Condition::Kind::Preference && !c.preference.empty()) out.insert(c.preference);
    for (const Condition& child : c.children) collect_preferences(child, out);
}

// The names (is-violated NAME) may take: of the domain's and problem's preferences.
std::unordered_set<Name> preference_names(const Domain& domain, const Problem& problem) {
    std::unordered_set<Name> names;
    for (const Action& a : domain.actions) collect_preferences(a.precondition, names);
    for (const DurativeAction& a : domain.durative_actions) collect_preferences(a.condition, names);
    collect_preferences(domain.constraints, names);
    collect_preferences(problem.goal, names);
    collect_preferences(problem.constraints, names);
    return names;
}

class ProblemParser {
public:
    ProblemParser(const Domain& domain, const std::string& file) : domain_(domain) { problem_.file = file; }

    Problem run(const std::vector<SExpr>& top) {
        const SExpr& def = single_definition(top, problem_.file, "problem");
        problem_.name = def.items[1].items[1].atom;
        const Sections s(
            def, {":domain", ":requirements", ":objects", ":init", ":goal", ":constraints", ":metric"}, {},
            ":domain, :requirements, :objects, :init, :goal, :constraints or :metric");
        const SExpr* domain = s.find(":domain");
        if (!domain) fail(def.items[1], "expected (:domain NAME) in problem " + in_quotes(problem_.name));
        read_domain_name(*domain);
        if (const SExpr* r = s.find(":requirements")) problem_.requirements = read_requirements(*r);
        if (const SExpr* o = s.find(":objects")) read_objects(*o);
        Vocabulary vocab = problem_vocabulary(domain_, problem_);
        if (const SExpr* i = s.find(":init")) read_init(*i, vocab);
        const SExpr* goal = s.find(":goal");
        if (!goal)
            fail(def.end, "expected (:goal ...) in problem " + in_quotes(problem_.name) + " but found ')'");
        read_goal(*goal, vocab);
        if (const SExpr* c = s.find(":constraints")) problem_.constraints = read_constraints(*c, vocab);
        vocab.preferences = preference_names(domain_, problem_);
        if (const SExpr* m = s.find(":metric")) read_metric(*m, vocab);
        return std::move(problem_);
    }

private:
    void read_domain_name(const SExpr& section);
    void read_objects(const SExpr& section);
    void read_init(const SExpr& section, const Vocabulary& vocab);
    void read_init_item(const SExpr& e, BodyReader& body);
    void read_timed_literal(const SExpr& e, BodyReader& body);
    void read_goal(const SExpr& section, const Vocabulary& vocab);
    void read_metric(const SExpr& section, const Vocabulary& vocab);

    const Domain& domain_;
    Problem problem_;
};

void ProblemParser::read_domain_name(const SExpr& section) {
    const SExpr& name = item_at(section, 1, "the domain's name");
    expect_name(name, "the domain's name");
    expect_end(section, 2, "(:domain NAME)");
    if (name.atom != domain_.name)
        fail(name, "problem is for domain " + in_quotes(name.atom) + " but the domain given is " +
                       in_quotes(domain_.name));
    problem_.domain_name = name.atom;
}

void ProblemParser::read_objects(const SExpr& section) {
    ObjectList objects(problem_.objects);
    for (const Declared& d : read_typed_list(section, 1, NameKind::Object)) {
        check_declared_types(domain_, d);
        // Problems often repeat the domain's constants; only another type is wrong.
        if (const TypedName* c = domain_.find_constant(d.typed.name))
            for (const Name& t : d.typed.types)
                if (std::find(c->types.begin(), c->types.end(), t) == c->types.end())
                    fail(*d.name, "object " + in_quotes(d.typed.name) +
                                      " is a constant of the domain of type " + type_text(c->types) +
                                      ", not " + t);
        objects.add(d.typed);
    }
}

void ProblemParser::read_init(const SExpr& section, const Vocabulary& vocab) {
    BodyReader body(vocab, {});
    body.ground_only(true);
    for (size_t i = 1; i < section.items.size(); ++i) read_init_item(section.items[i], body);
}

void ProblemParser::read_init_item(const SExpr& e, BodyReader& body) {
    expect_list(e, "a fact such as (at r1 a) or a value such as (= (fuel r1) 10)");
    if (e.items.empty() || !e.items[0].is_symbol())
        fail(e, "expected a fact such as (at r1 a) but found " + describe(e));
    const std::string& h = e.items[0].atom;
    if (h == "=") {
        FluentValue v;
        v.head = body.fluent_head(item_at(e, 1, "a function such as (fuel r1)"));
        v.value = read_number(item_at(e, 2, "a number"), "a number");
        expect_end(e, 3, "(= ...)");
        problem_.init_fluents.push_back(std::move(v));
    } else if (h == "at" && e.items.size() == 3 && e.items[1].is_symbol() && e.items[2].is_list) {
        read_timed_literal(e, body);
    } else if (h == "not") {
        fail(e, "negative facts are not allowed in :init (what is not listed is false)");
    } else {
        problem_.init.push_back(body.predicate_atom(e));
    }
}

// (at 10.5 (p a)) or (at 10.5 (not (p a))): a fact that changes at that time.
void ProblemParser::read_timed_literal(const SExpr& e, BodyReader& body) {
    TimedLiteral t;
    t.time = read_number(e.items[1], "a time");
    if (t.time < 0) fail(e.items[1], "a timed initial literal needs a time >= 0, got " + e.items[1].atom);
    const SExpr* literal = &e.items[2];
    if (head_symbol(*literal) == "not") {
        t.positive = false;
        literal = &expect_list(item_at(*literal, 1, "a fact after 'not'"), "a fact such as (at r1 a)");
        expect_end(e.items[2], 2, "(not ...)");
    }
    if (literal->items.empty() || !literal->items[0].is_symbol())
        fail(*literal, "expected a fact such as (at r1 a) but found " + describe(*literal));
    if (literal->items[0].is_symbol("="))
        fail(*literal, "timed fluent values such as (at 10 (= (f) 1)) are not supported");
    t.atom = body.predicate_atom(*literal);
    problem_.timed_literals.push_back(std::move(t));
}

void ProblemParser::read_goal(const SExpr& section, const Vocabulary& vocab) {
    BodyReader body(vocab, {});
    body.allow_preferences(true);
    problem_.goal = body.condition(item_at(section, 1, "a goal condition"), BodyReader::Ctx::Plain);
    expect_end(section, 2, "(:goal ...)");
}

void ProblemParser::read_metric(const SExpr& section, const Vocabulary& vocab) {
    const SExpr& direction = item_at(section, 1, "'minimize' or 'maximize'");
    if (!direction.is_symbol("minimize") && !direction.is_symbol("maximize"))
        fail(direction, "expected 'minimize' or 'maximize' but found " + describe(direction));
    BodyReader body(vocab, {});
    body.ground_only(true);
    body.allow_total_time(true);
    Metric m;
    m.minimize = direction.is_symbol("minimize");
    m.expression = body.numeric(item_at(section, 2, "a numeric expression such as (total-time)"));
    expect_end(section, 3, "(:metric ...)");
    problem_.metric = std::move(m);
}

// ---------------------------------------------------------------------------

std::string read_text(const std::string& path) {
    const SourceLocation where{path, 0, 0};
    std::error_code ec;
    if (std::filesystem::is_directory(path, ec)) fail(where, "cannot read " + path + ": it is a directory");
    std::ifstream in(path, std::ios::binary);
    if (!in) fail(where, "cannot open " + path);
    std::ostringstream text;
    text << in.rdbuf();
    if (in.bad()) fail(where, "cannot read " + path);
    return text.str();
}

// One expression given alone (a goal or a fact from a request).
const SExpr& single_expression(const std::vector<SExpr>& top, const std::string& file,
                               const std::string& what) {
    if (top.empty()) fail(SourceLocation{file, 1, 1}, "expected " + what + " but found nothing");
    if (top.size() > 1)
        fail(top[1], "expected the end of the text after " + what + " but found " + describe(top[1]));
    return top[0];
}

}  // namespace

bool parse_number(std::string_view text, double& value) {
    std::string_view s = text;
    const bool plus = !s.empty() && s[0] == '+';  // from_chars takes no '+'
    if (plus) s.remove_prefix(1);
    if (s.empty() ||
        !(std::isdigit(static_cast<unsigned char>(s[0])) || s[0] == '.' || (s[0] == '-' && !plus)))
        return false;
    double v = 0.0;
    const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
    if (ec != std::errc() || end != s.data() + s.size() || !std::isfinite(v)) return false;
    value = v;
    return true;
}

Domain parse_domain(std::string_view text, const std::string& file) {
    return DomainParser(file).run(read_sexprs(text, file));
}

Problem parse_problem(std::string_view text, const std::string& file, const Domain& domain) {
    return ProblemParser(domain, file).run(read_sexprs(text, file));
}

Domain read_domain_file(const std::string& path) { return parse_domain(read_text(path), path); }

Problem read_problem_file(const std::string& path, const Domain& domain) {
    return parse_problem(read_text(path), path, domain);
}

Condition parse_goal(std::string_view text, const std::string& file, const Domain& domain,
                     const Problem& problem) {
    const std::vector<SExpr> top = read_sexprs(text, file);
    const SExpr& e = single_expression(top, file, "a goal such as (visited wp1)");
    // "()" would read as the empty conjunction, true at once: a goal that asks
    // nothing is a mistake, not a mission.
    if (e.is_list && e.items.empty()) fail(e, "expected a goal such as (visited wp1) but found ()");
    const Vocabulary vocab = problem_vocabulary(domain, problem);
    BodyReader body(vocab, {});
    return body.condition(e, BodyReader::Ctx::Plain);
}

Atom parse_fact(std::string_view text, const std::string& file, const Domain& domain,
                const Problem& problem) {
    const std::vector<SExpr> top = read_sexprs(text, file);
    const SExpr& e = single_expression(top, file, "a fact such as (robot_at kenny wp0)");
    if (e.items.empty() || !e.items[0].is_symbol())
        fail(e, "expected a fact such as (robot_at kenny wp0) but found " + describe(e));
    const Vocabulary vocab = problem_vocabulary(domain, problem);
    BodyReader body(vocab, {});
    body.ground_only(true);
    return body.predicate_atom(e);
}

}  // namespace plansim::pddl
