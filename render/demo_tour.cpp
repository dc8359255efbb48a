#include "render/demo_tour.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace plansim::render {
namespace {
constexpr double kWheelRadius = 0.033;  // TurtleBot3's, for the wheel angles
constexpr double kTrailStep = 0.25;     // sim seconds between trail points
}  // namespace

DemoTour::DemoTour(const SceneDescription& scene, double speed, double speak_s)
    : robot_(scene.robot_name), speed_(speed) {
    if (scene.waypoints.size() < 2) throw std::invalid_argument("a demo tour needs at least two waypoints");
    if (!(speed > 0) || speak_s < 0) throw std::invalid_argument("a demo tour needs a positive speed");
    double t = 0;
    for (std::size_t i = 0; i + 1 < scene.waypoints.size(); ++i) {
        const Waypoint& a = scene.waypoints[i];
        const Waypoint& b = scene.waypoints[i + 1];
        const double length = std::hypot(b.pose.x - a.pose.x, b.pose.y - a.pose.y);
        Leg leg{a.pose, b.pose, a.name, b.name, b.label, t, t + length / speed, 0};
        leg.end = leg.arrive + speak_s;
        t = leg.end;
        legs_.push_back(leg);
    }
    duration_ = t;
}

const DemoTour::Leg& DemoTour::leg_at(double t) const {
    for (const auto& leg : legs_)
        if (t < leg.end) return leg;
    return legs_.back();
}

Pose2 DemoTour::pose_at(double t) const {
    const Leg& leg = leg_at(t);
    const double yaw = std::atan2(leg.to.y - leg.from.y, leg.to.x - leg.from.x);
    const double f = std::clamp((t - leg.start) / std::max(leg.arrive - leg.start, 1e-9), 0.0, 1.0);
    return {leg.from.x + f * (leg.to.x - leg.from.x), leg.from.y + f * (leg.to.y - leg.from.y), yaw};
}

double DemoTour::distance_at(double t) const {
    double distance = 0;
    for (const auto& leg : legs_) distance += speed_ * std::clamp(t - leg.start, 0.0, leg.arrive - leg.start);
    return distance;
}

// The robot speaks for the first kSpokenShare of its stop, then the check is shown.
Caption DemoTour::caption_at(const Leg& leg, double t) const {
    Caption caption;
    caption.said = leg.to_label + ": the exam ends in 10 minutes";
    const double speaking = kSpokenShare * (leg.end - leg.arrive);
    caption.spoken = std::clamp((t - leg.arrive) / std::max(speaking, 1e-9), 0.0, 1.0);
    if (caption.spoken >= 1) {
        caption.heard = "the exam ends in ten minutes";
        caption.check = SpeechCheck::passed;
    }
    return caption;
}

FrameState DemoTour::frame(double t) const {
    t = std::clamp(t, 0.0, duration_);
    FrameState frame;
    frame.sim_time = t;
    frame.robot = pose_at(t);
    frame.left_wheel_angle = frame.right_wheel_angle = distance_at(t) / kWheelRadius;
    const Leg& leg = leg_at(t);
    if (t < leg.arrive) frame.planned_path = {{frame.robot.x, frame.robot.y}, {leg.to.x, leg.to.y}};
    const double speaking = kSpokenShare * (leg.end - leg.arrive);
    if (t >= leg.arrive && t < leg.arrive + speaking && t < duration_)
        frame.speech_progress = (t - leg.arrive) / speaking;
    for (double s = 0; s < t; s += kTrailStep) {
        const Pose2 p = pose_at(s);
        frame.trail.push_back({p.x, p.y});
    }
    frame.trail.push_back({frame.robot.x, frame.robot.y});
    return frame;
}

HudState DemoTour::hud(double t, double playback_speed) const {
    HudState hud;
    hud.playback_speed = playback_speed;
    hud.status = t < duration_ ? "executing" : "succeeded";
    for (const auto& leg : legs_) {
        auto state_of = [&](double start, double end) {
            return t >= end ? ActionState::done : t >= start ? ActionState::running : ActionState::pending;
        };
        hud.timeline.push_back({"-> " + leg.to_name, leg.start, leg.arrive, state_of(leg.start, leg.arrive),
                                leg.start, leg.arrive});
        hud.timeline.push_back({"notify " + leg.to_name, leg.arrive, leg.end, state_of(leg.arrive, leg.end),
                                leg.arrive, leg.end});
        if (t >= leg.arrive) hud.kb_changes.push_back({"(visited " + leg.to_name + ")"});
    }
    if (t < duration_) {
        const Leg& leg = leg_at(t);
        const bool driving = t < leg.arrive;
        hud.action = driving ? "goto_waypoint " + robot_ + " " + leg.from_name + " " + leg.to_name
                             : "notify " + leg.to_name;
        const double start = driving ? leg.start : leg.arrive, end = driving ? leg.arrive : leg.end;
        hud.action_progress = (t - start) / std::max(end - start, 1e-9);
        if (!driving) hud.caption = caption_at(leg, t);
    }
    return hud;
}

}  // namespace plansim::render
