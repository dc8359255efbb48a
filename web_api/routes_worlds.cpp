// The worlds a mission may run in: the built-in ones and those uploaded as
// ROS maps (POST /worlds imports them with assets/importer into
// <data>/worlds/<name>/, DELETE /worlds/{world} removes an uploaded one).
#include <atomic>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <optional>
#include <regex>

#include "assets/importer/world_import.hpp"
#include "server/mission_manager.hpp"
#include "server/world_catalog.hpp"
#include "sim/json/object_reader.hpp"
#include "web_api/error.hpp"
#include "web_api/request_json.hpp"
#include "web_api/routes.hpp"

namespace plansim::web_api {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

std::shared_ptr<const server::WorldEntry> world_named(RouteContext& ctx, const std::string& name) {
    auto w = ctx.worlds.find(name);
    if (!w) throw ApiError::not_found("world '" + name + "'");
    return w;
}

// RFC 4648 base64 (padding optional, whitespace skipped); 400 naming the field otherwise.
std::string base64_decode(const std::string& text, const std::string& field) {
    static const std::string alphabet = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    std::string out;
    unsigned buffer = 0;
    int bits = 0;
    for (char c : text) {
        if (c == '=') break;
        if (std::isspace(static_cast<unsigned char>(c))) continue;
        const std::size_t v = alphabet.find(c);
        if (v == std::string::npos)
            throw ApiError(400, "invalid_field", field + ": not base64 (a '" + std::string(1, c) + "')",
                           {{"field", field}});
        buffer = (buffer << 6) | unsigned(v);
        bits += 6;
        if (bits >= 8) {
            bits -= 8;
            out.push_back(char((buffer >> bits) & 0xff));
        }
    }
    return out;
}

// An upload: {"name", "map_yaml" (map_server's YAML, as text), "image_base64"
// (the image it names), "waypoints_yaml"?, "rooms"?, "prm"?: {"nr_waypoints",
// "min_distance", "casting_distance", "connecting_distance", "seed"}, "wall_height"?}.
struct Upload {
    std::string name, map_yaml, image, waypoints_yaml;
    std::optional<json> rooms;
    std::optional<assets::PrmOptions> prm;
    double wall_height = 1.0;
};

Upload read_upload(const json& body, std::size_t max_bytes) {
    sim::ObjectReader fields(body, "");
    Upload u;
    u.name = bounded_string(fields, "name", 64);
    if (!std::regex_match(u.name, std::regex("[A-Za-z][A-Za-z0-9_-]*")))
        throw ApiError(400, "invalid_field", "name: a letter, then letters, digits, - or _",
                       {{"field", "name"}});
    u.map_yaml = bounded_string(fields, "map_yaml", 1 << 16);
    u.image = base64_decode(bounded_string(fields, "image_base64", max_bytes), "image_base64");
    if (fields.has("waypoints_yaml")) u.waypoints_yaml = bounded_string(fields, "waypoints_yaml", 1 << 20);
    if (const json* rooms = fields.find("rooms")) u.rooms = *rooms;
    if (const json* prm_body = fields.find("prm")) {
        sim::ObjectReader prm(*prm_body, "prm");
        assets::PrmOptions o;
        o.nr_waypoints = int(prm.integer("nr_waypoints", 1, 1000).value_or(o.nr_waypoints));
        o.min_distance = prm.number("min_distance", 0, 1e4).value_or(o.min_distance);
        o.casting_distance = prm.number("casting_distance", 0, 1e4).value_or(o.casting_distance);
        o.connecting_distance = prm.number("connecting_distance", 0, 1e4).value_or(o.connecting_distance);
        o.seed = unsigned(prm.integer("seed", 0, 4294967295ll).value_or(o.seed));
        prm.finish();
        u.prm = o;
    }
    u.wall_height = fields.number("wall_height", 0.1, 20).value_or(u.wall_height);
    fields.finish();
    if (u.waypoints_yaml.empty() && !u.prm)
        throw ApiError(400, "invalid_field", "waypoints_yaml or prm: a world needs its waypoints",
                       {{"field", "waypoints_yaml"}});
    return u;
}

// The field of an upload a MapError is about: its message starts with the
// file it read (map.yaml, the image, waypoints.yaml, rooms.json) or names a
// waypoint or room.
std::string field_of(const std::string& message, const std::string& image_file) {
    if (message.rfind("map.yaml", 0) == 0) return "map_yaml";
    if (message.rfind(image_file, 0) == 0) return "image_base64";
    if (message.rfind("rooms.json", 0) == 0 || message.rfind("room ", 0) == 0) return "rooms";
    if (message.rfind("the map has", 0) == 0) return "prm";
    return "waypoints_yaml";
}

// The image's file name, as map_server's reader takes it from the YAML
// written at `yaml`: a bare name, since the upload is one folder.
std::string image_file_of(const fs::path& yaml) {
    fs::path image;
    try {
        image = assets::read_map_yaml(yaml).image;
    } catch (const assets::MapError& e) {
        throw ApiError(422, "invalid_map", e.what(), {{"field", "map_yaml"}});
    }
    const std::string name = image.filename().string();
    if (image.parent_path() != yaml.parent_path() || name == ".." || name == ".")
        throw ApiError(422, "invalid_map",
                       "map.yaml: image: must be a file name, not a path ('" +
                           image.lexically_relative(yaml.parent_path()).string() + "')",
                       {{"field", "map_yaml"}});
    return name;
}

json import_upload(RouteContext& ctx, const Upload& u) {
    const fs::path uploads = ctx.worlds.uploads();
    if (uploads.empty()) throw ApiError(409, "conflict", "this server takes no uploaded worlds");
    if (ctx.worlds.find(u.name))
        throw ApiError::conflict("a world named '" + u.name +
                                 "' exists; DELETE it first (built-in ones stay)");
    // The files land in a folder of their own, removed whatever happens.
    fs::create_directories(uploads);
    const fs::path inbox = uploads / (".upload-" + u.name);
    fs::remove_all(inbox);
    fs::create_directories(inbox);
    struct Cleanup {
        fs::path dir;
        ~Cleanup() { fs::remove_all(dir); }
    } cleanup{inbox};
    std::ofstream(inbox / "map.yaml") << u.map_yaml;
    const std::string image_file = image_file_of(inbox / "map.yaml");
    std::ofstream(inbox / image_file, std::ios::binary) << u.image;
    assets::ImportOptions o;
    o.map_yaml = inbox / "map.yaml";
    o.name = u.name;
    o.wall_height = u.wall_height;
    o.prm = u.prm;
    if (!u.waypoints_yaml.empty()) {
        std::ofstream(inbox / "waypoints.yaml") << u.waypoints_yaml;
        o.waypoints = inbox / "waypoints.yaml";
    }
    if (u.rooms) {
        std::ofstream(inbox / "rooms.json") << u.rooms->dump();
        o.rooms = inbox / "rooms.json";
    }
    try {
        const assets::ImportSummary s = assets::import_world(o, uploads / u.name);
        auto entry = ctx.worlds.add_uploaded(u.name);
        json out = server::WorldCatalog::summary(*entry);
        out["import"] = {{"cells", {s.width, s.height}},
                         {"wall_boxes", s.wall_boxes},
                         {"unknown_boxes", s.unknown_boxes},
                         {"connections", s.connections}};
        return out;
    } catch (const assets::MapError& e) {
        throw ApiError(422, "invalid_map", e.what(), {{"field", field_of(e.what(), image_file)}});
    }
}

}  // namespace

