// The navigation goal's life, move_base's role: plan a global path, follow
// it, re-plan when the map shows it blocked or the robot was moved, and end
// with a clear result: reached, blocked (no progress, or no path any more
// after setting out), unreachable (no path at the start), timed out.
#pragma once

#include <cstdint>
#include <string>

#include "sim/navigation/global_planner.hpp"
#include "sim/navigation/path_follower.hpp"

namespace plansim::sim {

enum class NavigationState { idle, running, reached, blocked, unreachable, timed_out, cancelled };

std::string_view to_string(NavigationState state);

struct NavigationOptions {
    GlobalPlannerOptions planner;
    FollowerOptions follower;
    double progress_timeout = 10.0;  // s without getting 0.1 m nearer the goal: re-plan; twice: blocked
    double timeout = 0.0;            // s per goal; 0: 60 s + 3 × the first path's driving time
    int max_replans = 10;
};

struct NavigationStatus {
    NavigationState state = NavigationState::idle;
    std::string reason;     // why it ended (or what it is doing)
    std::string goal_name;  // the waypoint's name, or "" for a bare pose
    Pose2 goal;
    double started_at = 0, finished_at = 0;  // sim time
    int replans = 0;
    double planned_length = 0;  // of the first path, m
    double progress_at = 0;     // sim time it last got 0.1 m closer to the goal (or started, or re-planned)
};

class Navigator {
public:
    Navigator(const RobotSpec& robot, NavigationOptions options);

    // Plans at once, on `map` (the robot's inflated view of the world).
    void start(Pose2 goal, std::string goal_name, double now, Pose2 pose, const OccupancyGrid& map,
               std::uint64_t seed);
    void cancel(double now);

    // One control period. `map_changed`: the robot's map differs from the last
    // call's; `moved`: the pose estimate jumped (kidnap). Returns the command.
    Twist update(double now, double dt, Pose2 pose, const OccupancyGrid& map, bool map_changed, bool moved);

    const NavigationStatus& status() const { return status_; }
    bool running() const { return status_.state == NavigationState::running; }
    // The untravelled part of the current path (empty when not running).
    Path remaining_path(Pose2 pose) const;

private:
    bool replan(double now, Pose2 pose, const OccupancyGrid& map, const std::string& why);
    bool path_blocked(Pose2 pose, const OccupancyGrid& map) const;
    void finish(NavigationState state, double now, std::string reason);

    RobotSpec robot_;
    NavigationOptions options_;
    PathFollower follower_;
    NavigationStatus status_;
    std::uint64_t seed_ = 1;
    double deadline_ = 0;
    double best_remaining_ = 0, best_at_ = 0;
    int stalls_ = 0;  // no-progress periods in a row
};

}  // namespace plansim::sim
