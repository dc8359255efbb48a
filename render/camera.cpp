#include "render/camera.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <glm/geometric.hpp>
#include <glm/gtc/matrix_transform.hpp>

namespace plansim::render {
namespace {

constexpr double kOverviewFovDeg = 40;
// Seen a little from the south, so walls show their height and read as walls.
constexpr double kOverviewTiltDeg = 12;
// A chase camera nearly straight above the robot, its heading up the frame:
// from this steep a view (about 75 degrees down) a wall hides at most the
// half metre of floor behind it, never the robot, and the next corridor shows.
constexpr double kFollowBack = 2.0;
constexpr double kFollowUp = 8.0;
constexpr double kFollowAhead = 1.0;
constexpr double kFollowFovDeg = 55;

glm::vec3 to_glm(const Vec3& v) { return {float(v.x), float(v.y), float(v.z)}; }

}  // namespace

Camera::Camera(const SceneDescription& scene, const std::string& name, Insets insets)
    : name_(name), bounds_min_(scene.bounds_min), bounds_max_(scene.bounds_max), insets_(insets) {
    if (insets.top < 0 || insets.bottom < 0 || insets.top + insets.bottom > 0.8)
        throw std::invalid_argument(
            "camera insets must be non-negative and leave at least a fifth of the frame");
    if (name == "overview" || name == "follow") return;
    auto it = std::find_if(scene.cameras.begin(), scene.cameras.end(),
                           [&](const auto& c) { return c.name == name; });
    if (it == scene.cameras.end()) {
        std::string known = "overview, follow";
        for (const auto& c : scene.cameras) known += ", " + c.name;
        throw std::invalid_argument("camera '" + name + "': not one of " + known);
    }
    fixed_ = *it;
}

View Camera::view(const FrameState& frame, double aspect) const {
    if (fixed_) {
        View v;
        const glm::vec3 eye = to_glm(fixed_->eye), target = to_glm(fixed_->target);
        // Looking straight down, z cannot be "up" on the screen: north is.
        const glm::vec3 direction = glm::normalize(target - eye);
        const glm::vec3 up = std::abs(direction.z) > 0.999f ? glm::vec3(0, 1, 0) : glm::vec3(0, 0, 1);
        v.view = glm::lookAt(eye, target, up);
        v.projection = glm::perspective(glm::radians(float(fixed_->fov_deg)), float(aspect), 0.1f, 500.0f);
        return v;
    }
    return name_ == "follow" ? follow(frame.robot, aspect) : overview(aspect);
}

// Fits the bounds: the distance at which both the width and the depth of the
// campus fill the field of view, plus a margin.
View Camera::overview(double aspect) const {
    const double cx = (bounds_min_.x + bounds_max_.x) / 2, cy = (bounds_min_.y + bounds_max_.y) / 2;
    const double half_w = (bounds_max_.x - bounds_min_.x) / 2, half_h = (bounds_max_.y - bounds_min_.y) / 2;
    const double tan_y = std::tan(kOverviewFovDeg * M_PI / 360);
    const double visible = 1 - insets_.top - insets_.bottom;
    const double distance = 1.04 * std::max(half_h / (tan_y * visible), half_w / (tan_y * aspect));
    const double tilt = kOverviewTiltDeg * M_PI / 180;
    const glm::vec3 target(float(cx), float(cy), 0);
    const glm::vec3 eye(float(cx), float(cy - distance * std::sin(tilt)), float(distance * std::cos(tilt)));
    View v;
    v.view = glm::lookAt(eye, target, glm::vec3(0, 1, 0));
    // Shifted in clip space so the campus is centred between the insets.
    v.projection = glm::translate(glm::mat4(1), glm::vec3(0, float(insets_.bottom - insets_.top), 0)) *
                   glm::perspective(glm::radians(float(kOverviewFovDeg)), float(aspect),
                                    float(distance * 0.3), float(distance * 2));
    return v;
}

View Camera::follow(const Pose2& robot, double aspect) const {
    const double c = std::cos(robot.yaw), s = std::sin(robot.yaw);
    const glm::vec3 eye(float(robot.x - kFollowBack * c), float(robot.y - kFollowBack * s), float(kFollowUp));
    const glm::vec3 target(float(robot.x + kFollowAhead * c), float(robot.y + kFollowAhead * s), 0.0f);
    View v;
    v.view = glm::lookAt(eye, target, glm::vec3(float(c), float(s), 0));
    v.projection = glm::perspective(glm::radians(float(kFollowFovDeg)), float(aspect), 0.1f, 200.0f);
    return v;
}

}  // namespace plansim::render
