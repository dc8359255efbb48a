// Recording a mission's video changes nothing the mission does.
#include "tests/mission/mission_video.hpp"

#include <gtest/gtest.h>

namespace plansim::mission {
namespace {

using testing::CampusRun;
using testing::event_log;
using testing::run_campus;
using testing::video_of;

// The frames the recording fills in while kenny speaks are drawn, not
// simulated: the same mission with and without its video logs the same events.
TEST(MissionVideo, RecordingChangesNothingTheMissionDoes) {
    const auto body = nlohmann::json::parse(R"json({"seed": 3, "goals": ["(notified wp1)"]})json");
    nlohmann::json quiet = body;
    quiet["render"] = {{"video", false}};
    CampusRun with_video, without;
    with_video.video = true;
    run_campus(body, "mission_video_on", with_video);
    run_campus(quiet, "mission_video_off", without);
    EXPECT_FALSE(video_of(with_video).empty());
    EXPECT_TRUE(video_of(without).empty());
    EXPECT_EQ(event_log(with_video), event_log(without));
}

}  // namespace
}  // namespace plansim::mission
