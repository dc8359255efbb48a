// The world file (assets/worlds/<name>/world.json): what a simulated world is
// made of, as plain data. load_world_spec validates the whole file and throws
// WorldFileError naming the file and the field ("waypoints[2].pose").
#pragma once

#include <array>
#include <filesystem>
#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace plansim::sim {

struct Vec2 {
    double x = 0, y = 0;
};

// A pose on the floor: metres, radians, x east, y north, yaw from x.
struct Pose2 {
    double x = 0, y = 0, yaw = 0;
};

struct MeshSpec {
    std::filesystem::path file;         // absolute
    std::string role;                   // "static": collides and is mapped
    std::vector<std::string> walkable;  // node names that are floor, not obstacles
};

struct WaypointSpec {
    std::string name, label;
    Pose2 pose;
};

struct DoorSpec {
    std::string name;
    Vec2 center;
    double yaw = 0;  // 0: the doorway lies in a wall along x
    double width = 0;
};

struct RoomSpec {
    std::string name, label, waypoint, door;
    Vec2 min, max;
    std::optional<double> snr_db;  // how loud the room is to a speaker there; none: quiet
};

// A named stretch of corridor between two waypoints' routes, which a
// block_path fault closes with a barrier across it.
struct CorridorSpec {
    std::string name, from, to;
    Vec2 center;
    double yaw = 0;  // the direction the corridor runs in
    double width = 0;
};

struct CameraSpec {
    std::string name;
    std::array<double, 3> eye{}, target{};
    double fov_deg = 60;
};

struct ControllerSpec {
    std::string type;     // navigate, speak, symbolic
    std::string message;  // speak only
};

struct SensingSpec {
    std::string predicate, from;
    double tolerance = 0;
};

struct WorldSpec {
    std::filesystem::path file;  // the world file itself, absolute
    std::string name, description;
    std::vector<MeshSpec> meshes;
    Vec2 bounds_min, bounds_max;
    std::string robot_name;
    Pose2 robot_start;
    std::vector<WaypointSpec> waypoints;
    std::vector<RoomSpec> rooms;
    std::vector<DoorSpec> doors;
    std::vector<CorridorSpec> corridors;
    std::vector<CameraSpec> cameras;
    std::filesystem::path domain, problem;              // absolute
    std::map<std::string, ControllerSpec> controllers;  // operator name or "*"
    std::vector<SensingSpec> sensing;

    // Each throws std::out_of_range naming what was asked for.
    const WaypointSpec& waypoint(std::string_view name) const;
    const DoorSpec& door(std::string_view name) const;
    const CorridorSpec& corridor_between(std::string_view a, std::string_view b) const;
};

class WorldFileError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

// Reads and validates a world file; relative paths inside are resolved
// against the file's folder.
WorldSpec load_world_spec(const std::filesystem::path& file);

// The same from text already read; `file` names it in errors and anchors paths.
WorldSpec parse_world_spec(std::string_view text, const std::filesystem::path& file);

}  // namespace plansim::sim
