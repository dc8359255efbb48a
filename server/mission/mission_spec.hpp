// What a client asks of a mission (the body of POST /missions, docs/architecture.md's
// "Mission spec"), read strictly: every field is optional, but a field that is
// present must have the right type and value, and a field nobody knows is an
// error, so that a typo never silently runs the default mission.
#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "planning/pddl/model.hpp"
#include "server/mission/goal_order.hpp"
#include "sim/faults/fault.hpp"

namespace plansim::mission {

// A spec that does not fit; field() is a JSON path such as "faults[1].at".
class SpecError : public std::runtime_error {
public:
    SpecError(std::string field, const std::string& message,
              std::optional<pddl::SourceLocation> where = std::nullopt)
        : std::runtime_error(field + ": " + message), field_(std::move(field)), where_(std::move(where)) {}
    // PDDL of the spec (its domain, problem or goals[i]) that does not parse.
    explicit SpecError(const pddl::ModelError& e) : SpecError(e.part_name(), e.what(), e.where()) {}
    // A JSON field of the spec (or a fault) that does not fit, as sim/'s reader found it.
    explicit SpecError(const sim::FieldError& e) : SpecError(e.field(), e.message()) {}
    const std::string& field() const { return field_; }
    // Where in the field's PDDL the fault is; none when the field is not PDDL
    // or its fault has no place in it.
    const std::optional<pddl::SourceLocation>& where() const { return where_; }

private:
    std::string field_;
    std::optional<pddl::SourceLocation> where_;
};

// How the loop answers a world that disagrees with the plan: never re-plan,
// re-plan when an action fails (the paper's algorithm 1), or also check the
// rest of the plan against the KB at every step (algorithm 2).
enum class ReplanStrategy { none, on_failure, validate };
std::string_view to_string(ReplanStrategy strategy);

struct RenderSpec {
    // Unset: a video wherever the world can be drawn (a simulated world), none
    // on a symbolic one; false turns it off, true on a symbolic world is an error.
    std::optional<bool> video;
    int width = 640, height = 480;
    // 4x MSAA. Off by default: on llvmpipe it doubles what a mission with a
    // video takes (docs/benchmarks.md, "Render pipeline").
    bool antialiasing = true;
    double fps = 10, playback_speed = 4;
    std::string camera = "overview";
    double snapshot_every_s = 0;  // 0: no periodic snapshots
};

struct MissionSpec {
    std::string world = "campus";
    std::vector<std::string> goals;  // PDDL literals; replace the world problem's goals
    // (before, after) pairs of goals: the later one is planned for only once
    // the earlier is achieved or dropped ("visit room 1, then room 2").
    GoalOrder goal_order;
    // The minutes the robot's message says, by waypoint ("*": every other);
    // none: the world's speak controller's own.
    std::map<std::string, int> message_minutes;
    // A mission said in English ("Remind rooms 1 and 3 ..."): the server reads
    // it into goals, goal_order and message_minutes at submission
    // (mission_text.hpp) and keeps how in `from_text`: the sentence, the
    // goals in words, and for a spoken mission its transcript.
    std::optional<std::string> text;
    std::optional<nlohmann::json> from_text;
    std::optional<std::string> domain, problem;  // PDDL text; replace the world's model
    ReplanStrategy replan_strategy = ReplanStrategy::on_failure;
    int max_replans = 5;
    // A goal whose achieving action failed this often is dropped (with the
    // last failure as its reason); max_replans still caps the whole mission.
    int max_attempts_per_goal = 3;
    // ... and tried again after the other goals; when it is the only one
    // left, after this many seconds of waiting (a noisy room may quieten).
    double retry_delay_s = 30;
    double planner_time_limit_s = 10;
    std::optional<std::string> planner_command;  // external planner, "popf {domain} {problem}"
    // The Dispatcher cancels an action running longer than its planned
    // duration times (1 + overrun_fraction).
    double overrun_fraction = 0.5;
    // ... unless it made progress within the last stall_s (a drive still
    // approaching its goal): planned durations are estimates.
    double stall_s = 10;
    // Exogenous events in the simulated world, typed once here; each has an
    // id ("fault<N>" when the client gives none) and a time (0 when none).
    std::vector<sim::FaultSpec> faults;
    RenderSpec render;
    std::uint64_t seed = 1;
};

// Throws SpecError naming the field at fault.
MissionSpec parse_mission_spec(const nlohmann::json& body);
// The spec in the form parse_mission_spec reads, every field written (render.video
// only when the spec set it: unset means "where the world can be drawn").
nlohmann::json to_json(const MissionSpec& spec);

}  // namespace plansim::mission
