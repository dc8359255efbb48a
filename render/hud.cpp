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
constexpr int kMaxLaneHeight = 34;  // rows at 480
constexpr double kOffPlan = 0.5;    // sim seconds a run may differ from its plan before the plan is drawn
constexpr int kTopBar = 30;         // rows at 480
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

std::string format(const char* pattern, double value) {
    char buffer[64];
    std::snprintf(buffer, sizeof buffer, pattern, value);
    return buffer;
}

}  // namespace

cv::Scalar status_color(const std::string& status) {
    if (status == "succeeded") return {80, 175, 76};
    if (status == "partially_succeeded") return {0, 190, 230};  // amber: done, with goals dropped
    if (status == "failed" || status == "cancelled" || status == "interrupted") return {53, 57, 229};
    if (status == "replanning") return kReplanColor;
    return {243, 150, 33};
}

namespace {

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
        draw_text(image, fit_text(hud.action, action_style, text_width), {x, px(20, s)}, action_style);
        const cv::Rect bar(image.cols - bar_width - px(8, s), px(10, s), bar_width, px(11, s));
        cv::rectangle(image, bar, {90, 90, 90}, cv::FILLED);
        const double progress = std::clamp(hud.action_progress, 0.0, 1.0);
        cv::rectangle(image, {bar.x, bar.y, int(bar.width * progress), bar.height},
                      timeline_color(ActionState::running), cv::FILLED);
        cv::rectangle(image, bar, {230, 230, 230}, 1);
    }
}

// Plan effects green (added) or red (removed); what the robot sensed pale
// blue; what came from outside the mission magenta, marked "ext".
TextStyle kb_style(const KbChange& change, double s) {
    TextStyle style{0.38 * s, change.added ? cv::Scalar(150, 255, 150) : cv::Scalar(150, 150, 255), 1, false};
    if (change.source == KbSource::sensed) style.color = {255, 215, 160};
    if (change.source == KbSource::exogenous) style.color = {255, 120, 255};
    return style;
}

std::string kb_line(const KbChange& change) {
    const std::string sign = change.added ? "+ " : "- ";
    if (change.source == KbSource::sensed) return "sensed " + sign + change.fact;
    if (change.source == KbSource::exogenous) return "ext " + sign + change.fact;
    return sign + change.fact;
}

void draw_kb_changes(cv::Mat& image, const HudState& hud, double s) {
    if (hud.kb_changes.empty()) return;
    const int width = px(200, s), line = px(15, s);
    const std::size_t first = hud.kb_changes.size() > kKbLines ? hud.kb_changes.size() - kKbLines : 0;
    const int lines = int(hud.kb_changes.size() - first);
    const cv::Rect panel(image.cols - width - px(6, s), px(36, s), width, line * (lines + 1) + px(6, s));
    darken(image, panel);
    draw_text(image, "KB changes", {panel.x + px(6, s), panel.y + px(14, s)},
              {0.38 * s, {180, 200, 255}, 1, false});
    for (int i = 0; i < lines; ++i) {
        const KbChange& change = hud.kb_changes[first + std::size_t(i)];
        const TextStyle style = kb_style(change, s);
        draw_text(image, fit_text(kb_line(change), style, width - px(12, s)),
                  {panel.x + px(6, s), panel.y + px(14, s) + line * (i + 1)}, style);
    }
}

// The faults that just happened, under the top bar on the left.
void draw_notices(cv::Mat& image, const HudState& hud, double s) {
    const TextStyle style{0.42 * s, {120, 200, 255}, 1, false};
    int y = px(36, s);
    const int max_width = image.cols - px(230, s);
    for (const std::string& notice : hud.notices) {
        const std::string text = fit_text("fault: " + notice, style, max_width);
        const cv::Size size = text_size(text, style);
        darken(image, {px(6, s), y, size.width + px(12, s), px(20, s)}, 0.75);
        draw_text(image, text, {px(12, s), y + px(14, s)}, style);
        y += px(24, s);
    }
}

// The words of `said` spoken so far: a share of its letters, up to the last whole word.
std::string spoken_part(const std::string& said, double spoken) {
    if (spoken >= 1) return said;
    const std::size_t letters = std::size_t(std::clamp(spoken, 0.0, 1.0) * double(said.size()));
    const std::size_t end = said.rfind(' ', letters);
    return end == std::string::npos ? std::string() : said.substr(0, end);
}

void draw_check(cv::Mat& image, SpeechCheck check, cv::Point at, double s) {
    if (check == SpeechCheck::pending) return;
    const int k = px(6, s), thick = std::max(2, px(2, s));
    if (check == SpeechCheck::passed) {
        const cv::Point mark[] = {at + cv::Point(0, -k / 2), at + cv::Point(k / 2, 0),
                                  at + cv::Point(k * 3 / 2, -k * 3 / 2)};
        cv::polylines(image, std::vector<cv::Point>(mark, mark + 3), false, {80, 220, 80}, thick,
                      cv::LINE_AA);
    } else {
        cv::line(image, at + cv::Point(0, -k), at + cv::Point(k, 0), {60, 60, 240}, thick, cv::LINE_AA);
        cv::line(image, at + cv::Point(0, 0), at + cv::Point(k, -k), {60, 60, 240}, thick, cv::LINE_AA);
    }
}

