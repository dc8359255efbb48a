#pragma once
// The heads-up display drawn over a rendered frame with OpenCV: sim time and
// playback speed, mission status, the current action and its progress, the
// plan timeline (Gantt bars, re-plan marks), the latest KB changes and the
// caption of what the robot said and what was heard back.

#include <string>

#include <opencv2/core.hpp>

#include "render/camera.hpp"
#include "render/frame_state.hpp"

namespace plansim::render {

// BGR colours of the timeline bars, public so tests can look for them.
cv::Scalar timeline_color(ActionState state);
inline const cv::Scalar kReplanColor{0, 152, 255};
// The colour a mission status is shown in (its pill in the top bar, the end card's title).
cv::Scalar status_color(const std::string& status);

// Where the timeline is drawn on an image of `size`.
cv::Rect timeline_area(cv::Size size);

// The bands the HUD covers, for the overview camera to leave free.
Insets hud_insets();

void draw_hud(cv::Mat& image, double sim_time, const HudState& hud);

}  // namespace plansim::render
