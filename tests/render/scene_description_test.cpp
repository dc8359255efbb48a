#include "render/scene_description.hpp"

#include <gtest/gtest.h>

#include <fstream>

#include "render_test_support.hpp"

namespace plansim::render {
namespace {

TEST(SceneDescription, ReadsTheMiniWorld) {
    const SceneDescription scene = load_scene_description(testing::mini_world());
    EXPECT_EQ(scene.name, "mini");
    EXPECT_EQ(scene.robot_name, "kenny");
    ASSERT_EQ(scene.meshes.size(), 1u);
    EXPECT_TRUE(scene.meshes[0].file.is_absolute());
    EXPECT_TRUE(std::filesystem::exists(scene.meshes[0].file));
    ASSERT_EQ(scene.waypoints.size(), 3u);
    EXPECT_EQ(scene.waypoints[1].name, "wp1");
    EXPECT_EQ(scene.waypoints[1].label, "Room 1");
    EXPECT_DOUBLE_EQ(scene.waypoints[1].pose.x, 8.0);
    EXPECT_DOUBLE_EQ(scene.waypoints[1].pose.yaw, 1.57);
    ASSERT_EQ(scene.rooms.size(), 2u);
    EXPECT_EQ(scene.rooms[0].label, "Exam room 1");
    ASSERT_EQ(scene.doors.size(), 2u);
    EXPECT_DOUBLE_EQ(scene.doors[0].width, 1.2);
    ASSERT_EQ(scene.cameras.size(), 1u);
    EXPECT_DOUBLE_EQ(scene.cameras[0].eye.z, 5.0);
    EXPECT_DOUBLE_EQ(scene.bounds_max.x, 25.0);
}

std::string error_of(const std::string& json) {
    const auto dir = testing::scratch_dir("scene_error");
    const auto file = dir / "world.json";
    std::ofstream(file) << json;
    try {
        load_scene_description(file);
    } catch (const std::runtime_error& e) {
        return e.what();
    }
    return "";
}

TEST(SceneDescription, ErrorsNameTheField) {
    EXPECT_NE(error_of(R"({"name": "x", "waypoints": []})").find("bounds: missing"), std::string::npos);
    const std::string bad_pose = error_of(
        R"({"name": "x", "bounds": {"min": [0, 0], "max": [1, 1]}, "waypoints": [{"name": "a", "pose": [1, 2]}]})");
    EXPECT_NE(bad_pose.find("waypoints[0].pose: expected an array of 3 numbers"), std::string::npos)
        << bad_pose;
    const std::string no_mesh = error_of(
        R"({"name": "x", "bounds": {"min": [0, 0], "max": [1, 1]}, "waypoints": [], "meshes": [{"file": "none.glb"}]})");
    EXPECT_NE(no_mesh.find("meshes[0].file: no such file"), std::string::npos) << no_mesh;
    EXPECT_NE(error_of("{not json").find("not valid JSON"), std::string::npos);
    const std::string camera = error_of(
        R"({"name": "x", "bounds": {"min": [0, 0], "max": [1, 1]}, "waypoints": [],
          "cameras": [{"name": "c", "eye": [1, 1, 1], "target": [1, 1, 1]}]})");
    EXPECT_NE(camera.find("cameras[0]: eye and target are the same point"), std::string::npos) << camera;
    EXPECT_NE(error_of(R"({"name": "x", "bounds": {"min": [2, 0], "max": [1, 1]}, "waypoints": []})")
                  .find("bounds: min"),
              std::string::npos);
}

}  // namespace
}  // namespace plansim::render
