// The Dispatcher: runs one plan on the sim clock. A step is dispatched at its
// planned time (plan start + step time), and not before the nodes its start
// depends on in the plan graph have happened — ROSPlan's esterel dispatch,
// with the timing its simple dispatcher ignores. Actions overlap as the plan
// says, except on an exclusive controller (the robot's base), whose actions
// run one at a time; a step dispatched after its planned time is reported late; an action
// running past its planned duration by more than a fraction is cancelled.
// After a failure the Dispatcher dispatches nothing more and lets the running
// actions end, so that the knowledge base is left as the world really is.
#pragma once

#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "planning/plan/plan.hpp"
#include "server/mission/action_interface.hpp"
#include "server/mission/plan_graph.hpp"

namespace plansim::mission {

struct DispatchOptions {
    // An action running longer than its planned duration times
    // (1 + overrun_fraction) is cancelled, unless it is still making progress
    // (a drive getting closer to its goal): that one is cancelled only once it
    // has made none for stall_s. A planned duration is an estimate.
    double overrun_fraction = 0.5;
    double stall_s = 10;
    double late_tolerance = 0.01;  // seconds after its planned time a step counts as late
};

struct DispatchFailure {
    std::string cause;   // action_failed | precondition_false | timeout | plan_invalid
    std::string action;  // "(goto_waypoint kenny wp2 wp3)"
    std::string reason;
    std::optional<std::size_t> step;  // the plan step that failed; none for plan_invalid
};

// A running action's effects still to come, for validating the rest of the plan.
struct PendingEnd {
    double time = 0;  // absolute sim time it is expected to end
    const ActionInterface* action = nullptr;
};

class Dispatcher {
public:
    using ControllerFor = std::function<ActionController&(const std::string& op)>;

    // `next_id` numbers dispatches across the plans of one mission.
    Dispatcher(const plan::Plan& plan, const PlanGraph& graph, double plan_start, ControllerFor controllers,
               KnowledgeWriter& knowledge, EventLog& log, DispatchOptions options, int& next_id);

    // Steps due now whose dependencies have happened, in plan order.
    std::vector<std::size_t> ready(double now) const;
    void dispatch(std::size_t step, double now);
    // Steps the running actions (over-all checks, controllers, overrun limits).
    void step(double now);
    // The next sim time something may happen here (kNever when nothing will).
    double next_time(double now) const;

    bool running() const;
    // Nothing runs and nothing more will be dispatched.
    bool finished() const;
    void cancel_all(double now, const std::string& reason);
    // Dispatch nothing more (the rest of the plan no longer holds); running actions go on.
    void abandon(const std::string& reason);
    const std::optional<DispatchFailure>& failure() const { return failure_; }

    // The steps not dispatched yet, with absolute planned times.
    std::vector<plan::PlanStep> remaining_steps() const;
    std::vector<PendingEnd> pending_ends() const;

    // Every step as the HUD shows it: planned times, and what became of it.
    struct StepView {
        std::string action;
        double start = 0, end = 0;  // absolute sim time: as it ran (the end planned while it runs)
        double planned_start = 0, planned_end = 0;        // as the plan put it
        std::optional<ActionInterface::Outcome> outcome;  // none: not dispatched
    };
    std::vector<StepView> steps() const;

private:
    struct Slot {
        std::unique_ptr<ActionInterface> action;  // once dispatched
        double deadline = kNever;
    };
    double planned_time(std::size_t step) const { return plan_start_ + plan_.steps[step].time; }
    bool dependencies_met(std::size_t step) const;
    bool controller_busy(std::size_t step) const;
    bool claimed_by(const std::vector<std::size_t>& ready, std::size_t step) const;
    void check_invariants(double now);
    void fail(std::string cause, const ActionInterface& a);
    // Moves the overdue action's deadline on and says true when it still makes progress.
    bool postpone_if_progressing(Slot& slot, double now) const;
    std::string overrun_reason(const ActionInterface& a) const;

    const plan::Plan& plan_;
    const PlanGraph& graph_;
    double plan_start_;
    ControllerFor controllers_;
    KnowledgeWriter& knowledge_;
    EventLog& log_;
    DispatchOptions options_;
    int& next_id_;
    std::vector<Slot> slots_;
    std::vector<char> happened_;  // by plan-graph node
    std::optional<DispatchFailure> failure_;
};

}  // namespace plansim::mission
