#include "render/hud.hpp"

#include <gtest/gtest.h>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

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
    hud.replans = {{50, "the way from wp1 to wp2 is blocked"}};
    hud.kb_changes = {{"(visited wp1)", true, KbSource::plan},
                      {"(robot_at kenny wp1)", false, KbSource::sensed}};
    hud.caption = {"The exam ends in ten minutes", 1, "the exam ends in ten minutes", SpeechCheck::passed};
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

int bright_pixels(const cv::Mat& image, cv::Rect area) {
    cv::Mat gray, mask;
    cv::cvtColor(image(area), gray, cv::COLOR_BGR2GRAY);
    return cv::countNonZero(gray > 200);
}

// The subtitle grows word by word with the audio played; what was heard and
// its check appear once recognition ends.
TEST(Hud, SubtitleShowsTheWordsSpokenSoFar) {
    auto caption_pixels = [](Caption caption) {
        HudState hud = mission_hud();
        hud.caption = caption;
        cv::Mat image(480, 640, CV_8UC3, cv::Scalar(60, 60, 60));
        draw_hud(image, 60, hud);
        return bright_pixels(image, {0, 300, 640, 100});
    };
    const std::string said = "The exam in room 3 ends in five minutes";
    const int part = caption_pixels({said, 0.4, "", SpeechCheck::pending});
    const int whole = caption_pixels({said, 1, "", SpeechCheck::pending});
    EXPECT_GT(part, 50);
    EXPECT_LT(part, whole * 0.7);
    EXPECT_GT(caption_pixels({said, 1, "the exam in room three ends", SpeechCheck::pending}), whole);
}

TEST(Hud, CheckMarkSaysWhetherTheRoomHeardIt) {
    auto draw = [](SpeechCheck check) {
        HudState hud = mission_hud();
        hud.caption = {"the exam ends", 1, "the exam ends", check};
        cv::Mat image(480, 640, CV_8UC3, cv::Scalar(60, 60, 60));
        draw_hud(image, 60, hud);
        return image;
    };
    const cv::Rect caption(0, 300, 640, 100);
    EXPECT_GT(count_color(draw(SpeechCheck::passed), caption, {80, 220, 80}), 5);
    EXPECT_EQ(count_color(draw(SpeechCheck::passed), caption, {60, 60, 240}), 0);
    EXPECT_GT(count_color(draw(SpeechCheck::failed), caption, {60, 60, 240}), 5);
}

// Three actions at once: three lanes, each bar in its own row.
TEST(Hud, OverlappingActionsTakeTheirOwnLanes) {
    HudState hud = mission_hud();
    hud.timeline = {{"a", 0, 100, ActionState::done, 0, 100},
                    {"b", 10, 100, ActionState::failed, 10, 100},
                    {"c", 20, 100, ActionState::running, 20, 100}};
    hud.replans.clear();
    cv::Mat image(480, 640, CV_8UC3, cv::Scalar(60, 60, 60));
    draw_hud(image, 60, hud);
    const cv::Rect timeline = timeline_area(image.size());
    std::vector<int> rows;
    for (ActionState state : {ActionState::done, ActionState::failed, ActionState::running}) {
        cv::Mat mask;
        const cv::Scalar c = timeline_color(state), tolerance(12, 12, 12);
        cv::inRange(image(timeline), c - tolerance, c + tolerance, mask);
        cv::Mat any_in_row;
        cv::reduce(mask, any_in_row, 1, cv::REDUCE_MAX);
        int first = -1;
        for (int y = 0; y < any_in_row.rows && first < 0; ++y)
            if (any_in_row.at<uchar>(y) > 0) first = y;
        rows.push_back(first);
    }
    EXPECT_GE(rows[0], 0);
    EXPECT_GT(rows[1], rows[0] + 10);
    EXPECT_GT(rows[2], rows[1] + 10);
}

// Exogenous changes are magenta, what was sensed pale blue, the plan's own green/red.
TEST(Hud, KbChangesAreColouredByWhereTheyCameFrom) {
    HudState hud = mission_hud();
    hud.kb_changes = {{"(door_open door2)", true, KbSource::exogenous}};
    cv::Mat image(480, 640, CV_8UC3, cv::Scalar(60, 60, 60));
    draw_hud(image, 60, hud);
    const cv::Rect kb(430, 36, 210, 40);
    EXPECT_GT(count_color(image, kb, {255, 120, 255}), 10);
    EXPECT_EQ(count_color(image, kb, {150, 255, 150}), 0);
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
