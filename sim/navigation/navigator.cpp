#include "sim/navigation/navigator.hpp"

#include <cmath>
#include <numbers>
#include <sstream>

#include "sim/random/seed.hpp"

namespace plansim::sim {
namespace {

std::string where(Pose2 p) {
    std::ostringstream out;
    out.precision(2);
    out << std::fixed << "(" << p.x << ", " << p.y << ")";
    return out.str();
}

}  // namespace

std::string_view to_string(NavigationState state) {
    switch (state) {
        case NavigationState::idle: return "idle";
        case NavigationState::running: return "running";
        case NavigationState::reached: return "reached";
        case NavigationState::blocked: return "blocked";
        case NavigationState::unreachable: return "unreachable";
        case NavigationState::timed_out: return "timed_out";
        case NavigationState::cancelled: return "cancelled";
    }
    return "?";
}

Navigator::Navigator(const RobotSpec& robot, NavigationOptions options)
    : robot_(robot), options_(options), follower_(robot, options.follower) {}

void Navigator::start(Pose2 goal, std::string goal_name, double now, Pose2 pose, const OccupancyGrid& map,
                      std::uint64_t seed) {
    status_ =
        NavigationStatus{NavigationState::running, "planning", std::move(goal_name), goal, now, 0, 0, 0};
    seed_ = seed;
    const std::string name = status_.goal_name.empty() ? where(goal) : status_.goal_name;
    if (map.occupied(Vec2{goal.x, goal.y}))
        return finish(NavigationState::unreachable, now,
                      "the goal " + name + " " + where(goal) + " lies in an obstacle or too close to one");
    const GlobalPlanner planner(map, options_.planner);
    const auto path = planner.plan(pose, goal, seed_);
    if (!path)
        return finish(NavigationState::unreachable, now,
                      "no collision-free path from " + where(pose) + " to " + name + " (" +
                          options_.planner.algorithm + ")");
    status_.planned_length = path_length(*path);
    follower_.set_path(*path, goal);
    deadline_ =
        now + (options_.timeout > 0 ? options_.timeout : 60 + 3 * status_.planned_length / robot_.max_speed);
    best_remaining_ = follower_.remaining(pose);
    best_at_ = status_.progress_at = now;
    stalls_ = 0;
    status_.reason = "following a path of " + std::to_string(status_.planned_length).substr(0, 5) + " m";
}

void Navigator::cancel(double now) {
    if (running()) finish(NavigationState::cancelled, now, "cancelled");
}

void Navigator::finish(NavigationState state, double now, std::string reason) {
    status_.state = state;
    status_.finished_at = now;
    status_.reason = std::move(reason);
}

bool Navigator::path_blocked(Pose2 pose, const OccupancyGrid& map) const {
    const Path rest = follower_.remaining_path(pose);
    const double step = map.resolution() / 2;
    for (std::size_t i = 1; i < rest.size(); ++i) {
        const double dx = rest[i].x - rest[i - 1].x, dy = rest[i].y - rest[i - 1].y;
        const int n = int(std::ceil(std::hypot(dx, dy) / step));
        for (int k = 0; k <= n; ++k) {
            const Vec2 p{rest[i - 1].x + dx * k / std::max(n, 1), rest[i - 1].y + dy * k / std::max(n, 1)};
            // The robot's own cell may be in the margin (it was pushed there); only ahead counts.
            if (std::hypot(p.x - pose.x, p.y - pose.y) > 0.3 && map.occupied(p)) return true;
        }
    }
    return false;
}

bool Navigator::replan(double now, Pose2 pose, const OccupancyGrid& map, const std::string& why) {
    const std::string name = status_.goal_name.empty() ? where(status_.goal) : status_.goal_name;
    if (status_.replans >= options_.max_replans) {
        finish(NavigationState::blocked, now,
               why + "; gave up after " + std::to_string(status_.replans) + " re-plans");
        return false;
    }
    ++status_.replans;
    const GlobalPlanner planner(map, options_.planner);
    const auto path = planner.plan(pose, status_.goal, derive_seed(seed_, status_.replans));
    if (!path) {
        finish(NavigationState::blocked, now, why + "; no other path from " + where(pose) + " to " + name);
        return false;
    }
    follower_.set_path(*path, status_.goal);
    best_remaining_ = follower_.remaining(pose);
    best_at_ = status_.progress_at = now;
    status_.reason = why + "; re-planned a path of " + std::to_string(path_length(*path)).substr(0, 5) + " m";
    return true;
}

Twist Navigator::update(double now, double dt, Pose2 pose, const OccupancyGrid& map, bool map_changed,
                        bool moved) {
    if (!running()) return {};
    if (follower_.arrived(pose)) {
        finish(NavigationState::reached, now,
               "within " + std::to_string(options_.follower.position_tolerance).substr(0, 4) + " m and " +
                   std::to_string(options_.follower.yaw_tolerance).substr(0, 4) + " rad of the goal");
        return {};
    }
    if (now > deadline_) {
        finish(NavigationState::timed_out, now,
               "not there after " + std::to_string(int(now - status_.started_at)) + " s");
        return {};
    }
    if (moved && !replan(now, pose, map, "the robot was moved to " + where(pose))) return {};
    if (map_changed && path_blocked(pose, map) && !replan(now, pose, map, "an obstacle blocks the path"))
        return {};
    const double remaining =
        follower_.remaining(pose) +
        std::abs(std::remainder(status_.goal.yaw - pose.yaw, 2 * std::numbers::pi)) * 0.1;
    if (remaining < best_remaining_ - 0.1) {
        best_remaining_ = remaining;
        best_at_ = status_.progress_at = now;
        stalls_ = 0;
    } else if (now - best_at_ > options_.progress_timeout) {
        const std::string why =
            "no progress for " + std::to_string(int(options_.progress_timeout)) + " s at " + where(pose);
        if (++stalls_ >= 2) {
            finish(NavigationState::blocked, now, why + ", also after re-planning");
            return {};
        }
        if (!replan(now, pose, map, why)) return {};
    }
    return follower_.command(pose, dt);
}

Path Navigator::remaining_path(Pose2 pose) const {
    return running() ? follower_.remaining_path(pose) : Path{};
}

}  // namespace plansim::sim
