#include "sim/map/occupancy_grid.hpp"

#include <gtest/gtest.h>

#include <fstream>

#include "sim/map/geodesic.hpp"
#include "sim_test_support.hpp"

namespace plansim::sim {
namespace {

TEST(SimOccupancyGrid, SliceShowsWallsDoorwaysAndDesks) {
    const OccupancyGrid& map = testing::campus()->static_map();
    EXPECT_TRUE(map.occupied(Vec2{6.0, 3.0}));    // room 1's south wall
    EXPECT_FALSE(map.occupied(Vec2{8.0, 3.0}));   // its doorway
    EXPECT_TRUE(map.occupied(Vec2{6.5, 7.5}));    // inside a desk
    EXPECT_FALSE(map.occupied(Vec2{14.0, 2.0}));  // the north corridor
    EXPECT_TRUE(map.occupied(Vec2{40.0, 0.0}));   // off the map
}

TEST(SimOccupancyGrid, InflationGrowsObstaclesByTheRadius) {
    const OccupancyGrid inflated = testing::campus()->static_map().inflated(0.25);
    // The north corridor's south wall's face is at y = 1.1.
    EXPECT_TRUE(inflated.occupied(Vec2{14.0, 1.3}));
    EXPECT_FALSE(inflated.occupied(Vec2{14.0, 1.45}));
    EXPECT_FALSE(inflated.occupied(Vec2{8.0, 3.0}));  // a 1 m doorway stays open
}

TEST(SimOccupancyGrid, FilledRectangleIsOccupied) {
    OccupancyGrid grid({0, 0}, 0.1, 50, 50);
    grid.fill_rectangle({2.5, 2.5, 0.785}, {1.0, 0.2});
    EXPECT_TRUE(grid.occupied(Vec2{2.5, 2.5}));
    EXPECT_TRUE(grid.occupied(Vec2{2.8, 2.8}));  // along the 45° axis
    EXPECT_FALSE(grid.occupied(Vec2{2.8, 2.2}));
}

TEST(SimOccupancyGrid, WritesAPng) {
    const auto file = std::filesystem::temp_directory_path() / "plansim_occupancy_grid_test.png";
    testing::campus()->static_map().write_png(file);
    std::ifstream in(file, std::ios::binary);
    char magic[8] = {};
    in.read(magic, 8);
    EXPECT_EQ(std::string(magic + 1, 3), "PNG");
    std::filesystem::remove(file);
}

TEST(SimDistanceField, FollowsCorridorsAroundWalls) {
    const OccupancyGrid inflated = testing::campus()->static_map().inflated(0.22);
    const DistanceField from_wp1(inflated, {8, 6});
    const auto to_wp2 = from_wp1.to({20, 6});
    ASSERT_TRUE(to_wp2);
    // Out of room 1's door, along the corridor, in through room 2's: more than the straight 12 m.
    EXPECT_GT(*to_wp2, 16.0);
    EXPECT_LT(*to_wp2, 20.0);
    EXPECT_FALSE(from_wp1.to({6.0, 3.0}));  // in a wall
}

}  // namespace
}  // namespace plansim::sim
