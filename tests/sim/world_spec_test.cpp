#include "sim/world/world_spec.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "sim/world/static_geometry.hpp"
#include "sim_test_support.hpp"

namespace plansim::sim {
namespace {

nlohmann::json campus_json() {
    std::ifstream in(testing::campus_file());
    return nlohmann::json::parse(in);
}

// The error message for the campus file after `edit`.
std::string error_after(void (*edit)(nlohmann::json&)) {
    nlohmann::json j = campus_json();
    edit(j);
    try {
        parse_world_spec(j.dump(), testing::campus_file());
    } catch (const WorldFileError& e) {
        return e.what();
    }
    return "no error";
}

TEST(SimWorldSpec, CampusKeepsTheWaypointsOfTheDistanceProblem) {
    const WorldSpec w = load_world_spec(testing::campus_file());
    EXPECT_EQ(w.name, "campus");
    EXPECT_EQ(w.robot_name, "kenny");
    const std::vector<std::tuple<std::string, double, double>> expected{
        {"wp0", 0, 0}, {"wp1", 8, 6}, {"wp2", 20, 6}, {"wp3", 28, -4}, {"wp4", 14, -10}, {"wp5", -6, -8}};
    for (const auto& [name, x, y] : expected) {
        EXPECT_EQ(w.waypoint(name).pose.x, x) << name;
        EXPECT_EQ(w.waypoint(name).pose.y, y) << name;
    }
    EXPECT_EQ(w.rooms.size(), 5u);
    EXPECT_EQ(w.doors.size(), 5u);
    EXPECT_GE(w.corridors.size(), 5u);
    EXPECT_TRUE(std::filesystem::is_regular_file(w.domain));
    EXPECT_TRUE(std::filesystem::is_regular_file(w.problem));
    EXPECT_EQ(w.controllers.at("goto_waypoint").type, "navigate");
    EXPECT_EQ(w.corridor_between("wp3", "wp2").name, "east");
    EXPECT_THROW(w.waypoint("wp9"), std::out_of_range);
}

TEST(SimWorldSpec, ErrorsNameTheField) {
    EXPECT_NE(
        error_after([](auto& j) { j["waypoints"][2].erase("pose"); }).find("waypoints[2].pose: missing"),
        std::string::npos);
    EXPECT_NE(error_after([](auto& j) {
                  j["waypoints"][1]["pose"] = {1, 2};
              }).find("waypoints[1].pose: expected an array of 3"),
              std::string::npos);
    EXPECT_NE(error_after([](auto& j) {
                  j["rooms"][0]["waypoint"] = "nowhere";
              }).find("rooms[0].waypoint: no waypoint 'nowhere'"),
              std::string::npos);
    EXPECT_NE(
        error_after([](auto& j) { j["doors"][0]["width"] = -1; }).find("doors[0].width: must be positive"),
        std::string::npos);
    EXPECT_NE(error_after([](auto& j) {
                  j["meshes"][0]["file"] = "missing.glb";
              }).find("meshes[0].file: no such file"),
              std::string::npos);
    EXPECT_NE(error_after([](auto& j) {
                  j["controllers"]["goto_waypoint"]["type"] = "teleport";
              }).find("controllers.goto_waypoint.type: unknown controller type 'teleport'"),
              std::string::npos);
    EXPECT_NE(error_after([](auto& j) { j.erase("robot"); }).find("robot: missing"), std::string::npos);
    EXPECT_NE(error_after([](auto& j) { j["waypoints"][2]["name"] = "wp0"; }).find("duplicate name 'wp0'"),
              std::string::npos);
    EXPECT_NE(error_after([](auto& j) {
                  j["bounds"]["max"] = {-20, 0};
              }).find("bounds.max: must exceed min"),
              std::string::npos);
}

TEST(SimWorldSpec, BadJsonAndMissingFileAreNamed) {
    try {
        parse_world_spec("{\"name\": ", "broken.json");
        FAIL();
    } catch (const WorldFileError& e) {
        EXPECT_NE(std::string(e.what()).find("broken.json: not valid JSON"), std::string::npos);
    }
    EXPECT_THROW(load_world_spec("/nonexistent/world.json"), WorldFileError);
}

TEST(SimStaticGeometry, CampusMeshesLoadWithAssimpWithoutTheFloor) {
    const WorldSpec w = load_world_spec(testing::campus_file());
    const TriangleSoup soup = load_static_geometry(w);
    ASSERT_GT(soup.triangles.size(), 500u);
    double min_z = 1e9, max_z = -1e9, min_x = 1e9, max_x = -1e9;
    for (const auto& v : soup.vertices) {
        min_z = std::min(min_z, v[2]);
        max_z = std::max(max_z, v[2]);
        min_x = std::min(min_x, v[0]);
        max_x = std::max(max_x, v[0]);
    }
    EXPECT_NEAR(min_z, 0.0, 1e-6);
    EXPECT_NEAR(max_z, 2.5, 1e-6);  // z up: walls stand 2.5 m tall
    EXPECT_GE(min_x, w.bounds_min.x);
    EXPECT_LE(max_x, w.bounds_max.x);
    EXPECT_LT(std::filesystem::file_size(w.meshes[0].file), 5u << 20);
}

}  // namespace
}  // namespace plansim::sim
