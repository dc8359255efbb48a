#include "render/text.hpp"

#include <opencv2/imgproc.hpp>

namespace plansim::render {
namespace {
constexpr int kFont = cv::FONT_HERSHEY_SIMPLEX;
}

void draw_text(cv::Mat& image, const std::string& text, cv::Point origin, const TextStyle& style) {
    if (style.outline)
        cv::putText(image, text, origin, kFont, style.scale, cv::Scalar(20, 20, 20), style.thickness + 2,
                    cv::LINE_AA);
    cv::putText(image, text, origin, kFont, style.scale, style.color, style.thickness, cv::LINE_AA);
}

cv::Size text_size(const std::string& text, const TextStyle& style) {
    int baseline = 0;
    return cv::getTextSize(text, kFont, style.scale, style.thickness + (style.outline ? 2 : 0), &baseline);
}

std::string fit_text(std::string text, const TextStyle& style, int width) {
    if (text_size(text, style).width <= width) return text;
    while (!text.empty() && text_size(text + "...", style).width > width) text.pop_back();
    return text.empty() ? text : text + "...";
}

}  // namespace plansim::render
