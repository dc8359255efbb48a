#pragma once
// Where the scene is seen from: "overview" (the whole campus from above, the
// default), "follow" (a chase camera high above the robot, its heading up), or a named fixed camera
// from the world file.

#include <optional>
#include <string>

#include <glm/mat4x4.hpp>

#include "render/frame_state.hpp"
#include "render/scene_description.hpp"

namespace plansim::render {

struct View {
    glm::mat4 view{1.0f};
    glm::mat4 projection{1.0f};
};

// Bands of the frame that an overlay covers, as fractions of its height: the
// overview fits the campus between them.
struct Insets {
    double top = 0;
    double bottom = 0;
};

class Camera {
public:
    // Throws std::invalid_argument naming the camera and the ones the scene has
    // when `name` is neither overview, follow nor one of scene.cameras.
    Camera(const SceneDescription& scene, const std::string& name, Insets insets = {});

    View view(const FrameState& frame, double aspect) const;
    const std::string& name() const { return name_; }

private:
    View overview(double aspect) const;
    View follow(const Pose2& robot, double aspect) const;

    std::string name_;
    Vec2 bounds_min_;
    Vec2 bounds_max_;
    Insets insets_;
    std::optional<FixedCamera> fixed_;  // set for a named camera
};

}  // namespace plansim::render
