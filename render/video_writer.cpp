#include "render/video_writer.hpp"

#include <stdexcept>

#include <opencv2/videoio.hpp>

namespace plansim::render {
namespace {

std::filesystem::path with_extension(std::filesystem::path path, VideoCodec codec) {
    return path.replace_extension(codec == VideoCodec::h264_mp4 ? ".mp4" : ".webm");
}

int fourcc(VideoCodec codec) {
    return codec == VideoCodec::h264_mp4 ? cv::VideoWriter::fourcc('a', 'v', 'c', '1')
                                         : cv::VideoWriter::fourcc('V', 'P', '8', '0');
}

}  // namespace

VideoWriter::VideoWriter(const std::filesystem::path& path, const VideoOptions& options)
    : writer_(std::make_unique<cv::VideoWriter>()),
      codec_(options.codec),
      size_(options.width, options.height) {
    if (options.fps <= 0) throw std::invalid_argument("video fps must be positive");
    if (options.width < 16 || options.height < 16 || options.width % 2 || options.height % 2)
        throw std::invalid_argument("video size " + std::to_string(options.width) + "x" +
                                    std::to_string(options.height) +
                                    ": width and height must be even and at least 16");
    auto open = [&](VideoCodec codec) {
        path_ = with_extension(path, codec);
        codec_ = codec;
        return writer_->open(path_.string(), cv::CAP_FFMPEG, fourcc(codec), options.fps, size_, true);
    };
    if (open(options.codec)) return;
    if (options.fallback && options.codec == VideoCodec::h264_mp4 && open(VideoCodec::vp8_webm)) return;
    throw std::runtime_error(path_.string() + ": OpenCV (FFmpeg) cannot open a video writer for this codec");
}

VideoWriter::~VideoWriter() {
    if (writer_) writer_->release();
}

void VideoWriter::write(const cv::Mat& frame) {
    if (!writer_->isOpened()) throw std::logic_error(path_.string() + ": video already closed");
    if (frame.size() != size_ || frame.type() != CV_8UC3)
        throw std::invalid_argument(path_.string() + ": frame is not " + std::to_string(size_.width) + "x" +
                                    std::to_string(size_.height) + " BGR");
    writer_->write(frame);
    ++frames_;
}

void VideoWriter::close() { writer_->release(); }

}  // namespace plansim::render
