// The localisation estimate, like amcl_pose: the true pose plus seeded
// Gaussian noise, with its covariance. A jump between consecutive estimates
// larger than the robot could have driven is reported: the robot was moved
// (kidnapped), and whoever planned from the old pose must plan again.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <random>

#include "sim/world/world_spec.hpp"

namespace plansim::sim {

struct PoseEstimate {
    double time = 0;
    Pose2 pose;
    std::array<double, 9> covariance{};  // row-major over (x, y, yaw)
};

struct PoseSensorOptions {
    double sigma_xy = 0.0;     // m, per axis
    double sigma_yaw = 0.0;    // rad
    double jump_margin = 0.3;  // m beyond what the robot could drive between two estimates
};

struct PoseJump {
    Pose2 from, to;
    double distance = 0;
};

class PoseSensor {
public:
    PoseSensor(PoseSensorOptions options, double max_speed, std::uint64_t seed);

    // The estimate at `time` of the true pose; also remembers it for jump detection.
    PoseEstimate measure(double time, Pose2 truth);
    // Set by the last measure() when the estimate jumped.
    const std::optional<PoseJump>& jump() const { return jump_; }
    const std::optional<PoseEstimate>& last() const { return last_; }

private:
    PoseSensorOptions options_;
    double max_speed_;
    std::mt19937_64 random_;
    std::optional<PoseEstimate> last_;
    std::optional<PoseJump> jump_;
};

}  // namespace plansim::sim
