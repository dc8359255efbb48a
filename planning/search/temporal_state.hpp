// Forward search over snap actions, as POPF does it: a search state is the
// world after a sequence of happenings (action starts, action ends, timed
// initial literals), together with the actions still running and a simple
// temporal network over the happenings. Each new happening is ordered only
// after the happenings it interacts with, so the schedule read off the
// network is as compact as the causal structure allows and concurrency the
// domain requires (an action that must run while another holds a fact) comes
// out naturally.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <vector>

#include "planning/grounding/task.hpp"
#include "planning/search/schedule.hpp"

namespace plansim::search {

using grounding::FactId;

// The separation between interfering happenings (POPF's and VAL's epsilon).
inline constexpr double kEpsilon = 0.001;

enum class SnapKind { Start, End, Instant, TimedLiteral };

struct Snap {
    SnapKind kind = SnapKind::Instant;
    int index = 0;  // the action, or the timed literal
    bool operator==(const Snap&) const = default;
};

// One happening of a partial plan; happenings form a chain back to the first,
// shared between search states.
struct Happening {
    Snap snap;
    int step = 0;  // its time point in the network (1, 2, ...; 0 is the origin)
    std::vector<TemporalConstraint> constraints;  // those added with this happening
    std::shared_ptr<const Happening> previous;
};

struct RunningAction {
    int action = 0;
    int start_step = 0;
    double min_duration = 0.0, max_duration = 0.0;
    bool operator==(const RunningAction&) const = default;
};

class FactSet {
public:
    FactSet() = default;
    explicit FactSet(size_t n) : words_((n + 63) / 64, 0) {}
    bool test(FactId f) const { return (words_[f >> 6] >> (f & 63)) & 1u; }
    void set(FactId f) { words_[f >> 6] |= uint64_t{1} << (f & 63); }
    void reset(FactId f) { words_[f >> 6] &= ~(uint64_t{1} << (f & 63)); }
    const std::vector<uint64_t>& words() const { return words_; }
    bool operator==(const FactSet&) const = default;

private:
    std::vector<uint64_t> words_;
};

struct TemporalState {
    FactSet facts;
    std::vector<double> values;
    std::vector<RunningAction> running;  // sorted by action
    int next_timed_literal = 0;
    std::shared_ptr<const Happening> last;  // null: nothing happened yet
    int steps = 0;
    double makespan = 0.0;

    // What duplicate detection compares: the world and what is still running.
    bool same_situation(const TemporalState& o) const {
        return facts == o.facts && values == o.values && running == o.running &&
               next_timed_literal == o.next_timed_literal;
    }
    size_t situation_hash() const;
    bool is_running(int action) const;
};

// A finished plan: every action with its start time and duration.
struct ScheduledAction {
    int action = 0;
    double start = 0.0;
    double duration = 0.0;  // 0 for instantaneous actions
};

// Applies snaps to temporal states for one task. Holds no per-state data
// except a cache of the ordering bookkeeping of the last state expanded.
class SnapApplier {
public:
    explicit SnapApplier(const grounding::Task& task);

    TemporalState initial_state() const;
    bool is_goal(const TemporalState& s) const;

    // Every snap that can follow `s`, in a fixed order.
    std::vector<Snap> applicable(const TemporalState& s);
    // The successor, or nullopt when the snap's conditions fail or the schedule
    // would become inconsistent.
    std::optional<TemporalState> apply(const TemporalState& s, const Snap& snap);

    // The schedule of a goal state's happenings.
    std::vector<ScheduledAction> schedule(const TemporalState& s) const;

private:
    struct Touch;       // what a snap reads and writes
    struct History;     // per-fact and per-variable ordering bookkeeping of a state
    bool conditions_hold(const TemporalState& s, const Snap& snap, double duration) const;
    bool invariants_hold(const TemporalState& s) const;
    void apply_effects(const grounding::EffectSet& e, const TemporalState& pre, double duration,
                       TemporalState& post, Touch& touch) const;
    const History& history_of(const TemporalState& s);
    std::vector<TemporalConstraint> ordering(const History& h, const Touch& touch, int step) const;
    std::vector<const Happening*> chain(const TemporalState& s) const;
    std::optional<std::vector<double>> times(const TemporalState& s) const;
    bool start_duration(const TemporalState& s, int action, RunningAction& r, double& fixed) const;

    const grounding::Task& task_;
    // The bookkeeping of the state expanded last: all its successors need it.
    // Holding the happening keeps its address from being reused by another.
    std::shared_ptr<History> cached_;
    std::shared_ptr<const Happening> cached_for_;
    bool cached_valid_ = false;
};

}  // namespace plansim::search
