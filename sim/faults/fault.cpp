#include "sim/faults/fault.hpp"

#include <algorithm>
#include <array>
#include <cmath>

namespace plansim::sim {
namespace {

using nlohmann::json;

constexpr std::array kTypes = {FaultType::obstacle, FaultType::close_door, FaultType::block_path,
                               FaultType::clear,    FaultType::kidnap,     FaultType::motor,
                               FaultType::noise};

std::string type_names() {
    std::string out;
    for (FaultType t : kTypes) out += (out.empty() ? "" : ", ") + std::string(to_string(t));
    return out;
}

[[noreturn]] void fail(const std::string& field, const std::string& what) { throw FaultError(field, what); }

FaultType type_of(ObjectReader& r) {
    const std::string name = r.required_string("type");
    for (FaultType t : kTypes)
        if (to_string(t) == name) return t;
    fail(r.path_of("type"), "must be one of " + type_names() + ", not \"" + name + "\"");
}

std::string name(ObjectReader& r, const std::string& key) {
    auto s = r.string(key);
    if (!s || s->empty()) fail(r.path_of(key), s ? "must not be empty" : "is required");
    return *s;
}

Pose2 pose(const json& p, const std::string& field) {
    const std::string what = "must be [x, y] or [x, y, yaw]";
    if (!p.is_array() || (p.size() != 2 && p.size() != 3)) fail(field, what);
    for (const auto& n : p)
        if (!n.is_number() || !std::isfinite(n.get<double>())) fail(field, what);
    return {p[0].get<double>(), p[1].get<double>(), p.size() == 3 ? p[2].get<double>() : 0.0};
}

void read_obstacle(ObjectReader& r, FaultSpec& f) {
    const json* p = r.find("pose");
    if (!p) fail(r.path_of("pose"), "is required");
    f.pose = pose(*p, r.path_of("pose"));
    const json* s = r.find("size");
    if (!s) return;
    const std::string what = "must be [length, width] or [length, width, height], each positive";
    if (!s->is_array() || s->size() < 2 || s->size() > 3) fail(r.path_of("size"), what);
    for (const auto& n : *s)
        if (!n.is_number() || !(n.get<double>() > 0) || !std::isfinite(n.get<double>()))
            fail(r.path_of("size"), what);
    f.length = (*s)[0].get<double>();
    f.width = (*s)[1].get<double>();
    if (s->size() == 3) f.height = (*s)[2].get<double>();
}

void read_kidnap(ObjectReader& r, FaultSpec& f) {
    const json* to = r.find("to");
    if (!to) fail(r.path_of("to"), "is required: a waypoint name or [x, y, yaw]");
    if (to->is_string())
        f.waypoint = name(r, "to");
    else
        f.pose = pose(*to, r.path_of("to"));
}

void read_noise(ObjectReader& r, FaultSpec& f) {
    if (r.has("room"))
        f.room = name(r, "room");
    else if (r.has("waypoint"))
        f.waypoint = name(r, "waypoint");
    else
        fail(r.path_of("waypoint"), "a noise fault names a waypoint or a room");
    const auto snr = r.number("snr_db", -100, 100);
    if (!snr) fail(r.path_of("snr_db"), "is required: speech over noise, in dB");
    f.snr_db = *snr;
}

void read_fields(ObjectReader& r, FaultSpec& f) {
    switch (f.type) {
        case FaultType::obstacle: return read_obstacle(r, f);
        case FaultType::close_door: f.door = name(r, "door"); return;
        case FaultType::block_path:
            f.from = name(r, "from");
            f.to = name(r, "to");
            return;
        case FaultType::clear: f.target = name(r, r.has("fault") ? "fault" : "target"); return;
        case FaultType::kidnap: return read_kidnap(r, f);
        case FaultType::motor:
            f.wheel = name(r, "wheel");
            if (f.wheel != "left" && f.wheel != "right")
                fail(r.path_of("wheel"), "must be \"left\" or \"right\"");
            f.factor = r.number("factor", 0, 1).value_or(-1);
            if (f.factor < 0) fail(r.path_of("factor"), "is required: the share of speed left, in [0, 1]");
            return;
        case FaultType::noise: return read_noise(r, f);
    }
}

json pose_json(Pose2 p) { return json::array({p.x, p.y, p.yaw}); }

std::string field_path(const std::string& where, const std::string& key) {
    return where.empty() ? key : where + "." + key;
}

}  // namespace

FaultSpec parse_fault(const json& value, const std::string& where) try {
    ObjectReader r(value, where);
    FaultSpec f;
    f.type = type_of(r);
    if (r.has("id")) f.id = name(r, "id");
    f.at = r.number("at", 0, 1e9);
    read_fields(r, f);
    r.finish();
    return f;
} catch (const FaultError&) {
    throw;
} catch (const FieldError& e) {  // the reader's own errors are a fault's errors here
    throw FaultError(e.field(), e.message());
}

json to_json(const FaultSpec& f) {
    json j = {{"type", to_string(f.type)}};
    if (!f.id.empty()) j["id"] = f.id;
    if (f.at) j["at"] = *f.at;
    switch (f.type) {
        case FaultType::obstacle:
            j["pose"] = pose_json(f.pose);
            j["size"] = {f.length, f.width, f.height};
            break;
        case FaultType::close_door: j["door"] = f.door; break;
        case FaultType::block_path:
            j["from"] = f.from;
            j["to"] = f.to;
            break;
        case FaultType::clear: j["fault"] = f.target; break;
        case FaultType::kidnap: j["to"] = f.waypoint.empty() ? pose_json(f.pose) : json(f.waypoint); break;
        case FaultType::motor:
            j["wheel"] = f.wheel;
            j["factor"] = f.factor;
            break;
        case FaultType::noise:
            j[f.room.empty() ? "waypoint" : "room"] = f.room.empty() ? f.waypoint : f.room;
            j["snr_db"] = f.snr_db;
            break;
    }
    return j;
}

void check_fault(const FaultSpec& f, const WorldSpec& world, const std::string& where) {
    const auto field = [&](const std::string& key) { return field_path(where, key); };
    const auto has_waypoint = [&](const std::string& wp) {
        return std::any_of(world.waypoints.begin(), world.waypoints.end(),
                           [&](const auto& w) { return w.name == wp; });
    };
    const auto require_waypoint = [&](const std::string& wp, const std::string& key) {
        if (!has_waypoint(wp)) fail(field(key), "world " + world.name + " has no waypoint " + wp);
    };
    switch (f.type) {
        case FaultType::close_door:
            if (std::none_of(world.doors.begin(), world.doors.end(),
                             [&](const auto& d) { return d.name == f.door; }))
                fail(field("door"), "world " + world.name + " has no door " + f.door);
            return;
        case FaultType::block_path:
            require_waypoint(f.from, "from");
            require_waypoint(f.to, "to");
            try {
                world.corridor_between(f.from, f.to);
            } catch (const std::out_of_range&) {
                fail(field("to"),
                     "world " + world.name + " has no corridor between " + f.from + " and " + f.to);
            }
            return;
        case FaultType::kidnap:
            if (!f.waypoint.empty()) require_waypoint(f.waypoint, "to");
            return;
        case FaultType::noise:
            if (f.room.empty()) return require_waypoint(f.waypoint, "waypoint");
            noisy_waypoint(f, world, where);  // throws for a room the world lacks
            return;
        case FaultType::obstacle:
        case FaultType::clear:
        case FaultType::motor: return;
    }
}

const std::string& noisy_waypoint(const FaultSpec& noise, const WorldSpec& world, const std::string& where) {
    if (noise.room.empty()) return noise.waypoint;
    for (const RoomSpec& r : world.rooms)
        if (r.name == noise.room) return r.waypoint;
    fail(field_path(where, "room"), "world " + world.name + " has no room " + noise.room);
}

namespace faults {

namespace {
FaultSpec of(FaultType type) {
    FaultSpec f;
    f.type = type;
    return f;
}
}  // namespace

FaultSpec obstacle(Pose2 pose, double length, double width, double height) {
    FaultSpec f = of(FaultType::obstacle);
    f.pose = pose;
    f.length = length;
    f.width = width;
    f.height = height;
    return f;
}
FaultSpec close_door(std::string door) {
    FaultSpec f = of(FaultType::close_door);
    f.door = std::move(door);
    return f;
}
FaultSpec block_path(std::string from, std::string to) {
    FaultSpec f = of(FaultType::block_path);
    f.from = std::move(from);
    f.to = std::move(to);
    return f;
}
FaultSpec clear(std::string fault_id) {
    FaultSpec f = of(FaultType::clear);
    f.target = std::move(fault_id);
    return f;
}
FaultSpec kidnap(std::string waypoint) {
    FaultSpec f = of(FaultType::kidnap);
    f.waypoint = std::move(waypoint);
    return f;
}
FaultSpec kidnap(Pose2 to) {
    FaultSpec f = of(FaultType::kidnap);
    f.pose = to;
    return f;
}
FaultSpec motor(std::string wheel, double factor) {
    FaultSpec f = of(FaultType::motor);
    f.wheel = std::move(wheel);
    f.factor = factor;
    return f;
}
FaultSpec noise(std::string waypoint, double snr_db) {
    FaultSpec f = of(FaultType::noise);
    f.waypoint = std::move(waypoint);
    f.snr_db = snr_db;
    return f;
}
FaultSpec scheduled_at(double time, FaultSpec fault) {
    fault.at = time;
    return fault;
}

}  // namespace faults

std::string_view to_string(FaultType type) {
    switch (type) {
        case FaultType::obstacle: return "obstacle";
        case FaultType::close_door: return "close_door";
        case FaultType::block_path: return "block_path";
        case FaultType::clear: return "clear";
        case FaultType::kidnap: return "kidnap";
        case FaultType::motor: return "motor";
        case FaultType::noise: return "noise";
    }
    return "?";
}

}  // namespace plansim::sim
