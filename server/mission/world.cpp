#include "server/mission/world.hpp"

#include <fstream>

namespace plansim::mission {
namespace {

using nlohmann::json;

class Reader {
public:
    explicit Reader(std::filesystem::path file) : file_(std::move(file)) {}
    [[noreturn]] void fail(const std::string& field, const std::string& message) const {
        throw WorldError(file_.string() + ": " + field + ": " + message);
    }
    const std::filesystem::path& file() const { return file_; }

private:
    std::filesystem::path file_;
};

std::string string_field(const Reader& r, const json& j, const std::string& key, const std::string& path) {
    auto it = j.find(key);
    if (it == j.end() || !it->is_string()) r.fail(path + key, "must be a string");
    return it->get<std::string>();
}

std::optional<std::filesystem::path> model_path(const Reader& r, const json& world,
                                                const std::string& key, const std::filesystem::path& dir) {
    if (!world.contains(key)) return std::nullopt;
    const std::filesystem::path p = dir / string_field(r, world, key, "");
    if (!std::filesystem::is_regular_file(p)) r.fail(key, "no such file " + p.string());
    return std::filesystem::weakly_canonical(p);
}

void read_controllers(const Reader& r, const json& world, WorldModel& out) {
    if (!world.contains("controllers")) return;
    const json& c = world["controllers"];
    if (!c.is_object()) r.fail("controllers", "must be an object from operator name to controller");
    for (const auto& [op, entry] : c.items()) {
        const std::string path = "controllers." + op;
        if (!entry.is_object()) r.fail(path, "must be an object such as {\"type\": \"symbolic\"}");
        ControllerConfig config;
        config.type = string_field(r, entry, "type", path + ".");
        if (config.type != "symbolic" && config.type != "navigate" && config.type != "speak")
            r.fail(path + ".type", "must be symbolic, navigate or speak, not \"" + config.type + "\"");
        config.options = entry;
        config.options.erase("type");
        out.controllers[op] = std::move(config);
    }
}

void read_sensing(const Reader& r, const json& world, WorldModel& out) {
    if (!world.contains("sensing")) return;
    const json& s = world["sensing"];
    if (!s.is_array()) r.fail("sensing", "must be a list of rules");
    for (size_t i = 0; i < s.size(); ++i) {
        const std::string path = "sensing[" + std::to_string(i) + "].";
        if (!s[i].is_object()) r.fail(path, "must be an object");
        SensingRule rule;
        rule.predicate = string_field(r, s[i], "predicate", path);
        rule.from = string_field(r, s[i], "from", path);
        if (s[i].contains("tolerance")) {
            if (!s[i]["tolerance"].is_number() || s[i]["tolerance"].get<double>() <= 0)
                r.fail(path + "tolerance", "must be a positive number of metres");
            rule.tolerance = s[i]["tolerance"].get<double>();
        }
        out.sensing.push_back(rule);
    }
}

void read_waypoints(const Reader& r, const json& world, WorldModel& out) {
    if (!world.contains("waypoints")) return;
    const json& w = world["waypoints"];
    if (!w.is_array()) r.fail("waypoints", "must be a list");
    for (size_t i = 0; i < w.size(); ++i) {
        const std::string path = "waypoints[" + std::to_string(i) + "].";
        if (!w[i].is_object()) r.fail(path, "must be an object");
        Waypoint wp;
        wp.name = string_field(r, w[i], "name", path);
        if (w[i].contains("label")) wp.label = string_field(r, w[i], "label", path);
        const json pose = w[i].value("pose", json());
        if (!pose.is_array() || pose.size() != 3 || !pose[0].is_number() || !pose[1].is_number() ||
            !pose[2].is_number())
            r.fail(path + "pose", "must be [x, y, yaw]");
        wp.x = pose[0].get<double>();
        wp.y = pose[1].get<double>();
        wp.yaw = pose[2].get<double>();
        out.waypoints.push_back(wp);
    }
}

}  // namespace

ControllerConfig WorldModel::controller_for(const std::string& op) const {
    if (auto it = controllers.find(op); it != controllers.end()) return it->second;
    if (auto it = controllers.find("*"); it != controllers.end()) return it->second;
    return ControllerConfig{"symbolic", json::object()};
}

WorldModel load_world(const std::filesystem::path& dir) {
    const std::filesystem::path file = dir / "world.json";
    const Reader r(file);
    std::ifstream in(file);
    if (!in) throw WorldError(file.string() + ": cannot be read");
    json world;
    try {
        world = json::parse(in);
    } catch (const json::parse_error& e) {
        throw WorldError(file.string() + ": not JSON: " + e.what());
    }
    if (!world.is_object()) r.fail("(world)", "must be a JSON object");
    WorldModel out;
    out.dir = dir;
    out.name = world.contains("name") ? string_field(r, world, "name", "") : dir.filename().string();
    out.domain = model_path(r, world, "domain", dir);
    out.problem = model_path(r, world, "problem", dir);
    if (out.domain.has_value() != out.problem.has_value())
        r.fail(out.domain ? "problem" : "domain", "domain and problem come together");
    if (world.contains("meshes")) {
        if (!world["meshes"].is_array()) r.fail("meshes", "must be a list");
        out.simulated = !world["meshes"].empty();
    }
    read_controllers(r, world, out);
    read_sensing(r, world, out);
    read_waypoints(r, world, out);
    return out;
}

}  // namespace plansim::mission
