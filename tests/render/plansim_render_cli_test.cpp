// plansim-render, the tool a person uses to look: a snapshot and a tour video
// of the mini world, and a clear error for a bad world file.
#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>

#include <opencv2/imgcodecs.hpp>

#include "render_test_support.hpp"
#include "video_probe.hpp"

namespace plansim::render {
namespace {

const std::string kTool = std::string(PLANSIM_BINARY_DIR) + "/render/plansim-render";

int run(const std::string& arguments) { return std::system((kTool + " " + arguments + " 2>&1").c_str()); }

TEST(PlansimRenderCli, WritesASnapshot) {
    const auto out = testing::scratch_dir("cli_snapshot") / "tour.png";
    ASSERT_EQ(
        run(testing::mini_world().string() + " --tour --at 12 --width 320 --height 240 -o " + out.string()),
        0);
    const cv::Mat image = cv::imread(out.string());
    EXPECT_EQ(image.size(), cv::Size(320, 240));
}

TEST(PlansimRenderCli, RecordsTheTourAsVideo) {
    const auto out = testing::scratch_dir("cli_video") / "tour.mp4";
    ASSERT_EQ(run(testing::mini_world().string() + " --video " + out.string() +
                  " --width 320 --height 240 --fps 5 --speed 10"),
              0);
    // The mini tour lasts 30 s: frames at 0, 2, ..., 30 s of sim time.
    EXPECT_EQ(testing::decoded_frames(out), 16);
}

TEST(PlansimRenderCli, NamesTheFaultyFieldOfAWorldFile) {
    const auto dir = testing::scratch_dir("cli_error");
    std::ofstream(dir / "world.json") << R"({"name": "x", "waypoints": []})";
    const std::string command =
        kTool + " " + (dir / "world.json").string() + " -o " + (dir / "x.png").string() + " 2>&1";
    FILE* pipe = ::popen(command.c_str(), "r");
    ASSERT_NE(pipe, nullptr);
    std::string output;
    char buffer[256];
    while (std::fgets(buffer, sizeof buffer, pipe)) output += buffer;
    EXPECT_NE(::pclose(pipe), 0);
    EXPECT_NE(output.find("bounds: missing"), std::string::npos) << output;
}

}  // namespace
}  // namespace plansim::render
