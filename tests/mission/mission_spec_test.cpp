// parse_mission_spec: defaults, every field, and errors that name the field.
#include "server/mission/mission_spec.hpp"

#include <gtest/gtest.h>

namespace plansim::mission {
namespace {

using nlohmann::json;

std::string error_field(const json& body) {
    try {
        parse_mission_spec(body);
    } catch (const SpecError& e) {
        return e.field();
    }
    return "(accepted)";
}

TEST(MissionSpec, EmptyBodyIsTheWorldsDefaultMission) {
    const MissionSpec spec = parse_mission_spec(json::object());
    EXPECT_EQ(spec.world, "campus");
    EXPECT_TRUE(spec.goals.empty());
    EXPECT_FALSE(spec.domain);
    EXPECT_EQ(spec.replan_strategy, ReplanStrategy::on_failure);
    EXPECT_EQ(spec.max_replans, 5);
    EXPECT_EQ(spec.seed, 1u);
    EXPECT_FALSE(spec.render.video.has_value());  // unset: a video where the world can be drawn
}

TEST(MissionSpec, ReadsEveryField) {
    const json body = json::parse(R"json({
      "world": "campus", "goals": ["(notified wp1)", "(notified wp2)"],
      "replan": {"strategy": "validate", "max_replans": 2},
      "planner": {"time_limit_s": 3, "command": "popf {domain} {problem}"},
      "dispatch": {"overrun_fraction": 0.25, "stall_s": 4},
      "faults": [{"at": 40.0, "type": "block_path", "from": "wp2", "to": "wp3"},
                 {"id": "loud", "at": 0, "type": "noise", "waypoint": "wp3", "snr_db": -5}],
      "render": {"video": true, "width": 320, "height": 240, "antialiasing": false, "fps": 5,
                 "playback_speed": 8, "camera": "lobby", "snapshot_every_s": 10},
      "seed": 7})json");
    const MissionSpec spec = parse_mission_spec(body);
    EXPECT_EQ(spec.goals.size(), 2u);
    EXPECT_EQ(spec.replan_strategy, ReplanStrategy::validate);
    EXPECT_EQ(spec.max_replans, 2);
    EXPECT_DOUBLE_EQ(spec.planner_time_limit_s, 3);
    EXPECT_EQ(*spec.planner_command, "popf {domain} {problem}");
    EXPECT_DOUBLE_EQ(spec.overrun_fraction, 0.25);
    EXPECT_DOUBLE_EQ(spec.stall_s, 4);
    ASSERT_EQ(spec.faults.size(), 2u);
    EXPECT_EQ(spec.faults[0].id, "fault1");
    EXPECT_EQ(spec.faults[0].type, sim::FaultType::block_path);
    EXPECT_EQ(spec.faults[0].from, "wp2");
    EXPECT_EQ(spec.faults[0].to, "wp3");
    EXPECT_EQ(spec.faults[1].id, "loud");
    EXPECT_EQ(spec.faults[1].type, sim::FaultType::noise);
    EXPECT_EQ(spec.faults[1].waypoint, "wp3");
    EXPECT_DOUBLE_EQ(spec.faults[1].snr_db, -5);
    EXPECT_EQ(spec.render.video, true);
    EXPECT_EQ(spec.render.camera, "lobby");
    EXPECT_FALSE(spec.render.antialiasing);
    EXPECT_TRUE(parse_mission_spec(json::object()).render.antialiasing);
    EXPECT_EQ(spec.seed, 7u);
    // to_json writes what parse reads.
    const MissionSpec again = parse_mission_spec(to_json(spec));
    EXPECT_EQ(to_json(again), to_json(spec));
}

TEST(MissionSpec, ErrorsNameTheField) {
    EXPECT_EQ(error_field(json::array()), "body");
    EXPECT_EQ(error_field({{"wrold", "campus"}}), "wrold");
    EXPECT_EQ(error_field({{"world", 3}}), "world");
    EXPECT_EQ(error_field({{"world", "../etc"}}), "world");
    EXPECT_EQ(error_field({{"goals", "(notified wp1)"}}), "goals");
    EXPECT_EQ(error_field({{"goals", {"(notified wp1)", 2}}}), "goals[1]");
    EXPECT_EQ(error_field({{"domain", "(define (domain d))"}}), "problem");
    EXPECT_EQ(error_field({{"replan", {{"strategy", "sometimes"}}}}), "replan.strategy");
    EXPECT_EQ(error_field({{"replan", {{"max_replans", -1}}}}), "replan.max_replans");
    EXPECT_EQ(error_field({{"replan", {{"max_replans", 1.5}}}}), "replan.max_replans");
    EXPECT_EQ(error_field({{"planner", {{"time_limit_s", 0}}}}), "planner.time_limit_s");
    EXPECT_EQ(error_field({{"planner", {{"command", "popf"}}}}), "planner.command");
    EXPECT_EQ(error_field({{"dispatch", {{"overrun", 1}}}}), "dispatch.overrun");
    EXPECT_EQ(error_field({{"dispatch", {{"stall_s", 0}}}}), "dispatch.stall_s");
    EXPECT_EQ(error_field({{"faults", {{{"at", 1}}}}}), "faults[0].type");
    EXPECT_EQ(error_field({{"faults", {{{"at", -1}, {"type", "noise"}}}}}), "faults[0].at");
    EXPECT_EQ(error_field({{"faults", {{{"type", "earthquake"}}}}}), "faults[0].type");
    // A field the fault's type does not take is a typo, not an extra.
    EXPECT_EQ(error_field({{"faults", {{{"type", "close_door"}, {"door", "door3"}, {"dor", "door3"}}}}}),
              "faults[0].dor");
    EXPECT_EQ(error_field({{"faults", {{{"type", "noise"}, {"room", "room3"}}}}}), "faults[0].snr_db");
    EXPECT_EQ(error_field({{"faults", {{{"type", "motor"}, {"wheel", "left"}, {"factor", 1.5}}}}}),
              "faults[0].factor");
    EXPECT_EQ(error_field({{"render", {{"fps", "ten"}}}}), "render.fps");
    EXPECT_EQ(error_field({{"render", {{"width", 1}}}}), "render.width");
    EXPECT_EQ(error_field({{"seed", -3}}), "seed");
    EXPECT_EQ(error_field({{"render", {{"video", "yes"}}}}), "render.video");
    EXPECT_EQ(error_field({{"render", {{"antialiasing", 4}}}}), "render.antialiasing");
}

TEST(MissionSpec, TextOrderAndMinutesAreReadStrictly) {
    const json goals = {"(visited wp1)", "(robot_at kenny wp0)"};
    // Pairs as arrays: {{a, b}} alone would be read as an object.
    auto pairs = [](std::vector<std::vector<std::string>> p) {
        json out = json::array();
        for (const auto& pair : p) out.push_back(json(pair));
        return out;
    };
    const MissionSpec spec =
        parse_mission_spec({{"goals", goals},
                            {"goal_order", pairs({{"(visited wp1)", "(robot_at kenny wp0)"}})},
                            {"message", {{"minutes", {{"wp1", 15}}}}}});
    ASSERT_EQ(spec.goal_order.size(), 1u);
    EXPECT_EQ(spec.message_minutes.at("wp1"), 15);
    EXPECT_EQ(to_json(parse_mission_spec(to_json(spec))), to_json(spec));
    EXPECT_EQ(parse_mission_spec({{"message", {{"minutes", 7}}}}).message_minutes.at("*"), 7);
    EXPECT_EQ(parse_mission_spec({{"text", "Visit room 1."}}).text, "Visit room 1.");
    EXPECT_EQ(error_field({{"text", "Visit room 1."}, {"goals", goals}}), "text");
    EXPECT_EQ(error_field({{"text", "  "}}), "text");
    EXPECT_EQ(error_field({{"goal_order", pairs({{"(visited wp1)", "(robot_at kenny wp0)"}})}}),
              "goal_order");
    EXPECT_EQ(error_field({{"goals", goals}, {"goal_order", pairs({{"(visited wp1)"}})}}), "goal_order[0]");
    EXPECT_EQ(error_field({{"goals", goals}, {"goal_order", pairs({{"(visited wp1)", "(visited wp9)"}})}}),
              "goal_order[0]");
    EXPECT_EQ(error_field({{"goals", goals},
                           {"goal_order", pairs({{"(visited wp1)", "(robot_at kenny wp0)"},
                                                 {"(robot_at kenny wp0)", "(visited wp1)"}})}}),
              "goal_order");
    EXPECT_EQ(error_field({{"message", {{"minutes", 0}}}}), "message.minutes");
    EXPECT_EQ(error_field({{"message", {{"minutes", {{"wp1", 100}}}}}}), "message.minutes.wp1");
    EXPECT_EQ(error_field({{"message", {{"words", "hi"}}}}), "message.words");
}

TEST(MissionSpec, MessageSaysWhatIsExpected) {
    try {
        parse_mission_spec({{"replan", {{"strategy", "sometimes"}}}});
        FAIL();
    } catch (const SpecError& e) {
        EXPECT_NE(std::string(e.what()).find("none, on_failure, validate"), std::string::npos) << e.what();
    }
}

}  // namespace
}  // namespace plansim::mission
