#include "server/mission/goal_ledger.hpp"

#include <algorithm>

#include "planning/pddl/printer.hpp"

namespace plansim::mission {
namespace {

// The facts a goal asks to be true; the step that last adds one of them is the goal's achiever.
void positive_atoms(const pddl::Condition& c, bool negated, std::vector<pddl::Atom>& out) {
    using Kind = pddl::Condition::Kind;
    if (c.kind == Kind::Atom && !negated) out.push_back(c.atom);
    for (const pddl::Condition& child : c.children)
        positive_atoms(child, c.kind == Kind::Not ? !negated : negated, out);
}

bool contains(const std::vector<pddl::Condition>& list, const pddl::Condition& c) {
    return std::find(list.begin(), list.end(), c) != list.end();
}

}  // namespace

std::string_view to_string(GoalStatus status) {
    switch (status) {
        case GoalStatus::pending: return "pending";
        case GoalStatus::achieved: return "achieved";
        case GoalStatus::dropped: return "dropped";
    }
    return "pending";
}

void GoalLedger::update(const std::vector<pddl::Condition>& goals, const std::vector<pddl::Condition>& open,
                        double now) {
    std::erase_if(goals_, [&](const GoalRecord& g) { return !contains(goals, g.goal); });
    for (const pddl::Condition& g : goals)
        if (std::none_of(goals_.begin(), goals_.end(), [&](const GoalRecord& r) { return r.goal == g; })) {
            GoalRecord& added = goals_.emplace_back();
            added.goal = g;
            added.text = pddl::to_pddl(g);
        }
    for (GoalRecord& g : goals_) {
        const bool holds = !contains(open, g.goal);
        if (holds && g.status != GoalStatus::achieved) {
            g.status = GoalStatus::achieved;
            g.reason.clear();
            if (!g.achieved_at) g.achieved_at = now;
            log_.record(now, "goal_achieved", {{"goal", g.text}});
        } else if (!holds && g.status == GoalStatus::achieved) {
            g.status = GoalStatus::pending;
            log_.record(now, "goal_reopened", {{"goal", g.text}, {"reason", "it no longer holds"}});
        }
    }
}

std::vector<std::size_t> GoalLedger::pending() const {
    std::vector<std::size_t> out;
    for (std::size_t i = 0; i < goals_.size(); ++i)
        if (goals_[i].status == GoalStatus::pending) out.push_back(i);
    return out;
}

// Achieved once counts: a drive's "robot_at" stops holding when the robot
// moves on, and what waited for it must not wait again.
bool GoalLedger::settled(const std::string& text) const {
    auto it = std::find_if(goals_.begin(), goals_.end(), [&](const GoalRecord& g) { return g.text == text; });
    return it == goals_.end() || it->achieved_at || it->status == GoalStatus::dropped;
}

bool GoalLedger::held(const GoalRecord& g) const {
    return g.status == GoalStatus::pending &&
           std::any_of(order_.begin(), order_.end(),
                       [&](const auto& edge) { return edge.second == g.text && !settled(edge.first); });
}

std::vector<std::size_t> GoalLedger::held_by_order() const {
    std::vector<std::size_t> out;
    for (std::size_t i = 0; i < goals_.size(); ++i)
        if (held(goals_[i])) out.push_back(i);
    return out;
}

bool GoalLedger::only_deferred_pending() const {
    std::vector<std::size_t> open = pending();
    std::erase_if(open, [&](std::size_t i) { return held(goals_[i]); });
    return !open.empty() &&
           std::all_of(open.begin(), open.end(), [&](std::size_t i) { return goals_[i].deferred; });
}

std::vector<std::size_t> GoalLedger::unreachable() const {
    std::vector<std::size_t> out;
    for (std::size_t i = 0; i < goals_.size(); ++i)
        if (goals_[i].status == GoalStatus::dropped && goals_[i].unreachable) out.push_back(i);
    return out;
}

std::vector<pddl::Condition> GoalLedger::plan_goals() const {
    const bool only_deferred = only_deferred_pending();
    std::vector<pddl::Condition> out;
    for (const GoalRecord& g : goals_)
        if (g.status == GoalStatus::achieved ||
            (g.status == GoalStatus::pending && !held(g) && (!g.deferred || only_deferred)))
            out.push_back(g.goal);
    return out;
}

void GoalLedger::drop(std::size_t goal, std::string reason, bool unreachable, double now) {
    GoalRecord& g = goals_.at(goal);
    g.status = GoalStatus::dropped;
    g.reason = std::move(reason);
    g.unreachable = unreachable;
    g.deferred = false;
    log_.record(now, "goal_dropped", {{"goal", g.text}, {"reason", g.reason}, {"attempts", g.failures}});
}

void GoalLedger::restore(std::size_t goal, const std::string& why, double now) {
    GoalRecord& g = goals_.at(goal);
    g.status = GoalStatus::pending;
    g.reason.clear();
    g.unreachable = false;
    log_.record(now, "goal_restored", {{"goal", g.text}, {"reason", why}});
}

void GoalLedger::action_failed(const PlanGraph& graph, std::size_t step, const std::string& failure,
                               double now) {
    for (std::size_t i : pending()) {
        GoalRecord& g = goals_[i];
        std::vector<pddl::Atom> atoms;
        positive_atoms(g.goal, false, atoms);
        if (std::none_of(atoms.begin(), atoms.end(),
                         [&](const pddl::Atom& a) { return graph.achiever(a) == step; }))
            continue;
        if (++g.failures >= max_attempts_) {
            drop(i,
                 "not achieved after " + std::to_string(g.failures) + " attempt" +
                     (g.failures > 1 ? "s" : "") + "; last: " + failure,
                 false, now);
            continue;
        }
        g.deferred = true;
        deferred_now_.push_back(i);
        log_.record(now, "goal_deferred", {{"goal", g.text}, {"attempts", g.failures}, {"reason", failure}});
    }
}

void GoalLedger::plan_ended() {
    for (GoalRecord& g : goals_) g.deferred = false;
    for (std::size_t i : deferred_now_)
        if (i < goals_.size()) goals_[i].deferred = goals_[i].status == GoalStatus::pending;
    deferred_now_.clear();
}

bool GoalLedger::any(GoalStatus status) const {
    return std::any_of(goals_.begin(), goals_.end(), [&](const GoalRecord& g) { return g.status == status; });
}

nlohmann::json GoalLedger::to_json() const {
    nlohmann::json out = nlohmann::json::array();
    for (const GoalRecord& g : goals_)
        out.push_back({{"goal", g.text},
                       {"status", to_string(g.status)},
                       {"reason", g.reason.empty() ? nlohmann::json() : nlohmann::json(g.reason)},
                       {"achieved_at", g.achieved_at ? nlohmann::json(*g.achieved_at) : nlohmann::json()},
                       {"attempts", g.failures}});
    return out;
}

std::string GoalLedger::dropped_summary() const {
    std::string out;
    for (const GoalRecord& g : goals_)
        if (g.status == GoalStatus::dropped) out += (out.empty() ? "" : "; ") + g.text + ": " + g.reason;
    return out;
}

}  // namespace plansim::mission