void add_world_routes(Router& router, RouteContext& ctx) {
    router.get("/worlds", [&ctx](const httplib::Request&, httplib::Response& res) {
        json list = json::array();
        for (const auto& w : ctx.worlds.all()) {
            json summary = server::WorldCatalog::summary(*w);
            summary["uploaded"] = ctx.worlds.uploaded(w->name);
            list.push_back(summary);
        }
        send_json(res, 200, {{"worlds", list}});
    });
    router.post("/worlds", [&ctx](const httplib::Request& req, httplib::Response& res) {
        static std::mutex one_import_at_a_time;  // two uploads of one name must not interleave
        const Upload upload = read_upload(json_body(req), ctx.options.max_body_bytes);
        std::lock_guard lock(one_import_at_a_time);
        json created = import_upload(ctx, upload);
        res.set_header("Location", created["url"].get<std::string>());
        send_json(res, 201, created);
    });
    router.get(R"(/worlds/([^/]+))", [&ctx](const httplib::Request& req, httplib::Response& res) {
        send_json(res, 200, server::WorldCatalog::details(*world_named(ctx, req.matches[1])));
    });
    router.del(R"(/worlds/([^/]+))", [&ctx](const httplib::Request& req, httplib::Response& res) {
        const auto w = world_named(ctx, req.matches[1]);
        if (!ctx.worlds.uploaded(w->name))
            throw ApiError::conflict("world '" + w->name +
                                     "' is built in: only uploaded worlds can be deleted");
        if (ctx.missions.uses_world(w->name))
            throw ApiError::conflict("world '" + w->name +
                                     "' has queued or running missions; cancel them first");
        ctx.worlds.remove(w->name);
        ctx.missions.forget_world(w->name);
        ctx.maps.forget(w->name);
        fs::remove_all(w->folder);
        send_json(res, 200, {{"deleted", w->name}});
    });
    router.get(R"(/worlds/([^/]+)/map\.png)", [&ctx](const httplib::Request& req, httplib::Response& res) {
        const auto w = world_named(ctx, req.matches[1]);
        std::string png;
        try {
            png = ctx.maps.png(*w);
        } catch (const std::exception& e) {
            throw ApiError(404, "not_found", "no map of world '" + w->name + "': " + e.what());
        }
        res.set_content(png, "image/png");
    });
}

}  // namespace plansim::web_api
