#pragma once
// What a video file holds, read back by tools other than the writer:
// OpenCV's decoder and ffprobe.

#include <cstdio>
#include <filesystem>
#include <map>
#include <string>

#include <opencv2/videoio.hpp>

namespace plansim::render::testing {

// ffprobe's count of decoded frames, codec and container duration, as text.
inline std::map<std::string, std::string> ffprobe(const std::filesystem::path& file) {
    const std::string command =
        "ffprobe -v error -count_frames -select_streams v:0 "
        "-show_entries stream=codec_name,nb_read_frames,width,height:format=duration "
        "-of default=noprint_wrappers=1 '" +
        file.string() + "' 2>&1";
    std::map<std::string, std::string> fields;
    FILE* pipe = ::popen(command.c_str(), "r");
    if (!pipe) return fields;
    char line[512];
    while (std::fgets(line, sizeof line, pipe)) {
        std::string text(line);
        while (!text.empty() && (text.back() == '\n' || text.back() == '\r')) text.pop_back();
        const auto eq = text.find('=');
        if (eq != std::string::npos) fields[text.substr(0, eq)] = text.substr(eq + 1);
    }
    ::pclose(pipe);
    return fields;
}

// Frames OpenCV decodes, one by one (not the container's claim).
inline int decoded_frames(const std::filesystem::path& file, cv::Size* size = nullptr) {
    cv::VideoCapture capture(file.string(), cv::CAP_FFMPEG);
    int frames = 0;
    cv::Mat frame;
    while (capture.read(frame)) {
        if (size) *size = frame.size();
        ++frames;
    }
    return frames;
}

}  // namespace plansim::render::testing
