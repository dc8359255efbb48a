// The FF heuristic over snap actions: a relaxed planning graph in which the
// start and the end of each durative action are separate actions (an end
// needs its start), delete effects are ignored and numeric variables grow to
// intervals (Metric-FF's relaxation, coarsened); a conditional effect is a
// relaxed action of its own, as in FF. Its value is the number of
// snap actions in a relaxed plan; its helpful actions are the snaps of that
// plan that can be applied now. Actions still running must end in the
// relaxed plan too, so a state with work in flight is not mistaken for a goal.
#pragma once

#include <array>
#include <limits>
#include <span>
#include <vector>

#include "planning/grounding/task.hpp"
#include "planning/temporal/temporal_state.hpp"

namespace plansim::heuristic {

inline constexpr int kDeadEnd = std::numeric_limits<int>::max();

struct Evaluation {
    int value = kDeadEnd;
    std::vector<temporal::Snap> helpful;
    // Per helpful snap: how many facts it deletes that other actions of the
    // relaxed plan still need. Trying the least destructive first finds the
    // improving successor sooner.
    std::vector<int> conflicts;
    // No plan through this state ends sooner: the state's makespan, or
    // (time aware) when the relaxed graph reaches the goal on the state's
    // schedule if that is later. Optimistic, as it ignores deletes.
    double finish = 0.0;
};

class RelaxedPlanHeuristic {
public:
    explicit RelaxedPlanHeuristic(const grounding::Task& task);
    Evaluation evaluate(const temporal::TemporalState& s);
    // Time aware (the default): the graph is built in the order of the time
    // each fact can first hold on the state's schedule, as POPF's temporal
    // graph is, and the relaxed plan takes each fact's soonest achiever.
    // Helpful actions then favour an agent that is idle over one that is
    // busy, even when the idle one needs more actions, and plans come out
    // more parallel. Off: FF's layers and first achievers.
    void set_time_aware(bool on) { time_aware_ = on; }

private:
    struct RelaxedAction {
        temporal::Snap snap;
        std::vector<int> preconditions;  // relaxed fact ids
        std::vector<int> adds;
        const std::vector<grounding::NumericCondition>* numeric_a = nullptr;
        const std::vector<grounding::NumericCondition>* numeric_b = nullptr;
        const std::vector<grounding::NumericCondition>* numeric_c = nullptr;  // a conditional effect's
        std::vector<const grounding::NumericEffect*> numeric_effects;
        const std::vector<grounding::FactId>* deletes = nullptr;
        bool has_numeric = false;             // any numeric condition
        bool effects_read_variables = false;  // a numeric effect's value is not a constant
        int owner = -1;      // the relaxed action of the snap itself (this one, or it is an effect's)
        bool axiom = false;  // a derived fact's rule: free, no snap, never helpful
        std::array<const std::vector<grounding::NumericCondition>*, 3> numeric_lists() const {
            return {numeric_a, numeric_b, numeric_c};
        }
    };
    struct Interval {
        double lo = 0.0, hi = 0.0;
    };

    // "fact holds for at least `length`": see add_long_supports.
    struct LongSupport {
        int fact = 0;
        double length = 0.0;
        int id = 0;                      // the synthetic relaxed fact
        std::vector<int> short_windows;  // actions whose window of `fact` is shorter
    };

    void build();
    void add_conditional(const grounding::EffectSet& e, int owner);
    void add_axioms();
    void add_numeric(const std::vector<grounding::NumericEffect>& effects, RelaxedAction& r);
    int add_long_supports();
    void reach_long_support(const LongSupport& support, const temporal::TemporalState& s, int layer);
    void reset(const temporal::TemporalState& s);
    bool numeric_ok(const RelaxedAction& a) const;
    bool numeric_ok(const grounding::NumericCondition& c) const;
    Interval range(const grounding::Expr& e) const;
    void reach_fact(int fact, int layer, int achiever, double time = 0.0);
    void settle(int fact, int layer, int achiever, double time);
    void set_available_times(const temporal::TemporalState& s);
    bool apply_numeric(const RelaxedAction& a, int action, bool again = false);
    void widen_fired();
    bool expand();
    bool expand_by_time();
    void consider(int relaxed_action);
    void fire(int relaxed_action);
    bool goal_reached() const;
    Evaluation extract(const temporal::TemporalState& s);
    void need_fact(int fact, int at_most);
    void rank_helpful(Evaluation& out);
    void forget_snaps_seen();
    void include(int relaxed_action, int at_most, const temporal::TemporalState& s);
    void support_numeric(const grounding::NumericCondition& c, const temporal::TemporalState& s, int at_most);

