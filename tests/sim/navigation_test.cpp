#include <gtest/gtest.h>

#include <cmath>

#include "sim_test_support.hpp"

namespace plansim::sim {
namespace {

bool has_event(const std::vector<SimEvent>& events, const std::string& type) {
    return std::any_of(events.begin(), events.end(), [&](const SimEvent& e) { return e.type == type; });
}

double travelled(const Path& trail) { return path_length(trail); }

// An order of legs that drives every ordered pair of `names` once: an Euler
// circuit of the complete directed graph (Hierholzer).
std::vector<std::string> every_pair_once(const std::vector<std::string>& names) {
    const std::size_t n = names.size();
    std::vector<std::vector<std::size_t>> untravelled(n);
    for (std::size_t a = 0; a < n; ++a)
        for (std::size_t b = n; b-- > 0;)
            if (a != b) untravelled[a].push_back(b);
    std::vector<std::size_t> stack{0}, circuit;
    while (!stack.empty()) {
        const std::size_t at = stack.back();
        if (untravelled[at].empty()) {
            circuit.push_back(at);
            stack.pop_back();
        } else {
            stack.push_back(untravelled[at].back());
            untravelled[at].pop_back();
        }
    }
    std::vector<std::string> order;
    for (auto it = circuit.rbegin(); it != circuit.rend(); ++it) order.push_back(names[*it]);
    return order;
}

TEST(SimNavigation, ArrivesFromEveryWaypointAtEveryOther) {
    const auto world = testing::campus();
    std::vector<std::string> names;
    for (const auto& w : world->spec().waypoints)
        if (w.name != "dock") names.push_back(w.name);
    const auto order = every_pair_once(names);
    ASSERT_EQ(order.size(), names.size() * (names.size() - 1) + 1);
    SimulationOptions options;
    options.start = world->spec().waypoint(order.front()).pose;
    Simulation sim(world, options);
    for (std::size_t leg = 1; leg < order.size(); ++leg) {
        const std::string& from = order[leg - 1];
        const std::string& to = order[leg];
        sim.navigate_to(to);
        const NavigationStatus s = sim.run_navigation(400);
        EXPECT_EQ(s.state, NavigationState::reached) << from << " -> " << to << ": " << s.reason;
        const Pose2 goal = world->spec().waypoint(to).pose, p = sim.true_pose();
        EXPECT_LE(std::hypot(p.x - goal.x, p.y - goal.y), 0.1 + 0.01) << from << " -> " << to;
        EXPECT_LE(std::abs(std::remainder(p.yaw - goal.yaw, 2 * M_PI)), 0.15 + 0.01) << from << " -> " << to;
    }
}

TEST(SimNavigation, ClosedDoorwayIsReportedBlocked) {
    Simulation sim(testing::campus());
    sim.inject(faults::close_door("door1"));
    sim.navigate_to("wp1");
    const NavigationStatus s = sim.run_navigation(300);
    EXPECT_EQ(s.state, NavigationState::blocked) << s.reason;
    EXPECT_NE(s.reason.find("no other path"), std::string::npos) << s.reason;
    EXPECT_TRUE(has_event(sim.take_events(), "obstacle_seen"));
    // The door is known now: a new goal in the room is unreachable at once.
    sim.navigate_to("wp1");
    EXPECT_EQ(sim.navigation().state, NavigationState::unreachable) << sim.navigation().reason;
    EXPECT_FALSE(sim.distance("wp0", "wp1"));
}

TEST(SimNavigation, BlockedCorridorIsDrivenAround) {
    SimulationOptions options;
    options.start = testing::campus()->spec().waypoint("wp1").pose;
    Simulation sim(testing::campus(), options);
    const double open = *sim.distance("wp1", "wp2");
    sim.navigate_to("wp2");
    sim.advance(25);  // out of room 1 and on the way east
    sim.inject(faults::block_path("wp1", "wp2"));
    const NavigationStatus s = sim.run_navigation(600);
    EXPECT_EQ(s.state, NavigationState::reached) << s.reason;
    EXPECT_GE(s.replans, 1);
    const auto events = sim.take_events();
    EXPECT_TRUE(has_event(events, "replanned"));
    const auto detour = sim.distance("wp1", "wp2");
    ASSERT_TRUE(detour);
    EXPECT_GT(*detour, open + 20);  // round by the lobby, the south and the east corridors
    EXPECT_GT(travelled(sim.snapshot().trail), open + 20);
    EXPECT_EQ(sim.snapshot().blocked_corridors, std::vector<std::string>{"north"});
}

TEST(SimNavigation, GoalInsideAnObstacleIsUnreachable) {
    Simulation sim(testing::campus());
    sim.navigate_to(Pose2{6.5, 7.5, 0}, "desk");
    EXPECT_EQ(sim.navigation().state, NavigationState::unreachable);
    EXPECT_NE(sim.navigation().reason.find("desk"), std::string::npos);
    sim.navigate_to(Pose2{60, 0, 0});
    EXPECT_EQ(sim.navigation().state, NavigationState::unreachable);
}

TEST(SimNavigation, ObstacleInTheWayIsAvoided) {
    Simulation sim(testing::campus());
    // A trolley in the middle of the north corridor, 2 s into the drive.
    sim.inject(faults::scheduled_at(2.0, faults::obstacle({6.0, 2.0, 0}, 0.5, 0.6)));
    sim.navigate_to("wp2");
    const NavigationStatus s = sim.run_navigation(400);
    EXPECT_EQ(s.state, NavigationState::reached) << s.reason;
    const auto events = sim.take_events();
    EXPECT_TRUE(has_event(events, "fault_applied"));
    EXPECT_FALSE(has_event(events, "bumper"));
}

TEST(SimNavigation, NoProgressIsReportedBlocked) {
    Simulation sim(testing::campus());
    sim.inject(faults::motor("left", 0.0));
    sim.inject(faults::motor("right", 0.0));
    sim.navigate_to("wp1");
    const NavigationStatus s = sim.run_navigation(300);
    EXPECT_EQ(s.state, NavigationState::blocked) << s.reason;
    EXPECT_NE(s.reason.find("no progress"), std::string::npos) << s.reason;
}

TEST(SimNavigation, WeakMotorIsCompensated) {
    Simulation sim(testing::campus());
    const std::string id = sim.inject(faults::motor("left", 0.6));
    sim.navigate_to("wp1");
    EXPECT_EQ(sim.run_navigation(400).state, NavigationState::reached) << sim.navigation().reason;
    sim.inject(faults::clear(id));
    EXPECT_TRUE(sim.active_faults().empty());
}

TEST(SimNavigation, TimesOut) {
    SimulationOptions options;
    options.navigation.timeout = 5;
    Simulation sim(testing::campus(), options);
    sim.navigate_to("wp3");
    const NavigationStatus s = sim.run_navigation(60);
    EXPECT_EQ(s.state, NavigationState::timed_out);
    EXPECT_NEAR(s.finished_at - s.started_at, 5.0, 0.1);
}

TEST(SimSensors, KidnapIsDetectedAndTheGoalStillReached) {
    SimulationOptions options;
    options.pose_sensor.sigma_xy = 0.02;
    options.pose_sensor.sigma_yaw = 0.005;
    Simulation sim(testing::campus(), options);
    sim.inject(faults::scheduled_at(20.0, faults::kidnap("wp5")));
    sim.navigate_to("wp2");
    const NavigationStatus s = sim.run_navigation(600);
    const auto events = sim.take_events();
    EXPECT_TRUE(has_event(events, "kidnap_detected"));
    EXPECT_EQ(s.state, NavigationState::reached) << s.reason;
    EXPECT_GE(s.replans, 1);
}

TEST(SimSensors, PoseEstimateCarriesNoiseAndCovariance) {
    SimulationOptions options;
    options.pose_sensor.sigma_xy = 0.05;
    Simulation sim(testing::campus(), options);
    sim.advance(1);
    const PoseEstimate e = sim.pose_estimate();
    EXPECT_DOUBLE_EQ(e.covariance[0], 0.0025);
    EXPECT_DOUBLE_EQ(e.covariance[4], 0.0025);
    EXPECT_NE(e.pose.x, sim.true_pose().x);
    EXPECT_LT(std::abs(e.pose.x - sim.true_pose().x), 0.3);
}

TEST(SimSensors, BumperReportsAContact) {
    Simulation sim(testing::campus());
    // A box dropped onto the robot's nose: it touches at once.
    sim.inject(faults::obstacle({0.06, 0.0, 0}, 0.1, 0.5));
    sim.advance(0.1);
    const auto events = sim.take_events();
    EXPECT_TRUE(has_event(events, "bumper"));
}

}  // namespace
}  // namespace plansim::sim
