// The local controller: pure pursuit along the global path, then a turn on
// the spot to the goal's yaw. Speeds respect the robot's limits and
// acceleration.
#pragma once

#include <optional>

#include "sim/navigation/global_planner.hpp"
#include "sim/physics/robot_spec.hpp"

namespace plansim::sim {

struct Twist {
    double linear = 0, angular = 0;  // m/s, rad/s
};

struct FollowerOptions {
    double lookahead = 0.4;            // m
    double position_tolerance = 0.1;   // m
    double yaw_tolerance = 0.15;       // rad
    double turn_in_place_above = 1.0;  // rad of heading error
    // Gain of the correction that learns how far the measured turn rate falls
    // short of the commanded one (a weak wheel motor turns the robot aside).
    double turn_rate_gain = 1.5;  // 1/s
};

class PathFollower {
public:
    PathFollower(const RobotSpec& robot, FollowerOptions options);

    void set_path(Path path, Pose2 goal);
    // The command for this control period of `dt` seconds.
    Twist command(Pose2 pose, double dt);
    bool arrived(Pose2 pose) const;
    // Length of the path still to drive, from the point nearest to the robot.
    double remaining(Pose2 pose) const;
    const Path& path() const { return path_; }
    // The untravelled part of the path, from the robot on (for a validity check and for display).
    Path remaining_path(Pose2 pose) const;
    const FollowerOptions& options() const { return options_; }

private:
    // Index of the segment nearest to `p` at or after the last one, and the
    // point on it.
    std::pair<std::size_t, Vec2> nearest(Vec2 p) const;
    Vec2 lookahead_point(std::size_t segment, Vec2 from) const;
    Twist steer(Pose2 pose, double dt);
    Twist limit(Twist wanted, double dt);
    // The command plus the learnt turn-rate correction.
    Twist corrected(Twist command, Pose2 pose, double dt);

    RobotSpec robot_;
    FollowerOptions options_;
    Path path_;
    Pose2 goal_;
    std::size_t segment_ = 0;
    bool turning_to_goal_ = false;
    Twist last_;
    std::optional<Pose2> last_pose_;
    Twist desired_;         // the last command before the correction
    double turn_bias_ = 0;  // rad/s added to the commanded turn rate
};

}  // namespace plansim::sim
