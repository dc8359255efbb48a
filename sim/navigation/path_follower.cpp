#include "sim/navigation/path_follower.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace plansim::sim {
namespace {

double wrap(double a) { return std::remainder(a, 2 * std::numbers::pi); }
double distance(Vec2 a, Vec2 b) { return std::hypot(a.x - b.x, a.y - b.y); }

Vec2 closest_on_segment(Vec2 a, Vec2 b, Vec2 p, double& t) {
    const double dx = b.x - a.x, dy = b.y - a.y, len2 = dx * dx + dy * dy;
    t = len2 > 0 ? std::clamp(((p.x - a.x) * dx + (p.y - a.y) * dy) / len2, 0.0, 1.0) : 0.0;
    return {a.x + t * dx, a.y + t * dy};
}

}  // namespace

PathFollower::PathFollower(const RobotSpec& robot, FollowerOptions options)
    : robot_(robot), options_(options) {}

void PathFollower::set_path(Path path, Pose2 goal) {
    path_ = std::move(path);
    goal_ = goal;
    segment_ = 0;
    turning_to_goal_ = false;
}

std::pair<std::size_t, Vec2> PathFollower::nearest(Vec2 p) const {
    if (path_.size() < 2) return {0, path_.empty() ? p : path_.front()};
    std::size_t best = segment_;
    double t = 0;
    Vec2 best_point = closest_on_segment(path_[segment_], path_[segment_ + 1], p, t);
    // Look a few segments ahead only: the path may pass near itself.
    for (std::size_t i = segment_ + 1; i + 1 < path_.size() && i < segment_ + 4; ++i) {
        const Vec2 q = closest_on_segment(path_[i], path_[i + 1], p, t);
        if (distance(q, p) < distance(best_point, p)) {
            best = i;
            best_point = q;
        }
    }
    return {best, best_point};
}

Vec2 PathFollower::lookahead_point(std::size_t segment, Vec2 from) const {
    double left = options_.lookahead;
    Vec2 at = from;
    for (std::size_t i = segment + 1; i < path_.size(); ++i) {
        const double d = distance(at, path_[i]);
        if (d >= left) {
            const double f = left / d;
            return {at.x + f * (path_[i].x - at.x), at.y + f * (path_[i].y - at.y)};
        }
        left -= d;
        at = path_[i];
    }
    return path_.back();
}

double PathFollower::remaining(Pose2 pose) const {
    if (path_.size() < 2) return distance({pose.x, pose.y}, {goal_.x, goal_.y});
    const auto [segment, point] = nearest({pose.x, pose.y});
    double length = distance(point, path_[segment + 1]);
    for (std::size_t i = segment + 1; i + 1 < path_.size(); ++i) length += distance(path_[i], path_[i + 1]);
    return length;
}

Path PathFollower::remaining_path(Pose2 pose) const {
    if (path_.size() < 2) return path_;
    const auto [segment, point] = nearest({pose.x, pose.y});
    Path rest{point};
    rest.insert(rest.end(), path_.begin() + std::ptrdiff_t(segment + 1), path_.end());
    return rest;
}

bool PathFollower::arrived(Pose2 pose) const {
    return distance({pose.x, pose.y}, {goal_.x, goal_.y}) <= options_.position_tolerance &&
           std::abs(wrap(goal_.yaw - pose.yaw)) <= options_.yaw_tolerance;
}

Twist PathFollower::corrected(Twist command, Pose2 pose, double dt) {
    if (last_pose_ && dt > 0) {
        const double measured = wrap(pose.yaw - last_pose_->yaw) / dt;
        const double limit = robot_.max_turn_rate / 2;
        turn_bias_ = std::clamp(turn_bias_ + options_.turn_rate_gain * (desired_.angular - measured) * dt,
                                -limit, limit);
    }
    last_pose_ = pose;
    desired_ = command;
    if (command.linear == 0 && command.angular == 0) return command;  // standing still is standing still
    return {command.linear,
            std::clamp(command.angular + turn_bias_, -robot_.max_turn_rate, robot_.max_turn_rate)};
}

Twist PathFollower::command(Pose2 pose, double dt) { return corrected(steer(pose, dt), pose, dt); }

Twist PathFollower::steer(Pose2 pose, double dt) {
    const Vec2 here{pose.x, pose.y};
    const double to_goal = distance(here, {goal_.x, goal_.y});
    // Once in position, stay there and turn; leave it only if pushed well off.
    if (to_goal <= options_.position_tolerance * 0.8) turning_to_goal_ = true;
    if (to_goal > options_.position_tolerance * 2) turning_to_goal_ = false;
    if (turning_to_goal_) {
        const double error = wrap(goal_.yaw - pose.yaw);
        if (std::abs(error) <= options_.yaw_tolerance * 0.5) return limit({}, dt);
        return limit({0, std::clamp(2.0 * error, -1.5, 1.5)}, dt);
    }
    const auto [segment, point] = nearest(here);
    segment_ = segment;
    const Vec2 target =
        to_goal < options_.lookahead ? Vec2{goal_.x, goal_.y} : lookahead_point(segment, point);
    const double dx = target.x - pose.x, dy = target.y - pose.y;
    const double c = std::cos(pose.yaw), s = std::sin(pose.yaw);
    const double ahead = c * dx + s * dy, side = -s * dx + c * dy;
    const double alpha = std::atan2(side, ahead);
    if (std::abs(alpha) > options_.turn_in_place_above)
        return limit({0, std::copysign(robot_.max_turn_rate * 0.5, alpha)}, dt);
    const double d2 = std::max(dx * dx + dy * dy, 1e-6);
    const double curvature = 2 * side / d2;
    double v = robot_.max_speed * (1 - 0.6 * std::abs(alpha) / options_.turn_in_place_above);
    v = std::min(v, 0.5 * to_goal + 0.03);  // slow down into the goal
    double w = v * curvature;
    if (std::abs(w) > robot_.max_turn_rate) {
        v *= robot_.max_turn_rate / std::abs(w);
        w = std::copysign(robot_.max_turn_rate, w);
    }
    return limit({v, w}, dt);
}

Twist PathFollower::limit(Twist wanted, double dt) {
    const double dv = robot_.max_acceleration * dt, dw = robot_.max_acceleration / (robot_.track / 2) * dt;
    last_.linear = std::clamp(wanted.linear, last_.linear - dv, last_.linear + dv);
    last_.angular = std::clamp(wanted.angular, last_.angular - dw, last_.angular + dw);
    last_.linear = std::clamp(last_.linear, -robot_.max_speed, robot_.max_speed);
    last_.angular = std::clamp(last_.angular, -robot_.max_turn_rate, robot_.max_turn_rate);
    return last_;
}

}  // namespace plansim::sim
