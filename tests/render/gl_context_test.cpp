#include "render/gl_context.hpp"

#include <gtest/gtest.h>

#include <thread>

#include <opencv2/core.hpp>

#include "render/demo_tour.hpp"
#include "render/scene_renderer.hpp"
#include "render_test_support.hpp"

namespace plansim::render {
namespace {

TEST(GlContext, GivesACoreProfileOfAtLeast33) {
    GlContext context;
    const std::string version = context.version();
    EXPECT_NE(version.find("Core Profile"), std::string::npos) << version;
    EXPECT_GE(std::stod(version), 3.3) << version;
    EXPECT_FALSE(context.renderer().empty());
}

cv::Mat render_tour_at(const SceneDescription& scene, double t) {
    GlContext context;  // this thread's own
    SceneRenderer renderer(scene, {320, 240, 4});
    return renderer.render(DemoTour(scene).frame(t), Camera(scene, "overview"));
}

// OSMesa contexts are per thread: two threads rendering at once, each with its
// own context, must both get the picture one thread alone gets.
TEST(GlContext, OneContextPerThreadInTwoThreads) {
    const SceneDescription scene = load_scene_description(testing::mini_world());
    const cv::Mat alone = render_tour_at(scene, 10);
    cv::Mat first, second;
    std::thread a([&] { first = render_tour_at(scene, 10); });
    std::thread b([&] { second = render_tour_at(scene, 10); });
    a.join();
    b.join();
    ASSERT_EQ(first.size(), alone.size());
    EXPECT_EQ(cv::norm(first, alone, cv::NORM_INF), 0);
    EXPECT_EQ(cv::norm(second, alone, cv::NORM_INF), 0);
    // And the picture is not empty: the floor, walls and robot differ from the clear colour.
    cv::Scalar mean, stddev;
    cv::meanStdDev(alone, mean, stddev);
    EXPECT_GT(stddev[0], 10);
}

}  // namespace
}  // namespace plansim::render
