// Writes assets/worlds/campus/{campus.glb,world.json} from the layout below.
// The building is described as free-space rectangles (lobby, corridors,
// rooms) that overlap where they open into each other; every rectangle edge
// that does not lie inside another rectangle becomes a wall, minus the door
// gaps. One layout feeds both the meshes and the world file, so the two
// cannot drift apart. Run: plansim-make-campus --out assets/worlds/campus
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <numbers>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "assets/generator/exam_reminder.hpp"
#include "assets/generator/scene_export.hpp"

namespace {

using plansim::assets::Box;
using plansim::assets::FloorRect;
using plansim::assets::Part;

constexpr double wall_height = 2.5;
constexpr double wall_thickness = 0.2;
constexpr double half_pi = std::numbers::pi / 2;

struct Rect {
    std::string name;
    double x0, y0, x1, y1;
};

struct Door {
    std::string name;
    double x, y;
    double yaw;  // 0: the door lies in a wall running along x
    double width;
};

struct Waypoint {
    std::string name, label;
    double x, y, yaw;
};

struct Room {
    std::string name, label, waypoint, door;
    Rect area;
    std::vector<Box> furniture;
};

struct Corridor {
    std::string name, from, to;
    double x, y, yaw, width;
};

struct Layout {
    std::vector<Rect> open_areas;  // lobby, corridors, connectors (rooms are added from rooms)
    std::vector<Room> rooms;
    std::vector<Door> doors;
    std::vector<Box> lobby_furniture;
    std::vector<Waypoint> waypoints;
    std::vector<Corridor> corridors;
};

// The campus: a ring of corridors (north, east, south, and a connector from
// the lobby down to the south corridor), so every corridor segment but the
// room doors can be driven around. Waypoint coordinates are those of
// pddl/exam_reminder/problem_distance.pddl.
Layout campus() {
    Layout l;
    l.open_areas = {
        {"lobby", -4, -3, 4, 3},
        {"north_corridor", 3, 1, 25, 3},
        {"east_corridor", 23, -7, 25, 3},
        {"south_corridor", -7, -7, 25, -5},
        {"lobby_connector", -1, -6, 1, -2},
    };
    auto desk = [](double x, double y) { return Box{x, y, 1.2, 0.6, 0.75}; };
    auto desk_ns = [](double x, double y) { return Box{x, y, 0.6, 1.2, 0.75}; };
    auto cabinet = [](double x, double y) { return Box{x, y, 0.6, 0.8, 1.8}; };
    // One room at a time: GCC 12 misreads a braced list of these as uninitialised.
    auto room = [&](int n, Rect area, std::vector<Box> furniture) {
        const std::string id = std::to_string(n);
        area.name = "room" + id;
        l.rooms.push_back(
            Room{area.name, "Exam room " + id, "wp" + id, "door" + id, area, std::move(furniture)});
    };
    room(1, {"", 5, 3, 11, 9}, {desk(6.5, 7.5), desk(9.5, 7.5), cabinet(10.4, 4.2)});
    room(2, {"", 17, 3, 23, 9}, {desk(18.5, 7.5), desk(21.5, 7.5), cabinet(22.4, 4.2)});
    room(3, {"", 25, -7, 31, -1}, {desk_ns(29.5, -2.5), desk_ns(29.5, -5.5), Box{26.2, -1.6, 0.8, 0.6, 1.8}});
    room(4, {"", 11, -13, 17, -7}, {desk(12.5, -11.5), desk(15.5, -11.5), cabinet(16.4, -8.2)});
    room(5, {"", -9, -13, -3, -7}, {desk(-7.5, -11.0), desk(-4.5, -11.0), cabinet(-8.4, -9.5)});
    l.doors = {
        {"door1", 8, 3, 0, 1.0},   {"door2", 20, 3, 0, 1.0},  {"door3", 25, -4, half_pi, 1.0},
        {"door4", 14, -7, 0, 1.0}, {"door5", -6, -7, 0, 1.0},
    };
    l.lobby_furniture = {Box{-2.5, 2.2, 1.6, 0.6, 1.0}, Box{2.5, -2.2, 0.5, 0.5, 1.2}};
    l.waypoints = {
        {"dock", "Dock", -3.2, 0.0, 0.0},        {"wp0", "Lobby", 0.0, 0.0, 0.0},
        {"wp1", "Room 1", 8.0, 6.0, half_pi},    {"wp2", "Room 2", 20.0, 6.0, half_pi},
        {"wp3", "Room 3", 28.0, -4.0, 0.0},      {"wp4", "Room 4", 14.0, -10.0, -half_pi},
        {"wp5", "Room 5", -6.0, -8.0, -half_pi},
    };
    l.corridors = {
        {"north_west", "wp0", "wp1", 5.5, 2.0, 0.0, 2.0}, {"north", "wp1", "wp2", 14.0, 2.0, 0.0, 2.0},
        {"east", "wp2", "wp3", 24.0, -0.5, half_pi, 2.0}, {"south_east", "wp3", "wp4", 20.0, -6.0, 0.0, 2.0},
        {"south", "wp4", "wp0", 7.0, -6.0, 0.0, 2.0},     {"south_west", "wp0", "wp5", -3.5, -6.0, 0.0, 2.0},
    };
    return l;
}

std::vector<Rect> all_areas(const Layout& l) {
    std::vector<Rect> areas = l.open_areas;
    for (const auto& r : l.rooms) areas.push_back(r.area);
    return areas;
}

// One wall line: from `a` to `b` along one axis at a fixed other coordinate.
struct Segment {
    bool along_x;
    double fixed, a, b;
    bool extend_a = true, extend_b = true;  // door jambs are not extended into the gap
};

// Removes the parts of `s` that lie strictly inside `r`.
std::vector<Segment> subtract(const Segment& s, double lo, double hi, bool is_door) {
    if (hi <= s.a || lo >= s.b) return {s};
    std::vector<Segment> out;
    if (lo > s.a) {
        Segment left = s;
        left.b = lo;
        left.extend_b = !is_door;
        out.push_back(left);
    }
    if (hi < s.b) {
        Segment right = s;
        right.a = hi;
        right.extend_a = !is_door;
        out.push_back(right);
    }
    return out;
}

std::vector<Segment> walls(const Layout& l) {
    const auto areas = all_areas(l);
    std::vector<Segment> segments;
    for (const auto& r : areas) {
        segments.push_back({true, r.y0, r.x0, r.x1});
        segments.push_back({true, r.y1, r.x0, r.x1});
        segments.push_back({false, r.x0, r.y0, r.y1});
        segments.push_back({false, r.x1, r.y0, r.y1});
    }
    auto cut = [&](auto&& interval_of) {
        std::vector<Segment> next;
        for (const auto& s : segments) {
            std::vector<Segment> pieces{s};
            for (const auto& [lo, hi, is_door] : interval_of(s)) {
                std::vector<Segment> split;
                for (const auto& p : pieces)
                    for (const auto& q : subtract(p, lo, hi, is_door)) split.push_back(q);
                pieces = split;
            }
            next.insert(next.end(), pieces.begin(), pieces.end());
        }
        segments = next;
    };
    // Openings between overlapping areas.
    cut([&](const Segment& s) {
        std::vector<std::tuple<double, double, bool>> out;
        for (const auto& r : areas) {
            const double flo = s.along_x ? r.y0 : r.x0, fhi = s.along_x ? r.y1 : r.x1;
            if (s.fixed <= flo || s.fixed >= fhi) continue;
            out.emplace_back(s.along_x ? r.x0 : r.y0, s.along_x ? r.x1 : r.y1, false);
        }
        return out;
    });
    // Doorways.
    cut([&](const Segment& s) {
        std::vector<std::tuple<double, double, bool>> out;
        for (const auto& d : l.doors) {
            const bool door_along_x = std::abs(std::sin(d.yaw)) < 0.5;
            if (door_along_x != s.along_x) continue;
            const double fixed = s.along_x ? d.y : d.x, centre = s.along_x ? d.x : d.y;
            if (std::abs(fixed - s.fixed) > 1e-9) continue;
            out.emplace_back(centre - d.width / 2, centre + d.width / 2, true);
        }
        return out;
    });
    std::erase_if(segments, [](const Segment& s) { return s.b - s.a < 1e-6; });
    return segments;
}

Box wall_box(const Segment& s) {
    const double h = wall_thickness / 2;
    const double a = s.a - (s.extend_a ? h : 0), b = s.b + (s.extend_b ? h : 0);
    if (s.along_x) return {(a + b) / 2, s.fixed, b - a, wall_thickness, wall_height};
    return {s.fixed, (a + b) / 2, wall_thickness, b - a, wall_height};
}

std::vector<Part> parts(const Layout& l) {
    Part floor{"floor", {0.78f, 0.76f, 0.72f}, {}}, wall{"walls", {0.92f, 0.91f, 0.86f}, {}};
    Part desks{"desks", {0.55f, 0.38f, 0.22f}, {}}, cabinets{"cabinets", {0.45f, 0.5f, 0.56f}, {}};
    for (const auto& r : all_areas(l)) floor.mesh.floor(FloorRect{r.x0, r.y0, r.x1, r.y1});
    for (const auto& s : walls(l)) wall.mesh.box(wall_box(s));
    for (const auto& room : l.rooms)
        for (const auto& b : room.furniture) (b.height > 1.0 ? cabinets : desks).mesh.box(b);
    for (const auto& b : l.lobby_furniture) (b.height > 1.1 ? cabinets : desks).mesh.box(b);
    return {floor, wall, desks, cabinets};
}

nlohmann::ordered_json world_file(const Layout& l) {
    using json = nlohmann::ordered_json;
    json j;
    j["name"] = "campus";
    j["description"] =
        "A campus building: a lobby with kenny's dock, a ring of corridors (north, east, south and a "
        "connector "
        "from the lobby) and five exam rooms with desks and cabinets. Generated by plansim-make-campus.";
    j["meshes"] =
        json::array({{{"file", "campus.glb"}, {"role", "static"}, {"walkable", json::array({"floor"})}}});
    j["bounds"] = {{"min", {-12, -16}}, {"max", {34, 12}}};
    j["robot"] = {{"name", "kenny"}, {"start", {0.0, 0.0, 0.0}}};
    for (const auto& w : l.waypoints)
        j["waypoints"].push_back({{"name", w.name}, {"pose", {w.x, w.y, w.yaw}}, {"label", w.label}});
    for (const auto& r : l.rooms)
        j["rooms"].push_back({{"name", r.name},
                              {"label", r.label},
                              {"waypoint", r.waypoint},
                              {"min", {r.area.x0, r.area.y0}},
                              {"max", {r.area.x1, r.area.y1}},
                              {"door", r.door}});
    for (const auto& d : l.doors)
        j["doors"].push_back({{"name", d.name}, {"center", {d.x, d.y}}, {"yaw", d.yaw}, {"width", d.width}});
    for (const auto& c : l.corridors)
        j["corridors"].push_back({{"name", c.name},
                                  {"from", c.from},
                                  {"to", c.to},
                                  {"center", {c.x, c.y}},
                                  {"yaw", c.yaw},
                                  {"width", c.width}});
    j["cameras"] = json::array({
        {{"name", "overview"}, {"eye", {11.0, -30.0, 38.0}}, {"target", {11.0, -2.0, 0.0}}, {"fov_deg", 60}},
        {{"name", "lobby"}, {"eye", {-3.5, -2.5, 2.2}}, {"target", {3.0, 2.0, 0.5}}, {"fov_deg", 70}},
        {{"name", "top"}, {"eye", {11.0, -2.0, 45.0}}, {"target", {11.0, -1.99, 0.0}}, {"fov_deg", 60}},
    });
    j["domain"] = "../../../pddl/exam_reminder/domain_distance.pddl";
    j["problem"] = "../../../pddl/exam_reminder/problem_distance.pddl";
    plansim::assets::wire_exam_reminder(j);
    return j;
}

}  // namespace

int main(int argc, char** argv) {
    CLI::App app{"Generate the campus meshes (glTF 2.0 binary) and world file"};
    std::string out = "assets/worlds/campus";
    app.add_option("--out", out, "Output folder");
    CLI11_PARSE(app, argc, argv);

    const Layout layout = campus();
    std::filesystem::create_directories(out);
    const auto glb = std::filesystem::path(out) / "campus.glb";
    try {
        plansim::assets::write_glb(parts(layout), "campus", glb);
    } catch (const std::exception& e) {
        std::cerr << "plansim-make-campus: " << e.what() << "\n";
        return 1;
    }
    const auto world = std::filesystem::path(out) / "world.json";
    std::ofstream(world) << world_file(layout).dump(2) << "\n";
    std::cout << "wrote " << glb.string() << " and " << world.string() << "\n";
    return 0;
}
