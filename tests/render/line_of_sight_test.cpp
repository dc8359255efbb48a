// Labels are hidden behind walls: the segment test the renderer asks before
// it draws a name.
#include "render/line_of_sight.hpp"

#include <gtest/gtest.h>

#include <glm/gtc/matrix_transform.hpp>

namespace plansim::render {
namespace {

// A wall 2 m high, 4 m long and 0.2 m thick across x = 0, and a floor.
std::vector<Vertex> wall_and_floor() {
    TriangleBatch batch;
    batch.add_box(glm::scale(glm::translate(glm::mat4(1), {0, 0, 1}), {0.2f, 4, 2}), {1, 1, 1});
    batch.add_box(glm::scale(glm::translate(glm::mat4(1), {0, 0, -0.01f}), {20, 20, 0.02f}), {1, 1, 1});
    return batch.vertices();
}

TEST(LineOfSight, AWallBetweenHidesThePoint) {
    const LineOfSight sight(wall_and_floor());
    EXPECT_FALSE(sight.clear({-3, 0, 1.5f}, {3, 0, 0.05f}));
}

TEST(LineOfSight, LookingOverTheWallSeesThePoint) {
    const LineOfSight sight(wall_and_floor());
    EXPECT_TRUE(sight.clear({-3, 0, 10}, {3, 0, 0.05f}));
    EXPECT_TRUE(sight.clear({-3, 3, 1.5f}, {3, 3, 0.05f})) << "past the wall's end";
}

TEST(LineOfSight, TheFloorBelowALabelNeverHidesIt) {
    const LineOfSight sight(wall_and_floor());
    EXPECT_EQ(sight.triangles(), 10u) << "the wall's sides and top are kept; its foot and the floor are not";
    EXPECT_TRUE(sight.clear({3, 0, 5}, {5, 0, 0.02f}));
}

TEST(LineOfSight, APointTouchingTheWallStaysVisibleFromItsSide) {
    const LineOfSight sight(wall_and_floor());
    EXPECT_TRUE(sight.clear({3, 0, 5}, {0.15f, 0, 0.5f}));
}

}  // namespace
}  // namespace plansim::render
