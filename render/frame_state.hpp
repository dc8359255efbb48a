#pragma once
// What changes from frame to frame: the world's moving parts (FrameState) and
// the mission's progress (HudState). Plain data the mission loop fills in.

#include <string>
#include <vector>

#include "render/scene_description.hpp"

namespace plansim::render {

// An obstacle a fault placed: an axis box of `size` (x, y, z) metres
// standing on the floor at `center`, turned by `yaw`.
struct Obstacle {
    Vec2 center;
    Vec3 size{0.5, 0.5, 1.0};
    double yaw = 0;
};

struct FrameState {
    double sim_time = 0;  // for the caller's records; MissionRecorder::observe takes the time it uses
    Pose2 robot;
    double left_wheel_angle = 0;  // radians, for the spoke that shows the wheels turn
    double right_wheel_angle = 0;
    std::vector<Vec2> planned_path;  // the path the robot is following, start to goal
    std::vector<Vec2> trail;         // where the robot has been, oldest first
    std::vector<Obstacle> obstacles;
    std::vector<std::string> closed_doors;       // Door::name
    std::vector<std::string> blocked_corridors;  // Corridor::name
};

enum class ActionState { pending, running, done, failed };

struct TimelineItem {
    std::string label;  // e.g. "goto_waypoint wp0 wp1"
    double start = 0;   // sim seconds
    double end = 0;
    ActionState state = ActionState::pending;
};

struct Caption {
    std::string said;   // what the robot said
    std::string heard;  // what the recogniser heard back
};

struct HudState {
    double playback_speed = 1;   // sim seconds per video second
    std::string status;          // "executing", "replanning", ...
    std::string action;          // the current action with its arguments; empty when idle
    double action_progress = 0;  // 0..1
    std::vector<TimelineItem> timeline;
    std::vector<double> replans;          // sim times of re-plans
    std::vector<std::string> kb_changes;  // latest last, e.g. "+ (visited wp1)"
    Caption caption;                      // empty strings: no caption
};

}  // namespace plansim::render
