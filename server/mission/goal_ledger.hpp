// The mission's goals and what became of each: achieved (and when), dropped
// (and why) or pending, with how often an action each depended on failed.
// The loop asks it which goals the next plan is for. The policy, and why:
//   - a goal no plan can reach (proven by relaxed reachability, or by the
//     planner) is dropped with its cause, and comes back at the next re-plan
//     once it is reachable again (a door reopened);
//   - a goal whose achieving action just failed is deferred: the next plan is for the
//     other goals, and it comes back after them. Re-planning the identical
//     failing step at once is the one move that learns nothing; later, a
//     noisy room may have quietened, and the other rooms are notified first;
//     when it is the only goal left, the loop waits replan.retry_delay_s
//     before it tries again, for the same reason;
//   - after max_attempts failures it is dropped, naming the last failure.
//   - a goal the mission orders after others ("visit room 1, then room 2")
//     is held back until each of those has been achieved once or dropped:
//     the planner never sees it early, so no plan can reach it first.
// Goals are the knowledge base's: one posted or removed while the mission
// runs joins or leaves the ledger.
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "planning/pddl/ast.hpp"
#include "server/mission/events.hpp"
#include "server/mission/goal_order.hpp"
#include "server/mission/plan_graph.hpp"

namespace plansim::mission {

enum class GoalStatus { pending, achieved, dropped };
std::string_view to_string(GoalStatus status);

struct GoalRecord {
    pddl::Condition goal;
    std::string text;  // "(notified wp3)"
    GoalStatus status = GoalStatus::pending;
    std::string reason;  // why it was dropped
    std::optional<double> achieved_at;
    int failures = 0;          // failed actions it depended on
    bool unreachable = false;  // dropped as unreachable: it may come back
    bool deferred = false;     // left out of the next plan while others remain
};

class GoalLedger {
public:
    GoalLedger(int max_attempts, EventLog& log) : max_attempts_(max_attempts), log_(log) {}

    // Takes in the knowledge base's goals and which of them are open; a goal
    // that holds is achieved, one that no longer holds is pending again.
    void update(const std::vector<pddl::Condition>& goals, const std::vector<pddl::Condition>& open,
                double now);

    // (before, after) pairs of goal texts as to_pddl writes them.
    void set_order(GoalOrder order) { order_ = std::move(order); }

    // The goals to plan for: those achieved (a plan must keep them) and the
    // pending ones, less those held by the order, and less the deferred ones
    // while others are pending.
    std::vector<pddl::Condition> plan_goals() const;
    std::vector<std::size_t> pending() const;
    // Pending goals that wait for an earlier goal of the order.
    std::vector<std::size_t> held_by_order() const;
    // Every pending goal not held by the order is deferred: none can wait behind another.
    bool only_deferred_pending() const;
    // Dropped as unreachable: candidates to come back.
    std::vector<std::size_t> unreachable() const;

    void drop(std::size_t goal, std::string reason, bool unreachable, double now);
    void restore(std::size_t goal, const std::string& why, double now);
    // Step `step` of the plan behind `graph` failed: each pending goal it
    // was to achieve counts an attempt and is deferred, or dropped once it
    // has had max_attempts. The failure of a step before the achiever (a
    // drive) counts against no goal: what it taught the knowledge base (a
    // corridor cut) already makes the next plan a different one.
    void action_failed(const PlanGraph& graph, std::size_t step, const std::string& failure, double now);
    // A plan has ended: the goals deferred before it come back.
    void plan_ended();

    const std::vector<GoalRecord>& goals() const { return goals_; }
    bool any(GoalStatus status) const;
    // [{goal, status, reason, achieved_at, attempts}], the mission record's `goals`.
    nlohmann::json to_json() const;
    // "(notified wp3): room 3 is behind door3, which is closed; ...".
    std::string dropped_summary() const;

private:
    bool held(const GoalRecord& g) const;
    bool settled(const std::string& text) const;

    int max_attempts_;
    GoalOrder order_;
    EventLog& log_;
    std::vector<GoalRecord> goals_;
    std::vector<std::size_t> deferred_now_;  // deferred by the plan that is running
};

}  // namespace plansim::mission
