#include "planning/search/temporal_state.hpp"

#include <algorithm>
#include <cmath>
#include <unordered_map>

namespace plansim::search {

using grounding::ConditionSet;
using grounding::EffectSet;
using grounding::GroundAction;
using grounding::VarId;

// What a happening read and wrote, kept with it so that later happenings can
// be ordered after exactly those they interact with.
struct SnapApplier::Touch {
    std::vector<FactId> read_true, read_false, added, deleted;
    std::vector<VarId> read_vars, written_vars;
    std::vector<bool> added_changed, deleted_changed;  // false: it already held / did not hold
};

namespace {

// A happening with its reads and writes. The public Happening carries the
// constraints; this carries the interaction record.
struct RecordedHappening : Happening {
    std::vector<FactId> read_true, read_false, added, deleted;
    std::vector<VarId> read_vars, written_vars;
    std::vector<bool> added_changed, deleted_changed;
};

size_t mix(size_t h, size_t v) { return (h ^ v) * 1099511628211ull; }

bool holds(const ConditionSet& c, const FactSet& facts, const std::vector<double>& values,
           double duration) {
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

void collect_vars(const ConditionSet& c, std::vector<VarId>& out) {
    for (const auto& n : c.numeric) {
        n.lhs.collect_vars(out);
        n.rhs.collect_vars(out);
    }
}

}  // namespace

struct SnapApplier::History {
    struct FactLog {
        int last_add = -1, last_delete = -1;
        std::vector<int> readers_true, readers_false;  // since the fact last changed
    };
    struct VarLog {
        int last_write = -1;
        std::vector<int> readers;  // since the last write
    };
    std::unordered_map<FactId, FactLog> facts;
    std::unordered_map<VarId, VarLog> vars;
    std::vector<double> times;  // earliest times of the state's steps
};

size_t TemporalState::situation_hash() const {
    size_t h = 1469598103934665603ull;
    for (uint64_t w : facts.words()) h = mix(h, w);
    for (double v : values) h = mix(h, std::hash<double>{}(v));
    for (const auto& r : running) h = mix(h, static_cast<size_t>(r.action));
    return mix(h, static_cast<size_t>(next_timed_literal));
}

bool TemporalState::is_running(int action) const {
    return std::any_of(running.begin(), running.end(),
                       [&](const RunningAction& r) { return r.action == action; });
}

SnapApplier::SnapApplier(const grounding::Task& task) : task_(task) {}

TemporalState SnapApplier::initial_state() const {
    TemporalState s;
    s.facts = FactSet(task_.facts.size());
    for (FactId f : task_.initial_facts) s.facts.set(f);
    s.values = task_.initial_values;
    return s;
}

bool SnapApplier::is_goal(const TemporalState& s) const {
    return s.running.empty() && holds(task_.goal, s.facts, s.values, 0.0);
}

std::vector<Snap> SnapApplier::applicable(const TemporalState& s) {
    std::vector<Snap> out;
    if (s.next_timed_literal < static_cast<int>(task_.timed_literals.size()))
        out.push_back({SnapKind::TimedLiteral, s.next_timed_literal});
    for (const auto& r : s.running)
        if (holds(task_.actions[r.action].at_end, s.facts, s.values, r.min_duration))
            out.push_back({SnapKind::End, r.action});
    for (size_t i = 0; i < task_.actions.size(); ++i) {
        const GroundAction& a = task_.actions[i];
        if (!holds(a.at_start, s.facts, s.values, 0.0)) continue;
        if (a.durative && s.is_running(static_cast<int>(i))) continue;
        out.push_back({a.durative ? SnapKind::Start : SnapKind::Instant, static_cast<int>(i)});
    }
    return out;
}

bool SnapApplier::invariants_hold(const TemporalState& s) const {
    return std::all_of(s.running.begin(), s.running.end(), [&](const RunningAction& r) {
        return holds(task_.actions[r.action].over_all, s.facts, s.values, r.min_duration);
    });
}

void SnapApplier::apply_effects(const EffectSet& e, const TemporalState& pre, double duration,
                                TemporalState& post, Touch& touch) const {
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

bool SnapApplier::start_duration(const TemporalState& s, int action, RunningAction& r,
                                 double& fixed) const {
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

std::vector<const Happening*> SnapApplier::chain(const TemporalState& s) const {
    std::vector<const Happening*> out;
    for (const Happening* h = s.last.get(); h; h = h->previous.get()) out.push_back(h);
    std::reverse(out.begin(), out.end());
    return out;
}

std::optional<std::vector<double>> SnapApplier::times(const TemporalState& s) const {
    std::vector<TemporalConstraint> all;
    for (const Happening* h : chain(s)) all.insert(all.end(), h->constraints.begin(), h->constraints.end());
    return earliest_times(s.steps + 1, all);
}

const SnapApplier::History& SnapApplier::history_of(const TemporalState& s) {
    if (cached_valid_ && cached_for_ == s.last) return *cached_;
    auto h = std::make_shared<History>();
    for (const Happening* base : chain(s)) {
        const auto* e = static_cast<const RecordedHappening*>(base);
        for (FactId f : e->read_true) h->facts[f].readers_true.push_back(e->step);
        for (FactId f : e->read_false) h->facts[f].readers_false.push_back(e->step);
        for (size_t i = 0; i < e->deleted.size(); ++i) {
            auto& log = h->facts[e->deleted[i]];
            log.last_delete = e->step;
            if (e->deleted_changed[i]) log.readers_true.clear();
        }
        for (size_t i = 0; i < e->added.size(); ++i) {
            auto& log = h->facts[e->added[i]];
            log.last_add = e->step;
            if (e->added_changed[i]) log.readers_false.clear();
        }
        for (VarId v : e->read_vars) h->vars[v].readers.push_back(e->step);
        for (VarId v : e->written_vars) {
            auto& log = h->vars[v];
            log.last_write = e->step;
            log.readers.clear();
        }
    }
    h->times = times(s).value_or(std::vector<double>(s.steps + 1, 0.0));
    cached_ = std::move(h);
    cached_for_ = s.last;
    cached_valid_ = true;
    return *cached_;
}

std::vector<TemporalConstraint> SnapApplier::ordering(const History& h, const Touch& touch,
                                                      int step) const {
    std::vector<TemporalConstraint> out{{0, step, 0.0}};
    auto after = [&](int earlier) {
        if (earlier > 0) out.push_back({earlier, step, kEpsilon});
    };
    auto fact = [&](FactId f) -> const History::FactLog* {
        auto it = h.facts.find(f);
        return it == h.facts.end() ? nullptr : &it->second;
    };
    for (FactId f : touch.read_true)
        if (auto* log = fact(f)) after(log->last_add);
    for (FactId f : touch.read_false)
        if (auto* log = fact(f)) after(log->last_delete);
    for (FactId f : touch.added)
        if (auto* log = fact(f)) {
            after(log->last_delete);
            for (int r : log->readers_false) after(r);
        }
    for (FactId f : touch.deleted)
        if (auto* log = fact(f)) {
            after(log->last_add);
            for (int r : log->readers_true) after(r);
        }
    for (VarId v : touch.read_vars)
        if (auto it = h.vars.find(v); it != h.vars.end()) after(it->second.last_write);
    for (VarId v : touch.written_vars)
        if (auto it = h.vars.find(v); it != h.vars.end()) {
            after(it->second.last_write);
            for (int r : it->second.readers) after(r);
        }
    return out;
}

std::optional<TemporalState> SnapApplier::apply(const TemporalState& s, const Snap& snap) {
    TemporalState next = s;
    Touch touch;
    auto happening = std::make_shared<RecordedHappening>();
    happening->snap = snap;
    happening->step = s.steps + 1;
    std::vector<TemporalConstraint> timing;
    const int step = happening->step;

    switch (snap.kind) {
        case SnapKind::TimedLiteral: {
            const double t = task_.timed_literals[snap.index].time;
            int i = snap.index;
            EffectSet e;
            for (; i < static_cast<int>(task_.timed_literals.size()) &&
                   task_.timed_literals[i].time == t;
                 ++i)
                (task_.timed_literals[i].positive ? e.adds : e.deletes).push_back(task_.timed_literals[i].fact);
            apply_effects(e, s, 0.0, next, touch);
            next.next_timed_literal = i;
            timing = {{0, step, t}, {step, 0, -t}};
            break;
        }
        case SnapKind::Start:
        case SnapKind::Instant: {
            const GroundAction& a = task_.actions[snap.index];
            RunningAction r{snap.index, step, 0.0, 0.0};
            double fixed = 0.0;
            if (a.durative && !start_duration(s, snap.index, r, fixed)) return std::nullopt;
            if (!holds(a.at_start, s.facts, s.values, fixed)) return std::nullopt;
            touch.read_true = a.at_start.positive;
            touch.read_false = a.at_start.negative;
            collect_vars(a.at_start, touch.read_vars);
            if (a.durative) {
                touch.read_true.insert(touch.read_true.end(), a.over_all.positive.begin(), a.over_all.positive.end());
                touch.read_false.insert(touch.read_false.end(), a.over_all.negative.begin(), a.over_all.negative.end());
                collect_vars(a.over_all, touch.read_vars);
                a.duration.min.collect_vars(touch.read_vars);
                a.duration.max.collect_vars(touch.read_vars);
            }
            record_reads(a.start_reads, s.facts, touch.read_true, touch.read_false);
            apply_effects(a.start_effects, s, fixed, next, touch);
            if (a.durative) {
                auto pos = std::lower_bound(next.running.begin(), next.running.end(), r,
                                            [](const RunningAction& x, const RunningAction& y) {
                                                return x.action < y.action;
                                            });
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
            touch.read_true.insert(touch.read_true.end(), a.over_all.positive.begin(), a.over_all.positive.end());
            touch.read_false.insert(touch.read_false.end(), a.over_all.negative.begin(), a.over_all.negative.end());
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
    if (!invariants_hold(next)) return std::nullopt;

    const History& h = history_of(s);
    happening->constraints = ordering(h, touch, step);
    happening->constraints.insert(happening->constraints.end(), timing.begin(), timing.end());
    happening->read_true = std::move(touch.read_true);
    happening->read_false = std::move(touch.read_false);
    happening->added = std::move(touch.added);
    happening->deleted = std::move(touch.deleted);
    happening->read_vars = std::move(touch.read_vars);
    happening->written_vars = std::move(touch.written_vars);
    happening->added_changed = std::move(touch.added_changed);
    happening->deleted_changed = std::move(touch.deleted_changed);
    happening->previous = s.last;

    next.last = happening;
    next.steps = step;
    // Only constraints that bound a time from above can move earlier steps or
    // make the network inconsistent; otherwise the new step's time is the
    // latest of its lower bounds.
    const bool bounds_from_above = std::any_of(
        happening->constraints.begin(), happening->constraints.end(),
        [&](const TemporalConstraint& c) { return c.from == step; });
    if (bounds_from_above) {
        auto all = times(next);
        if (!all) return std::nullopt;
        next.makespan = *std::max_element(all->begin(), all->end());
        return next;
    }
    double t = 0.0;
    for (const auto& c : happening->constraints) t = std::max(t, h.times[c.from] + c.weight);
    next.makespan = std::max(s.makespan, t);
    return next;
}

std::vector<ScheduledAction> SnapApplier::schedule(const TemporalState& s) const {
    const std::vector<double> t = times(s).value_or(std::vector<double>(s.steps + 1, 0.0));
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

}  // namespace plansim::search
