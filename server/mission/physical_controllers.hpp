// The controllers that act in the simulated world.
//   navigate (goto_waypoint): the goal waypoint's pose from the world; sim/'s
//     OMPL planner and path follower drive the ODE robot. Achieved only when
//     the sensed pose is within tolerance of the waypoint. Failed when the
//     navigation ends blocked, unreachable or timed out, or when it has to
//     re-plan around something in its corridor: then the knowledge base
//     learns which waypoints the map no longer connects, and the task planner,
//     not the path planner, chooses the way round.
//   speak (notify_waypoint): the message is synthesised, played into the
//     room with its noise and recognised (sim/speech); achieved only when the
//     robot is in the room and the words heard match the message. The WAVs
//     and the transcript are mission artifacts.
#pragma once

#include <filesystem>
#include <functional>
#include <map>
#include <string>

#include <nlohmann/json.hpp>

#include "planning/pddl/ast.hpp"
#include "server/mission/action_controller.hpp"
#include "server/mission/simulated_world.hpp"

namespace plansim::mission {

struct NavigateOptions {
    std::string from_parameter = "?from", to_parameter = "?to";
    double tolerance = 0.3;  // m between the sensed pose and the waypoint
    std::string connected_predicate = "connected";
};

class NavigateController : public ActionController {
public:
    // `domain` tells whether the connected predicate exists to learn about.
    NavigateController(SimulatedWorld& world, const pddl::Domain& domain, NavigateOptions options);
    std::unique_ptr<ActionExecution> execute(const ActionRequest& request) override;
    bool exclusive() const override { return true; }

private:
    SimulatedWorld& world_;
    NavigateOptions options_;
    bool learns_connections_;
};

struct SpeakOptions {
    std::string message = speech::MessageTemplate::exam_reminder;
    int minutes = 5;                      // said in the message ({minutes})
    std::string waypoint_parameter = "";  // "": the operator's last parameter
    // The mission's own minutes by waypoint ("*": any other), over `minutes`.
    std::map<std::string, int> minutes_at;

    int minutes_for(const std::string& waypoint) const;
};

// Records a file as one of the mission's artifacts; returns its reference,
// "artifacts/<n>": relative, so that it names /missions/{id}/artifacts/<n>
// from the mission's own URLs without the events holding a server path.
using ArtifactCallback =
    std::function<std::string(const std::string& kind, const std::filesystem::path& path)>;
// Whether the mission may still write artifact files (false once it reached its quota).
using ArtifactGate = std::function<bool()>;

// A notification as it will sound, told when the robot starts speaking, so
// that the video can show the words as they are spoken; the event log has
// them only once the action ends.
struct SpokenNotification {
    std::string said, heard;
    bool matched = false;  // the words heard match the message
    double start = 0;      // sim time the robot starts speaking
    double spoken_s = 0;   // the synthesised audio's length
    double end = 0;        // the action's planned end
};
using NotificationObserver = std::function<void(const SpokenNotification&)>;

class SpeakController : public ActionController {
public:
    SpeakController(SimulatedWorld& world, SpeakOptions options, std::filesystem::path artifact_dir,
                    ArtifactCallback add_artifact, ArtifactGate may_write, NotificationObserver on_spoken,
                    std::uint64_t seed);
    std::unique_ptr<ActionExecution> execute(const ActionRequest& request) override;

private:
    SimulatedWorld& world_;
    SpeakOptions options_;
    std::filesystem::path artifact_dir_;
    ArtifactCallback add_artifact_;
    ArtifactGate may_write_;
    NotificationObserver on_spoken_;
    std::uint64_t seed_;
};

// The world file's options for each (the controller entry without "type");
// throw std::invalid_argument naming `field`.
NavigateOptions parse_navigate_options(const nlohmann::json& options, const std::string& field);
SpeakOptions parse_speak_options(const nlohmann::json& options, const std::string& field);

}  // namespace plansim::mission
