#pragma once
// The static world as render/ sees it: plain data, filled from a world.json
// (load_scene_description) or by whoever owns the world (the server glue).
// render/ never includes sim/ headers; this is the whole interface.

#include <array>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace plansim::render {

struct Vec2 {
    double x = 0;
    double y = 0;
};

struct Vec3 {
    double x = 0;
    double y = 0;
    double z = 0;
};

// x east, y north, yaw in radians counter-clockwise from east.
struct Pose2 {
    double x = 0;
    double y = 0;
    double yaw = 0;
};

struct MeshFile {
    std::filesystem::path file;  // absolute, or relative to the process's directory
};

struct Waypoint {
    std::string name;
    std::string label;  // shown beside the marker; the name when empty
    Pose2 pose;
};

struct Room {
    std::string name;
    std::string label;
    std::string waypoint;  // the waypoint inside it, if any
    Vec2 min;
    Vec2 max;
    std::optional<double> snr_db;  // the room's own loudness to a speaker there; none: quiet
};

// A doorway: a gap of `width` metres in a wall, centred at `center`, the wall
// running along `yaw`. A closed door is drawn as a slab filling the gap.
struct Door {
    std::string name;
    Vec2 center;
    double yaw = 0;
    double width = 0.9;
};

// A named corridor segment; a blocked one is drawn as a barrier across it.
struct Corridor {
    std::string name;
    Vec2 center;
    double yaw = 0;
    double width = 2.0;
};

struct FixedCamera {
    std::string name;
    Vec3 eye;
    Vec3 target;
    double fov_deg = 60;
};

struct SceneDescription {
    std::string name;
    std::string robot_name = "robot";
    std::vector<MeshFile> meshes;
    Vec2 bounds_min{-10, -10};
    Vec2 bounds_max{10, 10};
    std::vector<Waypoint> waypoints;
    std::vector<Room> rooms;
    std::vector<Door> doors;
    std::vector<Corridor> corridors;
    std::vector<FixedCamera> cameras;
};

// Reads the render-relevant part of a world file (assets/worlds/<name>/world.json);
// mesh paths become absolute. Throws std::runtime_error naming the file and
// the field on a missing or mistyped field.
SceneDescription load_scene_description(const std::filesystem::path& world_file);

}  // namespace plansim::render
