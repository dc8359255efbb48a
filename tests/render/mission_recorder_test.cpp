#include "render/mission_recorder.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <iterator>
#include <limits>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/videoio.hpp>

#include "render/demo_tour.hpp"
#include "render_test_support.hpp"
#include "video_probe.hpp"

namespace plansim::render {
namespace {

RecorderOptions small_options(const std::filesystem::path& dir) {
    RecorderOptions options;
    options.render = {320, 240, 4};
    options.fps = 10;
    options.playback_speed = 2;  // a frame every 0.2 sim seconds
    options.video = dir / "mission.mp4";
    options.snapshot_dir = dir / "snapshots";
    options.snapshot_every_s = 4;
    return options;
}

// Observes the tour every `step` sim seconds from 0 to `until`.
RecordingSummary record(const SceneDescription& scene, RecorderOptions options, double step, double until) {
    const DemoTour tour(scene);
    MissionRecorder recorder(scene, options);
    for (long i = 0; double(i) * step <= until + 1e-9; ++i) {
        const double t = double(i) * step;
        recorder.observe(t, tour.frame(t), tour.hud(t, options.playback_speed));
    }
    return recorder.finish();
}

std::string bytes_of(const std::filesystem::path& file) {
    std::ifstream in(file, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), {}};
}

class MissionRecorderTest : public ::testing::Test {
protected:
    SceneDescription scene_ = load_scene_description(testing::mini_world());
};

// 10 sim seconds at 2 sim s per video s and 10 fps: frames at 0, 0.2, ... 10.0.
TEST_F(MissionRecorderTest, PicksFramesByFpsAndPlaybackSpeed) {
    const auto dir = testing::scratch_dir("recorder_frames");
    const RecordingSummary summary = record(scene_, small_options(dir), 0.05, 10.0);
    EXPECT_EQ(summary.frames, 51);
    EXPECT_DOUBLE_EQ(summary.video_seconds, 5.1);
    EXPECT_EQ(summary.video, dir / "mission.mp4");
    EXPECT_EQ(testing::decoded_frames(summary.video), 51);
    auto probe = testing::ffprobe(summary.video);
    EXPECT_EQ(probe["nb_read_frames"], "51");
    EXPECT_NEAR(std::stod(probe["duration"]), 5.1, 0.11);
}

// A loop stepping coarser than the frame interval repeats its state, so the
// video still runs at sim time / playback speed; the last state ends it.
TEST_F(MissionRecorderTest, CoarseStepsRepeatFramesAndTheLastStateIsShown) {
    const auto dir = testing::scratch_dir("recorder_coarse");
    const RecordingSummary summary = record(scene_, small_options(dir), 0.5, 10.0);
    EXPECT_EQ(summary.frames, 51);  // 0.2 s frames up to 10.0, the state at 10.0 among them
    EXPECT_EQ(testing::decoded_frames(summary.video), 51);
}

// The end card is end_card_s of video after the last state; without one
// (the recording stopped early) the video ends on the last state.
TEST_F(MissionRecorderTest, AnEndCardEndsTheVideo) {
    const auto dir = testing::scratch_dir("recorder_end_card");
    auto options = small_options(dir);
    options.end_card_s = 2;
    const DemoTour tour(scene_);
    MissionRecorder recorder(scene_, options);
    for (int i = 0; i <= 20; ++i) recorder.observe(i * 0.1, tour.frame(i * 0.1), tour.hud(i * 0.1, 2));
    EndCard card;
    card.status = "succeeded";
    card.reason = "every goal holds";
    const RecordingSummary summary = recorder.finish(card);
    EXPECT_EQ(summary.frames, 11 + 20);  // 0, 0.2, ... 2.0, then 2 s at 10 fps
    cv::VideoCapture capture(summary.video.string(), cv::CAP_FFMPEG);
    std::vector<cv::Mat> frames;
    for (cv::Mat f; capture.read(f);) frames.push_back(f.clone());
    ASSERT_EQ(frames.size(), 31u);
    // The card darkens the whole frame: far darker than the last HUD frame.
    EXPECT_LT(cv::mean(frames[30])[1], cv::mean(frames[10])[1] * 0.6);
    EXPECT_LT(cv::norm(frames[11], frames[30], cv::NORM_L1) / double(frames[30].total()), 1.0);
}

// The next frame's sim time: what a caller holding the world still must fill.
TEST_F(MissionRecorderTest, TellsTheNextFrameTime) {
    const auto dir = testing::scratch_dir("recorder_next_frame");
    const DemoTour tour(scene_);
    MissionRecorder recorder(scene_, small_options(dir));
    recorder.observe(1.0, tour.frame(1), tour.hud(1, 2));
    EXPECT_DOUBLE_EQ(recorder.next_frame_time(), 1.2);
    recorder.observe(1.5, tour.frame(1.5), tour.hud(1.5, 2));
    EXPECT_DOUBLE_EQ(recorder.next_frame_time(), 1.6);
    auto no_video = small_options(dir);
    no_video.video.clear();
    MissionRecorder snapshots_only(scene_, no_video);
    snapshots_only.observe(1.0, tour.frame(1), tour.hud(1, 2));
    EXPECT_EQ(snapshots_only.next_frame_time(), std::numeric_limits<double>::infinity());
}

TEST_F(MissionRecorderTest, SnapshotsEveryKSimSecondsAndOnRequest) {
    const auto dir = testing::scratch_dir("recorder_snapshots");
    auto options = small_options(dir);
    const DemoTour tour(scene_);
    MissionRecorder recorder(scene_, options);
    for (int i = 0; i <= 100; ++i) {
        const double t = i * 0.1;
        recorder.observe(t, tour.frame(t), tour.hud(t, 2));
    }
    const SnapshotRecord asked = recorder.snapshot(10, tour.frame(10), tour.hud(10, 2));
    EXPECT_TRUE(std::filesystem::exists(asked.path));  // written before snapshot() returns
    const RecordingSummary summary = recorder.finish();
    ASSERT_EQ(summary.snapshots.size(), 4u);  // at 0, 4, 8 and the one asked for
    EXPECT_DOUBLE_EQ(summary.snapshots[1].sim_time, 4.0);
    EXPECT_DOUBLE_EQ(summary.snapshots[2].sim_time, 8.0);
    for (const auto& s : summary.snapshots) {
        const cv::Mat image = cv::imread(s.path.string());
        EXPECT_EQ(image.size(), cv::Size(320, 240)) << s.path;
    }
}

// Same observations, the same snapshots byte for byte, and a video of the
// same frames. Not the same MP4 bytes: x264's frame threads usually give
// identical output, but one run in a loaded CI differed, so the video is
// compared frame by frame after decoding, within what encoding can change.
TEST_F(MissionRecorderTest, IsDeterministic) {
    const auto options_a = small_options(testing::scratch_dir("recorder_det_a"));
    const auto options_b = small_options(testing::scratch_dir("recorder_det_b"));
    const auto a = record(scene_, options_a, 0.1, 8.0);
    const auto b = record(scene_, options_b, 0.1, 8.0);
    EXPECT_GT(bytes_of(a.video).size(), 1000u);
    cv::VideoCapture va(a.video.string()), vb(b.video.string());
    ASSERT_TRUE(va.isOpened() && vb.isOpened());
    int frames = 0;
    for (cv::Mat fa, fb; va.read(fa);) {
        ASSERT_TRUE(vb.read(fb)) << "the second video ends at frame " << frames;
        EXPECT_GE(cv::PSNR(fa, fb), 40.0) << "frame " << frames;
        ++frames;
    }
    cv::Mat extra;
    EXPECT_FALSE(vb.read(extra)) << "the second video has more than " << frames << " frames";
    EXPECT_GT(frames, 10);
    ASSERT_EQ(a.snapshots.size(), 3u);
    ASSERT_EQ(b.snapshots.size(), 3u);
    for (std::size_t i = 0; i < a.snapshots.size(); ++i)
        EXPECT_EQ(bytes_of(a.snapshots[i].path), bytes_of(b.snapshots[i].path)) << i;
}

// Frames reach the file while the mission runs. FFmpeg's MP4 muxer writes in
// 256 KiB chunks, so the follow camera (every frame changes) at 640x480 makes
// enough data; after 300 observed frames, at most two queues of 8 in flight,
// chunks are on disk before finish().
TEST_F(MissionRecorderTest, WritesTheVideoWhileTheMissionRuns) {
    const auto dir = testing::scratch_dir("recorder_streaming");
    auto options = small_options(dir);
    options.render = {640, 480, 0};
    options.camera = "follow";
    options.playback_speed = 1;  // a frame every 0.1 s
    options.snapshot_every_s = 0;
    const DemoTour tour(scene_);
    MissionRecorder recorder(scene_, options);
    for (int i = 0; i < 300; ++i) recorder.observe(i * 0.1, tour.frame(i * 0.1), tour.hud(i * 0.1, 1));
    EXPECT_GE(std::filesystem::file_size(dir / "mission.mp4"), 256u * 1024);
    EXPECT_EQ(recorder.finish().frames, 300);
}

TEST_F(MissionRecorderTest, WebmFallbackWhenAskedFor) {
    const auto dir = testing::scratch_dir("recorder_webm");
    auto options = small_options(dir);
    options.codec = VideoCodec::vp8_webm;
    options.snapshot_every_s = 0;
    const RecordingSummary summary = record(scene_, options, 0.1, 4.0);
    EXPECT_EQ(summary.video, dir / "mission.webm");
    EXPECT_EQ(summary.codec, VideoCodec::vp8_webm);
    EXPECT_EQ(summary.frames, 21);
    EXPECT_EQ(testing::ffprobe(summary.video)["nb_read_frames"], "21");
}

TEST_F(MissionRecorderTest, RefusesBadOptionsAndTimeGoingBack) {
    const auto dir = testing::scratch_dir("recorder_refuse");
    auto options = small_options(dir);
    options.camera = "roof";
    EXPECT_THROW(MissionRecorder(scene_, options), std::invalid_argument);
    options = small_options(dir);
    options.fps = 0;
    EXPECT_THROW(MissionRecorder(scene_, options), std::invalid_argument);
    options = small_options(dir);
    options.snapshot_dir.clear();
    EXPECT_THROW(MissionRecorder(scene_, options), std::invalid_argument);

    SceneDescription broken = scene_;
    broken.meshes = {{dir / "missing.obj"}};
    EXPECT_THROW(MissionRecorder(broken, small_options(dir)), std::runtime_error);

    MissionRecorder recorder(scene_, small_options(dir));
    recorder.observe(5, {}, {});
    EXPECT_THROW(recorder.observe(4, {}, {}), std::invalid_argument);
    recorder.finish();
    EXPECT_THROW(recorder.observe(6, {}, {}), std::logic_error);
}

}  // namespace
}  // namespace plansim::render
