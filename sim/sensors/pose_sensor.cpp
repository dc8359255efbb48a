#include "sim/sensors/pose_sensor.hpp"

#include <cmath>
#include <numbers>

namespace plansim::sim {

PoseSensor::PoseSensor(PoseSensorOptions options, double max_speed, std::uint64_t seed)
    : options_(options), max_speed_(max_speed), random_(seed) {}

PoseEstimate PoseSensor::measure(double time, Pose2 truth) {
    // Box–Muller by hand: std::normal_distribution's algorithm is the
    // library's choice, and the same seed must give the same noise everywhere.
    auto gaussian = [this](double sigma) {
        if (sigma <= 0) return 0.0;
        const double u1 = (double(random_() >> 11) + 0.5) * 0x1.0p-53,
                     u2 = double(random_() >> 11) * 0x1.0p-53;
        return sigma * std::sqrt(-2 * std::log(u1)) * std::cos(2 * std::numbers::pi * u2);
    };
    PoseEstimate e;
    e.time = time;
    e.pose = {truth.x + gaussian(options_.sigma_xy), truth.y + gaussian(options_.sigma_xy),
              std::remainder(truth.yaw + gaussian(options_.sigma_yaw), 2 * std::numbers::pi)};
    const double vxy = options_.sigma_xy * options_.sigma_xy, vyaw = options_.sigma_yaw * options_.sigma_yaw;
    e.covariance = {vxy, 0, 0, 0, vxy, 0, 0, 0, vyaw};
    jump_.reset();
    if (last_) {
        const double moved = std::hypot(e.pose.x - last_->pose.x, e.pose.y - last_->pose.y);
        const double possible =
            max_speed_ * (time - last_->time) + 6 * options_.sigma_xy + options_.jump_margin;
        if (moved > possible) jump_ = PoseJump{last_->pose, e.pose, moved};
    }
    last_ = e;
    return e;
}

}  // namespace plansim::sim
