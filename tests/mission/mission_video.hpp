// Checks of a mission's video, decoded as a viewer's player would: it moves
// all the while the mission executes (a notification is shown as it is
// spoken, not as a still) and it ends with the end card.
#pragma once

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include "tests/mission/campus_run.hpp"

namespace plansim::mission::testing {

constexpr double kFps = 10, kPlayback = 4;  // the render spec's defaults

inline std::vector<cv::Mat> decode(const std::filesystem::path& video) {
    cv::VideoCapture capture(video.string(), cv::CAP_FFMPEG);
    std::vector<cv::Mat> frames;
    for (cv::Mat f; capture.read(f);) frames.push_back(f.clone());
    return frames;
}

// The same picture, up to the codec's noise: a handful of pixels off by
// more than 40 (a clock digit that changes is a few hundred).
inline bool same_picture(const cv::Mat& a, const cv::Mat& b) {
    cv::Mat diff, gray;
    cv::absdiff(a, b, diff);
    cv::cvtColor(diff, gray, cv::COLOR_BGR2GRAY);
    return cv::countNonZero(gray > 40) <= 10;
}

// The sim time spans in which the mission's status was "executing".
inline std::vector<std::pair<double, double>> executing_spans(const CampusRun& r) {
    std::vector<std::pair<double, double>> spans;
    for (const MissionEvent& e : r.sink.of_type("status_changed")) {
        if (e.data["to"] == "executing")
            spans.push_back({e.sim_time, r.outcome.sim_duration});
        else if (e.data["from"] == "executing" && !spans.empty())
            spans.back().second = e.sim_time;
    }
    return spans;
}

inline std::filesystem::path video_of(const CampusRun& r) {
    for (const Artifact& a : r.artifacts)
        if (a.kind == "video") return a.path;
    return {};
}

// No run of identical frames longer than 0.5 s of video while the mission
// executes; the last 2 s are the end card. For a mission rendered at the
// spec's defaults (10 fps, x4).
inline void expect_video_moves_and_ends_with_its_card(const CampusRun& r) {
    const std::filesystem::path video = video_of(r);
    ASSERT_FALSE(video.empty()) << "POST /missions {} renders its video by default";
    const std::vector<cv::Mat> frames = decode(video);
    const int card = int(std::lround(2.5 * kFps));
    ASSERT_GT(frames.size(), std::size_t(card + 100));
    const std::size_t mission_frames = frames.size() - std::size_t(card);
    // One frame every playback/fps sim seconds from the first observation (t 0).
    EXPECT_NEAR(double(mission_frames), r.outcome.sim_duration * kFps / kPlayback, 2.0);

    const auto spans = executing_spans(r);
    ASSERT_FALSE(spans.empty());
    auto executing = [&](std::size_t k) {
        const double t = double(k) * kPlayback / kFps;
        return std::any_of(spans.begin(), spans.end(),
                           [&](const auto& s) { return t >= s.first && t < s.second; });
    };
    int run = 1, longest = 1;
    std::size_t longest_at = 0;
    for (std::size_t k = 1; k < mission_frames; ++k) {
        run = executing(k) && executing(k - 1) && same_picture(frames[k], frames[k - 1]) ? run + 1 : 1;
        if (run > longest) longest = run, longest_at = k;
    }
    EXPECT_LE(double(longest) / kFps, 0.5)
        << longest << " identical frames ending at sim time " << double(longest_at) * kPlayback / kFps;

    // The last 2 s are the card: one still picture, much darker than the mission's last frame.
    const std::size_t last = frames.size() - 1;
    for (std::size_t k = last - std::size_t(2 * kFps); k < last; ++k)
        EXPECT_TRUE(same_picture(frames[k], frames[last])) << "frame " << k;
    EXPECT_LT(cv::mean(frames[last])[1], 0.6 * cv::mean(frames[mission_frames - 1])[1]);
    EXPECT_FALSE(same_picture(frames[mission_frames - 1], frames[last]));
}

}  // namespace plansim::mission::testing
