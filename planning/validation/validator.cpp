#include "planning/validation/validator.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <memory>
#include <stdexcept>
#include <utility>
#include <vector>

#include "planning/pddl/printer.hpp"
#include "planning/state/axioms.hpp"
#include "planning/validation/trajectory.hpp"

namespace plansim::validation {
namespace {

using pddl::Atom;
using pddl::Condition;
using pddl::NumericExpr;
using pddl::TimeSpec;
using state::Bindings;
using state::State;

// VAL judges every numeric comparison with this fixed slack (independent of
// -t), so that rounding in fluent arithmetic does not flip a condition.
constexpr double kComparisonTolerance = 0.0001;

// The first failure, thrown from deep inside the execution and turned into the
// result by validate(); never escapes it.
struct Invalid {
    std::string reason;
    std::optional<std::size_t> step;
    std::optional<double> time;
    std::string action;
    std::string condition;
};

// Times and durations as plans print them ("6.001"), unless that would hide a
// difference that matters here ("5.00005").
std::string number(double v) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.3f", v);
    if (std::fabs(std::atof(buf) - v) > 1e-9) return pddl::format_number(v);
    return buf;
}

std::string action_text(const Atom& a) {
    std::string s = "(" + a.name;
    for (const auto& t : a.args) s += " " + t.name;
    return s + ")";
}

// ---------------------------------------------------------------------------
// Plan steps, checked against the domain and grounded.

struct GroundStep {
    std::size_t index = 0;
    const pddl::Action* action = nullptr;  // exactly one of these two
    const pddl::DurativeAction* durative = nullptr;
    Bindings bindings;
    double time = 0.0;
    double duration = 0.0;
    std::string text;  // "(name args)"
    int line = 0;

    const std::vector<pddl::TypedName>& parameters() const {
        return durative ? durative->parameters : action->parameters;
    }
};

std::string where(const GroundStep& g) {
    return g.text + (g.line > 0 ? " (line " + std::to_string(g.line) + ")" : "");
}

class StepReader {
public:
    StepReader(const pddl::Domain& d, const std::vector<pddl::TypedName>& objects) : domain_(d) {
        for (const auto& o : objects) objects_.emplace(o.name, &o);
    }

    GroundStep read(const plan::PlanStep& s, std::size_t index) const {
        GroundStep g;
        g.index = index;
        g.time = s.time;
        g.text = action_text(s.action);
        g.line = s.where.line;
        g.action = domain_.find_action(s.action.name);
        g.durative = domain_.find_durative_action(s.action.name);
        if (!g.action && !g.durative) fail(g, "unknown action " + s.action.name);
        bind(g, s.action);
        if (g.durative) g.duration = duration(g, s);
        return g;
    }

private:
    [[noreturn]] static void fail(const GroundStep& g, const std::string& why) {
        throw Invalid{"step " + std::to_string(g.index + 1) + ", " + where(g) + ": " + why,
                      g.index,
                      g.time,
                      g.text,
                      {}};
    }

    void bind(GroundStep& g, const Atom& call) const {
        const auto& params = g.parameters();
        if (params.size() != call.args.size())
            fail(g, call.name + " takes " + std::to_string(params.size()) + " arguments, not " +
                        std::to_string(call.args.size()));
        for (std::size_t i = 0; i < params.size(); ++i) {
            const std::string& name = call.args[i].name;
            auto it = objects_.find(name);
            if (it == objects_.end()) fail(g, "unknown object " + name);
            if (!domain_.fits(it->second->types, params[i].types))
                fail(g, "object " + name + " is not of type " + types(params[i].types) + " (parameter " +
                            params[i].name + ")");
            g.bindings[params[i].name] = name;
        }
    }

    static double duration(const GroundStep& g, const plan::PlanStep& s) {
        if (!s.duration) fail(g, "a durative action needs a duration, as in [10.000]");
        if (*s.duration < 0.0) fail(g, "negative duration " + number(*s.duration));
        return *s.duration;
    }

    static std::string types(const std::vector<pddl::Name>& t) {
        if (t.size() == 1) return t.front();
        std::string s = "(either";
        for (const auto& x : t) s += " " + x;
        return s + ")";
    }

