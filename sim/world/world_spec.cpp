#include "sim/world/world_spec.hpp"

#include <cmath>
#include <fstream>
#include <set>
#include <sstream>

#include <nlohmann/json.hpp>

#include "sim/json/object_reader.hpp"

namespace plansim::sim {
namespace {

using nlohmann::json;

// The geometry readers of world.json (poses, boxes, lists of named things)
// over sim's one ObjectReader; a FieldError becomes a WorldFileError naming
// the file in parse_world_spec. world.json is shared with mission/'s and
// render/'s readers, so no object here refuses the fields it does not read.
class Reader {
public:
    Reader(const json& value, std::string path) : fields_(value, std::move(path)) {}

    [[noreturn]] void fail_at(const std::string& path, const std::string& what) const {
        fail_field(path, what);
    }

    std::string field_path(const std::string& key) const { return fields_.path_of(key); }
    bool has(const std::string& key) const { return fields_.has(key); }

    const json& get(const std::string& key) const {
        const json* v = fields_.find(key);
        if (!v) fail_at(field_path(key), "missing");
        return *v;
    }

    std::string string(const std::string& key) const {
        const auto s = fields_.string(key);
        if (!s || s->empty()) fail_at(field_path(key), s ? "expected a non-empty string" : "missing");
        return *s;
    }
    std::string string_or(const std::string& key, const std::string& fallback) const {
        return has(key) ? string(key) : fallback;
    }

    double number(const std::string& key) const {
        const auto d = fields_.number(key);
        if (!d) fail_at(field_path(key), "missing");
        return *d;
    }
    double number_or(const std::string& key, double fallback) const {
        return has(key) ? number(key) : fallback;
    }
    double positive(const std::string& key) const {
        const double v = number(key);
        if (v <= 0) fail_at(field_path(key), "must be positive");
        return v;
    }

    template <std::size_t N>
    std::array<double, N> numbers(const std::string& key) const {
        const json& v = get(key);
        const std::string what = "expected an array of " + std::to_string(N) + " numbers";
        if (!v.is_array() || v.size() != N) fail_at(field_path(key), what);
        std::array<double, N> out{};
        for (std::size_t i = 0; i < N; ++i) {
            if (!v[i].is_number() || !std::isfinite(v[i].get<double>())) fail_at(field_path(key), what);
            out[i] = v[i].get<double>();
        }
        return out;
    }
    Vec2 vec2(const std::string& key) const {
        const auto a = numbers<2>(key);
        return {a[0], a[1]};
    }
    Pose2 pose(const std::string& key) const {
        const auto a = numbers<3>(key);
        return {a[0], a[1], a[2]};
    }

