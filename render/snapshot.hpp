#pragma once

#include <filesystem>

#include <opencv2/core.hpp>

namespace plansim::render {

// Writes a frame as PNG; throws std::runtime_error naming the path on failure.
void write_png(const std::filesystem::path& path, const cv::Mat& frame);

}  // namespace plansim::render
