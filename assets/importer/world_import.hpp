// A plansim world folder from a ROS map: the map_server files give the
// walls (occupied cells merged into few boxes, extruded), the floor (the free
// cells) and the unknown cells (low dark blocks: obstacles, drawn apart);
// waypoints come from ROSPlan's waypoints.yaml or are generated the way
// ROSPlan's roadmap server's create_prm does; rooms are optional. The folder
// gets world.glb, world.json, and the exam reminder's distance domain with a
// problem that visits every waypoint, its distances measured on the map.
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "assets/importer/map_file.hpp"

namespace plansim::assets {

struct ImportedWaypoint {
    std::string name;
    double x = 0, y = 0, yaw = 0;  // the map frame (map_server's origin is in it)
};

// ROSPlan's waypoints.yaml (`wp0: [x, y, theta]`, at the top or under one
// namespace, `waypoint_frameid` skipped) or its plain-text form, a
// `wp0[x,y,theta]` a line. Throws MapError naming the file and the line.
std::vector<ImportedWaypoint> read_waypoints(const std::filesystem::path& file);

// create_prm's parameters (rosplan_interface_mapping's roadmap server).
struct PrmOptions {
    int nr_waypoints = 10;
    double min_distance = 1.0;         // between any two waypoints
    double casting_distance = 3.0;     // a new waypoint lies within this of one already placed
    double connecting_distance = 8.0;  // waypoints this close, with a free line between, are connected
    unsigned seed = 1;
};

struct ImportedRoom {
    std::string name, label, waypoint;
    double min_x, min_y, max_x, max_y;
    std::optional<double> snr_db;  // the room's noise for speech there; none: quiet
};

// Rooms as JSON: [{"name", "label"?, "waypoint", "min": [x, y], "max": [x, y], "snr_db"?}].
std::vector<ImportedRoom> read_rooms(const std::filesystem::path& file);

struct ImportOptions {
    std::filesystem::path map_yaml;
    std::optional<std::filesystem::path> waypoints, rooms;
    std::optional<PrmOptions> prm;  // used when there is no waypoints file
    std::string name;               // the world's; the output folder's name when empty
    double wall_height = 1.0;
};

struct ImportSummary {
    int width = 0, height = 0;
    std::size_t wall_boxes = 0, unknown_boxes = 0, floor_tiles = 0, waypoints = 0, connections = 0;
};

// Writes the world folder `out` whole or not at all: it is built beside
// `out` and renamed into place. Throws MapError for bad input (naming the
// file, field or waypoint), std::runtime_error when it cannot write.
ImportSummary import_world(const ImportOptions& options, const std::filesystem::path& out);

}  // namespace plansim::assets