    // Calls `each(Reader, index)` for every element of an array of objects.
    template <typename F>
    void each(const std::string& key, bool required, F&& f) const {
        if (!required && !has(key)) return;
        const json& v = get(key);
        if (!v.is_array()) fail_at(field_path(key), "expected an array");
        for (std::size_t i = 0; i < v.size(); ++i)
            f(Reader(v[i], field_path(key) + "[" + std::to_string(i) + "]"));
    }

private:
    mutable ObjectReader fields_;  // reading marks a field as read, which nothing here asks about
};

std::filesystem::path resolve(const std::filesystem::path& file, const std::string& relative) {
    return (file.parent_path() / relative).lexically_normal();
}

template <typename T>
void require_unique(const Reader& r, const std::string& key, const std::vector<T>& items) {
    std::set<std::string> seen;
    for (std::size_t i = 0; i < items.size(); ++i)
        if (!seen.insert(items[i].name).second)
            r.fail_at(key + "[" + std::to_string(i) + "].name", "duplicate name '" + items[i].name + "'");
}

void read_meshes(const Reader& r, WorldSpec& w) {
    r.each("meshes", true, [&](const Reader& m) {
        MeshSpec spec{resolve(w.file, m.string("file")), m.string_or("role", "static"), {}};
        if (spec.role != "static")
            m.fail_at(m.field_path("role"), "unknown role '" + spec.role + "' (known: static)");
        if (!std::filesystem::is_regular_file(spec.file))
            m.fail_at(m.field_path("file"), "no such file " + spec.file.string());
        if (m.has("walkable")) {
            const json& names = m.get("walkable");
            if (!names.is_array()) m.fail_at(m.field_path("walkable"), "expected an array of node names");
            for (const auto& n : names) {
                if (!n.is_string()) m.fail_at(m.field_path("walkable"), "expected an array of node names");
                spec.walkable.push_back(n.get<std::string>());
            }
        }
        w.meshes.push_back(std::move(spec));
    });
    if (w.meshes.empty()) r.fail_at("meshes", "at least one mesh is needed");
}

void read_places(const Reader& r, WorldSpec& w) {
    r.each("waypoints", true, [&](const Reader& p) {
        w.waypoints.push_back({p.string("name"), p.string_or("label", p.string("name")), p.pose("pose")});
    });
    require_unique(r, "waypoints", w.waypoints);
    r.each("doors", false, [&](const Reader& d) {
        w.doors.push_back({d.string("name"), d.vec2("center"), d.number_or("yaw", 0.0), d.positive("width")});
    });
    require_unique(r, "doors", w.doors);
    std::set<std::string> waypoints, doors;
    for (const auto& p : w.waypoints) waypoints.insert(p.name);
    for (const auto& d : w.doors) doors.insert(d.name);
    r.each("rooms", false, [&](const Reader& m) {
        RoomSpec room{m.string("name"),     m.string_or("label", m.string("name")),
                      m.string("waypoint"), m.string_or("door", ""),
                      m.vec2("min"),        m.vec2("max"),
                      std::nullopt};
        if (!waypoints.count(room.waypoint))
            m.fail_at(m.field_path("waypoint"), "no waypoint '" + room.waypoint + "'");
        if (!room.door.empty() && !doors.count(room.door))
            m.fail_at(m.field_path("door"), "no door '" + room.door + "'");
        if (room.min.x >= room.max.x || room.min.y >= room.max.y)
            m.fail_at(m.field_path("max"), "must exceed min");
        if (m.has("snr_db")) room.snr_db = m.number("snr_db");
        w.rooms.push_back(std::move(room));
    });
    require_unique(r, "rooms", w.rooms);
    r.each("corridors", false, [&](const Reader& c) {
        CorridorSpec corridor{c.string("name"), c.string("from"),        c.string("to"),
                              c.vec2("center"), c.number_or("yaw", 0.0), c.positive("width")};
        if (!waypoints.count(corridor.from))
            c.fail_at(c.field_path("from"), "no waypoint '" + corridor.from + "'");
        if (!waypoints.count(corridor.to)) c.fail_at(c.field_path("to"), "no waypoint '" + corridor.to + "'");
        w.corridors.push_back(std::move(corridor));
    });
    require_unique(r, "corridors", w.corridors);
}

void read_views(const Reader& r, WorldSpec& w) {
    r.each("cameras", false, [&](const Reader& c) {
        CameraSpec cam{c.string("name"), c.numbers<3>("eye"), c.numbers<3>("target"),
                       c.number_or("fov_deg", 60.0)};
        if (cam.fov_deg <= 0 || cam.fov_deg >= 180)
            c.fail_at(c.field_path("fov_deg"), "must lie in (0, 180)");
        w.cameras.push_back(std::move(cam));
    });
    require_unique(r, "cameras", w.cameras);
}

void read_model(const Reader& r, WorldSpec& w) {
    w.domain = resolve(w.file, r.string("domain"));
    w.problem = resolve(w.file, r.string("problem"));
    if (!std::filesystem::is_regular_file(w.domain)) r.fail_at("domain", "no such file " + w.domain.string());
    if (!std::filesystem::is_regular_file(w.problem))
        r.fail_at("problem", "no such file " + w.problem.string());
    if (r.has("controllers")) {
        const json& cs = r.get("controllers");
        if (!cs.is_object()) r.fail_at("controllers", "expected an object: operator -> controller");
        for (const auto& [op, value] : cs.items()) {
            const Reader c(value, "controllers." + op);
            ControllerSpec spec{c.string("type"), c.string_or("message", "")};
            if (spec.type != "navigate" && spec.type != "speak" && spec.type != "symbolic")
                c.fail_at(c.field_path("type"),
                          "unknown controller type '" + spec.type + "' (known: navigate, speak, symbolic)");
            w.controllers[op] = spec;
        }
    }
    r.each("sensing", false, [&](const Reader& s) {
        w.sensing.push_back({s.string("predicate"), s.string("from"), s.number_or("tolerance", 0.3)});
    });
}

WorldSpec read_world(const json& root, const std::filesystem::path& file) {
    const Reader r(root, "");
    WorldSpec w;
    w.file = std::filesystem::absolute(file).lexically_normal();
    w.name = r.string("name");
    w.description = r.string_or("description", "");
    read_meshes(r, w);
    const Reader bounds(r.get("bounds"), "bounds");
    w.bounds_min = bounds.vec2("min");
    w.bounds_max = bounds.vec2("max");
    if (w.bounds_min.x >= w.bounds_max.x || w.bounds_min.y >= w.bounds_max.y)
        bounds.fail_at("bounds.max", "must exceed min");
    const Reader robot(r.get("robot"), "robot");
    w.robot_name = robot.string("name");
    w.robot_start = robot.pose("start");
    read_places(r, w);
    read_views(r, w);
    read_model(r, w);
    return w;
}

}  // namespace

WorldSpec parse_world_spec(std::string_view text, const std::filesystem::path& file) {
    json root;
    try {
        root = json::parse(text);
    } catch (const json::parse_error& e) {
        throw WorldFileError(file.string() + ": not valid JSON: " + e.what());
    }
    try {
        return read_world(root, file);
    } catch (const FieldError& e) {
        throw WorldFileError(file.string() + ": " + e.what());
    }
}

WorldSpec load_world_spec(const std::filesystem::path& file) {
    std::ifstream in(file);
    if (!in) throw WorldFileError(file.string() + ": cannot open the world file");
    std::stringstream text;
    text << in.rdbuf();
    return parse_world_spec(text.str(), file);
}

const WaypointSpec& WorldSpec::waypoint(std::string_view n) const {
    for (const auto& w : waypoints)
        if (w.name == n) return w;
    throw std::out_of_range("world '" + name + "' has no waypoint '" + std::string(n) + "'");
}

const DoorSpec& WorldSpec::door(std::string_view n) const {
    for (const auto& d : doors)
        if (d.name == n) return d;
    throw std::out_of_range("world '" + name + "' has no door '" + std::string(n) + "'");
}

const CorridorSpec& WorldSpec::corridor_between(std::string_view a, std::string_view b) const {
    for (const auto& c : corridors)
        if ((c.from == a && c.to == b) || (c.from == b && c.to == a)) return c;
    throw std::out_of_range("world '" + name + "' has no corridor between '" + std::string(a) + "' and '" +
                            std::string(b) + "'");
}

}  // namespace plansim::sim
