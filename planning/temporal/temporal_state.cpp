#include "planning/temporal/temporal_state.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <unordered_map>

namespace plansim::temporal {

using grounding::ConditionSet;
using grounding::EffectSet;
using grounding::GroundAction;
using grounding::VarId;

namespace {

size_t mix(size_t h, size_t v) { return (h ^ v) * 1099511628211ull; }

bool holds(const ConditionSet& c, const FactSet& facts, const std::vector<double>& values, double duration) {
    for (FactId f : c.positive)
        if (!facts.test(f)) return false;
    for (FactId f : c.negative)
        if (facts.test(f)) return false;
    for (const auto& n : c.numeric)
        if (!n.holds(values, duration)) return false;
    return true;
}

// A fact a condition mentions counts as read with the value it has now.
void record_reads(const std::vector<FactId>& facts, const FactSet& now, std::vector<FactId>& read_true,
                  std::vector<FactId>& read_false) {
    for (FactId f : facts) (now.test(f) ? read_true : read_false).push_back(f);
}

// An action's over-all facts, as held at its start or its end.
void hold_invariants(const GroundAction& a, const FactSet& now, Interactions& touch) {
    touch.invariant_true.insert(touch.invariant_true.end(), a.over_all.positive.begin(),
                                a.over_all.positive.end());
    touch.invariant_false.insert(touch.invariant_false.end(), a.over_all.negative.begin(),
                                 a.over_all.negative.end());
    record_reads(a.invariant_reads, now, touch.invariant_true, touch.invariant_false);
}

void collect_vars(const ConditionSet& c, std::vector<VarId>& out) {
    for (const auto& n : c.numeric) {
        n.lhs.collect_vars(out);
        n.rhs.collect_vars(out);
    }
}

}  // namespace

// Ordering bookkeeping, dense by fact and variable id; only the entries a
// state's happenings touched are in use, and only those are reset.
struct SnapApplier::History {
    struct FactLog {
        int last_add = -1, last_delete = -1;
        std::vector<int> readers_true, readers_false;  // since the fact last changed
        std::vector<int> holders_true, holders_false;  // invariant readers, likewise
    };
    struct VarLog {
        int last_write = -1;
        std::vector<int> readers;  // since the last write
    };
    std::vector<FactLog> facts;
    std::vector<VarLog> vars;
    std::vector<FactId> touched_facts;
    std::vector<VarId> touched_vars;

