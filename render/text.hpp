#pragma once
// Text that reads on any background: OpenCV's Hershey font, antialiased, with
// a dark outline.

#include <string>

#include <opencv2/core.hpp>

namespace plansim::render {

struct TextStyle {
    double scale = 0.45;
    cv::Scalar color{255, 255, 255};
    int thickness = 1;
    bool outline = true;
};

// `origin` is the baseline's left end, as in cv::putText.
void draw_text(cv::Mat& image, const std::string& text, cv::Point origin, const TextStyle& style);
cv::Size text_size(const std::string& text, const TextStyle& style);
// The text, shortened with "..." until it fits `width` pixels.
std::string fit_text(std::string text, const TextStyle& style, int width);

}  // namespace plansim::render
