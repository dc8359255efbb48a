// Forward search over snap actions, as POPF does it: a search state is the
// world after a sequence of happenings (action starts, action ends, timed
// initial literals), together with the actions still running and a simple
// temporal network over the happenings. Each new happening is ordered only
// after the happenings it interacts with, so the schedule read off the
// network is as compact as the causal structure allows and concurrency the
// domain requires (an action that must run while another holds a fact) comes
// out naturally.
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <optional>
#include <vector>

#include "planning/grounding/task.hpp"
#include "planning/temporal/axiom_evaluator.hpp"
#include "planning/temporal/fact_set.hpp"
#include "planning/temporal/schedule.hpp"

namespace plansim::temporal {

using grounding::FactId;

// The separation between interfering happenings (POPF's and VAL's epsilon).
inline constexpr double kEpsilon = 0.001;

enum class SnapKind { Start, End, Instant, TimedLiteral };

struct Snap {
    SnapKind kind = SnapKind::Instant;
    int index = 0;  // the action, or the timed literal
    bool operator==(const Snap&) const = default;
};

// What a happening read and wrote: later happenings are ordered after
// exactly the earlier ones they interact with.
struct Interactions {
    std::vector<FactId> read_true, read_false, added, deleted;
    // Read as an over-all condition: it must hold over the open interval of
    // the action, so its achiever may share the start's happening and its
    // destroyer the end's; no separation is needed there.
    std::vector<FactId> invariant_true, invariant_false;
    std::vector<bool> added_changed, deleted_changed;  // false: it already held / did not hold
    std::vector<grounding::VarId> read_vars, written_vars;
};

// One happening of a partial plan; happenings form a chain back to the first,
// shared between search states.
struct Happening {
    Snap snap;
    int step = 0;  // its time point in the network (1, 2, ...; 0 is the origin)
    std::vector<TemporalConstraint> constraints;  // those added with this happening
    Interactions interactions;
    std::shared_ptr<const Happening> previous;
    // Every kCheckpointEvery steps, the ordering bookkeeping of the plan up to
    // here, made when first needed: rebuilding it then replays at most that
    // many happenings instead of the whole plan.
    mutable std::shared_ptr<const struct HistoryCheckpoint> checkpoint;
};

inline constexpr int kCheckpointEvery = 32;

struct RunningAction {
    int action = 0;
    int start_step = 0;
    double min_duration = 0.0, max_duration = 0.0;
    // What is already known to come before this action's end, which is not a
    // step yet: steps that interact with it, and running actions whose
    // invariants its end would destroy. Checked against the end's deadline
    // (start + max duration) at every step, as POPF does, so that a plan
    // that could never end the action is cut at once, not when it tries.
    std::vector<int> steps_before_end;
    std::vector<int> ends_before_end;  // actions
    // Situations compare the world and which actions run, not their history.
    bool operator==(const RunningAction& o) const { return action == o.action; }
};

// The earliest time of every step of a partial plan (index 0: the origin).
// Successor states share all but the last block, so extending a plan of
// thousands of steps copies a few dozen numbers, not thousands.
class StepTimes {
public:
    static constexpr size_t kBlock = 64;
    using Block = std::array<double, kBlock>;

    StepTimes() { push_back(0.0); }
    explicit StepTimes(const std::vector<double>& all);
    double operator[](size_t i) const { return (*blocks_[i / kBlock])[i % kBlock]; }
    size_t size() const { return size_; }
    void push_back(double t);

private:
    std::vector<std::shared_ptr<const Block>> blocks_;
    size_t size_ = 0;
};

struct TemporalState {
    FactSet facts;
    std::vector<double> values;
    std::vector<RunningAction> running;  // sorted by action
    int next_timed_literal = 0;
    std::shared_ptr<const Happening> last;  // null: nothing happened yet
    int steps = 0;
    double makespan = 0.0;
    StepTimes times;

    // What duplicate detection compares: the world and what is still running.
    // Of a variable whose place in `counted` is 0, only whether it is
    // defined (see grounding::variables_read).
    bool same_situation(const TemporalState& o, const std::vector<char>& counted) const;
    size_t situation_hash(const std::vector<char>& counted) const;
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
    ~SnapApplier();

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
public:
    struct History;  // per-fact and per-variable ordering bookkeeping of a state

private:
    void file_by_start_fact();
    bool conditions_hold(const TemporalState& s, const Snap& snap, double duration) const;
    bool invariants_hold(const TemporalState& s) const;
    void read_through_axioms(Interactions& touch, const FactSet& now) const;
    void through_axioms(std::vector<FactId>& facts, std::vector<grounding::VarId>& vars) const;
    void apply_effects(const grounding::EffectSet& e, const TemporalState& pre, double duration,
                       TemporalState& post, Interactions& touch) const;
    const History& history_of(const TemporalState& s);
    static void record(History& h, const Happening& e);
    void rebuild(History& h, const TemporalState& s) const;
    static std::shared_ptr<const HistoryCheckpoint> checkpoint_of(History& h);
    std::vector<TemporalConstraint> ordering(const History& h, const Interactions& touch, int step) const;
    bool schedule_step(TemporalState& next, const Happening& h) const;
    void note_pending_ends(TemporalState& next, const Happening& h) const;
    bool pending_ends_fit(const TemporalState& next) const;
    bool solve_with_pending_ends(TemporalState& next) const;
    // What an action's end will read and write, for ordering it while pending.
    struct EndProfile {
        std::vector<FactId> reads, adds, deletes, invariants;
        std::vector<grounding::VarId> read_vars, written_vars;
    };
    std::vector<EndProfile> end_profiles_;
    std::vector<const Happening*> chain(const TemporalState& s) const;
    bool start_duration(const TemporalState& s, int action, RunningAction& r, double& fixed) const;

    const grounding::Task& task_;
    AxiomEvaluator axioms_;
    // Each action filed under one fact of its start condition, the fact the
    // fewest actions need, so that `applicable` tests only the actions whose
    // fact holds: a truck is at one place, not at all forty. (Fast
    // Downward's successor generator is a deeper tree of the same idea.)
    std::vector<std::vector<int>> needing_;  // fact -> actions filed under it
    std::vector<int> needing_no_fact_;
    // The bookkeeping of the state expanded last: all its successors need it.
    // Holding the happening keeps its address from being reused by another.
    std::unique_ptr<History> history_;
    std::shared_ptr<const Happening> history_for_;
    bool history_valid_ = false;
};

}  // namespace plansim::temporal