    const pddl::Domain& domain_;
    std::map<pddl::Name, const pddl::TypedName*> objects_;
};

// ---------------------------------------------------------------------------
// The timeline: snap actions grouped into happenings.

enum class SnapKind { Instant, Start, End, TimedLiteral };

struct SnapAction {
    SnapKind kind = SnapKind::Instant;
    double time = 0.0;
    const GroundStep* step = nullptr;             // none for a timed literal
    const pddl::TimedLiteral* literal = nullptr;  // only for a timed literal
    int id = 0;  // its position in the timeline; names it in the interference table

    std::optional<TimeSpec> phase_time() const {
        if (kind == SnapKind::Start) return TimeSpec::AtStart;
        if (kind == SnapKind::End) return TimeSpec::AtEnd;
        return std::nullopt;
    }
};

std::string describe(const SnapAction& s) {
    switch (s.kind) {
        case SnapKind::Start: return "the start of " + where(*s.step);
        case SnapKind::End: return "the end of " + where(*s.step);
        case SnapKind::Instant: return where(*s.step);
        case SnapKind::TimedLiteral: break;
    }
    return "the timed initial literal " + pddl::to_pddl(*s.literal);
}

struct Happening {
    double time = 0.0;
    std::vector<const SnapAction*> snaps;
    // False when it holds timed initial literals only: those do not extend the plan.
    bool of_plan = false;
};

std::vector<SnapAction> snap_actions(const std::vector<GroundStep>& steps, const pddl::Problem& problem) {
    std::vector<SnapAction> snaps;
    for (const auto& g : steps) {
        if (g.action) {
            snaps.push_back({SnapKind::Instant, g.time, &g, nullptr, 0});
            continue;
        }
        snaps.push_back({SnapKind::Start, g.time, &g, nullptr, 0});
        snaps.push_back({SnapKind::End, g.time + g.duration, &g, nullptr, 0});
    }
    for (const auto& l : problem.timed_literals)
        snaps.push_back({SnapKind::TimedLiteral, l.time, nullptr, &l, 0});
    // Stable: at one time, plan order, starts before their own ends, literals last.
    std::stable_sort(snaps.begin(), snaps.end(),
                     [](const SnapAction& a, const SnapAction& b) { return a.time < b.time; });
    for (std::size_t i = 0; i < snaps.size(); ++i) snaps[i].id = static_cast<int>(i);
    return snaps;
}

// As VAL: a happening takes every snap action no later than its first one's
// time plus tolerance/10, and happens at that first time. So 0.001 apart (the
// separation planners leave) is two happenings, while the rounding of
// start + duration never splits one.
std::vector<Happening> happenings(const std::vector<SnapAction>& snaps, double tolerance) {
    std::vector<Happening> out;
    for (std::size_t i = 0; i < snaps.size();) {
        Happening h;
        h.time = snaps[i].time;
        for (; i < snaps.size() && snaps[i].time <= h.time + tolerance / 10; ++i) {
            h.snaps.push_back(&snaps[i]);
            h.of_plan = h.of_plan || snaps[i].kind != SnapKind::TimedLiteral;
        }
        out.push_back(std::move(h));
    }
    return out;
}

// ---------------------------------------------------------------------------
// What a snap action reads: ground atoms and fluents of its conditions.

struct Reads {
    std::vector<Atom> atoms;
    std::vector<Atom> fluents;
};

class ReadCollector {
public:
    explicit ReadCollector(const state::Evaluator& ev) : ev_(ev) {}

    // Timed parts count only at `time` (all of them without one), as VAL splits
    // a durative action's conditions between its snap actions.
    void condition(const Condition& c, const Bindings& b, std::optional<TimeSpec> time, Reads& out) const {
        using K = Condition::Kind;
        switch (c.kind) {
            case K::Atom: out.atoms.push_back(ev_.ground(c.atom, b)); return;
            case K::Equality: return;
            case K::Compare:
                for (const auto& e : c.operands) expression(e, b, out);
                return;
            case K::Timed:
                if (!time || c.time == *time) condition(c.children.at(0), b, std::nullopt, out);
                return;
            case K::Exists:
            case K::Forall: quantified(c, b, time, out); return;
            default:
                for (const auto& x : c.children) condition(x, b, time, out);
                return;
        }
    }

