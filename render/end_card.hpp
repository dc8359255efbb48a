#pragma once
// The card a mission video ends with: how the mission came out (status and
// reason), the goals achieved, dropped (with why) and still open, the
// re-plans with their causes, and the sim duration, over the last frame.

#include <opencv2/core.hpp>

#include "render/frame_state.hpp"

namespace plansim::render {

void draw_end_card(cv::Mat& image, const EndCard& card);

}  // namespace plansim::render
