#include "planning/heuristic/relaxed_plan.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <utility>

namespace plansim::heuristic {

using grounding::Expr;
using grounding::NumericCondition;
using temporal::Snap;
using temporal::SnapKind;

namespace {

constexpr int kUnreached = std::numeric_limits<int>::max();
constexpr double kInf = std::numeric_limits<double>::infinity();

// A fact a pending timed literal will add is reached for free; its achiever is
// recorded as -(2 + literal index).
int til_achiever(int til) { return -2 - til; }
int til_of(int achiever) { return -2 - achiever; }

double product(double a, double b) { return (a == 0.0 || b == 0.0) ? 0.0 : a * b; }

// A conditional effect gets a relaxed action of its own (add_conditional)
// unless its condition is negative only, which the relaxation ignores: then
// it holds whenever its snap happens.
bool has_own_action(const grounding::ConditionalEffect& c) {
    return !c.condition.positive.empty() || !c.condition.numeric.empty();
}

}  // namespace

RelaxedPlanHeuristic::RelaxedPlanHeuristic(const grounding::Task& task)
    : task_(task),
      facts_(static_cast<int>(task.facts.size())),
      actions_(static_cast<int>(task.actions.size())) {
    build();
}

void RelaxedPlanHeuristic::build() {
    variable_read_ = grounding::variables_read(task_);
    auto add_effects = [this](const grounding::EffectSet& e, RelaxedAction& r) {
        r.adds.insert(r.adds.end(), e.adds.begin(), e.adds.end());
        add_numeric(e.numeric, r);
        for (const auto& c : e.conditional) {
            if (has_own_action(c)) continue;
            r.adds.insert(r.adds.end(), c.adds.begin(), c.adds.end());
            add_numeric(c.numeric, r);
        }
    };
    for (int i = 0; i < actions_; ++i) {
        const auto& a = task_.actions[i];
        min_duration_.push_back(
            a.durative && a.duration.min.is_constant() ? std::max(0.0, a.duration.min.value) : 0.0);
        RelaxedAction start;
        start_of_.push_back(static_cast<int>(relaxed_.size()));
        start.snap = {a.durative ? SnapKind::Start : SnapKind::Instant, i};
        start.deletes = &a.start_effects.deletes;
        start.preconditions = a.at_start.positive;
        start.numeric_a = &a.at_start.numeric;
        if (a.durative) {
            start.preconditions.insert(start.preconditions.end(), a.over_all.positive.begin(),
                                       a.over_all.positive.end());
            start.numeric_b = &a.over_all.numeric;
            start.adds.push_back(started(i));
        }
        add_effects(a.start_effects, start);
        relaxed_.push_back(std::move(start));
        add_conditional(a.start_effects, start_of_.back());
        if (!a.durative) continue;
        RelaxedAction end;
        end.snap = {SnapKind::End, i};
        end.deletes = &a.end_effects.deletes;
        end.preconditions = a.at_end.positive;
        end.preconditions.insert(end.preconditions.end(), a.over_all.positive.begin(),
                                 a.over_all.positive.end());
        end.preconditions.push_back(started(i));
        end.numeric_a = &a.at_end.numeric;
        end.numeric_b = &a.over_all.numeric;
        end.adds.push_back(ended(i));
        add_effects(a.end_effects, end);
        relaxed_.push_back(std::move(end));
        add_conditional(a.end_effects, static_cast<int>(relaxed_.size()) - 1);
    }
    add_axioms();
    const int synthetic = add_long_supports();
    std::vector<std::vector<int>> consumer_lists(facts_ + 2 * actions_ + synthetic);
    for (size_t r = 0; r < relaxed_.size(); ++r) {
        auto& pre = relaxed_[r].preconditions;
        std::sort(pre.begin(), pre.end());
        pre.erase(std::unique(pre.begin(), pre.end()), pre.end());
        for (int f : pre) consumer_lists[f].push_back(static_cast<int>(r));
        initial_unmet_.push_back(static_cast<int>(pre.size()));
        if (pre.empty()) unconditional_.push_back(static_cast<int>(r));
        std::vector<grounding::VarId> read;
        for (const auto* e : relaxed_[r].numeric_effects) e->value.collect_vars(read);
        relaxed_[r].effects_read_variables = !read.empty();
        const auto lists = relaxed_[r].numeric_lists();
        relaxed_[r].has_numeric =
            std::any_of(lists.begin(), lists.end(), [](const auto* list) { return list && !list->empty(); });
        if (relaxed_[r].owner < 0) relaxed_[r].owner = static_cast<int>(r);
    }
    consumers_ = FlatLists(consumer_lists);
    snap_seen_.assign(relaxed_.size(), 0);
    std::vector<int> achievers(consumer_lists.size(), 0);
    for (const auto& r : relaxed_)
        for (int f : r.adds) ++achievers[f];
    for (const auto& til : task_.timed_literals) {
        if (!til.positive) continue;
        ++achievers[til.fact];
        for (const auto& support : long_supports_)  // a timed literal's fact lasts
            if (support.fact == til.fact) ++achievers[support.id];
    }
    sole_achiever_.resize(achievers.size());
    for (size_t f = 0; f < achievers.size(); ++f) sole_achiever_[f] = achievers[f] == 1;
    std::vector<std::vector<int>> add_lists;
    for (const auto& r : relaxed_) add_lists.push_back(r.adds);
    adds_ = FlatLists(add_lists);
}

// FF's treatment of a conditional effect: a relaxed action of its own, with
// the snap's conditions and the effect's, that adds what the effect adds.
// Counting its adds as the snap's made a truck that drives anywhere carry
// every parcel there (logistics ADL), and the heuristic lost its way.
void RelaxedPlanHeuristic::add_conditional(const grounding::EffectSet& e, int owner) {
    for (const auto& c : e.conditional) {
        if (!has_own_action(c)) continue;
        RelaxedAction r;
        r.owner = owner;
        r.snap = relaxed_[owner].snap;
        r.deletes = relaxed_[owner].deletes;
        r.preconditions = relaxed_[owner].preconditions;
        r.preconditions.insert(r.preconditions.end(), c.condition.positive.begin(),
                               c.condition.positive.end());
        r.numeric_a = relaxed_[owner].numeric_a;
        r.numeric_b = relaxed_[owner].numeric_b;
        r.numeric_c = &c.condition.numeric;
        r.adds = c.adds;
        add_numeric(c.numeric, r);
        relaxed_.push_back(std::move(r));
    }
}

// An axiom is a relaxed action that costs nothing: a relaxed plan counts
// the snaps that make its body true, not the rule that then holds.
void RelaxedPlanHeuristic::add_axioms() {
    static const std::vector<grounding::FactId> kNone;
    for (const auto& a : task_.axioms) {
        RelaxedAction r;
        r.axiom = true;
        r.deletes = &kNone;
        r.preconditions = a.body.positive;
        r.numeric_a = &a.body.numeric;
        r.adds = {a.head};
        relaxed_.push_back(std::move(r));
    }
}

void RelaxedPlanHeuristic::add_numeric(const std::vector<grounding::NumericEffect>& effects,
                                       RelaxedAction& r) {
    for (const auto& n : effects)
        if (variable_read_[n.var]) r.numeric_effects.push_back(&n);
}

namespace {

// The duration of an action when it is a constant, else NaN.
double fixed_duration(const grounding::GroundAction& a) {
    const auto& d = a.duration;
    if (!a.durative || !d.min.is_constant() || !d.max.is_constant() || d.min.value != d.max.value)
        return std::nan("");
    return d.min.value;
}

}  // namespace

// Delete relaxation forgets that a fact an action adds at its start and
// deletes at its end lasts only that action's duration: a kiln fired for 8 s
// cannot hold a 15 s bake. For each over-all condition that such a short
// window cannot cover, the action's start needs a synthetic fact, "p for at
// least d", which every achiever of p but the short windows provides.
int RelaxedPlanHeuristic::add_long_supports() {
    std::map<int, std::vector<std::pair<int, double>>> windows;  // fact -> (action, length)
    for (int i = 0; i < actions_; ++i) {
        const auto& a = task_.actions[i];
        const double d = fixed_duration(a);
        if (std::isnan(d)) continue;
        for (int f : a.start_effects.adds)
            if (std::find(a.end_effects.deletes.begin(), a.end_effects.deletes.end(), f) !=
                a.end_effects.deletes.end())
                windows[f].emplace_back(i, d);
    }
    std::map<std::pair<int, double>, int> ids;  // (fact, needed length) -> synthetic fact
    const int first = facts_ + 2 * actions_;
    for (int i = 0; i < actions_; ++i) {
        const double d = fixed_duration(task_.actions[i]);
        if (std::isnan(d)) continue;
        for (int& f : relaxed_[start_of_[i]].preconditions) {
            auto w = windows.find(f);
            if (w == windows.end()) continue;
            LongSupport support{f, d, first + static_cast<int>(ids.size()), {}};
            for (const auto& [action, length] : w->second)
                if (length < d + 2 * temporal::kEpsilon) support.short_windows.push_back(action);
            if (support.short_windows.empty()) continue;
            auto [it, fresh] = ids.try_emplace({f, d}, support.id);
            if (fresh) long_supports_.push_back(std::move(support));
            f = it->second;
        }
    }
    for (const auto& support : long_supports_)
        for (size_t r = 0; r < relaxed_.size(); ++r) {
            const auto& adds = relaxed_[r].adds;
            if (std::find(adds.begin(), adds.end(), support.fact) == adds.end()) continue;
            const auto& shorts = support.short_windows;
            const bool short_window =
                relaxed_[r].snap.kind == SnapKind::Start &&
                std::find(shorts.begin(), shorts.end(), relaxed_[r].snap.index) != shorts.end();
            if (!short_window) relaxed_[r].adds.push_back(support.id);
        }
    return static_cast<int>(long_supports_.size());
}

RelaxedPlanHeuristic::Interval RelaxedPlanHeuristic::range(const Expr& e) const {
    switch (e.kind) {
        case Expr::Kind::Number: return {e.value, e.value};
        case Expr::Kind::Var: return values_[e.var];
        case Expr::Kind::Duration: return {0.0, kInf};
        case Expr::Kind::Negate: {
            Interval x = range(e.children[0]);
            return {-x.hi, -x.lo};
        }
        default: break;
    }
    const Interval a = range(e.children[0]);
    const Interval b = range(e.children[1]);
    switch (e.kind) {
        case Expr::Kind::Add: return {a.lo + b.lo, a.hi + b.hi};
        case Expr::Kind::Subtract: return {a.lo - b.hi, a.hi - b.lo};
        case Expr::Kind::Multiply: {
            const double p[] = {product(a.lo, b.lo), product(a.lo, b.hi), product(a.hi, b.lo),
                                product(a.hi, b.hi)};
            return {*std::min_element(p, p + 4), *std::max_element(p, p + 4)};
        }
        case Expr::Kind::Divide: {
            if (b.lo <= 0.0 && b.hi >= 0.0) return {-kInf, kInf};
            const double p[] = {a.lo / b.lo, a.lo / b.hi, a.hi / b.lo, a.hi / b.hi};
            return {*std::min_element(p, p + 4), *std::max_element(p, p + 4)};
        }
        default: return {-kInf, kInf};
    }
}

bool RelaxedPlanHeuristic::numeric_ok(const NumericCondition& c) const {
    const Interval l = range(c.lhs), r = range(c.rhs);
    if (std::isnan(l.lo) || std::isnan(l.hi) || std::isnan(r.lo) || std::isnan(r.hi)) return false;
    switch (c.comparison) {
        case pddl::Comparison::Less: return l.lo < r.hi;
        case pddl::Comparison::LessEqual: return l.lo <= r.hi;
        case pddl::Comparison::Equal: return l.lo <= r.hi && r.lo <= l.hi;
        case pddl::Comparison::GreaterEqual: return l.hi >= r.lo;
        case pddl::Comparison::Greater: return l.hi > r.lo;
    }
    return false;
}

bool RelaxedPlanHeuristic::numeric_ok(const RelaxedAction& a) const {
    for (const auto* list : a.numeric_lists())
        if (list)
            for (const auto& c : *list)
                if (!numeric_ok(c)) return false;
    return true;
}

void RelaxedPlanHeuristic::reset(const temporal::TemporalState& s) {
    const size_t n = consumers_.lists();
    fact_layer_.assign(n, kUnreached);
    fact_achiever_.assign(n, -1);
    fact_time_.assign(n, 0.0);
    if (time_aware_) set_available_times(s);
    action_layer_.assign(relaxed_.size(), kUnreached);
    unmet_ = initial_unmet_;
    values_.resize(s.values.size());
    for (size_t v = 0; v < s.values.size(); ++v) values_[v] = {s.values[v], s.values[v]};
    raise_achiever_.assign(s.values.size(), -1);
    lower_achiever_.assign(s.values.size(), -1);
    frontier_.clear();
    next_frontier_.clear();
    waiting_.clear();
    fired_readers_.clear();
    if (time_aware_) {  // the time-ordered graph's own bookkeeping
        events_.clear();
        pending_time_.assign(n, kInf);
        readiness_.assign(relaxed_.size(), {});
    }
    layer_ = 0;

    goal_facts_ = task_.goal.positive;
    for (const auto& r : s.running) goal_facts_.push_back(ended(r.action));
    std::sort(goal_facts_.begin(), goal_facts_.end());
    goal_facts_.erase(std::unique(goal_facts_.begin(), goal_facts_.end()), goal_facts_.end());
    is_goal_.assign(n, 0);
    for (int g : goal_facts_) is_goal_[g] = 1;
    goals_unreached_ = static_cast<int>(goal_facts_.size());

    for (int f = 0; f < facts_; ++f)
        if (s.facts.test(f)) reach_fact(f, 0, -1, fact_time_[f]);
    for (const auto& r : s.running)
        reach_fact(started(r.action), 0, -1, s.times[r.start_step] + r.min_duration);
    for (const auto& support : long_supports_) reach_long_support(support, s, 0);
    std::swap(frontier_, next_frontier_);
    for (int t = s.next_timed_literal; t < static_cast<int>(task_.timed_literals.size()); ++t) {
        const auto& til = task_.timed_literals[t];
        if (til.positive && fact_layer_[til.fact] != 0) reach_fact(til.fact, 1, til_achiever(t), til.time);
    }
    for (const auto& support : long_supports_) reach_long_support(support, s, 1);
}

// "p for at least d" holds now (layer 0) when p does and no running short
// window is what holds it; a timed literal's p (layer 1) lasts.
void RelaxedPlanHeuristic::reach_long_support(const LongSupport& support, const temporal::TemporalState& s,
                                              int layer) {
    if (layer == 1) {
        if (s.facts.test(support.fact)) return;
        for (int t = s.next_timed_literal; t < static_cast<int>(task_.timed_literals.size()); ++t) {
            const auto& til = task_.timed_literals[t];
            if (!til.positive || til.fact != support.fact) continue;
            reach_fact(support.id, 1, til_achiever(t), til.time);
            return;
        }
        return;
    }
    if (fact_layer_[support.fact] != 0) return;
    const bool held_by_short =
        std::any_of(s.running.begin(), s.running.end(), [&](const temporal::RunningAction& r) {
            return std::find(support.short_windows.begin(), support.short_windows.end(), r.action) !=
                   support.short_windows.end();
        });
    if (!held_by_short) reach_fact(support.id, 0, -1, fact_time_[support.fact]);
}

// When each fact of `s` came true: the time of the latest happening that
// added it, looking back a bounded number of happenings (older ones count as
// the start of the plan: the estimate errs early).
void RelaxedPlanHeuristic::set_available_times(const temporal::TemporalState& s) {
    constexpr int kLookBack = 256;
    dated_.assign(facts_, 0);
    int walked = 0;
    for (const temporal::Happening* h = s.last.get(); h && walked < kLookBack;
         h = h->previous.get(), ++walked)
        for (grounding::FactId f : h->interactions.added)
            if (!dated_[f]) {
                dated_[f] = 1;
                fact_time_[f] = s.times[h->step];
            }
}

void RelaxedPlanHeuristic::reach_fact(int fact, int layer, int achiever, double time) {
    if (fact_layer_[fact] != kUnreached) return;
    // Timed: what holds now, and what only one achiever adds, is settled at
    // once; anything else waits its turn, so that its soonest achiever
    // settles it.
    if (time_aware_ && layer > 0 && !sole_achiever_[fact]) {
        if (time >= pending_time_[fact]) return;  // an achiever already on its way is as soon
        pending_time_[fact] = time;
        events_.push_back({time, fact, achiever, layer});
        std::push_heap(events_.begin(), events_.end(), std::greater<>());
        return;
    }
    settle(fact, layer, achiever, time);
    if (time_aware_) layer_ = std::max(layer_, layer);
}

void RelaxedPlanHeuristic::settle(int fact, int layer, int achiever, double time) {
    fact_layer_[fact] = layer;
    fact_achiever_[fact] = achiever;
    fact_time_[fact] = time;
    next_frontier_.push_back(fact);
    if (is_goal_[fact]) --goals_unreached_;
}

// `again`: the action fired before, and a variable its effects read has
// widened since. A bound it would widen now goes to infinity, as Metric-FF's
// does after its first layers: x := y + 1, y := x + 1 would otherwise widen
// both by one forever.
bool RelaxedPlanHeuristic::apply_numeric(const RelaxedAction& a, int action, bool again) {
    bool widened = false;
    for (const auto* e : a.numeric_effects) {
        Interval& x = values_[e->var];
        const Interval v = range(e->value);
        const Interval before = x;
        // An undefined fluent (NaN) takes its first defined value from an
        // assign (settlers' carts: space-in is assigned when one is built);
        // any other update of it is an error in the plan, so it stays undefined.
        const bool undefined = std::isnan(x.lo);
        if (undefined && (e->op != pddl::AssignOp::Assign || std::isnan(v.lo) || std::isnan(v.hi))) continue;
        switch (e->op) {
            case pddl::AssignOp::Assign:
                x = undefined ? v : Interval{std::min(x.lo, v.lo), std::max(x.hi, v.hi)};
                if (again && !undefined)
                    x = {x.lo < before.lo ? -kInf : x.lo, x.hi > before.hi ? kInf : x.hi};
                break;
            case pddl::AssignOp::Increase:
                if (v.hi > 0) x.hi = kInf;
                if (v.lo < 0) x.lo = -kInf;
                break;
            case pddl::AssignOp::Decrease:
                if (v.hi > 0) x.lo = -kInf;
                if (v.lo < 0) x.hi = kInf;
                break;
            case pddl::AssignOp::ScaleUp:
            case pddl::AssignOp::ScaleDown: x = {-kInf, kInf}; break;
        }
        if ((undefined || x.hi > before.hi) && raise_achiever_[e->var] < 0) raise_achiever_[e->var] = action;
        if ((undefined || x.lo < before.lo) && lower_achiever_[e->var] < 0) lower_achiever_[e->var] = action;
        widened |= undefined || x.hi > before.hi || x.lo < before.lo;
    }
    return widened;
}

// Effects that read variables are applied again while what they read
// widens: "fill: fuel += rate" fired while rate was 0 must raise fuel once
// "open valve" has raised rate, whichever fired first. Applying each
// effect once left fuel at 0, and a reachable goal was a dead end.
void RelaxedPlanHeuristic::widen_fired() {
    for (bool grew = true; grew;) {
        grew = false;
        for (int r : fired_readers_) grew |= apply_numeric(relaxed_[r], r, true);
    }
}

bool RelaxedPlanHeuristic::goal_reached() const {
    if (goals_unreached_ > 0) return false;
    return std::all_of(task_.goal.numeric.begin(), task_.goal.numeric.end(),
                       [&](const NumericCondition& c) { return numeric_ok(c); });
}

// Builds the relaxed planning graph layer by layer until the goal is reached
// (true) or nothing new can be reached (false).
bool RelaxedPlanHeuristic::expand() {
    std::vector<int>& ready = ready_;
    ready.clear();
    for (int r : unconditional_) (numeric_ok(relaxed_[r]) ? ready : waiting_).push_back(r);
    while (true) {
        for (int f : frontier_)
            for (int r : consumers_.of(f))
                if (--unmet_[r] == 0)
                    (!relaxed_[r].has_numeric || numeric_ok(relaxed_[r]) ? ready : waiting_).push_back(r);
        if (goal_reached()) return true;
        frontier_.clear();
        bool widened = false;
        for (int r : ready) {
            action_layer_[r] = layer_;
            const RelaxedAction& a = relaxed_[r];
            for (int f : adds_.of(r)) reach_fact(f, layer_ + 1, r);
            if (a.numeric_effects.empty()) continue;
            widened |= apply_numeric(a, r);
            if (a.effects_read_variables) fired_readers_.push_back(r);
        }
        ready.clear();
        if (widened) {
            widen_fired();
            std::erase_if(waiting_, [&](int r) {
                if (!numeric_ok(relaxed_[r])) return false;
                ready.push_back(r);
                return true;
            });
        }
        std::swap(frontier_, next_frontier_);
        next_frontier_.clear();
        ++layer_;
        if (frontier_.empty() && ready.empty()) return goal_reached();
    }
}

// Settles facts in the order of the time they can first hold, as POPF's
// temporal relaxed planning graph does: a fact's achiever is the one that
// has it soonest, wherever it lies in the graph. An action starts when the
// last of its conditions holds; its effects hold an epsilon later, and its
// end no sooner than its shortest duration after its start. A fact's layer
// is one more than its achiever's, for FF's extraction.
bool RelaxedPlanHeuristic::expand_by_time() {
    next_frontier_.insert(next_frontier_.end(), frontier_.begin(), frontier_.end());
    frontier_.clear();
    for (int r : unconditional_) consider(r);
    while (true) {
        // Settling a fact can settle others at once (see sole_achiever_).
        while (!next_frontier_.empty()) {
            std::swap(frontier_, next_frontier_);
            for (int f : frontier_)
                for (int r : consumers_.of(f)) {
                    Ready& ready = readiness_[r];
                    ready.layer = std::max(ready.layer, fact_layer_[f]);
                    ready.time = std::max(ready.time, fact_time_[f]);
                    if (--unmet_[r] == 0) consider(r);
                }
            frontier_.clear();
        }
        if (goal_reached()) {
            finish_time_ = 0.0;
            for (int g : goal_facts_) finish_time_ = std::max(finish_time_, fact_time_[g]);
            return true;
        }
        while (!events_.empty() && next_frontier_.empty()) {
            std::pop_heap(events_.begin(), events_.end(), std::greater<>());
            const Event e = events_.back();
            events_.pop_back();
            if (fact_layer_[e.fact] != kUnreached) continue;
            settle(e.fact, e.layer, e.achiever, e.time);
            layer_ = std::max(layer_, e.layer);
        }
        if (next_frontier_.empty()) return false;
    }
}

// An action whose facts all hold fires if its numeric conditions can, else
// waits for a numeric effect that might let it.
void RelaxedPlanHeuristic::consider(int r) {
    if (relaxed_[r].has_numeric && !numeric_ok(relaxed_[r])) {
        waiting_.push_back(r);
        return;
    }
    fire(r);
}

void RelaxedPlanHeuristic::fire(int r) {
    const RelaxedAction& a = relaxed_[r];
    action_layer_[r] = readiness_[r].layer;
    const double start = readiness_[r].time;
    const bool starts = a.snap.kind == SnapKind::Start;
    const double delay = a.axiom ? 0.0 : temporal::kEpsilon;  // a derived fact holds with its body
    for (int f : adds_.of(r)) {
        const bool ends_later = starts && f == started(a.snap.index);
        reach_fact(f, action_layer_[r] + 1, r, start + (ends_later ? min_duration_[a.snap.index] : delay));
    }
    if (a.numeric_effects.empty()) return;
    const bool widened = apply_numeric(a, r);
    if (a.effects_read_variables) fired_readers_.push_back(r);
    if (!widened) return;
    widen_fired();
    std::vector<int> now_ok;
    std::erase_if(waiting_, [&](int w) {
        if (!numeric_ok(relaxed_[w])) return false;
        now_ok.push_back(w);
        return true;
    });
    for (int w : now_ok) fire(w);
}

Evaluation RelaxedPlanHeuristic::evaluate(const temporal::TemporalState& s) {
    reset(s);
    if (!(time_aware_ ? expand_by_time() : expand())) return {};
    Evaluation out = extract(s);
    out.finish = time_aware_ ? std::max(s.makespan, finish_time_) : s.makespan;
    return out;
}

// FF's backward extraction: each open goal, latest layer first, is achieved
// by the action that first reached it; that action's conditions become goals.
Evaluation RelaxedPlanHeuristic::extract(const temporal::TemporalState& s) {
    goals_.assign(layer_ + 2, {});
    in_plan_.assign(relaxed_.size(), 0);
    achieved_at_.assign(consumers_.lists(), kUnreached);
    plan_.clear();
    // What is running must end: those ends come first, so that whatever
    // they add is not achieved a second time by another action.
    for (const auto& r : s.running) {
        const int end = ended(r.action);
        include(fact_achiever_[end], fact_layer_[end] - 1, s);
    }
    for (int g : goal_facts_) need_fact(g, layer_ + 1);
    for (const auto& c : task_.goal.numeric) support_numeric(c, s, layer_ + 1);
    Evaluation out;
    for (int layer = layer_ + 1; layer > 0; --layer)
        for (size_t i = 0; i < goals_[layer].size(); ++i) {  // grows while we walk it
            const int g = goals_[layer][i];
            if (achieved_at_[g] <= layer) continue;
            const int a = fact_achiever_[g];
            if (a <= -2) {
                out.helpful.push_back({SnapKind::TimedLiteral, til_of(a)});
                achieved_at_[g] = 1;
                continue;
            }
            include(a, layer - 1, s);
        }
    // A snap counts once, however many of its conditional effects serve.
    out.value = 0;
    for (int r : plan_)
        if (!relaxed_[r].axiom && !std::exchange(snap_seen_[relaxed_[r].owner], 1)) ++out.value;
    forget_snaps_seen();
    out.conflicts.assign(out.helpful.size(), 0);
    rank_helpful(out);
    return out;
}

void RelaxedPlanHeuristic::rank_helpful(Evaluation& out) {
    needed_by_.assign(consumers_.lists(), 0);
    for (int r : plan_)
        for (int f : relaxed_[r].preconditions) ++needed_by_[f];
    for (int r : plan_) {
        if (relaxed_[r].axiom || action_layer_[r] != 0 || std::exchange(snap_seen_[relaxed_[r].owner], 1))
            continue;
        const RelaxedAction& a = relaxed_[r];
        int conflicts = 0;
        for (int f : *a.deletes) {
            const bool own = std::binary_search(a.preconditions.begin(), a.preconditions.end(), f);
            conflicts += needed_by_[f] - (own ? 1 : 0) > 0;
        }
        out.helpful.push_back(a.snap);
        out.conflicts.push_back(conflicts);
    }
    forget_snaps_seen();
}

// Clears only the marks the relaxed plan set: clearing all of them took a
// pass over every relaxed action, twice per evaluation.
void RelaxedPlanHeuristic::forget_snaps_seen() {
    for (int r : plan_) snap_seen_[relaxed_[r].owner] = 0;
}

void RelaxedPlanHeuristic::need_fact(int fact, int at_most) {
    if (fact_layer_[fact] > 0) goals_[std::max(1, std::min(fact_layer_[fact], at_most))].push_back(fact);
}

void RelaxedPlanHeuristic::include(int r, int at_most, const temporal::TemporalState& s) {
    if (in_plan_[r]) return;
    in_plan_[r] = 1;
    plan_.push_back(r);
    const int layer = std::min(action_layer_[r], at_most);
    // Its adds serve goals at later layers only, as in FF: a goal needed
    // before this action happens must be achieved by another.
    for (int f : relaxed_[r].adds) achieved_at_[f] = std::min(achieved_at_[f], layer + 1);
    for (int f : relaxed_[r].preconditions) need_fact(f, layer);
    for (const auto* list : relaxed_[r].numeric_lists())
        if (list)
            for (const auto& c : *list) support_numeric(c, s, layer);
}

// A numeric condition that fails now is supported by the first action that
// moved each of its variables in the direction the comparison needs.
void RelaxedPlanHeuristic::support_numeric(const NumericCondition& c, const temporal::TemporalState& s,
                                           int at_most) {
    if (c.holds(s.values)) return;
    using pddl::Comparison;
    const bool raise_lhs = c.comparison != Comparison::Less && c.comparison != Comparison::LessEqual;
    const bool lower_lhs = c.comparison != Comparison::Greater && c.comparison != Comparison::GreaterEqual;
    std::vector<grounding::VarId> up, down;
    if (raise_lhs) {
        c.lhs.collect_vars(up);
        c.rhs.collect_vars(down);
    }
    if (lower_lhs) {
        c.lhs.collect_vars(down);
        c.rhs.collect_vars(up);
    }
    for (auto v : up)
        if (raise_achiever_[v] >= 0) include(raise_achiever_[v], at_most, s);
    for (auto v : down)
        if (lower_achiever_[v] >= 0) include(lower_achiever_[v], at_most, s);
}

}  // namespace plansim::heuristic