    void expression(const NumericExpr& e, const Bindings& b, Reads& out) const {
        if (e.kind == NumericExpr::Kind::Fluent && e.head.name != "total-time")
            out.fluents.push_back(ev_.ground(e.head, b));
        for (const auto& x : e.children) expression(x, b, out);
    }

private:
    // A quantifier reads every instance of its body, as VAL expands it.
    void quantified(const Condition& c, const Bindings& b, std::optional<TimeSpec> time, Reads& out) const {
        std::vector<std::vector<pddl::Name>> domains;
        for (const auto& v : c.variables) domains.push_back(ev_.objects_of_type(v.types));
        Bindings inner = b;
        enumerate(c, domains, 0, inner, time, out);
    }

    void enumerate(const Condition& c, const std::vector<std::vector<pddl::Name>>& domains, std::size_t i,
                   Bindings& inner, std::optional<TimeSpec> time, Reads& out) const {
        if (i == domains.size()) {
            condition(c.children.at(0), inner, time, out);
            return;
        }
        for (const auto& o : domains[i]) {
            inner[c.variables[i].name] = o;
            enumerate(c, domains, i + 1, inner, time, out);
        }
    }

    const state::Evaluator& ev_;
};

// ---------------------------------------------------------------------------
// Interference within one happening, exactly as VAL's ownership table: each
// atom and fluent is owned by the snap action that first used it, and a
// second snap action's use conflicts unless both only read it, both add it,
// both delete it, or both increase/decrease it.

class Interference {
public:
    struct Conflict {
        int snap = 0;
        std::string use;   // "adds", "deletes", "requires", "reads", "updates"
        std::string what;  // the atom or fluent, as PDDL
        std::optional<int> other;
    };

    bool require(int a, const Atom& p) {
        auto it = atoms_.find(p);
        if (it == atoms_.end()) {
            atoms_[p] = {a, Use::Pre, {a}};
            return true;
        }
        Owner& o = it->second;
        note(o, a);
        if (o.use == Use::Pre) {
            if (o.snap != a) o.snap = kShared;
            return true;
        }
        return o.snap == a || conflict(a, "requires", pddl::to_pddl(p), o);
    }

    bool add(int a, const Atom& p) {
        auto it = atoms_.find(p);
        if (it == atoms_.end()) {
            atoms_[p] = {a, Use::Add, {a}};
            return true;
        }
        Owner& o = it->second;
        note(o, a);
        if (o.snap != a && o.use != Use::Add) return conflict(a, "adds", pddl::to_pddl(p), o);
        switch (o.use) {
            case Use::Pre: o.use = Use::AddPre; return true;
            case Use::Add:
            case Use::Del: return true;
            default:
                // VAL's own quirk: a snap action that requires p and has
                // already added or deleted it may not add it again.
                return conflict(a, "adds", pddl::to_pddl(p), o);
        }
    }

    bool del(int a, const Atom& p) {
        auto it = atoms_.find(p);
        if (it == atoms_.end()) {
            atoms_[p] = {a, Use::Del, {a}};
            return true;
        }
        Owner& o = it->second;
        note(o, a);
        if (o.snap != a && o.use != Use::Del) return conflict(a, "deletes", pddl::to_pddl(p), o);
        if (o.use == Use::Pre) o.use = Use::DelPre;
        return true;
    }

    bool read(int a, const Atom& f) {
        auto it = fluents_.find(f);
        if (it == fluents_.end()) {
            fluents_[f] = {a, Use::Pre, {a}};
            return true;
        }
        Owner& o = it->second;
        note(o, a);
        if (o.snap == a) return true;
        if (o.use == Use::Pre) {
            o.snap = kShared;
            return true;
        }
        return conflict(a, "reads", pddl::to_pddl(f), o);
    }

