#include <gtest/gtest.h>

#include <cmath>

#include "sim/navigation/global_planner.hpp"
#include "sim/physics/physics_world.hpp"
#include "sim_test_support.hpp"

namespace plansim::sim {
namespace {

TEST(SimPhysics, PositiveWheelSpeedsDriveForward) {
    PhysicsWorld world(testing::campus()->geometry(), RobotSpec{}, {0, 0, 0.5}, 1);
    const double w = 0.2 / RobotSpec{}.wheel_radius;
    world.set_wheel_speeds(w, w);
    for (int i = 0; i < 1000; ++i) world.step(0.005);  // 5 s
    const Pose2 p = world.pose();
    EXPECT_NEAR(std::hypot(p.x, p.y), 1.0, 0.05);
    EXPECT_NEAR(p.x, std::cos(0.5), 0.05);
    EXPECT_NEAR(p.yaw, 0.5, 0.02);
}

TEST(SimPhysics, UnequalWheelsTurnTowardsTheSlowerOne) {
    PhysicsWorld world(testing::campus()->geometry(), RobotSpec{}, {0, 0, 0}, 1);
    world.set_wheel_speeds(2, 4);  // right faster: turn left
    for (int i = 0; i < 200; ++i) world.step(0.005);
    EXPECT_GT(world.pose().yaw, 0.1);
}

TEST(SimPhysics, WallsStopTheRobot) {
    // From the lobby straight north into its wall at y = 2.9.
    PhysicsWorld world(testing::campus()->geometry(), RobotSpec{}, {1.5, 1.5, M_PI / 2}, 1);
    const double w = 0.22 / RobotSpec{}.wheel_radius;
    world.set_wheel_speeds(w, w);
    bool touched = false;
    for (int i = 0; i < 2000; ++i) {
        world.step(0.005);
        touched = touched || !world.bumper_contacts().empty();
    }
    EXPECT_TRUE(touched);
    EXPECT_LT(world.pose().y, 2.9);
}

TEST(SimGlobalPlanner, PathsAreCollisionFreeAndSeeded) {
    const OccupancyGrid map = testing::campus()->static_map().inflated(0.22);
    const GlobalPlanner planner(map);
    const auto a = planner.plan({0, 0, 0}, {28, -4, 0}, 5), b = planner.plan({0, 0, 0}, {28, -4, 0}, 5);
    ASSERT_TRUE(a && b);
    ASSERT_EQ(a->size(), b->size());
    for (std::size_t i = 0; i < a->size(); ++i) {
        EXPECT_EQ((*a)[i].x, (*b)[i].x);
        EXPECT_EQ((*a)[i].y, (*b)[i].y);
    }
    // Every point along the path, 1 cm apart, is free: no step through a wall.
    for (std::size_t i = 1; i < a->size(); ++i)
        for (int k = 0; k <= 100; ++k) {
            const double t = k / 100.0;
            const Vec2 p{(*a)[i - 1].x + t * ((*a)[i].x - (*a)[i - 1].x),
                         (*a)[i - 1].y + t * ((*a)[i].y - (*a)[i - 1].y)};
            const Cell c = map.cell(p);
            EXPECT_FALSE(map.occupied(c)) << p.x << ", " << p.y;
            if (map.occupied(c)) return;
        }
}

TEST(SimGlobalPlanner, OtherAlgorithmsAndBadNames) {
    const OccupancyGrid map = testing::campus()->static_map().inflated(0.22);
    for (const char* name : {"rrt", "kpiece", "prm"}) {
        GlobalPlannerOptions options;
        options.algorithm = name;
        EXPECT_TRUE(GlobalPlanner(map, options).plan({0, 0, 0}, {8, 6, 0}, 3)) << name;
    }
    GlobalPlannerOptions bad;
    bad.algorithm = "astar";
    EXPECT_THROW(GlobalPlanner(map, bad), std::invalid_argument);
}

}  // namespace
}  // namespace plansim::sim
