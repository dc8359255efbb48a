#include "render/video_writer.hpp"

#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

#include "render_test_support.hpp"
#include "video_probe.hpp"

namespace plansim::render {
namespace {

// A moving bar, so the encoder has something to encode.
cv::Mat frame_number(int i, cv::Size size) {
    cv::Mat image(size, CV_8UC3, cv::Scalar(40, 40, 40));
    cv::rectangle(image, {(i * 7) % size.width, 20, 30, size.height - 40}, cv::Scalar(0, 200, 255),
                  cv::FILLED);
    return image;
}

void write_and_probe(VideoCodec codec, const std::string& extension, const std::string& codec_name) {
    const auto dir = testing::scratch_dir("video_" + extension);
    VideoOptions options;
    options.width = 320;
    options.height = 240;
    options.fps = 10;
    options.codec = codec;
    VideoWriter writer(dir / "mission.video", options);
    ASSERT_EQ(writer.codec(), codec);
    ASSERT_EQ(writer.path().extension(), extension);
    for (int i = 0; i < 25; ++i) writer.write(frame_number(i, {320, 240}));
    writer.close();
    EXPECT_EQ(writer.frames(), 25);

    cv::Size size;
    EXPECT_EQ(testing::decoded_frames(writer.path(), &size), 25);
    EXPECT_EQ(size, cv::Size(320, 240));
    auto probe = testing::ffprobe(writer.path());
    EXPECT_EQ(probe["codec_name"], codec_name);
    EXPECT_EQ(probe["nb_read_frames"], "25");
    EXPECT_EQ(probe["width"], "320");
    ASSERT_FALSE(probe["duration"].empty());
    EXPECT_NEAR(std::stod(probe["duration"]), 2.5, 0.11);  // 25 frames at 10 fps
}

TEST(VideoWriter, H264Mp4DecodesWithEveryFrame) { write_and_probe(VideoCodec::h264_mp4, ".mp4", "h264"); }

TEST(VideoWriter, Vp8WebmDecodesWithEveryFrame) { write_and_probe(VideoCodec::vp8_webm, ".webm", "vp8"); }

TEST(VideoWriter, RefusesWrongFramesAndSizes) {
    const auto dir = testing::scratch_dir("video_refuse");
    VideoOptions options;
    options.width = 321;
    EXPECT_THROW(VideoWriter(dir / "odd.mp4", options), std::invalid_argument);
    options.width = 320;
    options.height = 240;
    VideoWriter writer(dir / "ok.mp4", options);
    EXPECT_THROW(writer.write(cv::Mat(100, 100, CV_8UC3)), std::invalid_argument);
    writer.close();
    EXPECT_THROW(writer.write(frame_number(0, {320, 240})), std::logic_error);
}

}  // namespace
}  // namespace plansim::render