    bool write(int a, const Atom& f, pddl::AssignOp op) {
        const bool additive = op == pddl::AssignOp::Increase || op == pddl::AssignOp::Decrease;
        const Use use = additive ? Use::Add : Use::Assign;
        auto it = fluents_.find(f);
        if (it == fluents_.end()) {
            fluents_[f] = {a, use, {a}};
            return true;
        }
        Owner& o = it->second;
        note(o, a);
        if (o.snap != a) {
            if (o.use == Use::Add && additive) {  // commuting updates
                o.snap = kShared;
                return true;
            }
            return conflict(a, "updates", pddl::to_pddl(f), o);
        }
        if (o.use == Use::Pre) {
            o.use = use;
            return true;
        }
        // The same snap action assigning a fluent twice, or assigning and
        // updating it, is a conflict with itself in VAL.
        return (o.use == Use::Add && additive) || conflict(a, "updates", pddl::to_pddl(f), o);
    }

    const Conflict& last_conflict() const { return conflict_; }

private:
    // Atoms use the first five, fluents Pre (read), Add (increase/decrease)
    // and Assign (assign, scale-up, scale-down).
    enum class Use { Pre, Add, Del, AddPre, DelPre, Assign };
    static constexpr int kShared = -1;
    struct Owner {
        int snap;
        Use use;
        std::vector<int> users;  // for the message only
    };

    static void note(Owner& o, int a) {
        if (std::find(o.users.begin(), o.users.end(), a) == o.users.end()) o.users.push_back(a);
    }

    bool conflict(int a, std::string use, std::string what, const Owner& o) {
        conflict_ = {a, std::move(use), std::move(what), std::nullopt};
        for (int u : o.users)
            if (u != a) {
                conflict_.other = u;
                break;
            }
        return false;
    }

    std::map<Atom, Owner> atoms_;
    std::map<Atom, Owner> fluents_;
    Conflict conflict_;
};

// ---------------------------------------------------------------------------
// Duration constraints, with VAL's tolerance: (= ?duration e) within it,
// (<= ...) and (>= ...) up to it over, (< ...) and (> ...) strict.

bool duration_fits(pddl::Comparison op, double d, double bound, double tolerance) {
    switch (op) {
        case pddl::Comparison::Less: return d < bound;
        case pddl::Comparison::Greater: return d > bound;
        case pddl::Comparison::LessEqual: return d - bound <= tolerance;
        case pddl::Comparison::GreaterEqual: return bound - d <= tolerance;
        case pddl::Comparison::Equal: return std::fabs(d - bound) < tolerance;
    }
    return false;
}

std::string comparison_text(pddl::Comparison op) {
    switch (op) {
        case pddl::Comparison::Less: return "<";
        case pddl::Comparison::LessEqual: return "<=";
        case pddl::Comparison::Equal: return "=";
        case pddl::Comparison::GreaterEqual: return ">=";
        case pddl::Comparison::Greater: return ">";
    }
    return "?";
}

// True when some conditional effect of the action reads the state at its
// start to act at its end: only then must the start state be kept.
bool needs_start_state(const pddl::Effect& e) {
    if (e.kind == pddl::Effect::Kind::When) return true;
    return std::any_of(e.children.begin(), e.children.end(), needs_start_state);
}

// ---------------------------------------------------------------------------
// The execution of the timeline.

struct Active {
    const GroundStep* step = nullptr;
    std::shared_ptr<const State> start_state;  // only when its end effects need it
};

class Execution {
public:
    Execution(const pddl::Domain& d, const pddl::Problem& p, const ValidationOptions& o,
              const std::vector<pddl::TypedName>& objects)
        : domain_(d),
          problem_(p),
          options_(o),
          ev_(d, objects, kComparisonTolerance),
          reads_(ev_),
          axioms_(d, ev_),
          state_(state::initial_state(p)),
          record_(!d.constraints.is_true() || !p.constraints.is_true()) {
        axioms_.close(state_);
        if (record_) trajectory_.push_back({0.0, state_});
    }

    const State& state() const { return state_; }

