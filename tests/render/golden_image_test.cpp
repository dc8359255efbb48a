// Snapshots of known states against committed reference images.
//
// To regenerate the references after an intended change of the picture:
//   PLANSIM_UPDATE_GOLDEN=1 ctest --test-dir build-render -R GoldenImage
// then look at tests/render/golden/*.png and commit them.
#include <gtest/gtest.h>

#include <cstdlib>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "render/demo_tour.hpp"
#include "render/end_card.hpp"
#include "render/gl_context.hpp"
#include "render/hud.hpp"
#include "render/mission_recorder.hpp"
#include "render/scene_renderer.hpp"
#include "render_test_support.hpp"

namespace plansim::render {
namespace {

struct Difference {
    double psnr = 0;
    double changed = 0;  // fraction of pixels off by more than 40 in some channel
};

Difference compare(const cv::Mat& a, const cv::Mat& b) {
    cv::Mat diff, channel_max;
    cv::absdiff(a, b, diff);
    cv::Mat channels[3];
    cv::split(diff, channels);
    channel_max = cv::max(channels[0], cv::max(channels[1], channels[2]));
    return {cv::PSNR(a, b), double(cv::countNonZero(channel_max > 40)) / double(a.total())};
}

// A picture matches its reference when it differs only along edges, where
// another CPU's llvmpipe may round a sample the other way: a few pixels.
constexpr double kMostChanged = 0.003;

void expect_matches_golden(const cv::Mat& image, const std::string& name) {
    const auto path = testing::golden_dir() / name;
    if (std::getenv("PLANSIM_UPDATE_GOLDEN")) {
        ASSERT_TRUE(cv::imwrite(path.string(), image));
        GTEST_SKIP() << "wrote " << path;
    }
    const cv::Mat golden = cv::imread(path.string(), cv::IMREAD_COLOR);
    ASSERT_FALSE(golden.empty()) << "no reference " << path << " (PLANSIM_UPDATE_GOLDEN=1 writes it)";
    ASSERT_EQ(golden.size(), image.size());
    const Difference d = compare(image, golden);
    EXPECT_GE(d.psnr, 32.0) << name;
    EXPECT_LT(d.changed, kMostChanged) << name;
    if (::testing::Test::HasFailure())
        cv::imwrite((testing::scratch_dir("golden_failure") / name).string(), image);
}

class GoldenImage : public ::testing::Test {
protected:
    GlContext context_;
    SceneDescription scene_ = load_scene_description(testing::mini_world());
    DemoTour tour_{scene_};
};

// The recorder's default: 640x480, 4x MSAA, overview with the HUD.
TEST_F(GoldenImage, OverviewWithHud) {
    SceneRenderer renderer(scene_, RecorderOptions().render);
    const double t = 14;
    cv::Mat image = renderer.render(tour_.frame(t), Camera(scene_, "overview", hud_insets()));
    draw_hud(image, t, tour_.hud(t, 4));
    expect_matches_golden(image, "overview_hud_t14.png");
}

// A frame draws only what moves over the static layer it keeps from the
// frames before: it must come out as if it were the renderer's first,
// whatever those frames showed and from whichever camera. (That the first
// frame is right, the goldens say.)
TEST_F(GoldenImage, AFrameIsAsIfItWereTheFirst) {
    SceneRenderer fresh(scene_, {480, 360, 4}), used(scene_, {480, 360, 4});
    const Camera overview(scene_, "overview"), follow(scene_, "follow");
    for (const double t : {3.0, 14.0}) used.render(tour_.frame(t), overview);
    used.render(tour_.frame(21), follow);
    used.render(tour_.frame(5), overview);
    const cv::Mat expected = fresh.render(tour_.frame(11.2), overview);
    EXPECT_EQ(cv::norm(used.render(tour_.frame(11.2), overview), expected, cv::NORM_INF), 0);
}

TEST_F(GoldenImage, FollowCamera) {
    SceneRenderer renderer(scene_, {320, 240, 4});
    expect_matches_golden(renderer.render(tour_.frame(21), Camera(scene_, "follow")), "follow_t21.png");
}

TEST_F(GoldenImage, NamedCamera) {
    SceneRenderer renderer(scene_, {320, 240, 4});
    expect_matches_golden(renderer.render(tour_.frame(3), Camera(scene_, "room1")), "camera_room1_t3.png");
}

TEST_F(GoldenImage, FaultsInTheOverview) {
    SceneRenderer renderer(scene_, {480, 360, 4});
    FrameState frame = tour_.frame(3);
    frame.closed_doors = {"door1"};
    frame.blocked_corridors = {"east"};
    frame.obstacles = {{{6.0, 1.0}, {0.8, 0.8, 0.9}, 0.4}};
    frame.weak_wheels = {{true, 0.3}};    // the left motor at 30 %: that wheel red
    frame.noisy_rooms = {{"room2", -5}};  // outlined, "noise -5 dB SNR" in it
    expect_matches_golden(renderer.render(frame, Camera(scene_, "overview")), "faults_overview_t3.png");
}

// The robot halfway through its first notification (the tour speaks from
// 10 s to 12.4 s at wp1): sound rings around it, half the words subtitled.
TEST_F(GoldenImage, NotificationInProgress) {
    SceneRenderer renderer(scene_, RecorderOptions().render);
    const double t = 11.2;
    const FrameState frame = tour_.frame(t);
    ASSERT_TRUE(frame.speech_progress);
    EXPECT_NEAR(*frame.speech_progress, 0.5, 1e-9);
    cv::Mat image = renderer.render(frame, Camera(scene_, "overview", hud_insets()));
    draw_hud(image, t, tour_.hud(t, 4));
    expect_matches_golden(image, "notification_in_progress_t11.png");
}

TEST_F(GoldenImage, EndCardOfAPartiallySucceededMission) {
    SceneRenderer renderer(scene_, RecorderOptions().render);
    cv::Mat image = renderer.render(tour_.frame(tour_.duration()), Camera(scene_, "overview", hud_insets()));
    EndCard card;
    card.status = "partially_succeeded";
    card.reason = "every goal still achievable holds; dropped (notified wp2)";
    card.sim_duration = 131.4;
    card.achieved = {"(visited wp1)", "(notified wp1)", "(visited wp2)"};
    card.dropped = {
        {"(notified wp2)", "the room did not hear the message (heard \"the exam\" at -5 dB SNR)"}};
    card.replans = {{61.2, "the room did not hear the message"}};
    draw_end_card(image, card);
    expect_matches_golden(image, "end_card_partially_succeeded.png");
}

// Three actions that overlap in time take three lanes; the re-plan mark
// carries its cause; a late action shows where the plan had it.
TEST_F(GoldenImage, TimelineWithConcurrentActionsAndAReplan) {
    SceneRenderer renderer(scene_, RecorderOptions().render);
    const double t = 14;
    cv::Mat image = renderer.render(tour_.frame(t), Camera(scene_, "overview", hud_insets()));
    HudState hud = tour_.hud(t, 4);
    hud.timeline = {{"-> wp1", 0, 10, ActionState::done, 0, 10},
                    {"notify wp1", 10, 14, ActionState::failed, 10, 14},
                    {"undock", 2, 9, ActionState::done, 2, 9},
                    {"charge", 4, 18, ActionState::running, 4, 18},
                    {"-> wp2", 16, 28, ActionState::pending, 14, 26}};
    hud.replans = {{14, "the room did not hear the message"}};
    draw_hud(image, t, hud);
    expect_matches_golden(image, "timeline_concurrent_replan_t14.png");
}

// Kidnapped from the corridor into room 2: the trail stops where it was
// taken and starts again where it was put, with no line through the walls.
TEST_F(GoldenImage, KidnapBreaksTheTrail) {
    SceneRenderer renderer(scene_, RecorderOptions().render);
    const double t = 30;
    FrameState frame;
    for (double x = 0; x <= 4.0; x += 0.1) frame.trail.push_back({x, 0});
    for (double y = 5.0; y <= 6.0; y += 0.1) frame.trail.push_back({20, y});
    frame.robot = {20, 6, 1.57};
    cv::Mat image = renderer.render(frame, Camera(scene_, "overview", hud_insets()));
    HudState hud;
    hud.playback_speed = 4;
    hud.status = "replanning";
    hud.notices = {"kidnap: robot moved from (4, 0) to wp2"};
    hud.kb_changes = {{"(robot_at kenny wp2)", true, KbSource::sensed},
                      {"(door_open door2)", true, KbSource::exogenous}};
    hud.replans = {{30, "kenny was moved"}};
    draw_hud(image, t, hud);
    expect_matches_golden(image, "kidnap_t30.png");
}

// The comparison can fail: the robot 1.5 m away from where the reference has
// it is a different picture.
TEST_F(GoldenImage, AMovedRobotDoesNotMatch) {
    SceneRenderer renderer(scene_, RecorderOptions().render);
    const cv::Mat golden =
        cv::imread((testing::golden_dir() / "overview_hud_t14.png").string(), cv::IMREAD_COLOR);
    ASSERT_FALSE(golden.empty());
    const double t = 14;
    FrameState frame = tour_.frame(t);
    frame.robot.x += 1.5;
    cv::Mat image = renderer.render(frame, Camera(scene_, "overview", hud_insets()));
    draw_hud(image, t, tour_.hud(t, 4));
    const Difference d = compare(image, golden);
    EXPECT_GT(d.changed, kMostChanged) << "psnr " << d.psnr;
    EXPECT_LT(d.psnr, 40) << "changed " << d.changed;
}

}  // namespace
}  // namespace plansim::render
