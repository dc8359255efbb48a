// One dispatched action, with ROSPlan's action-interface semantics: check the
// at-start conditions in the knowledge base (else precondition_false, nothing
// applied); report enabled; apply the at-start effects; let the controller
// act; check the over-all conditions while it runs; check the at-end
// conditions and apply the at-end effects (numeric ones too); report achieved,
// or failed with a reason. Whatever was applied before a failure or a cancel
// is named in that event: it stays in the knowledge base, as it happened.
#pragma once

#include <memory>
#include <string>

#include "server/mission/action_controller.hpp"
#include "server/mission/events.hpp"
#include "server/mission/ground_action.hpp"
#include "server/mission/knowledge_writer.hpp"

namespace plansim::mission {

class ActionInterface {
public:
    enum class Outcome { running, achieved, failed, precondition_false, cancelled };

    ActionInterface(int id, std::size_t step, GroundAction action, double planned_start,
                    ActionController& controller, KnowledgeWriter& knowledge, EventLog& log);

    Outcome begin(double now);
    // Fails the action when an over-all condition is false in the current state.
    Outcome check_invariant(double now);
    // Lets the controller act at `now`; on success, the at-end part.
    Outcome step(double now);
    void cancel(double now, const std::string& reason);

    double next_wake() const;
    std::optional<double> progressed_at() const;
    Outcome outcome() const { return outcome_; }
    const std::string& reason() const { return reason_; }
    const GroundAction& action() const { return action_; }
    std::size_t plan_step() const { return step_; }
    double start_time() const { return start_time_; }
    // When it achieved, failed or was cancelled; none while it runs.
    std::optional<double> end_time() const { return end_time_; }

private:
    nlohmann::json describe() const;
    Outcome fail(double now, std::string reason);
    Outcome finish(double now);
    std::string source() const;

    int id_;
    std::size_t step_;
    GroundAction action_;
    double planned_start_;
    ActionController& controller_;
    KnowledgeWriter& knowledge_;
    EventLog& log_;
    std::unique_ptr<ActionExecution> execution_;
    state::State start_state_;  // for conditional at-end effects on at-start conditions
    state::Changes applied_;    // what this action has applied so far
    nlohmann::json details_ = nlohmann::json::object();  // the controller's last report
    double start_time_ = 0;
    std::optional<double> end_time_;
    Outcome outcome_ = Outcome::running;
    std::string reason_;
};

std::string_view to_string(ActionInterface::Outcome outcome);

}  // namespace plansim::mission