    int started(int action) const { return facts_ + action; }
    int ended(int action) const { return facts_ + actions_ + action; }

    const grounding::Task& task_;
    int facts_ = 0, actions_ = 0;
    std::vector<RelaxedAction> relaxed_;
    std::vector<int> start_of_;         // action -> its start (or instant) relaxed action
    std::vector<double> min_duration_;  // action -> a lower bound of its duration
    bool time_aware_ = true;
    std::vector<LongSupport> long_supports_;
    std::vector<char> variable_read_;  // var -> read by a condition, a duration or such an effect
    // Lists of ints stored back to back: the graph is walked thousands of
    // times per second, and one allocation per list scattered it in memory.
    class FlatLists {
    public:
        FlatLists() = default;
        explicit FlatLists(const std::vector<std::vector<int>>& lists) {
            start_.push_back(0);
            for (const auto& l : lists) {
                data_.insert(data_.end(), l.begin(), l.end());
                start_.push_back(static_cast<int>(data_.size()));
            }
        }
        std::span<const int> of(int i) const {
            return {data_.data() + start_[i], static_cast<size_t>(start_[i + 1] - start_[i])};
        }
        size_t lists() const { return start_.empty() ? 0 : start_.size() - 1; }

    private:
        std::vector<int> data_, start_;
    };
    FlatLists consumers_;             // relaxed fact -> actions needing it
    FlatLists adds_;                  // relaxed action -> facts it adds
    std::vector<int> initial_unmet_;  // relaxed action -> number of preconditions
    std::vector<int> unconditional_;  // relaxed actions without preconditions
    // Relaxed facts with one achiever (an action's start, most goals): no
    // other can have them sooner, so the time-ordered graph settles them as
    // soon as that achiever fires instead of queueing them.
    std::vector<char> sole_achiever_;

    // Per evaluation.
    std::vector<int> fact_layer_, fact_achiever_, unmet_, action_layer_;
    std::vector<double> fact_time_;  // earliest time a fact can hold, on the state's schedule
    std::vector<char> dated_;        // fact -> its time was read off the plan
    struct Event {                   // a fact an achiever can make hold at a time
        double time;
        int fact, achiever, layer;
        auto operator<=>(const Event&) const = default;
    };
    std::vector<Event> events_;         // a min-heap on time
    std::vector<double> pending_time_;  // fact -> its soonest event so far
    struct Ready {                      // of a relaxed action's facts, those settled so far
        double time = 0.0;              // the latest time
        int layer = 0;                  // the latest layer
    };
    std::vector<Ready> readiness_;
    double finish_time_ = 0.0;
    std::vector<Interval> values_;
    std::vector<int> raise_achiever_, lower_achiever_;  // var -> action that widened it
    std::vector<int> frontier_, next_frontier_, waiting_;
    std::vector<int> fired_readers_;  // fired, with effects that read variables
    std::vector<int> goal_facts_;
    std::vector<char> is_goal_;
    int goals_unreached_ = 0;
    std::vector<int> ready_;
    int layer_ = 0;

    // Per extraction.
    std::vector<std::vector<int>> goals_;  // layer -> facts to achieve there
    std::vector<char> in_plan_;
    std::vector<char> snap_seen_;   // owner -> its snap counted (or offered) already; all 0 between uses
    std::vector<int> needed_by_;    // fact -> relaxed-plan actions that need it
    std::vector<int> achieved_at_;  // fact -> earliest layer a chosen action adds it
    std::vector<int> plan_;
};

}  // namespace plansim::heuristic
