#pragma once
// Draws one frame of the world: floor, campus meshes, rooms, waypoints with
// their labels, the planned path, the robot's trail, fault obstacles and
// closed doors, and the robot. Needs a GlContext current on the calling
// thread for its whole life.

#include <memory>
#include <string>
#include <vector>

#include <glm/mat4x4.hpp>
#include <opencv2/core.hpp>

#include "render/camera.hpp"
#include "render/frame_state.hpp"
#include "render/scene_description.hpp"

namespace plansim::render {

class LineOfSight;

struct RenderOptions {
    int width = 640;
    int height = 480;
    int msaa_samples = 4;  // 0 or 1: no antialiasing
};

class SceneRenderer {
public:
    // Uploads the static scene (reads the mesh files). Throws std::runtime_error
    // on an unreadable mesh, std::invalid_argument on a bad size.
    SceneRenderer(const SceneDescription& scene, const RenderOptions& options);
    ~SceneRenderer();
    SceneRenderer(const SceneRenderer&) = delete;
    SceneRenderer& operator=(const SceneRenderer&) = delete;

    // The frame as BGR 8-bit, top row first, labels drawn.
    cv::Mat render(const FrameState& frame, const Camera& camera);

private:
    struct Gpu;
    // Draws the static scene into its layer; expects the program in use with
    // `mirrored_view_projection` set.
    void draw_static_layer(const glm::mat4& mirrored_view_projection);
    void draw_labels(cv::Mat& image, const FrameState& frame, const View& view) const;

    SceneDescription scene_;
    RenderOptions options_;
    std::unique_ptr<Gpu> gpu_;
    std::unique_ptr<LineOfSight> sight_;  // the static scene, for labels hidden behind walls
};

}  // namespace plansim::render
