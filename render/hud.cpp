#include "render/hud.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include <opencv2/imgproc.hpp>

#include "render/text.hpp"

namespace plansim::render {
namespace {

constexpr int kMaxLanes = 3;
constexpr int kTopBar = 30;  // rows at 480
constexpr int kTimeline = 72;
constexpr std::size_t kKbLines = 5;
const cv::Scalar kPanel(25, 22, 20);

// Everything is laid out for 480 rows and scaled from there.
double scale_of(const cv::Mat& image) { return image.rows / 480.0; }
int px(double value, double scale) { return int(std::lround(value * scale)); }

void darken(cv::Mat& image, cv::Rect area, double opacity = 0.62) {
    area &= cv::Rect(0, 0, image.cols, image.rows);
    if (area.empty()) return;
    cv::Mat roi = image(area);
    cv::Mat panel(roi.size(), roi.type(), kPanel);
    cv::addWeighted(panel, opacity, roi, 1 - opacity, 0, roi);
}

// Shortens text with "..." until it fits `width` pixels.
std::string fit(std::string text, const TextStyle& style, int width) {
    if (text_size(text, style).width <= width) return text;
    while (!text.empty() && text_size(text + "...", style).width > width) text.pop_back();
    return text.empty() ? text : text + "...";
}

std::string format(const char* pattern, double value) {
    char buffer[64];
    std::snprintf(buffer, sizeof buffer, pattern, value);
    return buffer;
}

cv::Scalar status_color(const std::string& status) {
    if (status == "succeeded") return {80, 175, 76};
    if (status == "partially_succeeded") return {0, 190, 230};  // amber: done, with goals dropped
    if (status == "failed" || status == "cancelled" || status == "interrupted") return {53, 57, 229};
    if (status == "replanning") return kReplanColor;
    return {243, 150, 33};
}

void draw_top_bar(cv::Mat& image, double sim_time, const HudState& hud, double s) {
    darken(image, {0, 0, image.cols, px(kTopBar, s)});
    const TextStyle time_style{0.55 * s, {255, 255, 255}, 1, false};
    const std::string clock = "t " + format("%.1f", sim_time) + " s";
    draw_text(image, clock, {px(8, s), px(21, s)}, time_style);
    int x = px(8, s) + text_size(clock, time_style).width + px(10, s);
    const TextStyle speed_style{0.45 * s, {200, 200, 200}, 1, false};
    const std::string speed = format("x%g", hud.playback_speed);
    draw_text(image, speed, {x, px(21, s)}, speed_style);
    x += text_size(speed, speed_style).width + px(12, s);
    if (!hud.status.empty()) {
        const TextStyle status_style{0.45 * s, {255, 255, 255}, 1, false};
        const cv::Size size = text_size(hud.status, status_style);
        cv::rectangle(image, {x, px(6, s), size.width + px(12, s), px(19, s)}, status_color(hud.status),
                      cv::FILLED, cv::LINE_AA);
        draw_text(image, hud.status, {x + px(6, s), px(20, s)}, status_style);
        x += size.width + px(24, s);
    }
    if (!hud.action.empty()) {
        const int bar_width = px(90, s);
        const int text_width = image.cols - x - bar_width - px(16, s);
        const TextStyle action_style{0.45 * s, {255, 255, 255}, 1, false};
        draw_text(image, fit(hud.action, action_style, text_width), {x, px(20, s)}, action_style);
        const cv::Rect bar(image.cols - bar_width - px(8, s), px(10, s), bar_width, px(11, s));
        cv::rectangle(image, bar, {90, 90, 90}, cv::FILLED);
        const double progress = std::clamp(hud.action_progress, 0.0, 1.0);
        cv::rectangle(image, {bar.x, bar.y, int(bar.width * progress), bar.height},
                      timeline_color(ActionState::running), cv::FILLED);
        cv::rectangle(image, bar, {230, 230, 230}, 1);
    }
}

void draw_kb_changes(cv::Mat& image, const HudState& hud, double s) {
    if (hud.kb_changes.empty()) return;
    const TextStyle style{0.38 * s, {235, 235, 235}, 1, false};
    const int width = px(200, s), line = px(15, s);
    const std::size_t first = hud.kb_changes.size() > kKbLines ? hud.kb_changes.size() - kKbLines : 0;
    const int lines = int(hud.kb_changes.size() - first);
    const cv::Rect panel(image.cols - width - px(6, s), px(36, s), width, line * (lines + 1) + px(6, s));
    darken(image, panel);
    draw_text(image, "KB changes", {panel.x + px(6, s), panel.y + px(14, s)},
              {0.38 * s, {180, 200, 255}, 1, false});
    for (int i = 0; i < lines; ++i) {
        const std::string& change = hud.kb_changes[first + std::size_t(i)];
        TextStyle change_style = style;
        if (!change.empty() && change[0] == '-') change_style.color = {150, 150, 255};
        if (!change.empty() && change[0] == '+') change_style.color = {150, 255, 150};
        draw_text(image, fit(change, change_style, width - px(12, s)),
                  {panel.x + px(6, s), panel.y + px(14, s) + line * (i + 1)}, change_style);
    }
}

void draw_caption(cv::Mat& image, const Caption& caption, double s) {
    std::vector<std::pair<std::string, cv::Scalar>> lines;
    if (!caption.said.empty()) lines.push_back({"said: \"" + caption.said + "\"", {255, 255, 255}});
    if (!caption.heard.empty()) lines.push_back({"heard: \"" + caption.heard + "\"", {170, 255, 200}});
    if (lines.empty()) return;
    const TextStyle style{0.45 * s, {}, 1, false};
    const int max_width = image.cols - px(40, s), line = px(19, s);
    const cv::Rect timeline = timeline_area(image.size());
    int width = 0;
    for (auto& [text, color] : lines) {
        text = fit(text, style, max_width);
        width = std::max(width, text_size(text, style).width);
    }
    const int height = line * int(lines.size()) + px(8, s);
    const cv::Rect box((image.cols - width) / 2 - px(8, s), timeline.y - height - px(6, s), width + px(16, s),
                       height);
    darken(image, box, 0.72);
    for (std::size_t i = 0; i < lines.size(); ++i) {
        TextStyle line_style = style;
        line_style.color = lines[i].second;
        draw_text(image, lines[i].first, {box.x + px(8, s), box.y + line * int(i + 1)}, line_style);
    }
}

// Greedy lanes: each bar goes into the first lane whose last bar ended
// before it starts; overlapping actions (a concurrent plan) stack.
std::vector<int> assign_lanes(const std::vector<TimelineItem>& items) {
    std::vector<int> lanes(items.size(), 0);
    std::vector<double> lane_end;
    std::vector<std::size_t> order(items.size());
    for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
    std::stable_sort(order.begin(), order.end(),
                     [&](auto a, auto b) { return items[a].start < items[b].start; });
    for (auto i : order) {
        int lane = 0;
        while (lane < int(lane_end.size()) && lane_end[std::size_t(lane)] > items[i].start + 1e-9) ++lane;
        lane = std::min(lane, kMaxLanes - 1);
        if (lane == int(lane_end.size())) lane_end.push_back(0);
        lane_end[std::size_t(lane)] = std::max(lane_end[std::size_t(lane)], items[i].end);
        lanes[i] = lane;
    }
    return lanes;
}

void draw_timeline(cv::Mat& image, double sim_time, const HudState& hud, double s) {
    const cv::Rect area = timeline_area(image.size());
    darken(image, area, 0.7);
    double horizon = std::max(sim_time, 1.0);
    for (const auto& item : hud.timeline) horizon = std::max(horizon, item.end);
    const int left = area.x + px(6, s), right = area.x + area.width - px(6, s);
    auto x_of = [&](double t) {
        return left + int(std::lround((right - left) * std::clamp(t / horizon, 0.0, 1.0)));
    };
    const int top = area.y + px(16, s), lane_height = px(15, s), gap = px(3, s);

    const TextStyle axis_style{0.35 * s, {200, 200, 200}, 1, false};
    draw_text(image, "plan", {left, area.y + px(12, s)}, axis_style);
    const std::string end = format("%.0f s", horizon);
    draw_text(image, end, {right - text_size(end, axis_style).width, area.y + px(12, s)}, axis_style);

    const auto lanes = assign_lanes(hud.timeline);
    const TextStyle bar_style{0.33 * s, {255, 255, 255}, 1, false};
    for (std::size_t i = 0; i < hud.timeline.size(); ++i) {
        const TimelineItem& item = hud.timeline[i];
        const int y = top + lanes[i] * (lane_height + gap);
        const cv::Rect bar(x_of(item.start), y, std::max(2, x_of(item.end) - x_of(item.start)), lane_height);
        cv::rectangle(image, bar, timeline_color(item.state), cv::FILLED);
        cv::rectangle(image, bar, {30, 30, 30}, 1);
        const std::string label = fit(item.label, bar_style, bar.width - px(6, s));
        if (label.size() > 5)
            draw_text(image, label, {bar.x + px(3, s), y + lane_height - px(4, s)}, bar_style);
    }
    for (double t : hud.replans) {
        const int x = x_of(t);
        cv::line(image, {x, area.y + px(14, s)}, {x, area.y + area.height - px(2, s)}, kReplanColor,
                 std::max(1, px(2, s)));
        const cv::Point mark[] = {
            {x - px(5, s), area.y + px(3, s)}, {x + px(5, s), area.y + px(3, s)}, {x, area.y + px(12, s)}};
        cv::fillConvexPoly(image, mark, 3, kReplanColor, cv::LINE_AA);
    }
    const int now = x_of(sim_time);
    cv::line(image, {now, area.y + px(14, s)}, {now, area.y + area.height - px(2, s)}, {255, 255, 255}, 1);
}

}  // namespace

cv::Scalar timeline_color(ActionState state) {
    switch (state) {
        case ActionState::done: return {80, 175, 76};
        case ActionState::running: return {243, 150, 33};
        case ActionState::failed: return {53, 57, 229};
        case ActionState::pending: break;
    }
    return {140, 140, 140};
}

cv::Rect timeline_area(cv::Size size) {
    const double s = size.height / 480.0;
    const int height = px(kTimeline, s);
    return {0, size.height - height, size.width, height};
}

Insets hud_insets() { return {kTopBar / 480.0, kTimeline / 480.0}; }

void draw_hud(cv::Mat& image, double sim_time, const HudState& hud) {
    const double s = scale_of(image);
    draw_top_bar(image, sim_time, hud, s);
    draw_kb_changes(image, hud, s);
    draw_timeline(image, sim_time, hud, s);
    draw_caption(image, hud.caption, s);
}

}  // namespace plansim::render
