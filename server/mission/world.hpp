// The part of a world file (assets/worlds/<name>/world.json, owned by sim/'s
// loader) that the loop itself needs: the PDDL model, which controller runs
// each operator, the sensing rules and the waypoints. A plain reader, so that
// purely symbolic worlds (any PDDL domain, no physics) need nothing of sim/.
#pragma once

#include <filesystem>
#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace plansim::mission {

// "path/world.json: controllers.goto_waypoint.type: must be a string".
class WorldError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

struct ControllerConfig {
    std::string type;                                   // symbolic | navigate | speak
    nlohmann::json options = nlohmann::json::object();  // the rest of the entry
};

// Passive sensing: keep `predicate` true to the simulation, read from `from`.
struct SensingRule {
    std::string predicate;
    std::string from;
    double tolerance = 0.3;
};

struct Waypoint {
    std::string name, label;
    double x = 0, y = 0, yaw = 0;
};

// A room of the world: a label people say and the waypoint inside it.
struct Room {
    std::string name, label, waypoint;
};

struct WorldModel {
    std::string name;
    std::filesystem::path dir;
    std::optional<std::filesystem::path> domain, problem;  // absolute
    std::map<std::string, ControllerConfig> controllers;   // by operator; "*" for the rest
    std::vector<SensingRule> sensing;
    std::vector<Waypoint> waypoints;
    std::vector<Room> rooms;
    bool simulated = false;  // the world has physical geometry (meshes)

    // The controller configured for `op`, else "*", else symbolic.
    ControllerConfig controller_for(const std::string& op) const;
};

// Reads `dir`/world.json; throws WorldError naming the file and field.
WorldModel load_world(const std::filesystem::path& dir);

}  // namespace plansim::mission
