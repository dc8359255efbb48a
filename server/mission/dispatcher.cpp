#include "server/mission/dispatcher.hpp"

#include <algorithm>

#include "planning/pddl/printer.hpp"

namespace plansim::mission {

// Floating-point slack when comparing sim times that were computed as sums.
constexpr double kTimeEpsilon = 1e-9;

Dispatcher::Dispatcher(const plan::Plan& plan, const PlanGraph& graph, double plan_start,
                       ControllerFor controllers, KnowledgeWriter& knowledge, EventLog& log,
                       DispatchOptions options, int& next_id)
    : plan_(plan),
      graph_(graph),
      plan_start_(plan_start),
      controllers_(std::move(controllers)),
      knowledge_(knowledge),
      log_(log),
      options_(options),
      next_id_(next_id),
      slots_(plan.steps.size()),
      happened_(graph.nodes().size(), 0) {}

bool Dispatcher::dependencies_met(std::size_t step) const {
    for (std::size_t n : graph_.predecessors(PlanGraph::start_node(step)))
        if (!happened_[n]) return false;
    return true;
}

bool Dispatcher::controller_busy(std::size_t step) const {
    const ActionController& controller = controllers_(plan_.steps[step].action.name);
    if (!controller.exclusive()) return false;
    return std::any_of(slots_.begin(), slots_.end(), [&](const Slot& s) {
        return s.action && s.action->outcome() == ActionInterface::Outcome::running &&
               &controllers_(s.action->action().op()) == &controller;
    });
}

std::vector<std::size_t> Dispatcher::ready(double now) const {
    std::vector<std::size_t> out;
    if (failure_) return out;
    for (std::size_t i = 0; i < slots_.size(); ++i)
        if (!slots_[i].action && planned_time(i) <= now + kTimeEpsilon && dependencies_met(i) &&
            !controller_busy(i) && !claimed_by(out, i))
            out.push_back(i);
    return out;
}

// Two steps due at once on one exclusive controller: the first in plan order goes.
bool Dispatcher::claimed_by(const std::vector<std::size_t>& ready, std::size_t step) const {
    const ActionController& controller = controllers_(plan_.steps[step].action.name);
    return controller.exclusive() && std::any_of(ready.begin(), ready.end(), [&](std::size_t r) {
               return &controllers_(plan_.steps[r].action.name) == &controller;
           });
}

void Dispatcher::dispatch(std::size_t step, double now) {
    const double planned = planned_time(step);
    if (now - planned > options_.late_tolerance)
        log_.record(now, "action_late",
                    {{"step", step},
                     {"action", plan::to_text(plan_.steps[step].action)},
                     {"planned_time", planned},
                     {"delay", now - planned}});
    GroundAction action(knowledge_.domain(), plan_.steps[step]);
    ActionController& controller = controllers_(action.op());
    Slot& slot = slots_[step];
    slot.action = std::make_unique<ActionInterface>(next_id_++, step, std::move(action), planned, controller,
                                                    knowledge_, log_);
    if (slot.action->action().durative() && slot.action->action().duration() > 0)
        slot.deadline = now + slot.action->action().duration() * (1 + options_.overrun_fraction);
    const auto outcome = slot.action->begin(now);
    if (outcome == ActionInterface::Outcome::precondition_false)
        return fail("precondition_false", *slot.action);
    happened_[PlanGraph::start_node(step)] = 1;
    if (outcome == ActionInterface::Outcome::achieved) happened_[PlanGraph::end_node(step)] = 1;
    if (outcome == ActionInterface::Outcome::failed) fail("action_failed", *slot.action);
}

bool Dispatcher::postpone_if_progressing(Slot& slot, double now) const {
    const std::optional<double> progressed = slot.action->progressed_at();
    if (!progressed || now - *progressed >= options_.stall_s) return false;
    slot.deadline = *progressed + options_.stall_s;  // look again once it could have stalled
    return true;
}

std::string Dispatcher::overrun_reason(const ActionInterface& a) const {
    std::string why = "ran past its planned duration of " + pddl::format_number(a.action().duration()) +
                      " s by more than " + pddl::format_number(options_.overrun_fraction * 100) + "%";
    if (a.progressed_at()) why += " and made no progress for " + pddl::format_number(options_.stall_s) + " s";
    return why;
}

void Dispatcher::step(double now) {
    // Over-all conditions must hold up to now, so they are judged before the
    // happenings of this instant (an invariant may end where another action's
    // end deletes it), and again after them for the actions still running.
    check_invariants(now);
    for (std::size_t i = 0; i < slots_.size(); ++i) {
        Slot& slot = slots_[i];
        if (!slot.action || slot.action->outcome() != ActionInterface::Outcome::running) continue;
        if (now + kTimeEpsilon >= slot.deadline && now < slot.action->next_wake() &&
            !postpone_if_progressing(slot, now)) {
            slot.action->cancel(now, overrun_reason(*slot.action));
            fail("timeout", *slot.action);
            continue;
        }
        // A wake-up a rounding error after now belongs to this instant: an
        // action the plan ends exactly where another starts (start + duration
        // summed in floating point) must end before that start, not after it.
        const double wake = slot.action->next_wake();
        const auto outcome = slot.action->step(wake > now && wake <= now + kTimeEpsilon ? wake : now);
        if (outcome == ActionInterface::Outcome::achieved) happened_[PlanGraph::end_node(i)] = 1;
        if (outcome == ActionInterface::Outcome::failed) fail("action_failed", *slot.action);
    }
    check_invariants(now);
}

void Dispatcher::check_invariants(double now) {
    for (Slot& slot : slots_)
        if (slot.action && slot.action->check_invariant(now) == ActionInterface::Outcome::failed)
            fail("action_failed", *slot.action);
}

void Dispatcher::fail(std::string cause, const ActionInterface& a) {
    if (!failure_) failure_ = DispatchFailure{std::move(cause), a.action().text(), a.reason(), a.plan_step()};
}

double Dispatcher::next_time(double now) const {
    double next = kNever;
    for (std::size_t i = 0; i < slots_.size(); ++i) {
        const Slot& slot = slots_[i];
        if (!slot.action) {
            // One waiting for a busy controller goes when that controller's action ends.
            if (!failure_ && dependencies_met(i) && !controller_busy(i))
                next = std::min(next, std::max(now, planned_time(i)));
        } else if (slot.action->outcome() == ActionInterface::Outcome::running) {
            next = std::min({next, slot.action->next_wake(), slot.deadline});
        }
    }
    return next;
}

bool Dispatcher::running() const {
    return std::any_of(slots_.begin(), slots_.end(), [](const Slot& s) {
        return s.action && s.action->outcome() == ActionInterface::Outcome::running;
    });
}

bool Dispatcher::finished() const {
    if (running()) return false;
    if (failure_) return true;
    return std::all_of(slots_.begin(), slots_.end(), [](const Slot& s) { return s.action != nullptr; });
}

void Dispatcher::cancel_all(double now, const std::string& reason) {
    for (Slot& slot : slots_)
        if (slot.action) slot.action->cancel(now, reason);
}

void Dispatcher::abandon(const std::string& reason) {
    if (!failure_) failure_ = DispatchFailure{"plan_invalid", "", reason, std::nullopt};
}

std::vector<plan::PlanStep> Dispatcher::remaining_steps() const {
    std::vector<plan::PlanStep> out;
    for (std::size_t i = 0; i < slots_.size(); ++i)
        if (!slots_[i].action) {
            plan::PlanStep s = plan_.steps[i];
            s.time = planned_time(i);
            out.push_back(std::move(s));
        }
    return out;
}

std::vector<Dispatcher::StepView> Dispatcher::steps() const {
    std::vector<StepView> out;
    for (std::size_t i = 0; i < slots_.size(); ++i) {
        const plan::PlanStep& s = plan_.steps[i];
        const double planned_end = planned_time(i) + s.duration.value_or(0);
        StepView v{plan::to_text(s.action), planned_time(i), planned_end,
                   planned_time(i),         planned_end,     std::nullopt};
        if (const auto& a = slots_[i].action) {
            v.outcome = a->outcome();
            v.start = a->start_time();
            v.end = a->end_time().value_or(std::max(planned_end - planned_time(i) + v.start, v.start));
        }
        out.push_back(std::move(v));
    }
    return out;
}

std::vector<PendingEnd> Dispatcher::pending_ends() const {
    std::vector<PendingEnd> out;
    for (const Slot& slot : slots_)
        if (slot.action && slot.action->outcome() == ActionInterface::Outcome::running)
            out.push_back({slot.action->start_time() + slot.action->action().duration(), slot.action.get()});
    return out;
}

}  // namespace plansim::mission
