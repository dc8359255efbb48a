// Issue 19 over HTTP: a mission said in a sentence, typed ("text") or spoken
// (audio/wav), read into goals, their order and the message's minutes; a
// sentence that cannot be mapped is 400 naming the words.
#include <gtest/gtest.h>

#include <string>

#include "sim/speech/room_acoustics.hpp"
#include "sim/speech/synthesizer.hpp"
#include "sim/speech/wav.hpp"
#include "tests/http/server_process.hpp"

namespace plansim::http_test {
namespace {

using nlohmann::json;

json events_of(const ServerProcess& s, const std::string& id) {
    s.get("/missions/" + id + "/events", {"-N", "--max-time", "300", "-H", "Accept: text/event-stream"});
    return s.get("/missions/" + id + "/events?limit=10000").json()["events"];
}

TEST(HttpMissionText, ParseReturnsTheSpecASentenceMakes) {
    ServerProcess s("text_parse");
    const Response r = s.post("/missions/parse", {{"text",
                                                   "Remind rooms 1 and 3 that the exam ends in 15 minutes, "
                                                   "then go back to the dock."}});
    expect_conforms("POST", "/missions/parse", r);
    ASSERT_EQ(r.status, 200) << r.body;
    const json spec = r.json()["spec"];
    EXPECT_EQ(spec["goals"], json({"(notified wp1)", "(notified wp3)", "(robot_at kenny dock)"}));
    EXPECT_EQ(spec["message"]["minutes"], json({{"wp1", 15}, {"wp3", 15}}));
    EXPECT_EQ(spec["goal_order"].size(), 2u);
    EXPECT_EQ(spec["from_text"]["understood"][0], "notify Room 1 (15 minutes)");
    EXPECT_FALSE(spec.contains("text"));
    EXPECT_EQ(s.get("/missions").json()["missions"].size(), 0u);  // nothing was run
}

TEST(HttpMissionText, AnUnmappedSentenceIs400NamingTheWords) {
    ServerProcess s("text_refused");
    const Response r = s.post("/missions", {{"text", "Notify room 9."}});
    expect_conforms("POST", "/missions", r);
    ASSERT_EQ(r.status, 400) << r.body;
    const json e = r.json()["error"];
    EXPECT_EQ(e["code"], "not_understood");
    EXPECT_EQ(e["field"], "text");
    EXPECT_EQ(e["phrase"], "room 9");
    EXPECT_EQ(e["suggestion"], "room 5");
    EXPECT_NE(e["message"].get<std::string>().find("rooms 1\u20135"), std::string::npos) << e;
    const Response two = s.post("/missions/parse", {{"text", "Visit room 2 or room 3."}});
    ASSERT_EQ(two.status, 400) << two.body;
    EXPECT_EQ(two.json()["error"]["readings"].size(), 2u);
    const Response both = s.post("/missions", {{"text", "Visit room 2."}, {"goals", {"(visited wp2)"}}});
    EXPECT_EQ(both.status, 400);
    EXPECT_EQ(both.json()["error"]["field"], "text");
}

// The order is the planner's: room 1 is notified with the sentence's minutes
// before the robot is sent to the lobby, and that second plan is no re-plan.
TEST(HttpMissionText, ASentenceRunsInItsOrderWithItsMinutes) {
    ServerProcess s("text_run");
    const Response r = s.post("/missions", {{"text",
                                             "Tell room 1 that the exam ends in 12 minutes, then go to the "
                                             "dock."},
                                            {"render", {{"video", false}}}});
    ASSERT_EQ(r.status, 202) << r.body;
    const std::string id = r.json()["id"];
    const json events = events_of(s, id);
    const json mission = s.get("/missions/" + id).json();
    EXPECT_EQ(mission["status"], "succeeded") << mission;
    EXPECT_EQ(mission["replans"], 0);
    double notified_at = -1, released_at = -1;
    std::string said;
    for (const json& e : events) {
        if (e["type"] == "goal_achieved" && e["data"]["goal"] == "(notified wp1)")
            notified_at = e["sim_time"];
        if (e["type"] == "goals_released") released_at = e["sim_time"];
        if (e["data"].contains("details") && e["data"]["details"].contains("said"))
            said = e["data"]["details"]["said"];
    }
    EXPECT_GE(notified_at, 0);
    EXPECT_GE(released_at, notified_at);
    EXPECT_NE(said.find("twelve"), std::string::npos) << said;
}

TEST(HttpMissionText, ASpokenMissionIsHeardAndKeepsItsTranscript) {
    ServerProcess s("text_spoken");
    const auto wav = s.dir() / "command.wav";
    // As a microphone records it: room tone around the words, at espeak-ng's
    // own 22,050 Hz, which the server resamples.
    speech::write_wav(wav, speech::RoomAcoustics{}.play(
                               speech::Synthesizer().synthesize("go back to the dock"), {30.0}, 1));
    const Response r =
        s.curl("/missions/parse?world=campus&seed=4",
               {"-X", "POST", "-H", "Content-Type: audio/wav", "--data-binary", "@" + wav.string()});
    expect_conforms("POST", "/missions/parse", r);
    ASSERT_EQ(r.status, 200) << r.body;
    const json spec = r.json()["spec"];
    EXPECT_EQ(spec["goals"], json({"(robot_at kenny dock)"}));
    EXPECT_EQ(spec["from_text"]["transcript"], "go back to the dock");
    EXPECT_EQ(spec["from_text"]["hearings"], 3);               // every vocal tract warp heard it
    EXPECT_TRUE(spec["from_text"]["rival_margin"].is_null());  // no number to weigh against another
    EXPECT_TRUE(spec["from_text"]["vote_margin"].is_null());   // the warps heard one mission
    EXPECT_TRUE(spec["from_text"]["refuted"].is_null());       // and no other to refute
    EXPECT_EQ(spec["seed"], 4);
    std::ofstream(s.dir() / "noise.wav") << "RIFF not a wave";
    const Response bad = s.curl("/missions", {"-X", "POST", "-H", "Content-Type: audio/wav", "--data-binary",
                                              "@" + (s.dir() / "noise.wav").string()});
    EXPECT_EQ(bad.status, 400) << bad.body;
    EXPECT_EQ(bad.json()["error"]["field"], "audio");
}

}  // namespace
}  // namespace plansim::http_test