    FactLog& fact(FactId f) {
        const FactLog& l = facts[f];
        if (l.last_add < 0 && l.last_delete < 0 && l.readers_true.empty() && l.readers_false.empty() &&
            l.holders_true.empty() && l.holders_false.empty())
            touched_facts.push_back(f);
        return facts[f];
    }
    VarLog& var(VarId v) {
        if (vars[v].last_write < 0 && vars[v].readers.empty()) touched_vars.push_back(v);
        return vars[v];
    }
    void clear() {
        for (FactId f : touched_facts) facts[f] = {};
        for (VarId v : touched_vars) vars[v] = {};
        touched_facts.clear();
        touched_vars.clear();
    }
};

struct HistoryCheckpoint {
    std::vector<std::pair<FactId, SnapApplier::History::FactLog>> facts;
    std::vector<std::pair<VarId, SnapApplier::History::VarLog>> vars;
};

StepTimes::StepTimes(const std::vector<double>& all) {
    for (double t : all) push_back(t);
}

void StepTimes::push_back(double t) {
    const size_t at = size_ % kBlock;
    auto block = at == 0 ? std::make_shared<Block>() : std::make_shared<Block>(*blocks_.back());
    (*block)[at] = t;
    if (at == 0)
        blocks_.push_back(std::move(block));
    else
        blocks_.back() = std::move(block);
    ++size_;
}

bool TemporalState::same_situation(const TemporalState& o, const std::vector<char>& counted) const {
    if (facts != o.facts || running != o.running || next_timed_literal != o.next_timed_literal) return false;
    for (size_t v = 0; v < values.size(); ++v)
        if (counted[v] ? values[v] != o.values[v] && !(std::isnan(values[v]) && std::isnan(o.values[v]))
                       : std::isnan(values[v]) != std::isnan(o.values[v]))
            return false;
    return true;
}

size_t TemporalState::situation_hash(const std::vector<char>& counted) const {
    size_t h = 1469598103934665603ull;
    for (uint64_t w : facts.words()) h = mix(h, w);
    for (size_t v = 0; v < values.size(); ++v)
        h = mix(h, counted[v] ? std::hash<double>{}(values[v]) : std::isnan(values[v]));
    for (const auto& r : running) h = mix(h, static_cast<size_t>(r.action));
    return mix(h, static_cast<size_t>(next_timed_literal));
}

bool TemporalState::is_running(int action) const {
    return std::any_of(running.begin(), running.end(),
                       [&](const RunningAction& r) { return r.action == action; });
}

namespace {

void sort_unique(std::vector<int>& v) {
    std::sort(v.begin(), v.end());
    v.erase(std::unique(v.begin(), v.end()), v.end());
}

bool meets(const std::vector<int>& small, const std::vector<int>& sorted) {
    return std::any_of(small.begin(), small.end(),
                       [&](int x) { return std::binary_search(sorted.begin(), sorted.end(), x); });
}

}  // namespace

SnapApplier::SnapApplier(const grounding::Task& task)
    : task_(task), axioms_(task), needing_(task.facts.size()), history_(std::make_unique<History>()) {
    file_by_start_fact();
    history_->facts.resize(task.facts.size());
    history_->vars.resize(task.variables.size());
    for (const auto& a : task.actions) {
        EndProfile p;
        auto add_reads = [&](const ConditionSet& c) {
            p.reads.insert(p.reads.end(), c.positive.begin(), c.positive.end());
            p.reads.insert(p.reads.end(), c.negative.begin(), c.negative.end());
            collect_vars(c, p.read_vars);
        };
        add_reads(a.at_end);
        add_reads(a.over_all);
        p.reads.insert(p.reads.end(), a.end_reads.begin(), a.end_reads.end());
        p.reads.insert(p.reads.end(), a.invariant_reads.begin(), a.invariant_reads.end());
        p.adds = a.end_effects.adds;
        p.deletes = a.end_effects.deletes;
        for (const auto& n : a.end_effects.numeric) {
            p.written_vars.push_back(n.var);
            n.value.collect_vars(p.read_vars);
        }
        for (const auto& c : a.end_effects.conditional) {
            add_reads(c.condition);
            p.adds.insert(p.adds.end(), c.adds.begin(), c.adds.end());
            p.deletes.insert(p.deletes.end(), c.deletes.begin(), c.deletes.end());
            for (const auto& n : c.numeric) p.written_vars.push_back(n.var);
        }
        p.invariants = a.over_all.positive;
        through_axioms(p.reads, p.read_vars);
        through_axioms(p.invariants, p.read_vars);
        for (auto* v : {&p.reads, &p.adds, &p.deletes, &p.invariants, &p.read_vars, &p.written_vars})
            sort_unique(*v);
        end_profiles_.push_back(std::move(p));
    }
}

SnapApplier::~SnapApplier() = default;

TemporalState SnapApplier::initial_state() const {
    TemporalState s;
    s.facts = FactSet(task_.facts.size());
    for (FactId f : task_.initial_facts) s.facts.set(f);
    s.values = task_.initial_values;
    axioms_.close(s.facts, s.values);
    return s;
}

// The validator judges the goal after every timed literal, those due after
// the plan's last happening included. One due before then (or with it) falls
// inside the plan, where the search must place it among the happenings it
// interacts with, so the state is no goal yet.
bool SnapApplier::is_goal(const TemporalState& s) const {
    if (!s.running.empty()) return false;
    const auto& tils = task_.timed_literals;
    if (s.next_timed_literal >= static_cast<int>(tils.size()))
        return holds(task_.goal, s.facts, s.values, 0.0);
    FactSet after = s.facts;
    for (size_t i = s.next_timed_literal; i < tils.size();) {
        if (tils[i].time <= s.makespan + kEpsilon / 2) return false;
        // One time's literals are one happening: deletes, then adds.
        size_t j = i;
        for (; j < tils.size() && tils[j].time == tils[i].time; ++j)
            if (!tils[j].positive) after.reset(tils[j].fact);
        for (; i < j; ++i)
            if (tils[i].positive) after.set(tils[i].fact);
    }
    axioms_.close(after, s.values);
    return holds(task_.goal, after, s.values, 0.0);
}

void SnapApplier::file_by_start_fact() {
    std::vector<size_t> needed_by(task_.facts.size(), 0);
    for (const auto& a : task_.actions)
        for (FactId f : a.at_start.positive) ++needed_by[f];
    for (size_t i = 0; i < task_.actions.size(); ++i) {
        const auto& positive = task_.actions[i].at_start.positive;
        auto rarest = std::min_element(positive.begin(), positive.end(),
                                       [&](FactId a, FactId b) { return needed_by[a] < needed_by[b]; });
        (rarest == positive.end() ? needing_no_fact_ : needing_[*rarest]).push_back(static_cast<int>(i));
    }
}

std::vector<Snap> SnapApplier::applicable(const TemporalState& s) {
    std::vector<Snap> out;
    if (s.next_timed_literal < static_cast<int>(task_.timed_literals.size()))
        out.push_back({SnapKind::TimedLiteral, s.next_timed_literal});
    for (const auto& r : s.running)
        if (holds(task_.actions[r.action].at_end, s.facts, s.values, r.min_duration))
            out.push_back({SnapKind::End, r.action});
    std::vector<int> candidates = needing_no_fact_;
    const auto& words = s.facts.words();
    for (size_t w = 0; w < words.size(); ++w)
        for (uint64_t bits = words[w]; bits != 0; bits &= bits - 1) {
            const auto& filed = needing_[w * 64 + static_cast<size_t>(std::countr_zero(bits))];
            candidates.insert(candidates.end(), filed.begin(), filed.end());
        }
    std::sort(candidates.begin(), candidates.end());
    for (int i : candidates) {
        const GroundAction& a = task_.actions[i];
        if (!holds(a.at_start, s.facts, s.values, 0.0)) continue;
        if (a.durative && s.is_running(i)) continue;
        out.push_back({a.durative ? SnapKind::Start : SnapKind::Instant, i});
    }
    return out;
}

bool SnapApplier::invariants_hold(const TemporalState& s) const {
    return std::all_of(s.running.begin(), s.running.end(), [&](const RunningAction& r) {
        return holds(task_.actions[r.action].over_all, s.facts, s.values, r.min_duration);
    });
}

void SnapApplier::apply_effects(const EffectSet& e, const TemporalState& pre, double duration,
                                TemporalState& post, Interactions& touch) const {
    std::vector<FactId> adds = e.adds, deletes = e.deletes;
    std::vector<const grounding::NumericEffect*> numeric;
    for (const auto& n : e.numeric) numeric.push_back(&n);
    for (const auto& c : e.conditional) {
        // The outcome depends on the condition's facts either way, so each is
        // recorded as read with the value it had.
        record_reads(c.condition.positive, pre.facts, touch.read_true, touch.read_false);
        record_reads(c.condition.negative, pre.facts, touch.read_true, touch.read_false);
        collect_vars(c.condition, touch.read_vars);
        if (!holds(c.condition, pre.facts, pre.values, duration)) continue;
        adds.insert(adds.end(), c.adds.begin(), c.adds.end());
        deletes.insert(deletes.end(), c.deletes.begin(), c.deletes.end());
        for (const auto& n : c.numeric) numeric.push_back(&n);
    }
    for (FactId f : deletes) {
        touch.deleted.push_back(f);
        touch.deleted_changed.push_back(pre.facts.test(f));
        post.facts.reset(f);
    }
    for (FactId f : adds) {
        touch.added.push_back(f);
        touch.added_changed.push_back(!pre.facts.test(f));
        post.facts.set(f);
    }
    for (const auto* n : numeric) {
        n->value.collect_vars(touch.read_vars);
        touch.written_vars.push_back(n->var);
        const double v = n->value.eval(pre.values, duration);
        double& x = post.values[n->var];
        switch (n->op) {
            case pddl::AssignOp::Assign: x = v; break;
            case pddl::AssignOp::Increase: x += v; break;
            case pddl::AssignOp::Decrease: x -= v; break;
            case pddl::AssignOp::ScaleUp: x *= v; break;
            case pddl::AssignOp::ScaleDown: x = v == 0.0 ? std::nan("") : x / v; break;
        }
    }
}

bool SnapApplier::start_duration(const TemporalState& s, int action, RunningAction& r, double& fixed) const {
    const GroundAction& a = task_.actions[action];
    r.min_duration = a.duration.min.eval(s.values);
    r.max_duration = a.duration.max.eval(s.values);
    if (std::isnan(r.min_duration) || std::isnan(r.max_duration)) return false;
    // Plans are written with millisecond times, and the reference validator
    // reads durations back from that text: schedule with the written values.
    r.min_duration = std::max(std::round(r.min_duration * 1000.0) / 1000.0, 0.0);
    if (std::isfinite(r.max_duration)) r.max_duration = std::round(r.max_duration * 1000.0) / 1000.0;
    if (r.min_duration > r.max_duration + 1e-9) return false;
    fixed = r.min_duration;
    if (a.effects_use_duration) {
        // An effect reads ?duration, so the duration must be known now: the
        // shortest that is allowed and positive.
        if (fixed <= 0.0) fixed = std::isfinite(r.max_duration) ? r.max_duration : kEpsilon;
        r.min_duration = r.max_duration = fixed;
    }
    return true;
}

// No happening changes a derived fact itself, so to order it among the
// others, reading one is reading what decides it, each with its value then.
void SnapApplier::read_through_axioms(Interactions& touch, const FactSet& now) const {
    auto expand = [&](std::vector<FactId>& read_true, std::vector<FactId>& read_false) {
        std::vector<FactId> derived;
        for (auto* list : {&read_true, &read_false})
            std::erase_if(*list,
                          [&](FactId f) { return axioms_.is_derived(f) && (derived.push_back(f), true); });
        for (FactId d : derived) {
            const auto& support = axioms_.support(d);
            record_reads(support.facts, now, read_true, read_false);
            touch.read_vars.insert(touch.read_vars.end(), support.vars.begin(), support.vars.end());
        }
    };
    expand(touch.read_true, touch.read_false);
    expand(touch.invariant_true, touch.invariant_false);
}

// A derived fact in an end's profile stands for what decides it.
void SnapApplier::through_axioms(std::vector<FactId>& facts, std::vector<VarId>& vars) const {
    if (axioms_.empty()) return;
    std::vector<FactId> base;
    for (FactId f : facts) {
        if (!axioms_.is_derived(f)) {
            base.push_back(f);
            continue;
        }
        const auto& support = axioms_.support(f);
        base.insert(base.end(), support.facts.begin(), support.facts.end());
        vars.insert(vars.end(), support.vars.begin(), support.vars.end());
    }
    facts = std::move(base);
}

std::vector<const Happening*> SnapApplier::chain(const TemporalState& s) const {
    std::vector<const Happening*> out;
    for (const Happening* h = s.last.get(); h; h = h->previous.get()) out.push_back(h);
    std::reverse(out.begin(), out.end());
    return out;
}

const SnapApplier::History& SnapApplier::history_of(const TemporalState& s) {
    if (history_valid_ && history_for_ == s.last) return *history_;
    History& h = *history_;
    // Best-first search mostly expands a child of the state it expanded
    // before: then one happening brings the bookkeeping up to date, instead
    // of a walk over the whole plan.
    const bool child_of_cached = history_valid_ && s.last && s.last->previous == history_for_;
    if (child_of_cached) {
        record(h, *s.last);
    } else {
        rebuild(h, s);
    }
    if (s.last && s.steps % kCheckpointEvery == 0 && !s.last->checkpoint)
        s.last->checkpoint = checkpoint_of(h);
    history_for_ = s.last;
    history_valid_ = true;
    return h;
}

void SnapApplier::rebuild(History& h, const TemporalState& s) const {
    h.clear();
    std::vector<const Happening*> replay;
    const Happening* e = s.last.get();
    for (; e && !e->checkpoint; e = e->previous.get()) replay.push_back(e);
    if (e) {
        for (const auto& [f, log] : e->checkpoint->facts) h.fact(f) = log;
        for (const auto& [v, log] : e->checkpoint->vars) h.var(v) = log;
    }
    for (auto it = replay.rbegin(); it != replay.rend(); ++it) record(h, **it);
}

std::shared_ptr<const HistoryCheckpoint> SnapApplier::checkpoint_of(History& h) {
    auto c = std::make_shared<HistoryCheckpoint>();
    std::sort(h.touched_facts.begin(), h.touched_facts.end());
    h.touched_facts.erase(std::unique(h.touched_facts.begin(), h.touched_facts.end()), h.touched_facts.end());
    std::sort(h.touched_vars.begin(), h.touched_vars.end());
    h.touched_vars.erase(std::unique(h.touched_vars.begin(), h.touched_vars.end()), h.touched_vars.end());
    for (FactId f : h.touched_facts) c->facts.emplace_back(f, h.facts[f]);
    for (VarId v : h.touched_vars) c->vars.emplace_back(v, h.vars[v]);
    return c;
}

void SnapApplier::record(History& h, const Happening& e) {
    const Interactions& x = e.interactions;
    for (FactId f : x.read_true) h.fact(f).readers_true.push_back(e.step);
    for (FactId f : x.read_false) h.fact(f).readers_false.push_back(e.step);
    for (FactId f : x.invariant_true) h.fact(f).holders_true.push_back(e.step);
    for (FactId f : x.invariant_false) h.fact(f).holders_false.push_back(e.step);
    for (size_t i = 0; i < x.deleted.size(); ++i) {
        auto& log = h.fact(x.deleted[i]);
        log.last_delete = e.step;
        if (x.deleted_changed[i]) {
            log.readers_true.clear();
            log.holders_true.clear();
        }
    }
    for (size_t i = 0; i < x.added.size(); ++i) {
        auto& log = h.fact(x.added[i]);
        log.last_add = e.step;
        if (x.added_changed[i]) {
            log.readers_false.clear();
            log.holders_false.clear();
        }
    }
    for (VarId v : x.read_vars) h.var(v).readers.push_back(e.step);
    for (VarId v : x.written_vars) {
        auto& log = h.var(v);
        log.last_write = e.step;
        log.readers.clear();
    }
}

std::vector<TemporalConstraint> SnapApplier::ordering(const History& h, const Interactions& touch,
                                                      int step) const {
    std::vector<TemporalConstraint> out{{0, step, 0.0}};
    auto after = [&](int earlier, double gap = kEpsilon) {
        if (earlier > 0) out.push_back({earlier, step, gap});
    };
    for (FactId f : touch.read_true) after(h.facts[f].last_add);
    for (FactId f : touch.read_false) after(h.facts[f].last_delete);
    for (FactId f : touch.invariant_true) after(h.facts[f].last_add, 0.0);
    for (FactId f : touch.invariant_false) after(h.facts[f].last_delete, 0.0);
    // Readers are forgotten when a happening changes the fact, since that
    // happening follows them. A later one that writes the same value changes
    // nothing and so is not ordered after them directly: it must follow the
    // one that did (in the same happening at the earliest, which VAL allows
    // for two adds or two deletes), or it could fall before those readers.
    for (FactId f : touch.added) {
        after(h.facts[f].last_delete);
        after(h.facts[f].last_add, 0.0);
        for (int r : h.facts[f].readers_false) after(r);
        for (int r : h.facts[f].holders_false) after(r, 0.0);
    }
    for (FactId f : touch.deleted) {
        after(h.facts[f].last_add);
        after(h.facts[f].last_delete, 0.0);
        for (int r : h.facts[f].readers_true) after(r);
        for (int r : h.facts[f].holders_true) after(r, 0.0);
    }
    for (VarId v : touch.read_vars) after(h.vars[v].last_write);
    for (VarId v : touch.written_vars) {
        after(h.vars[v].last_write);
        for (int r : h.vars[v].readers) after(r);
    }
    return out;
}

// Gives the new step its earliest time. A step constrained only from below
// lands at the latest of its bounds and moves nothing else; one that bounds
// an earlier step from above (an action's end, a timed literal) may push
// earlier steps, so the whole network is solved again only when it does.
bool SnapApplier::schedule_step(TemporalState& next, const Happening& h) const {
    StepTimes& t = next.times;
    double at = 0.0;
    for (const auto& c : h.constraints)
        if (c.to == h.step) at = std::max(at, t[c.from] + c.weight);
    constexpr double kSlack = 1e-9;
    const bool violated =
        std::any_of(h.constraints.begin(), h.constraints.end(), [&](const TemporalConstraint& c) {
            return c.from == h.step && (c.to == h.step ? at : t[c.to]) + kSlack < at + c.weight;
        });
    note_pending_ends(next, h);
    if (violated) return solve_with_pending_ends(next);
    t.push_back(at);
    next.makespan = std::max(next.makespan, at);
    return pending_ends_fit(next) || solve_with_pending_ends(next);
}

// Records which running actions' ends the new step must precede.
void SnapApplier::note_pending_ends(TemporalState& next, const Happening& h) const {
    const Interactions& x = h.interactions;
    const bool started = h.snap.kind == SnapKind::Start;
    for (auto& r : next.running) {
        if (started && r.action == h.snap.index) continue;
        const EndProfile& end = end_profiles_[r.action];
        const bool interacts =
            meets(x.added, end.reads) || meets(x.added, end.deletes) || meets(x.deleted, end.reads) ||
            meets(x.deleted, end.adds) || meets(x.read_true, end.deletes) || meets(x.read_false, end.adds) ||
            meets(x.invariant_true, end.deletes) || meets(x.invariant_false, end.adds) ||
            meets(x.written_vars, end.read_vars) || meets(x.written_vars, end.written_vars) ||
            meets(x.read_vars, end.written_vars);
        if (interacts) r.steps_before_end.push_back(h.step);
    }
    if (!started) return;
    // The new action must end before any running action whose end deletes
    // one of its invariants, and the other way round.
    const int a = h.snap.index;
    auto self = std::find_if(next.running.begin(), next.running.end(),
                             [&](const RunningAction& r) { return r.action == a; });
    for (auto& r : next.running) {
        if (r.action == a) continue;
        if (meets(end_profiles_[r.action].deletes, end_profiles_[a].invariants))
            r.ends_before_end.push_back(a);
        if (meets(end_profiles_[a].deletes, end_profiles_[r.action].invariants))
            self->ends_before_end.push_back(r.action);
    }
}

// The quick test: with the steps' times as they are, can every pending end
// still meet its deadline?
bool SnapApplier::pending_ends_fit(const TemporalState& next) const {
    const auto& running = next.running;
    std::vector<double> end(running.size());
    for (size_t i = 0; i < running.size(); ++i) {
        const auto& r = running[i];
        end[i] = next.times[r.start_step] + r.min_duration;
        for (int s : r.steps_before_end) end[i] = std::max(end[i], next.times[s] + kEpsilon);
    }
    // Ends ordered among themselves: relax until stable (few actions run at once).
    for (size_t pass = 0; pass <= running.size(); ++pass) {
        bool changed = false;
        for (size_t i = 0; i < running.size(); ++i)
            for (int other : running[i].ends_before_end) {
                auto j = std::find_if(running.begin(), running.end(),
                                      [&](const RunningAction& r) { return r.action == other; });
                if (j == running.end()) continue;
                const double need = end[j - running.begin()] + kEpsilon;
                if (need > end[i] + 1e-9) {
                    end[i] = need;
                    changed = true;
                }
            }
        if (!changed) break;
    }
    for (size_t i = 0; i < running.size(); ++i)
        if (end[i] > next.times[running[i].start_step] + running[i].max_duration + 1e-9) return false;
    return true;
}

// The full test: the network of all steps plus one time point per pending
// end; starts may move later to let the ends fit.
bool SnapApplier::solve_with_pending_ends(TemporalState& next) const {
    std::vector<TemporalConstraint> all;
    for (const Happening* h : chain(next))
        all.insert(all.end(), h->constraints.begin(), h->constraints.end());
    const int steps = next.steps + 1;
    const auto& running = next.running;
    auto end_node = [&](int action) {
        for (size_t i = 0; i < running.size(); ++i)
            if (running[i].action == action) return steps + static_cast<int>(i);
        return -1;
    };
    for (size_t i = 0; i < running.size(); ++i) {
        const auto& r = running[i];
        const int e = steps + static_cast<int>(i);
        all.push_back({r.start_step, e, r.min_duration});
        if (std::isfinite(r.max_duration)) all.push_back({e, r.start_step, -r.max_duration});
        for (int s : r.steps_before_end) all.push_back({s, e, kEpsilon});
        for (int other : r.ends_before_end)
            if (int o = end_node(other); o >= 0) all.push_back({o, e, kEpsilon});
    }
    auto solved = earliest_times(steps + static_cast<int>(running.size()), all);
    if (!solved) return false;
    solved->resize(steps);
    next.makespan = *std::max_element(solved->begin(), solved->end());
    next.times = StepTimes(*solved);
    return true;
}

std::optional<TemporalState> SnapApplier::apply(const TemporalState& s, const Snap& snap) {
    TemporalState next = s;
    auto happening = std::make_shared<Happening>();
    Interactions& touch = happening->interactions;
    happening->snap = snap;
    happening->step = s.steps + 1;
    std::vector<TemporalConstraint> timing;
    const int step = happening->step;

    switch (snap.kind) {
        case SnapKind::TimedLiteral: {
            const double t = task_.timed_literals[snap.index].time;
            int i = snap.index;
            EffectSet e;
            for (; i < static_cast<int>(task_.timed_literals.size()) && task_.timed_literals[i].time == t;
                 ++i)
                (task_.timed_literals[i].positive ? e.adds : e.deletes)
                    .push_back(task_.timed_literals[i].fact);
            apply_effects(e, s, 0.0, next, touch);
            next.next_timed_literal = i;
            timing = {{0, step, t}, {step, 0, -t}};
            break;
        }
        case SnapKind::Start:
        case SnapKind::Instant: {
            const GroundAction& a = task_.actions[snap.index];
            RunningAction r;
            r.action = snap.index;
            r.start_step = step;
            double fixed = 0.0;
            if (a.durative && !start_duration(s, snap.index, r, fixed)) return std::nullopt;
            if (!holds(a.at_start, s.facts, s.values, fixed)) return std::nullopt;
            touch.read_true = a.at_start.positive;
            touch.read_false = a.at_start.negative;
            collect_vars(a.at_start, touch.read_vars);
            if (a.durative) {
                hold_invariants(a, s.facts, touch);
                collect_vars(a.over_all, touch.read_vars);
                a.duration.min.collect_vars(touch.read_vars);
                a.duration.max.collect_vars(touch.read_vars);
            }
            record_reads(a.start_reads, s.facts, touch.read_true, touch.read_false);
            apply_effects(a.start_effects, s, fixed, next, touch);
            if (a.durative) {
                auto pos = std::lower_bound(
                    next.running.begin(), next.running.end(), r,
                    [](const RunningAction& x, const RunningAction& y) { return x.action < y.action; });
                next.running.insert(pos, r);
            }
            break;
        }
        case SnapKind::End: {
            auto it = std::find_if(next.running.begin(), next.running.end(),
                                   [&](const RunningAction& r) { return r.action == snap.index; });
            if (it == next.running.end()) return std::nullopt;
            const RunningAction r = *it;
            next.running.erase(it);
            const GroundAction& a = task_.actions[snap.index];
            if (!holds(a.at_end, s.facts, s.values, r.min_duration)) return std::nullopt;
            touch.read_true = a.at_end.positive;
            touch.read_false = a.at_end.negative;
            hold_invariants(a, s.facts, touch);
            collect_vars(a.at_end, touch.read_vars);
            collect_vars(a.over_all, touch.read_vars);
            record_reads(a.end_reads, s.facts, touch.read_true, touch.read_false);
            apply_effects(a.end_effects, s, r.min_duration, next, touch);
            timing.push_back({r.start_step, step, r.min_duration});
            if (std::isfinite(r.max_duration)) timing.push_back({step, r.start_step, -r.max_duration});
            break;
        }
    }
    for (double v : next.values)
        if (std::isinf(v)) return std::nullopt;
    axioms_.close(next.facts, next.values);
    if (!invariants_hold(next)) return std::nullopt;
    if (!axioms_.empty()) read_through_axioms(touch, s.facts);

    happening->constraints = ordering(history_of(s), touch, step);
    happening->constraints.insert(happening->constraints.end(), timing.begin(), timing.end());
    happening->previous = s.last;
    next.last = happening;
    next.steps = step;
    if (!schedule_step(next, *happening)) return std::nullopt;
    return next;
}

std::vector<ScheduledAction> SnapApplier::schedule(const TemporalState& s) const {
    const StepTimes& t = s.times;
    std::vector<ScheduledAction> out;
    std::unordered_map<int, size_t> open;  // action -> index in out
    for (const Happening* h : chain(s)) {
        const Snap& snap = h->snap;
        if (snap.kind == SnapKind::TimedLiteral) continue;
        if (snap.kind == SnapKind::End) {
            auto& a = out[open.at(snap.index)];
            a.duration = t[h->step] - a.start;
            open.erase(snap.index);
            continue;
        }
        if (task_.actions[snap.index].internal) continue;
        if (snap.kind == SnapKind::Start) open[snap.index] = out.size();
        out.push_back({snap.index, t[h->step], 0.0});
    }
    std::stable_sort(out.begin(), out.end(),
                     [](const ScheduledAction& a, const ScheduledAction& b) { return a.start < b.start; });
    return out;
}

}  // namespace plansim::temporal
