#include "render/snapshot.hpp"

#include <stdexcept>

#include <opencv2/imgcodecs.hpp>

namespace plansim::render {

void write_png(const std::filesystem::path& path, const cv::Mat& frame) {
    if (path.has_parent_path()) std::filesystem::create_directories(path.parent_path());
    // Fast compression: snapshots are written while the mission runs.
    if (!cv::imwrite(path.string(), frame, {cv::IMWRITE_PNG_COMPRESSION, 3}))
        throw std::runtime_error(path.string() + ": cannot write PNG");
}

}  // namespace plansim::render
