// The reference campus (assets/worlds/campus, made by sim/'s generator) as
// the renderer draws it: every waypoint and room in the overview, the robot
// visible wherever it is.
#include <gtest/gtest.h>

#include <algorithm>

#include <opencv2/imgproc.hpp>

#include "render/demo_tour.hpp"
#include "render/gl_context.hpp"
#include "render/hud.hpp"
#include "render/scene_renderer.hpp"

namespace plansim::render {
namespace {

const std::filesystem::path kCampus =
    std::filesystem::path(PLANSIM_SOURCE_DIR) / "assets/worlds/campus/world.json";

// The robot's halo is flat and faces the sky: lit, it keeps its colour (BGR).
int halo_pixels(const cv::Mat& image, cv::Rect area) {
    cv::Mat mask;
    cv::inRange(image(area & cv::Rect({}, image.size())), cv::Scalar(0, 190, 225), cv::Scalar(70, 240, 255),
                mask);
    return cv::countNonZero(mask);
}

class CampusTest : public ::testing::Test {
protected:
    GlContext context_;
    SceneDescription scene_ = load_scene_description(kCampus);
};

TEST_F(CampusTest, LoadsTheExamRoomsAndTheirWaypoints) {
    EXPECT_EQ(scene_.name, "campus");
    EXPECT_EQ(scene_.rooms.size(), 5u);
    for (const char* name : {"wp0", "wp1", "wp2", "wp3", "wp4", "wp5"})
        EXPECT_TRUE(std::any_of(scene_.waypoints.begin(), scene_.waypoints.end(), [&](auto& w) {
            return w.name == name;
        })) << name;
    EXPECT_FALSE(scene_.meshes.empty());
}

// At every waypoint, the overview shows the robot's halo around it.
TEST_F(CampusTest, TheRobotIsVisibleAtEveryWaypoint) {
    SceneRenderer renderer(scene_, {640, 480, 4});
    const Camera camera(scene_, "overview", hud_insets());
    for (const auto& waypoint : scene_.waypoints) {
        FrameState frame;
        frame.robot = waypoint.pose;
        const std::string t = waypoint.name;
        const cv::Mat image = renderer.render(frame, camera);
        const View view = camera.view(frame, 640.0 / 480);
        const glm::vec4 clip =
            view.projection * view.view * glm::vec4(float(frame.robot.x), float(frame.robot.y), 0, 1);
        const cv::Point at(int((clip.x / clip.w * 0.5 + 0.5) * 640),
                           int((0.5 - clip.y / clip.w * 0.5) * 480));
        ASSERT_TRUE(cv::Rect(0, 0, 640, 480).contains(at)) << t;
        EXPECT_GT(halo_pixels(image, {at.x - 12, at.y - 12, 24, 24}), 15) << t;
        EXPECT_LT(halo_pixels(image, {0, 0, 640, 480}), 400) << t;  // and only there
    }
}

TEST_F(CampusTest, EveryNamedCameraRenders) {
    SceneRenderer renderer(scene_, {320, 240, 0});
    const DemoTour tour(scene_);
    for (const auto& fixed : scene_.cameras) {
        const cv::Mat image = renderer.render(tour.frame(10), Camera(scene_, fixed.name));
        cv::Scalar mean, stddev;
        cv::meanStdDev(image, mean, stddev);
        EXPECT_GT(stddev[1], 8) << fixed.name;  // not a blank picture
    }
}

// A room loud by the world's own account (rooms[].snr_db) is drawn as a
// noise fault of the same SNR would draw it; a fault on it takes over.
TEST_F(CampusTest, ARoomsOwnNoiseIsDrawnLikeANoiseFault) {
    FrameState frame;
    frame.robot = scene_.waypoints.front().pose;
    const Camera camera(scene_, "overview", hud_insets());
    SceneRenderer quiet(scene_, {640, 480, 0});
    FrameState faulted = frame;
    faulted.noisy_rooms.push_back({scene_.rooms[2].name, 5});
    const cv::Mat with_fault = quiet.render(faulted, camera);
    const cv::Mat plain = quiet.render(frame, camera);

    SceneDescription loud = scene_;
    loud.rooms[2].snr_db = 5;
    SceneRenderer renderer(loud, {640, 480, 0});
    const cv::Mat own = renderer.render(frame, camera);
    EXPECT_GT(cv::norm(own, plain, cv::NORM_L1), 0) << "the loud room is marked";
    EXPECT_EQ(cv::norm(own, with_fault, cv::NORM_L1), 0) << "as a noise fault of 5 dB marks it";
    faulted.noisy_rooms.back().snr_db = -3;
    EXPECT_EQ(cv::norm(renderer.render(faulted, camera), quiet.render(faulted, camera), cv::NORM_L1), 0)
        << "a fault on the room replaces its own SNR";
}

}  // namespace
}  // namespace plansim::render
