#pragma once
// A scripted tour of a scene's waypoints in order, along straight lines: the
// robot drives each leg, then speaks at the waypoint. It is no mission (no
// planner, no physics) — it gives plansim-render, the render tests and the
// bench a moving, repeatable state to draw, with every HUD element in use.

#include "render/frame_state.hpp"
#include "render/scene_description.hpp"

namespace plansim::render {

class DemoTour {
public:
    // Throws std::invalid_argument when the scene has fewer than two waypoints.
    explicit DemoTour(const SceneDescription& scene, double speed = 1.0, double speak_s = 4.0);

    double duration() const { return duration_; }
    FrameState frame(double t) const;
    HudState hud(double t, double playback_speed) const;

private:
    struct Leg {
        Pose2 from;
        Pose2 to;
        std::string from_name, to_name, to_label;
        double start = 0;
        double arrive = 0;  // driving ends, speaking starts
        double end = 0;
    };
    static constexpr double kSpokenShare = 0.6;
    const Leg& leg_at(double t) const;
    Caption caption_at(const Leg& leg, double t) const;
    Pose2 pose_at(double t) const;
    double distance_at(double t) const;

    std::vector<Leg> legs_;
    std::string robot_;
    double speed_;
    double duration_ = 0;
};

}  // namespace plansim::render