void draw_caption(cv::Mat& image, const Caption& caption, double s) {
    if (caption.said.empty()) return;
    std::vector<std::pair<std::string, cv::Scalar>> lines;
    lines.push_back({"said: \"" + spoken_part(caption.said, caption.spoken) + "\"", {255, 255, 255}});
    if (!caption.heard.empty()) lines.push_back({"heard: \"" + caption.heard + "\"", {170, 255, 200}});
    const TextStyle style{0.45 * s, {}, 1, false};
    const int max_width = image.cols - px(60, s), line = px(19, s);
    const cv::Rect timeline = timeline_area(image.size());
    // As wide as the whole message from the start, so the box does not grow word by word.
    int width = text_size(fit_text("said: \"" + caption.said + "\"", style, max_width), style).width;
    for (auto& [text, color] : lines) {
        text = fit_text(text, style, max_width);
        width = std::max(width, text_size(text, style).width);
    }
    const int height = line * int(lines.size()) + px(8, s);
    const cv::Rect box((image.cols - width) / 2 - px(8, s), timeline.y - height - px(6, s),
                       width + px(16, s) + px(14, s), height);
    darken(image, box, 0.72);
    for (std::size_t i = 0; i < lines.size(); ++i) {
        TextStyle line_style = style;
        line_style.color = lines[i].second;
        const cv::Point origin{box.x + px(8, s), box.y + line * int(i + 1)};
        draw_text(image, lines[i].first, origin, line_style);
        if (i == 1)
            draw_check(image, caption.check,
                       origin + cv::Point(text_size(lines[i].first, line_style).width + px(6, s), -px(3, s)),
                       s);
    }
}

// An item that ran (or is running) away from where its plan had it; one
// without a planned extent (planned_end not after planned_start) has none to show.
bool off_plan(const TimelineItem& item) {
    return item.planned_end > item.planned_start && (std::abs(item.planned_start - item.start) > kOffPlan ||
                                                     std::abs(item.planned_end - item.end) > kOffPlan);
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

// One line when it fits or the bar is low; else the verb above its
// arguments ("notify" over "wp3"), each cut to the bar's width.
void draw_bar_label(cv::Mat& image, const std::string& label, const cv::Rect& bar, const TextStyle& style,
                    double s) {
    const int width = bar.width - px(4, s), line = text_size("Ag", style).height + px(3, s);
    const std::size_t space = label.find(' ');
    const bool two_lines = text_size(label, style).width > width && bar.height >= 2 * line + px(2, s) &&
                           space != std::string::npos;
    const std::vector<std::string> lines =
        two_lines ? std::vector<std::string>{label.substr(0, space), label.substr(space + 1)}
                  : std::vector<std::string>{label};
    int baseline = bar.y + (bar.height - int(lines.size()) * line) / 2 + line - px(3, s);
    for (const std::string& text : lines) {
        const std::string fitted = fit_text(text, style, width);
        if (fitted.size() > 3 || fitted == text)
            draw_text(image, fitted, {bar.x + px(2, s), baseline}, style);
        baseline += line;
    }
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
    const auto lanes = assign_lanes(hud.timeline);
    // The lanes share the band's height: one lane gets bars tall enough for
    // a label in two lines, three get the single-line bars they need.
    const int used = hud.timeline.empty() ? 1 : *std::max_element(lanes.begin(), lanes.end()) + 1;
    const int top = area.y + px(16, s), gap = px(3, s);
    const int lane_height =
        std::min(px(kMaxLaneHeight, s), (area.y + area.height - px(4, s) - top - (used - 1) * gap) / used);

    const TextStyle axis_style{0.35 * s, {200, 200, 200}, 1, false};
    draw_text(image, "plan", {left, area.y + px(12, s)}, axis_style);
    const std::string end = format("%.0f s", horizon);
    draw_text(image, end, {right - text_size(end, axis_style).width, area.y + px(12, s)}, axis_style);

    const TextStyle bar_style{0.33 * s, {255, 255, 255}, 1, false};
    for (std::size_t i = 0; i < hud.timeline.size(); ++i) {
        const TimelineItem& item = hud.timeline[i];
        const int y = top + lanes[i] * (lane_height + gap);
        const cv::Rect bar(x_of(item.start), y, std::max(2, x_of(item.end) - x_of(item.start)), lane_height);
        // Where the plan had it, when the run moved off it: a line along the bar's foot.
        if (off_plan(item))
            cv::line(image, {x_of(item.planned_start), y + lane_height + 1},
                     {x_of(item.planned_end), y + lane_height + 1}, {235, 235, 235}, 1);
        cv::rectangle(image, bar, timeline_color(item.state), cv::FILLED);
        cv::rectangle(image, bar, {30, 30, 30}, 1);
        draw_bar_label(image, item.label, bar, bar_style, s);
    }
    const TextStyle cause_style{0.33 * s, kReplanColor, 1, false};
    for (std::size_t i = 0; i < hud.replans.size(); ++i) {
        const int x = x_of(hud.replans[i].time);
        cv::line(image, {x, area.y + px(14, s)}, {x, area.y + area.height - px(2, s)}, kReplanColor,
                 std::max(1, px(2, s)));
        const cv::Point mark[] = {
            {x - px(5, s), area.y + px(3, s)}, {x + px(5, s), area.y + px(3, s)}, {x, area.y + px(12, s)}};
        cv::fillConvexPoly(image, mark, 3, kReplanColor, cv::LINE_AA);
        // Its cause beside the mark, up to the next mark or the axis label.
        const int next = i + 1 < hud.replans.size() ? x_of(hud.replans[i + 1].time) : right - px(40, s);
        const std::string cause = fit_text(hud.replans[i].cause, cause_style, next - x - px(10, s));
        if (cause.size() > 3) draw_text(image, cause, {x + px(7, s), area.y + px(11, s)}, cause_style);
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
    draw_notices(image, hud, s);
    draw_timeline(image, sim_time, hud, s);
    draw_caption(image, hud.caption, s);
}

}  // namespace plansim::render