    // Runs every happening; returns the state at the end of the plan's own
    // happenings (for the metric), before any later timed literal.
    State run(const std::vector<Happening>& hs) {
        std::optional<std::size_t> last;
        for (std::size_t i = 0; i < hs.size(); ++i)
            if (hs[i].of_plan) last = i;
        State at_plan_end = state_;
        for (std::size_t i = 0; i < hs.size(); ++i) {
            happen(hs[i]);
            if (record_) trajectory_.push_back({hs[i].time, state_});
            if (i + 1 < hs.size()) check_invariants(hs[i]);
            if (i == last) at_plan_end = state_;
        }
        return at_plan_end;
    }

    // As VAL, in the state after every happening, timed literals after the
    // plan's end included; then the PDDL 3 constraints on the states passed.
    void check_goal(double end) {
        if (!ev_.holds(problem_.goal, state_, {})) {
            const std::string goal = ev_.first_failure(problem_.goal, state_, {});
            throw Invalid{"goal not satisfied at the end of the plan: " + goal, std::nullopt, end, {}, goal};
        }
        validation::count_preferences(ev_, problem_.goal, state_, {}, {}, violations_);
        for (const Condition* c : {&domain_.constraints, &problem_.constraints}) {
            const std::string broken = judge_constraints(ev_, *c, trajectory_, violations_);
            if (!broken.empty())
                throw Invalid{"constraint " + broken + " is violated by the plan's states",
                              std::nullopt,
                              end,
                              {},
                              broken};
        }
    }

    std::optional<double> metric(State at_end, double makespan) const {
        if (!problem_.metric) return std::nullopt;
        at_end.fluents[Atom{"total-time", {}}] = makespan;
        try {
            return ev_.value(with_violations(problem_.metric->expression, violations_), at_end, {});
        } catch (const state::EvalError&) {
            return std::nullopt;
        }
    }

private:
    state::Phase phase(const SnapAction& s) const {
        return {s.phase_time(), s.step && s.step->durative ? std::optional(s.step->duration) : std::nullopt,
                nullptr};
    }

    void happen(const Happening& h) {
        for (const auto* s : h.snaps) check_conditions(*s, h.time);
        state::Changes changes = effects(h);
        track_active(h);
        apply(changes);
    }

    // --- conditions -------------------------------------------------------

    void check_conditions(const SnapAction& s, double time) {
        if (s.kind == SnapKind::TimedLiteral) return;
        const GroundStep& g = *s.step;
        if (g.durative) check_durations(s, time);
        const Condition& c = g.durative ? g.durative->condition : g.action->precondition;
        const state::Phase ph = phase(s);
        if (ev_.holds(c, state_, g.bindings, ph)) {
            count_preferences(ev_, c, state_, g.bindings, ph, violations_);
            return;
        }
        const std::string what = ev_.first_failure(c, state_, g.bindings, ph);
        const std::string part = s.kind == SnapKind::Start ? "at start condition"
                                 : s.kind == SnapKind::End ? "at end condition"
                                                           : "precondition";
        fail(s, time, part + " " + what + " is false", what);
    }

    void check_durations(const SnapAction& s, double time) const {
        const GroundStep& g = *s.step;
        for (const auto& dc : g.durative->duration) {
            const TimeSpec at = dc.time.value_or(TimeSpec::AtStart);
            if (at != s.phase_time()) continue;
            double bound = 0.0;
            try {
                bound = ev_.value(dc.value, state_, g.bindings, phase(s));
            } catch (const state::EvalError& e) {
                fail(s, time, std::string("cannot evaluate its duration bound: ") + e.what(), {});
            }
            if (duration_fits(dc.comparison, g.duration, bound, options_.tolerance)) continue;
            const std::string what = pddl::to_pddl(dc);
            fail(s, time,
                 "duration " + number(g.duration) + " violates " + what + ": ?duration " +
                     comparison_text(dc.comparison) + " " + number(bound) + " here",
                 what);
        }
    }

    [[noreturn]] void fail(const SnapAction& s, double time, const std::string& why,
                           const std::string& condition) const {
        Invalid e{describe(s) + " at time " + number(time) + ": " + why, std::nullopt, time, {}, condition};
        if (s.step) {
            e.step = s.step->index;
            e.action = s.step->text;
        }
        throw e;
    }

