#include "server/mission/world.hpp"

#include <fstream>

#include "sim/json/object_reader.hpp"

namespace plansim::mission {
namespace {

using nlohmann::json;

using sim::ObjectReader;

// The file's mission part: world.json also holds sim/'s fields (meshes,
// doors, ...), so the top level takes fields it does not read.
std::optional<std::filesystem::path> model_path(ObjectReader& world, const std::string& key,
                                                const std::filesystem::path& dir) {
    const auto name = world.string(key);
    if (!name) return std::nullopt;
    const std::filesystem::path p = dir / *name;
    if (!std::filesystem::is_regular_file(p)) world.fail(key, "no such file " + p.string());
    return std::filesystem::weakly_canonical(p);
}

void read_controllers(ObjectReader& world, WorldModel& out) {
    const json* c = world.find("controllers");
    if (!c) return;
    if (!c->is_object()) world.fail("controllers", "must be an object from operator name to controller");
    for (const auto& [op, entry] : c->items()) {
        ObjectReader r(entry, "controllers." + op);
        ControllerConfig config;
        config.type = r.required_string("type");
        if (config.type != "symbolic" && config.type != "navigate" && config.type != "speak")
            r.fail("type", "must be symbolic, navigate or speak, not \"" + config.type + "\"");
        config.options = entry;  // the controller's own options, read by its parser
        config.options.erase("type");
        out.controllers[op] = std::move(config);
    }
}

void read_sensing(ObjectReader& world, WorldModel& out) {
    const json* s = world.find("sensing");
    if (!s) return;
    if (!s->is_array()) world.fail("sensing", "must be a list of rules");
    for (size_t i = 0; i < s->size(); ++i) {
        ObjectReader r((*s)[i], "sensing[" + std::to_string(i) + "]");
        SensingRule rule;
        rule.predicate = r.required_string("predicate");
        rule.from = r.required_string("from");
        if (auto t = r.number("tolerance", 1e-9)) rule.tolerance = *t;
        r.finish();
        out.sensing.push_back(rule);
    }
}

void read_waypoints(ObjectReader& world, WorldModel& out) {
    const json* w = world.find("waypoints");
    if (!w) return;
    if (!w->is_array()) world.fail("waypoints", "must be a list");
    for (size_t i = 0; i < w->size(); ++i) {
        ObjectReader r((*w)[i], "waypoints[" + std::to_string(i) + "]");  // sim/ reads the rest
        Waypoint wp;
        wp.name = r.required_string("name");
        wp.label = r.string("label").value_or("");
        const json* pose = r.find("pose");
        if (!pose || !pose->is_array() || pose->size() != 3 || !(*pose)[0].is_number() ||
            !(*pose)[1].is_number() || !(*pose)[2].is_number())
            r.fail("pose", "must be [x, y, yaw]");
        wp.x = (*pose)[0].get<double>();
        wp.y = (*pose)[1].get<double>();
        wp.yaw = (*pose)[2].get<double>();
        out.waypoints.push_back(wp);
    }
}

void read_rooms(ObjectReader& world, WorldModel& out) {
    const json* rooms = world.find("rooms");
    if (!rooms) return;
    if (!rooms->is_array()) world.fail("rooms", "must be a list");
    for (size_t i = 0; i < rooms->size(); ++i) {
        ObjectReader r((*rooms)[i], "rooms[" + std::to_string(i) + "]");  // sim/ reads the rest
        Room room;
        room.name = r.required_string("name");
        room.label = r.string("label").value_or("");
        room.waypoint = r.string("waypoint").value_or("");
        out.rooms.push_back(room);
    }
}

WorldModel read_world(const json& document, const std::filesystem::path& dir) {
    ObjectReader world(document, "");
    WorldModel out;
    out.dir = dir;
    out.name = world.string("name").value_or(dir.filename().string());
    out.domain = model_path(world, "domain", dir);
    out.problem = model_path(world, "problem", dir);
    if (out.domain.has_value() != out.problem.has_value())
        world.fail(out.domain ? "problem" : "domain", "domain and problem come together");
    if (const json* meshes = world.find("meshes")) {
        if (!meshes->is_array()) world.fail("meshes", "must be a list");
        out.simulated = !meshes->empty();
    }
    read_controllers(world, out);
    read_sensing(world, out);
    read_waypoints(world, out);
    read_rooms(world, out);
    return out;
}

}  // namespace

ControllerConfig WorldModel::controller_for(const std::string& op) const {
    if (auto it = controllers.find(op); it != controllers.end()) return it->second;
    if (auto it = controllers.find("*"); it != controllers.end()) return it->second;
    return ControllerConfig{"symbolic", json::object()};
}

WorldModel load_world(const std::filesystem::path& dir) {
    std::ifstream in(dir / "world.json");
    // Named within the worlds folder: a mission's reason never shows the server's paths.
    const std::string name = (dir.filename() / "world.json").string();
    if (!in) throw WorldError(name + ": cannot be read");
    json document;
    try {
        document = json::parse(in);
    } catch (const json::parse_error& e) {
        throw WorldError(name + ": not JSON: " + e.what());
    }
    try {
        return read_world(document, dir);
    } catch (const sim::FieldError& e) {
        throw WorldError(name + ": " + e.what());
    }
}

}  // namespace plansim::mission
