// The default mission's video, decoded as a viewer's player would: it moves
// all the while the mission executes (a notification is shown as it is
// spoken, not as a still), it ends with the end card, and recording it
// changes nothing the mission does.
#include <gtest/gtest.h>

#include <algorithm>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include "tests/mission/campus_run.hpp"

namespace plansim::mission {
namespace {

using testing::CampusRun;
using testing::run_campus;

constexpr double kFps = 10, kPlayback = 4;  // the render spec's defaults

std::vector<cv::Mat> decode(const std::filesystem::path& video) {
    cv::VideoCapture capture(video.string(), cv::CAP_FFMPEG);
    std::vector<cv::Mat> frames;
    for (cv::Mat f; capture.read(f);) frames.push_back(f.clone());
    return frames;
}

// The same picture, up to the codec's noise: a handful of pixels off by
// more than 40 (a clock digit that changes is a few hundred).
bool same_picture(const cv::Mat& a, const cv::Mat& b) {
    cv::Mat diff, gray;
    cv::absdiff(a, b, diff);
    cv::cvtColor(diff, gray, cv::COLOR_BGR2GRAY);
    return cv::countNonZero(gray > 40) <= 10;
}

// The sim time spans in which the mission's status was "executing".
std::vector<std::pair<double, double>> executing_spans(const CampusRun& r) {
    std::vector<std::pair<double, double>> spans;
    for (const MissionEvent& e : r.sink.of_type("status_changed")) {
        if (e.data["to"] == "executing")
            spans.push_back({e.sim_time, r.outcome.sim_duration});
        else if (e.data["from"] == "executing" && !spans.empty())
            spans.back().second = e.sim_time;
    }
    return spans;
}

std::filesystem::path video_of(const CampusRun& r) {
    for (const Artifact& a : r.artifacts)
        if (a.kind == "video") return a.path;
    return {};
}

std::vector<std::string> event_log(const CampusRun& r) {
    std::vector<std::string> out;
    for (const MissionEvent& e : r.sink.events()) {
        nlohmann::json j = to_json(e);
        j.erase("wall_time");
        out.push_back(j.dump());
    }
    return out;
}

TEST(MissionVideo, DefaultMissionNeverFreezesWhileExecutingAndEndsWithItsCard) {
    CampusRun r;
    r.video = true;
    run_campus(nlohmann::json::object(), "mission_video_default", r);
    ASSERT_EQ(r.outcome.status, MissionStatus::succeeded) << r.outcome.reason;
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

// The frames the recording fills in while kenny speaks are drawn, not
// simulated: the same mission with and without its video logs the same events.
TEST(MissionVideo, RecordingChangesNothingTheMissionDoes) {
    const auto body = nlohmann::json::parse(R"json({"seed": 3, "goals": ["(notified wp1)"]})json");
    nlohmann::json quiet = body;
    quiet["render"] = {{"video", false}};
    CampusRun with_video, without;
    with_video.video = true;
    run_campus(body, "mission_video_on", with_video);
    run_campus(quiet, "mission_video_off", without);
    EXPECT_FALSE(video_of(with_video).empty());
    EXPECT_TRUE(video_of(without).empty());
    EXPECT_EQ(event_log(with_video), event_log(without));
}

}  // namespace
}  // namespace plansim::mission
