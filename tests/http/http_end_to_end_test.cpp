// The README's story end to end, with curl: submit the exam-reminder mission
// on the campus with a video, follow its events until it finishes, download
// the video (whole and by Range) and a snapshot, and check that the video
// decodes (ffprobe) with the duration the sim time and playback speed give.
// It needs the loop's physical controllers and render/; until this build has
// them the server refuses the campus mission (422 world_unusable) and the
// test says so and skips.
#include <gtest/gtest.h>

#include <cmath>

#include "tests/http/server_process.hpp"

namespace plansim::http_test {
namespace {

using nlohmann::json;

TEST(HttpEndToEnd, TheExamReminderOnTheCampusGivesAVideoAndSnapshots) {
    ServerProcess s("end_to_end");
    const double speed = 8, fps = 5;
    Response created = s.post("/missions", {{"render",
                                             {{"video", true},
                                              {"fps", fps},
                                              {"playback_speed", speed},
                                              {"width", 320},
                                              {"height", 240},
                                              {"snapshot_every_s", 60}}}});
    expect_conforms("POST", "/missions", created);
    ASSERT_EQ(created.status, 202) << created.body;
    std::string id = created.json()["id"];

    Response stream =
        s.get("/missions/" + id + "/events", {"-N", "--max-time", "600", "-H", "Accept: text/event-stream"});
    ASSERT_NE(stream.body.find("event: mission_finished"), std::string::npos) << stream.body.substr(0, 500);
    json mission = s.get("/missions/" + id).json();
    ASSERT_EQ(mission["status"], "succeeded") << mission.dump();

    Response video = s.get("/missions/" + id + "/video");
    ASSERT_EQ(video.status, 200);
    fs::path file = s.dir() / "video.mp4";
    std::ofstream(file, std::ios::binary) << video.body;
    // The video runs to the mission's last instant (one frame more when that
    // instant falls between two frame times: the final state is shown), then
    // shows its end card for 2.5 s, in whole frames.
    double expected = mission["sim_duration"].get<double>() / speed + std::lround(2.5 * fps) / fps;
    EXPECT_NEAR(ffprobe_duration(file), expected, 2.0 / fps);

    Response part = s.get("/missions/" + id + "/video", {"-r", "100-199"});
    EXPECT_EQ(part.status, 206);
    EXPECT_EQ(part.body, video.body.substr(100, 100));
    EXPECT_EQ(part.header("content-range"), "bytes 100-199/" + std::to_string(video.body.size()));

    Response shots = s.get("/missions/" + id + "/snapshots");
    expect_conforms("GET", "/missions/" + id + "/snapshots", shots);
    ASSERT_FALSE(shots.json()["snapshots"].empty());
    Response png = s.get("/missions/" + id + "/snapshots/0");
    EXPECT_EQ(png.status, 200);
    EXPECT_EQ(png.body.substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8));
}

// Issue 13 over HTTP: a door that closes on the way gives a mission that
// ends partially_succeeded, and its record says which goal was dropped and
// why; the record conforms to the contract, and the filter finds it.
TEST(HttpEndToEnd, AClosedDoorGivesAPartiallySucceededMissionWithItsGoals) {
    ServerProcess s("partially_succeeded");
    Response created = s.post(
        "/missions", {{"faults", json::array({{{"at", 100}, {"type", "close_door"}, {"door", "door3"}}})},
                      {"render", {{"video", false}}}});
    ASSERT_EQ(created.status, 202) << created.body;
    std::string id = created.json()["id"];
    Response stream =
        s.get("/missions/" + id + "/events", {"-N", "--max-time", "600", "-H", "Accept: text/event-stream"});
    ASSERT_NE(stream.body.find("event: goal_dropped"), std::string::npos) << stream.body.substr(0, 500);
    Response got = s.get("/missions/" + id);
    expect_conforms("GET", "/missions/" + id, got);
    const json mission = got.json();
    ASSERT_EQ(mission["status"], "partially_succeeded") << mission.dump();
    int achieved = 0;
    for (const json& g : mission["goals"]) {
        if (g["goal"] == "(notified wp3)") {
            EXPECT_EQ(g["status"], "dropped");
            EXPECT_NE(g["reason"].get<std::string>().find("door3, which is closed"), std::string::npos) << g;
        } else {
            EXPECT_EQ(g["status"], "achieved") << g;
            ++achieved;
        }
    }
    EXPECT_EQ(achieved, 4);
    // Its spec turned the video off, and the 404 says so.
    const Response video = s.get("/missions/" + id + "/video");
    EXPECT_EQ(video.status, 404);
    EXPECT_NE(video.body.find("its spec turned it off"), std::string::npos) << video.body;
    // Issue 14, row 7: events name artifacts by reference, never by a path on the server.
    const json events = s.get("/missions/" + id + "/events?limit=10000").json()["events"];
    std::string transcript;
    for (const json& e : events) {
        EXPECT_EQ(e.dump().find(s.dir().string()), std::string::npos) << e.dump();
        if (e["type"] == "action_achieved" && e["data"].contains("details") &&
            e["data"]["details"].contains("transcript"))
            transcript = e["data"]["details"]["transcript"];
    }
    ASSERT_EQ(transcript.rfind("artifacts/", 0), 0u) << transcript;
    const Response text = s.get("/missions/" + id + "/" + transcript);
    EXPECT_EQ(text.status, 200);
    EXPECT_FALSE(text.body.empty());
    Response listed = s.get("/missions?status=partially_succeeded");
    ASSERT_EQ(listed.status, 200);
    EXPECT_EQ(listed.json()["total"], 1);
}

}  // namespace
}  // namespace plansim::http_test
