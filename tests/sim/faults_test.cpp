#include <gtest/gtest.h>

#include "sim/faults/fault.hpp"
#include "sim_test_support.hpp"

namespace plansim::sim {
namespace {

std::string error_of(const char* text) {
    try {
        parse_fault(nlohmann::json::parse(text), "faults[0]");
    } catch (const FaultError& e) {
        return e.what();
    }
    return "no error";
}

TEST(SimFaults, ParsesTheMissionSpecForms) {
    const FaultSpec block = parse_fault(
        nlohmann::json::parse(R"({"at": 40.0, "type": "block_path", "from": "wp2", "to": "wp3"})"));
    EXPECT_EQ(block.type, FaultType::block_path);
    EXPECT_EQ(*block.at, 40.0);
    EXPECT_EQ(block.from, "wp2");
    const FaultSpec kidnap = parse_fault(nlohmann::json::parse(R"({"type": "kidnap", "to": [1, 2, 0.5]})"));
    EXPECT_EQ(kidnap.pose.y, 2);
    EXPECT_EQ(parse_fault(nlohmann::json::parse(R"({"type": "kidnap", "to": "wp3"})")).waypoint, "wp3");
    EXPECT_EQ(
        parse_fault(nlohmann::json::parse(R"({"type": "motor", "wheel": "left", "factor": 0.5})")).factor,
        0.5);
    EXPECT_EQ(parse_fault(nlohmann::json::parse(R"({"type": "clear", "fault": "f1"})")).target, "f1");
}

TEST(SimFaults, WritesWhatItReads) {
    for (const char* text :
         {R"({"at": 40.0, "type": "block_path", "from": "wp2", "to": "wp3", "id": "b"})",
          R"({"type": "kidnap", "to": [1, 2, 0.5]})", R"({"type": "noise", "room": "room3", "snr_db": -5})",
          R"({"type": "obstacle", "pose": [1, 2, 0], "size": [0.5, 0.6, 0.8]})"}) {
        const nlohmann::json j = nlohmann::json::parse(text);
        EXPECT_EQ(to_json(parse_fault(j)), j) << text;
    }
}

TEST(SimFaults, NamesAreCheckedAgainstTheWorld) {
    const WorldSpec& world = testing::campus()->spec();
    const auto error_in_world = [&](const char* text) {
        try {
            check_fault(parse_fault(nlohmann::json::parse(text), "faults[0]"), world, "faults[0]");
        } catch (const FaultError& e) {
            return e.field();
        }
        return std::string("accepted");
    };
    EXPECT_EQ(error_in_world(R"({"type": "close_door", "door": "door9"})"), "faults[0].door");
    EXPECT_EQ(error_in_world(R"({"type": "block_path", "from": "wp2", "to": "wp42"})"), "faults[0].to");
    EXPECT_EQ(error_in_world(R"({"type": "noise", "room": "attic", "snr_db": 0})"), "faults[0].room");
    EXPECT_EQ(error_in_world(R"({"type": "kidnap", "to": "wp99"})"), "faults[0].to");
    EXPECT_EQ(error_in_world(R"({"type": "close_door", "door": "door3"})"), "accepted");
}

TEST(SimFaults, NoiseIsHeardWhereItIsAndClearedByClear) {
    Simulation sim(testing::campus());
    EXPECT_EQ(sim.snr_db_at("wp3"), 30);
    const std::string id = sim.inject(faults::noise("wp3", -5));
    EXPECT_EQ(sim.snr_db_at("wp3"), -5);
    EXPECT_EQ(sim.snr_db_at("wp2"), 30);
    sim.inject(faults::clear(id));
    EXPECT_EQ(sim.snr_db_at("wp3"), 30);
    sim.inject(faults::scheduled_at(1.0, faults::noise("wp2", 3)));
    EXPECT_EQ(sim.next_fault_at(), 1.0);
    sim.advance(1.01);
    EXPECT_EQ(sim.snr_db_at("wp2"), 3);
    EXPECT_FALSE(sim.next_fault_at());
}

TEST(SimFaults, ErrorsNameTheField) {
    EXPECT_EQ(error_of(R"({"type": "close_door"})"), "faults[0].door: is required");
    EXPECT_EQ(error_of(R"({"type": "motor", "wheel": "middle", "factor": 1})"),
              "faults[0].wheel: must be \"left\" or \"right\"");
    EXPECT_EQ(error_of(R"({"type": "motor", "wheel": "left", "factor": 2})"),
              "faults[0].factor: must be between 0 and 1");
    EXPECT_NE(error_of(R"({"type": "flood"})").find("faults[0].type: must be one of obstacle, "),
              std::string::npos);
    EXPECT_EQ(error_of(R"({"type": "noise", "waypoint": "wp3"})"),
              "faults[0].snr_db: is required: speech over noise, in dB");
    EXPECT_EQ(error_of(R"({"type": "block_path", "from": "wp2", "to": "wp3", "at": -1})"),
              "faults[0].at: must be between 0 and 1000000000");
    EXPECT_EQ(error_of(R"({"type": "block_path", "from": "wp2", "to": "wp3", "extra": {"a": 1}})"),
              "faults[0].extra: unknown field");
}

TEST(SimFaults, UnknownNamesAreRefusedWhenInjected) {
    Simulation sim(testing::campus());
    EXPECT_THROW(sim.inject(faults::close_door("door9")), FaultError);
    EXPECT_THROW(sim.inject(faults::block_path("wp2", "wp5")), FaultError);
    EXPECT_THROW(sim.inject(faults::clear("f42")), FaultError);
    EXPECT_THROW(sim.inject(faults::kidnap(Pose2{6.0, 3.0, 0})), FaultError);  // into room 1's wall
}

TEST(SimFaults, AreWorldStateAndCanBeCleared) {
    Simulation sim(testing::campus());
    const std::string door = sim.inject(faults::close_door("door3"));
    const std::string later = sim.inject(faults::scheduled_at(1.0, faults::block_path("wp2", "wp3")));
    EXPECT_EQ(sim.snapshot().closed_doors, std::vector<std::string>{"door3"});
    EXPECT_EQ(sim.snapshot().obstacles.size(), 1u);
    EXPECT_FALSE(sim.distance("wp2", "wp3"));  // room 3 has one door
    sim.advance(1.5);
    ASSERT_EQ(sim.snapshot().obstacles.size(), 2u);
    EXPECT_EQ(sim.snapshot().obstacles[1].kind, "barrier");
    sim.inject(faults::clear(door));
    EXPECT_TRUE(sim.snapshot().closed_doors.empty());
    // The east corridor is still blocked: wp2 reaches wp3 the long way round.
    const auto around = sim.distance("wp2", "wp3");
    ASSERT_TRUE(around);
    EXPECT_GT(*around, 40);
    sim.inject(faults::clear(later));
    EXPECT_LT(*sim.distance("wp2", "wp3"), 20);
}

}  // namespace
}  // namespace plansim::sim
