#pragma once
// The mission video: H.264 in MP4 (fourcc avc1, plays and seeks in Chromium),
// or VP8 in WebM when H.264 is not available or asked for.

#include <filesystem>
#include <memory>
#include <string>

#include <opencv2/core.hpp>

namespace cv {
class VideoWriter;
}

namespace plansim::render {

enum class VideoCodec { h264_mp4, vp8_webm };

struct VideoOptions {
    int width = 640;
    int height = 480;
    double fps = 10;
    VideoCodec codec = VideoCodec::h264_mp4;
    bool fallback = true;  // h264_mp4 unavailable: write VP8 WebM beside it instead
};

class VideoWriter {
public:
    // Opens `path` (its extension is replaced by .mp4 or .webm to match the
    // codec). Throws std::runtime_error when no codec can be opened.
    VideoWriter(const std::filesystem::path& path, const VideoOptions& options);
    ~VideoWriter();
    VideoWriter(const VideoWriter&) = delete;
    VideoWriter& operator=(const VideoWriter&) = delete;

    // A BGR 8-bit frame of the opened size; throws std::invalid_argument otherwise.
    void write(const cv::Mat& frame);
    // Flushes and closes the file; write() after close() throws.
    void close();

    const std::filesystem::path& path() const { return path_; }
    VideoCodec codec() const { return codec_; }
    long frames() const { return frames_; }

private:
    std::unique_ptr<cv::VideoWriter> writer_;
    std::filesystem::path path_;
    VideoCodec codec_;
    cv::Size size_;
    long frames_ = 0;
};

}  // namespace plansim::render
