// What carries out one action in the world. The Dispatcher's action interface
// (running_action.hpp) does ROSPlan's bookkeeping around it — conditions,
// effects, events — so a controller only acts and reports, from what it
// senses, whether the action really succeeded.
#pragma once

#include <limits>
#include <memory>
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

#include "planning/state/state.hpp"
#include "server/mission/ground_action.hpp"

namespace plansim::mission {

struct ActionRequest {
    int id = 0;  // the dispatch's number within the mission
    const GroundAction* action = nullptr;
    double planned_duration = 0;
    double start_time = 0;  // sim time it starts
};

struct Progress {
    enum class State { running, succeeded, failed };
    State state = State::running;
    std::string reason;  // why it failed
    // What the controller found out about the world (a corridor that is
    // blocked: the waypoints are not connected), applied to the knowledge base.
    state::Changes learned;
    // What the controller observed, for the achieved/failed event ("said", "heard", ...).
    nlohmann::json details = nlohmann::json::object();

    static Progress running() { return {}; }
    static Progress succeeded(nlohmann::json details = nlohmann::json::object()) {
        return {State::succeeded, "", {}, std::move(details)};
    }
    static Progress failed(std::string why, state::Changes learned = {},
                           nlohmann::json details = nlohmann::json::object()) {
        return {State::failed, std::move(why), std::move(learned), std::move(details)};
    }
};

// One action being carried out. Stepped on the sim clock; never sleeps.
class ActionExecution {
public:
    virtual ~ActionExecution() = default;
    // The sim time it next needs to be stepped at (infinity: only when asked).
    virtual double next_wake() const = 0;
    virtual Progress step(double now) = 0;
    // The sim time the action last got measurably closer to done (a drive
    // nearer its goal), for the Dispatcher's watchdog; none when it cannot tell.
    virtual std::optional<double> progressed_at() const { return std::nullopt; }
    // Stop acting (the Dispatcher cancelled it); no further step follows.
    virtual void cancel(double now) = 0;
};

class ActionController {
public:
    virtual ~ActionController() = default;
    virtual std::unique_ptr<ActionExecution> execute(const ActionRequest& request) = 0;
    // It drives one thing (the robot's base, for navigation): two of its
    // actions never run at once, whatever the plan allows (a model whose
    // notification gives robot_at back at its end lets a plan start a second
    // drive while the first is on its way); the second waits for the first.
    virtual bool exclusive() const { return false; }
};

inline constexpr double kNever = std::numeric_limits<double>::infinity();

}  // namespace plansim::mission
