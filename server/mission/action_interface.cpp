#include "server/mission/action_interface.hpp"

namespace plansim::mission {

using pddl::TimeSpec;

std::string_view to_string(ActionInterface::Outcome outcome) {
    switch (outcome) {
        case ActionInterface::Outcome::running: return "running";
        case ActionInterface::Outcome::achieved: return "achieved";
        case ActionInterface::Outcome::failed: return "failed";
        case ActionInterface::Outcome::precondition_false: return "precondition_false";
        case ActionInterface::Outcome::cancelled: return "cancelled";
    }
    return "?";
}

ActionInterface::ActionInterface(int id, std::size_t step, GroundAction action, double planned_start,
                                 ActionController& controller, KnowledgeWriter& knowledge, EventLog& log)
    : id_(id),
      step_(step),
      action_(std::move(action)),
      planned_start_(planned_start),
      controller_(controller),
      knowledge_(knowledge),
      log_(log) {}

nlohmann::json ActionInterface::describe() const {
    return {{"id", id_}, {"step", step_}, {"action", action_.text()}};
}

std::string ActionInterface::source() const { return "action " + std::to_string(id_) + " " + action_.text(); }

ActionInterface::Outcome ActionInterface::begin(double now) {
    start_time_ = now;
    nlohmann::json dispatched = describe();
    dispatched["planned_time"] = planned_start_;
    dispatched["duration"] = action_.duration();
    log_.record(now, "action_dispatched", dispatched);

    const state::State s = knowledge_.kb().state();
    const std::string missing = action_.first_false(knowledge_.evaluator(), s, TimeSpec::AtStart);
    if (!missing.empty()) {
        nlohmann::json data = describe();
        data["condition"] = missing;
        log_.record(now, "precondition_false", data);
        reason_ = "at-start condition " + missing + " is false";
        return outcome_ = Outcome::precondition_false;
    }
    log_.record(now, "action_enabled", describe());
    start_state_ = s;
    try {
        applied_ = action_.effects(knowledge_.evaluator(), s, TimeSpec::AtStart);
        knowledge_.apply(applied_, source());
    } catch (const std::exception& e) {
        return fail(now, std::string("its at-start effects cannot be applied: ") + e.what());
    }
    execution_ = controller_.execute({id_, &action_, action_.duration(), now});
    if (check_invariant(now) != Outcome::running) return outcome_;
    return step(now);
}

ActionInterface::Outcome ActionInterface::check_invariant(double now) {
    if (outcome_ != Outcome::running) return outcome_;
    const std::string broken =
        action_.first_false(knowledge_.evaluator(), knowledge_.kb().state(), TimeSpec::OverAll);
    if (broken.empty()) return outcome_;
    execution_->cancel(now);
    return fail(now, "over-all condition " + broken + " became false");
}

ActionInterface::Outcome ActionInterface::step(double now) {
    if (outcome_ != Outcome::running || now < execution_->next_wake()) return outcome_;
    const Progress p = execution_->step(now);
    if (!p.learned.empty()) {
        // What it learned about facts the knowledge base does not hold (or
        // objects it does not have) changes nothing.
        state::Changes learned = p.learned;
        const state::State s = knowledge_.kb().state();
        std::erase_if(learned.deletes, [&](const pddl::Atom& a) { return !s.holds(a); });
        knowledge_.apply(learned, source() + " learned");
        applied_.append(learned);
    }
    details_ = p.details;
    if (p.state == Progress::State::failed) return fail(now, p.reason);
    if (p.state == Progress::State::succeeded) return finish(now);
    return outcome_;
}

ActionInterface::Outcome ActionInterface::finish(double now) {
    const state::State s = knowledge_.kb().state();
    const std::string missing = action_.first_false(knowledge_.evaluator(), s, TimeSpec::AtEnd);
    if (!missing.empty()) return fail(now, "at-end condition " + missing + " is false");
    try {
        const state::Changes at_end =
            action_.effects(knowledge_.evaluator(), s, TimeSpec::AtEnd, &start_state_);
        knowledge_.apply(at_end, source());
        applied_.append(at_end);
    } catch (const std::exception& e) {
        return fail(now, std::string("its at-end effects cannot be applied: ") + e.what());
    }
    nlohmann::json data = describe();
    data["applied"] = to_json(applied_);
    data["duration"] = now - start_time_;
    if (!details_.empty()) data["details"] = details_;
    log_.record(now, "action_achieved", data);
    end_time_ = now;
    return outcome_ = Outcome::achieved;
}

ActionInterface::Outcome ActionInterface::fail(double now, std::string reason) {
    reason_ = std::move(reason);
    end_time_ = now;
    nlohmann::json data = describe();
    data["reason"] = reason_;
    data["applied"] = to_json(applied_);
    if (!details_.empty()) data["details"] = details_;
    log_.record(now, "action_failed", data);
    return outcome_ = Outcome::failed;
}

void ActionInterface::cancel(double now, const std::string& reason) {
    if (outcome_ != Outcome::running) return;
    if (execution_) execution_->cancel(now);
    reason_ = reason;
    end_time_ = now;
    nlohmann::json data = describe();
    data["reason"] = reason;
    data["applied"] = to_json(applied_);
    log_.record(now, "action_cancelled", data);
    outcome_ = Outcome::cancelled;
}

std::optional<double> ActionInterface::progressed_at() const {
    return execution_ ? execution_->progressed_at() : std::nullopt;
}

double ActionInterface::next_wake() const {
    return outcome_ == Outcome::running && execution_ ? execution_->next_wake() : kNever;
}

}  // namespace plansim::mission
