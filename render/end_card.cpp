#include "render/end_card.hpp"

#include <algorithm>
#include <cstdio>
#include <string>
#include <vector>

#include <opencv2/imgproc.hpp>

#include "render/hud.hpp"
#include "render/text.hpp"

namespace plansim::render {
namespace {

constexpr int kMostLines = 5;  // per section at 480 rows; the rest is counted, not listed

int px(double value, double scale) { return int(std::lround(value * scale)); }

std::string seconds(double s) {
    char text[32];
    std::snprintf(text, sizeof text, "%.1f s", s);
    return text;
}

// Writes the lines top down from `y`, returning the row below the last.
class Column {
public:
    Column(cv::Mat& image, double scale) : image_(image), s_(scale), y_(px(60, scale)) {}

    void title(const std::string& text, cv::Scalar color) {
        const TextStyle style{1.0 * s_, color, 2, false};
        draw_text(image_, fit_text(text, style, width()), {left(), y_}, style);
        y_ += px(26, s_);
    }
    void line(const std::string& text, cv::Scalar color = {235, 235, 235}, double size = 0.45) {
        const TextStyle style{size * s_, color, 1, false};
        draw_text(image_, fit_text(text, style, width()), {left(), y_}, style);
        y_ += px(19, s_);
    }
    // A heading and its items, at most kMostLines of them.
    void section(const std::string& heading, const std::vector<std::string>& items, cv::Scalar color) {
        if (items.empty()) return;
        y_ += px(6, s_);
        line(heading + " (" + std::to_string(items.size()) + ")", {180, 200, 255}, 0.48);
        for (std::size_t i = 0; i < items.size() && i < kMostLines; ++i) line("  " + items[i], color, 0.42);
        if (items.size() > kMostLines)
            line("  and " + std::to_string(items.size() - kMostLines) + " more", color, 0.42);
    }

private:
    int left() const { return px(40, s_); }
    int width() const { return image_.cols - 2 * left(); }

    cv::Mat& image_;
    double s_;
    int y_;
};

}  // namespace

void draw_end_card(cv::Mat& image, const EndCard& card) {
    const double s = image.rows / 480.0;
    cv::Mat panel(image.size(), image.type(), cv::Scalar(25, 22, 20));
    cv::addWeighted(panel, 0.82, image, 0.18, 0, image);
    Column column(image, s);
    std::string status = card.status;  // "partially_succeeded" reads as two words
    std::replace(status.begin(), status.end(), '_', ' ');
    column.title("mission " + status, status_color(card.status));
    column.line(card.reason);
    column.line("sim duration " + seconds(card.sim_duration) + ", " + std::to_string(card.replans.size()) +
                    " re-plan" + (card.replans.size() == 1 ? "" : "s"),
                {200, 200, 200});
    column.section("goals achieved", card.achieved, {150, 255, 150});
    std::vector<std::string> dropped;
    for (const DroppedGoal& g : card.dropped) dropped.push_back(g.goal + ": " + g.reason);
    column.section("goals dropped", dropped, {150, 150, 255});
    column.section("goals still open", card.open, {200, 200, 200});
    std::vector<std::string> replans;
    for (const Replan& r : card.replans) replans.push_back("at " + seconds(r.time) + ": " + r.cause);
    column.section("re-plans", replans, kReplanColor);
}

}  // namespace plansim::render
