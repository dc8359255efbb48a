#include "sim/faults/fault.hpp"

#include "sim_test_support.hpp"

#include <gtest/gtest.h>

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
  const FaultSpec block = parse_fault(nlohmann::json::parse(R"({"at": 40.0, "type": "block_path", "from": "wp2", "to": "wp3"})"));
  EXPECT_EQ(block.type, FaultType::block_path);
  EXPECT_EQ(*block.at, 40.0);
  EXPECT_EQ(block.from, "wp2");
  const FaultSpec kidnap = parse_fault(nlohmann::json::parse(R"({"type": "kidnap", "to": [1, 2, 0.5]})"));
  EXPECT_EQ(kidnap.pose.y, 2);
  EXPECT_EQ(parse_fault(nlohmann::json::parse(R"({"type": "kidnap", "to": "wp3"})")).waypoint, "wp3");
  EXPECT_EQ(parse_fault(nlohmann::json::parse(R"({"type": "motor", "wheel": "left", "factor": 0.5})")).factor, 0.5);
  EXPECT_EQ(parse_fault(nlohmann::json::parse(R"({"type": "clear", "fault": "f1"})")).target, "f1");
}

TEST(SimFaults, ErrorsNameTheField) {
  EXPECT_EQ(error_of(R"({"type": "close_door"})"), "faults[0].door: missing");
  EXPECT_EQ(error_of(R"({"type": "motor", "wheel": "middle", "factor": 1})"), "faults[0].wheel: expected 'left' or 'right'");
  EXPECT_EQ(error_of(R"({"type": "motor", "wheel": "left", "factor": 2})"), "faults[0].factor: must lie in [0, 1]");
  EXPECT_NE(error_of(R"({"type": "flood"})").find("faults[0].type: unknown fault type 'flood'"), std::string::npos);
  EXPECT_NE(error_of(R"({"type": "noise", "waypoint": "wp3"})").find("speech fault"), std::string::npos);
  EXPECT_EQ(error_of(R"({"type": "block_path", "from": "wp2", "to": "wp3", "at": -1})"), "faults[0].at: must not be negative");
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