    // --- effects and interference ----------------------------------------

    state::Changes effects(const Happening& h) {
        Interference own;
        // One snap action alone cannot interfere with another; VAL then skips
        // the conditions (but still checks an action's effects against itself).
        const bool several = h.snaps.size() > 1;
        if (several)
            for (const auto* s : h.snaps) require_conditions(own, *s, h);
        state::Changes all;
        for (const auto* s : h.snaps) all.append(effects_of(own, *s, h, several));
        return all;
    }

    void require_conditions(Interference& own, const SnapAction& s, const Happening& h) const {
        if (s.kind == SnapKind::TimedLiteral) return;
        const GroundStep& g = *s.step;
        Reads r;
        const Condition& c = g.durative ? g.durative->condition : g.action->precondition;
        reads_.condition(c, g.bindings, s.phase_time(), r);
        if (g.durative)
            for (const auto& dc : g.durative->duration)
                if (dc.time.value_or(TimeSpec::AtStart) == s.phase_time())
                    reads_.expression(dc.value, g.bindings, r);
        claim_reads(own, s, r, h);
    }

    void claim_reads(Interference& own, const SnapAction& s, const Reads& r, const Happening& h) const {
        for (const auto& a : r.atoms)
            if (!own.require(s.id, a)) mutex(own, h);
        for (const auto& f : r.fluents)
            if (!own.read(s.id, f)) mutex(own, h);
    }

    state::Changes effects_of(Interference& own, const SnapAction& s, const Happening& h,
                              bool several) const {
        state::EffectReads er;
        state::Changes c = compute_effects(s, er, h.time);
        for (const auto& a : c.adds)
            if (!own.add(s.id, a)) mutex(own, h);
        for (const auto& a : c.deletes)
            if (!own.del(s.id, a)) mutex(own, h);
        if (several)
            for (const auto& [cond, b] : er.conditions) {
                Reads r;
                reads_.condition(*cond, b, s.phase_time(), r);
                claim_reads(own, s, r, h);
            }
        for (std::size_t i = 0; i < c.numeric.size(); ++i) {
            Reads r;
            reads_.expression(*er.expressions.at(i).first, er.expressions.at(i).second, r);
            for (const auto& f : r.fluents)
                if (!own.read(s.id, f)) mutex(own, h);
            if (!own.write(s.id, c.numeric[i].fluent, c.numeric[i].op)) mutex(own, h);
        }
        return c;
    }

    state::Changes compute_effects(const SnapAction& s, state::EffectReads& er, double time) const {
        if (s.kind == SnapKind::TimedLiteral) {
            state::Changes c;
            (s.literal->positive ? c.adds : c.deletes).push_back(s.literal->atom);
            return c;
        }
        const GroundStep& g = *s.step;
        state::Phase ph = phase(s);
        if (s.kind == SnapKind::End) {
            auto it = active_.find(g.index);
            if (it != active_.end()) ph.start_state = it->second.start_state.get();
        }
        const pddl::Effect& e = g.durative ? g.durative->effect : g.action->effect;
        try {
            return ev_.effects(e, state_, g.bindings, ph, &er);
        } catch (const state::EvalError& x) {
            fail(s, time, std::string("its effects cannot be computed: ") + x.what(), {});
        }
    }

    [[noreturn]] void mutex(const Interference& own, const Happening& h) const {
        const auto& c = own.last_conflict();
        const SnapAction& s = *find(h, c.snap);
        std::string why = "mutex violation: it " + c.use + " " + c.what;
        why += c.other ? ", which " + describe(*find(h, *c.other)) + " also uses"
                       : ", which another action of the same happening also uses";
        fail(s, h.time,
             why + " (snap actions less than " + pddl::format_number(options_.tolerance / 10) +
                 " apart happen together)",
             c.what);
    }

    static const SnapAction* find(const Happening& h, int id) {
        for (const auto* s : h.snaps)
            if (s->id == id) return s;
        return h.snaps.front();
    }

    // --- state and invariants ---------------------------------------------

