#include "render/scene_description.hpp"

#include <fstream>
#include <stdexcept>

#include <nlohmann/json.hpp>

namespace plansim::render {
namespace {

using nlohmann::json;

// Every error names the file and the JSON path of the field, e.g.
// "world.json: waypoints[2].pose: expected an array of 3 numbers".
class Reader {
public:
    explicit Reader(std::filesystem::path file) : file_(std::move(file)) {}

    [[noreturn]] void fail(const std::string& where, const std::string& what) const {
        throw std::runtime_error(file_.string() + ": " + where + ": " + what);
    }

    const json& field(const json& object, const std::string& where, const char* key) const {
        if (!object.is_object()) fail(where, "expected an object");
        auto it = object.find(key);
        if (it == object.end()) fail(join(where, key), "missing");
        return *it;
    }

    const json* optional(const json& object, const char* key) const {
        auto it = object.find(key);
        return it == object.end() ? nullptr : &*it;
    }

    std::string string(const json& value, const std::string& where) const {
        if (!value.is_string()) fail(where, "expected a string");
        return value.get<std::string>();
    }

    double number(const json& value, const std::string& where) const {
        if (!value.is_number()) fail(where, "expected a number");
        return value.get<double>();
    }

    std::vector<double> numbers(const json& value, const std::string& where, std::size_t n) const {
        if (!value.is_array() || value.size() != n)
            fail(where, "expected an array of " + std::to_string(n) + " numbers");
        std::vector<double> out;
        for (std::size_t i = 0; i < n; ++i)
            out.push_back(number(value[i], where + "[" + std::to_string(i) + "]"));
        return out;
    }

    Vec2 vec2(const json& value, const std::string& where) const {
        auto v = numbers(value, where, 2);
        return {v[0], v[1]};
    }

    Vec3 vec3(const json& value, const std::string& where) const {
        auto v = numbers(value, where, 3);
        return {v[0], v[1], v[2]};
    }

    const json& array(const json& value, const std::string& where) const {
        if (!value.is_array()) fail(where, "expected an array");
        return value;
    }

    static std::string join(const std::string& where, const char* key) {
        return where.empty() ? std::string(key) : where + "." + key;
    }
    static std::string index(const char* key, std::size_t i) {
        return std::string(key) + "[" + std::to_string(i) + "]";
    }

private:
    std::filesystem::path file_;
};

template <class T, class Parse>
std::vector<T> read_list(const Reader& r, const json& root, const char* key, bool required, Parse parse) {
    const json* list = required ? &r.field(root, "", key) : r.optional(root, key);
    std::vector<T> out;
    if (!list) return out;
    r.array(*list, key);
    for (std::size_t i = 0; i < list->size(); ++i) out.push_back(parse((*list)[i], Reader::index(key, i)));
    return out;
}

}  // namespace

SceneDescription load_scene_description(const std::filesystem::path& world_file) {
    std::ifstream in(world_file);
    if (!in) throw std::runtime_error(world_file.string() + ": cannot open");
    json root;
    try {
        root = json::parse(in);
    } catch (const json::parse_error& e) {
        throw std::runtime_error(world_file.string() + ": not valid JSON: " + e.what());
    }
    const Reader r(world_file);
    const auto folder = std::filesystem::absolute(world_file).parent_path();

    SceneDescription scene;
    scene.name = r.string(r.field(root, "", "name"), "name");
    const json& bounds = r.field(root, "", "bounds");
    scene.bounds_min = r.vec2(r.field(bounds, "bounds", "min"), "bounds.min");
    scene.bounds_max = r.vec2(r.field(bounds, "bounds", "max"), "bounds.max");
    if (scene.bounds_min.x >= scene.bounds_max.x || scene.bounds_min.y >= scene.bounds_max.y)
        r.fail("bounds", "min must be below max on both axes");

    if (const json* robot = r.optional(root, "robot"))
        scene.robot_name = r.string(r.field(*robot, "robot", "name"), "robot.name");
    scene.meshes = read_list<MeshFile>(r, root, "meshes", false, [&](const json& m, const std::string& at) {
        auto file = folder / r.string(r.field(m, at, "file"), at + ".file");
        if (!std::filesystem::exists(file)) r.fail(at + ".file", "no such file: " + file.string());
        return MeshFile{file.lexically_normal()};
    });
    scene.waypoints =
        read_list<Waypoint>(r, root, "waypoints", true, [&](const json& w, const std::string& at) {
            Waypoint wp;
            wp.name = r.string(r.field(w, at, "name"), at + ".name");
            auto pose = r.numbers(r.field(w, at, "pose"), at + ".pose", 3);
            wp.pose = {pose[0], pose[1], pose[2]};
            const json* label = r.optional(w, "label");
            wp.label = label ? r.string(*label, at + ".label") : wp.name;
            return wp;
        });
    scene.rooms = read_list<Room>(r, root, "rooms", false, [&](const json& j, const std::string& at) {
        Room room;
        room.name = r.string(r.field(j, at, "name"), at + ".name");
        const json* label = r.optional(j, "label");
        room.label = label ? r.string(*label, at + ".label") : room.name;
        if (const json* waypoint = r.optional(j, "waypoint"))
            room.waypoint = r.string(*waypoint, at + ".waypoint");
        room.min = r.vec2(r.field(j, at, "min"), at + ".min");
        room.max = r.vec2(r.field(j, at, "max"), at + ".max");
        if (const json* snr = r.optional(j, "snr_db")) room.snr_db = r.number(*snr, at + ".snr_db");
        return room;
    });
    scene.doors = read_list<Door>(r, root, "doors", false, [&](const json& j, const std::string& at) {
        Door door;
        door.name = r.string(r.field(j, at, "name"), at + ".name");
        door.center = r.vec2(r.field(j, at, "center"), at + ".center");
        if (const json* yaw = r.optional(j, "yaw")) door.yaw = r.number(*yaw, at + ".yaw");
        if (const json* width = r.optional(j, "width")) door.width = r.number(*width, at + ".width");
        return door;
    });
    scene.corridors =
        read_list<Corridor>(r, root, "corridors", false, [&](const json& j, const std::string& at) {
            Corridor corridor;
            corridor.name = r.string(r.field(j, at, "name"), at + ".name");
            corridor.center = r.vec2(r.field(j, at, "center"), at + ".center");
            if (const json* yaw = r.optional(j, "yaw")) corridor.yaw = r.number(*yaw, at + ".yaw");
            if (const json* width = r.optional(j, "width")) corridor.width = r.number(*width, at + ".width");
            return corridor;
        });
    scene.cameras =
        read_list<FixedCamera>(r, root, "cameras", false, [&](const json& j, const std::string& at) {
            FixedCamera camera;
            camera.name = r.string(r.field(j, at, "name"), at + ".name");
            camera.eye = r.vec3(r.field(j, at, "eye"), at + ".eye");
            camera.target = r.vec3(r.field(j, at, "target"), at + ".target");
            if (const json* fov = r.optional(j, "fov_deg")) camera.fov_deg = r.number(*fov, at + ".fov_deg");
            if (!(camera.fov_deg > 1 && camera.fov_deg < 179))
                r.fail(at + ".fov_deg", "must be between 1 and 179 degrees");
            if (camera.eye.x == camera.target.x && camera.eye.y == camera.target.y &&
                camera.eye.z == camera.target.z)
                r.fail(at, "eye and target are the same point");
            return camera;
        });
    return scene;
}

}  // namespace plansim::render
