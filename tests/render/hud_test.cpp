#include "render/hud.hpp"

#include <gtest/gtest.h>

#include <opencv2/core.hpp>

namespace plansim::render {
namespace {

// The number of pixels in `area` within 12 of `color` on every channel.
int count_color(const cv::Mat& image, cv::Rect area, cv::Scalar color) {
    cv::Mat mask;
    const cv::Scalar tolerance(12, 12, 12);
    cv::inRange(image(area), color - tolerance, color + tolerance, mask);
    return cv::countNonZero(mask);
}

HudState mission_hud() {
    HudState hud;
    hud.playback_speed = 4;
    hud.status = "executing";
    hud.action = "goto_waypoint kenny wp1 wp2";
    hud.action_progress = 0.5;
    // Four sequential actions over 0..100 s, one of each state; a re-plan at 50 s.
    hud.timeline = {{"goto_waypoint kenny wp0 wp1", 0, 25, ActionState::done},
                    {"notify wp1", 25, 50, ActionState::failed},
                    {"goto_waypoint kenny wp1 wp2", 50, 75, ActionState::running},
                    {"notify wp2", 75, 100, ActionState::pending}};
    hud.replans = {50};
    hud.kb_changes = {"+ (visited wp1)", "- (robot_at kenny wp1)"};
    hud.caption = {"The exam ends in ten minutes", "the exam ends in ten minutes"};
    return hud;
}

// Each quarter of the timeline holds its bar's colour, and no other quarter does.
TEST(Hud, TimelineBarsHaveTheirStatesColoursInOrder) {
    cv::Mat image(480, 640, CV_8UC3, cv::Scalar(200, 200, 200));
    draw_hud(image, 60, mission_hud());
    const cv::Rect timeline = timeline_area(image.size());
    const ActionState order[] = {ActionState::done, ActionState::failed, ActionState::running,
                                 ActionState::pending};
    const int quarter = timeline.width / 4;
    for (int q = 0; q < 4; ++q) {
        const cv::Rect area(timeline.x + q * quarter + quarter / 4, timeline.y, quarter / 2, timeline.height);
        for (int other = 0; other < 4; ++other) {
            const int pixels = count_color(image, area, timeline_color(order[other]));
            if (other == q)
                EXPECT_GT(pixels, 200) << "quarter " << q;
            else
                EXPECT_LT(pixels, 20) << "quarter " << q << " has colour of " << other;
        }
    }
}

TEST(Hud, ReplanMarkSitsAtItsTime) {
    cv::Mat image(480, 640, CV_8UC3, cv::Scalar(200, 200, 200));
    draw_hud(image, 60, mission_hud());
    const cv::Rect timeline = timeline_area(image.size());
    const int x = timeline.x + timeline.width / 2;  // 50 s of 100
    EXPECT_GT(count_color(image, {x - 4, timeline.y, 8, timeline.height}, kReplanColor), 20);
    EXPECT_EQ(
        count_color(image, {timeline.x + 10, timeline.y, timeline.width / 4, timeline.height}, kReplanColor),
        0);
}

TEST(Hud, DrawsTextPanelsOnlyForWhatItHas) {
    cv::Mat full(480, 640, CV_8UC3, cv::Scalar(200, 200, 200));
    draw_hud(full, 60, mission_hud());
    HudState bare = mission_hud();
    bare.kb_changes.clear();
    bare.caption = {};
    cv::Mat without(480, 640, CV_8UC3, cv::Scalar(200, 200, 200));
    draw_hud(without, 60, bare);
    // The KB panel (top right) and the caption (above the timeline, centred) differ; the top bar does not.
    const cv::Rect kb(440, 40, 190, 40), caption(200, 360, 240, 40), top(0, 0, 640, 30);
    EXPECT_GT(cv::norm(full(kb), without(kb), cv::NORM_L1), 1e4);
    EXPECT_GT(cv::norm(full(caption), without(caption), cv::NORM_L1), 1e4);
    EXPECT_EQ(cv::norm(full(top), without(top), cv::NORM_L1), 0);
    // The status pill is drawn in the running colour in the top bar.
    EXPECT_GT(count_color(full, top, timeline_color(ActionState::running)), 200);
}

TEST(Hud, ScalesWithTheFrame) {
    cv::Mat image(720, 1280, CV_8UC3, cv::Scalar(200, 200, 200));
    draw_hud(image, 60, mission_hud());
    const cv::Rect timeline = timeline_area(image.size());
    EXPECT_EQ(timeline.height, 108);
    EXPECT_GT(count_color(image, timeline, timeline_color(ActionState::done)), 1000);
}

}  // namespace
}  // namespace plansim::render