    void apply(const state::Changes& c) {
        // VAL creates an undefined fluent at 0 when an update touches it.
        for (const auto& u : c.numeric)
            if (u.op != pddl::AssignOp::Assign) state_.fluents.try_emplace(u.fluent, 0.0);
        state::apply(c, state_);
        axioms_.close(state_);
    }

    // Starts open their over-all conditions before the happening, ends close
    // them (VAL adjusts its invariants in the same order).
    void track_active(const Happening& h) {
        std::shared_ptr<const State> pre;
        for (const auto* s : h.snaps) {
            if (s->kind == SnapKind::End) active_.erase(s->step->index);
            if (s->kind != SnapKind::Start) continue;
            Active a{s->step, nullptr};
            if (needs_start_state(s->step->durative->effect)) {
                if (!pre) pre = std::make_shared<const State>(state_);
                a.start_state = pre;
            }
            active_[s->step->index] = a;
        }
    }

    // The state after a happening lasts until the next one: every action under
    // way must have its over-all condition true in it.
    void check_invariants(const Happening& h) const {
        for (const auto& [index, a] : active_) {
            const GroundStep& g = *a.step;
            const state::Phase ph{TimeSpec::OverAll, g.duration, nullptr};
            const Condition& c = g.durative->condition;
            if (ev_.holds(c, state_, g.bindings, ph)) continue;
            const std::string what = ev_.first_failure(c, state_, g.bindings, ph);
            throw Invalid{"over all condition " + what + " of " + where(g) + ", started at " +
                              number(g.time) + ", is false after the happening at time " + number(h.time),
                          g.index, h.time, g.text, what};
        }
    }

    const pddl::Domain& domain_;
    const pddl::Problem& problem_;
    const ValidationOptions& options_;
    state::Evaluator ev_;
    ReadCollector reads_;
    state::Axioms axioms_;
    State state_;
    const bool record_;                     // the trajectory is kept only for constraints
    Trajectory trajectory_;                 // the states passed, for (:constraints ...)
    Violations violations_;                 // of preferences, for (is-violated NAME)
    std::map<std::size_t, Active> active_;  // by step index
};

double plan_end(const std::vector<Happening>& hs) {
    double end = 0.0;
    for (const auto& h : hs)
        if (h.of_plan) end = h.time;
    return end;
}

// Fills `result` for a valid plan; throws Invalid at the first failure, with
// result.makespan and result.final_state already set as far as they got.
void run(const pddl::Domain& domain, const pddl::Problem& problem, const plan::Plan& plan,
         const ValidationOptions& options, const std::vector<pddl::TypedName>& objects,
         ValidationResult& result) {
    StepReader reader(domain, objects);
    std::vector<GroundStep> steps;
    for (std::size_t i = 0; i < plan.steps.size(); ++i) steps.push_back(reader.read(plan.steps[i], i));
    const std::vector<SnapAction> snaps = snap_actions(steps, problem);
    const std::vector<Happening> hs = happenings(snaps, options.tolerance);
    result.makespan = plan_end(hs);
    Execution exec(domain, problem, options, objects);
    try {
        const State at_end = exec.run(hs);
        exec.check_goal(result.makespan);
        result.metric = exec.metric(at_end, result.makespan);
    } catch (...) {
        result.final_state = exec.state();
        throw;
    }
    result.final_state = exec.state();
    result.valid = true;
}

}  // namespace

ValidationResult validate(const pddl::Domain& domain, const pddl::Problem& problem, const plan::Plan& plan,
                          const ValidationOptions& options) {
    ValidationResult result;
    const std::vector<pddl::TypedName> objects = state::universe(domain, problem);
    try {
        result.final_state = state::initial_state(problem);
        run(domain, problem, plan, options, objects, result);
        return result;
    } catch (const Invalid& e) {
        result.reason = e.reason;
        result.step = e.step;
        result.time = e.time;
        result.action = e.action;
        result.condition = e.condition;
    } catch (const std::exception& e) {
        // A model the parser would not produce (a malformed expression): still
        // an answer, not a crash.
        result.reason = std::string("cannot validate: ") + e.what();
    }
    result.valid = false;
    result.metric.reset();
    return result;
}

}  // namespace plansim::validation
