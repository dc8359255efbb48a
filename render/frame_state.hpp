#pragma once
// What changes from frame to frame: the world's moving parts (FrameState) and
// the mission's progress (HudState). Plain data the mission loop fills in.

#include <optional>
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

// A wheel whose motor a fault weakened: drawn red.
struct WeakWheel {
    bool left = true;
    double factor = 1;  // share of its speed and torque left
};

// A room a noise fault made loud: outlined, its SNR written in it.
struct NoisyRoom {
    std::string room;  // Room::name, or its Room::waypoint
    double snr_db = 0;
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
    std::vector<WeakWheel> weak_wheels;
    std::vector<NoisyRoom> noisy_rooms;
    // While the robot speaks: the share of its utterance played so far, which
    // animates the sound rings drawn around it. None: it is silent.
    std::optional<double> speech_progress;
};

enum class ActionState { pending, running, done, failed };

struct TimelineItem {
    std::string label;  // short enough for its bar, e.g. "-> wp2", "notify wp3"
    double start = 0;   // sim seconds: where it ran, or is planned to run
    double end = 0;
    ActionState state = ActionState::pending;
    // Where the plan put it, drawn as a thin line when the run moved off it;
    // equal to start/end when it ran as planned or has not run (or both 0: none).
    double planned_start = 0, planned_end = 0;
};

struct Replan {
    double time = 0;    // sim seconds
    std::string cause;  // short, written at the mark
};

enum class SpeechCheck { pending, passed, failed };

// The subtitle of what the robot says: the words appear as the audio plays,
// then what the recogniser heard and whether it matched.
struct Caption {
    std::string said;   // the whole message
    double spoken = 1;  // share of the message's audio played so far: that share of the words shows
    std::string heard;  // what the recogniser heard back; empty until recognition ends
    SpeechCheck check = SpeechCheck::pending;
};

// Where a knowledge-base change came from: the plan's own effects, the
// robot's sensors, or outside the mission (an operator, another system).
enum class KbSource { plan, sensed, exogenous };

struct KbChange {
    std::string fact;  // e.g. "(visited wp1)"
    bool added = true;
    KbSource source = KbSource::plan;
};

struct HudState {
    double playback_speed = 1;   // sim seconds per video second
    std::string status;          // "executing", "replanning", ...
    std::string action;          // the current action with its arguments; empty when idle
    double action_progress = 0;  // 0..1
    std::vector<TimelineItem> timeline;
    std::vector<Replan> replans;
    std::vector<KbChange> kb_changes;  // latest last
    Caption caption;                   // empty strings: no caption
    std::vector<std::string> notices;  // faults that just happened, e.g. "kidnap: moved to wp4"
};

struct DroppedGoal {
    std::string goal, reason;
};

// What the video ends with: how the mission came out.
struct EndCard {
    std::string status;  // succeeded, partially_succeeded, failed, cancelled
    std::string reason;
    double sim_duration = 0;  // sim seconds
    std::vector<std::string> achieved;
    std::vector<DroppedGoal> dropped;
    std::vector<std::string> open;  // neither achieved nor dropped when it ended (a failed mission)
    std::vector<Replan> replans;
};

}  // namespace plansim::render
