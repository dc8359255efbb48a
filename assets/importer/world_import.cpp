#include "assets/importer/world_import.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <random>
#include <regex>
#include <sstream>

#include <nlohmann/json.hpp>
#include <yaml-cpp/yaml.h>

#include "assets/generator/exam_reminder.hpp"
#include "assets/generator/scene_export.hpp"
#include "sim/map/geodesic.hpp"
#include "sim/map/occupancy_grid.hpp"
#include "sim/simulation.hpp"

namespace plansim::assets {
namespace {

using json = nlohmann::ordered_json;
namespace fs = std::filesystem;

// The map's frame: cell (i, j)'s lower-left corner lies at the origin plus
// (i, j)·resolution turned by the origin's yaw.
struct MapFrame {
    double x, y, yaw, resolution;
    sim::Vec2 to_world(double i, double j) const {
        const double u = i * resolution, v = j * resolution;
        return {x + std::cos(yaw) * u - std::sin(yaw) * v, y + std::sin(yaw) * u + std::cos(yaw) * v};
    }
    // Map-frame coordinates in the grid's own axes (metres from cell (0, 0)'s corner).
    sim::Vec2 to_grid(double wx, double wy) const {
        const double dx = wx - x, dy = wy - y;
        return {std::cos(yaw) * dx + std::sin(yaw) * dy, -std::sin(yaw) * dx + std::cos(yaw) * dy};
    }
};

// Cells [x0, x1) × [y0, y1).
struct CellRect {
    int x0, y0, x1, y1;
};

// Greedy merge: each rectangle grows right as far as the state lasts, then
// up while the whole span does. A wall drawn as lines becomes a box a line.
std::vector<CellRect> merge_cells(const MapImage& map, CellState state) {
    std::vector<bool> taken(map.cells.size(), false);
    auto free_to_take = [&](int x, int y) {
        const std::size_t i = std::size_t(y) * std::size_t(map.width) + std::size_t(x);
        return map.cells[i] == state && !taken[i];
    };
    std::vector<CellRect> rects;
    for (int y = 0; y < map.height; ++y)
        for (int x = 0; x < map.width; ++x) {
            if (!free_to_take(x, y)) continue;
            int x1 = x + 1;
            while (x1 < map.width && free_to_take(x1, y)) ++x1;
            int y1 = y + 1;
            while (y1 < map.height) {
                bool whole = true;
                for (int i = x; i < x1 && whole; ++i) whole = free_to_take(i, y1);
                if (!whole) break;
                ++y1;
            }
            for (int j = y; j < y1; ++j)
                for (int i = x; i < x1; ++i)
                    taken[std::size_t(j) * std::size_t(map.width) + std::size_t(i)] = true;
            rects.push_back({x, y, x1, y1});
        }
    return rects;
}

// The map in its own axes, unknown cells occupied: what navigation may use.
sim::OccupancyGrid grid_of(const MapImage& map) {
    std::vector<std::uint8_t> cells(map.cells.size());
    std::transform(map.cells.begin(), map.cells.end(), cells.begin(),
                   [](CellState s) { return s == CellState::free ? std::uint8_t(0) : std::uint8_t(255); });
    return sim::OccupancyGrid({0, 0}, map.file.resolution, map.width, map.height, std::move(cells));
}

// The free cells 8-connected to `start`: one flood fill answers every
// waypoint's reachability, where a search per waypoint would cross a large
// map again and again. 1 in the cells it reaches.
std::vector<std::uint8_t> component(const sim::OccupancyGrid& g, sim::Cell start) {
    const int w = g.width(), h = g.height();
    const auto& occupied = g.cells();
    std::vector<std::uint8_t> in(occupied.size(), 0);
    if (g.occupied(start)) return in;
    std::vector<std::uint32_t> frontier = {std::uint32_t(start.y * w + start.x)};
    in[frontier.back()] = 1;
    while (!frontier.empty()) {
        const std::uint32_t i = frontier.back();
        frontier.pop_back();
        const int x = int(i % std::uint32_t(w)), y = int(i / std::uint32_t(w));
        for (int ny = std::max(0, y - 1); ny <= std::min(h - 1, y + 1); ++ny)
            for (int nx = std::max(0, x - 1); nx <= std::min(w - 1, x + 1); ++nx) {
                const std::uint32_t n = std::uint32_t(ny * w + nx);
                if (occupied[n] || in[n]) continue;
                in[n] = 1;
                frontier.push_back(n);
            }
    }
    return in;
}

bool in_component(const std::vector<std::uint8_t>& in, const sim::OccupancyGrid& g, sim::Vec2 p) {
    const sim::Cell c = g.cell(p);
    return g.inside(c) && in[std::size_t(c.y) * std::size_t(g.width()) + std::size_t(c.x)] != 0;
}

Box box_of(const CellRect& r, const MapFrame& frame, double height) {
    const sim::Vec2 centre = frame.to_world((r.x0 + r.x1) / 2.0, (r.y0 + r.y1) / 2.0);
    return {centre.x, centre.y, (r.x1 - r.x0) * frame.resolution, (r.y1 - r.y0) * frame.resolution,
            height,   frame.yaw};
}

bool pddl_name(const std::string& s) { return std::regex_match(s, std::regex("[A-Za-z][A-Za-z0-9_-]*")); }

std::vector<ImportedWaypoint> waypoints_of(const YAML::Node& map, const std::string& file) {
    std::vector<ImportedWaypoint> out;
    for (const auto& entry : map) {
        const std::string name = entry.first.as<std::string>();
        const YAML::Node& v = entry.second;
        if (name == "waypoint_frameid") continue;
        if (v.IsMap()) {  // a namespace: its waypoints
            auto inner = waypoints_of(v, file);
            out.insert(out.end(), inner.begin(), inner.end());
            continue;
        }
        if (!v.IsSequence() || v.size() != 3)
            throw MapError(file + ": " + name + ": must be [x, y, theta], line " +
                           std::to_string(v.Mark().line + 1));
        try {
            out.push_back({name, v[0].as<double>(), v[1].as<double>(), v[2].as<double>()});
        } catch (const YAML::Exception&) {
            throw MapError(file + ": " + name + ": [x, y, theta] must be numbers, line " +
                           std::to_string(v.Mark().line + 1));
        }
    }
    return out;
}

// The plain-text form: `wp0[1.5,2.0,0.0]` (or `wp0: [...]`) a line.
std::vector<ImportedWaypoint> waypoints_of_text(const fs::path& path, const std::string& file) {
    static const std::regex line_form(
        R"(\s*([A-Za-z_][A-Za-z0-9_-]*)\s*:?\s*\[\s*([^,\]]+),\s*([^,\]]+),\s*([^,\]]+)\]\s*)");
    std::ifstream in(path);
    std::vector<ImportedWaypoint> out;
    int number = 0;
    for (std::string line; std::getline(in, line);) {
        ++number;
        if (line.find_first_not_of(" \t\r") == std::string::npos || line[0] == '#') continue;
        std::smatch m;
        if (!std::regex_match(line, m, line_form))
            throw MapError(file + ":" + std::to_string(number) + ": not a waypoint (name[x,y,theta])");
        try {
            out.push_back({m[1], std::stod(m[2]), std::stod(m[3]), std::stod(m[4])});
        } catch (const std::exception&) {
            throw MapError(file + ":" + std::to_string(number) + ": x, y and theta must be numbers");
        }
    }
    return out;
}

// Waypoints as ROSPlan's roadmap server's create_prm places them: random
// free cells at least min_distance from the others and within
// casting_distance of one already placed, reproducible from the seed.
std::vector<ImportedWaypoint> generate_prm(const sim::OccupancyGrid& inflated, const MapFrame& frame,
                                           const PrmOptions& o, std::vector<std::uint8_t>& reachable) {
    std::mt19937 random(o.seed);
    std::uniform_int_distribution<int> pick_x(0, inflated.width() - 1), pick_y(0, inflated.height() - 1);
    std::vector<sim::Vec2> placed;
    for (int attempt = 0; attempt < 10000 * o.nr_waypoints && int(placed.size()) < o.nr_waypoints;
         ++attempt) {
        const sim::Cell cell{pick_x(random), pick_y(random)};
        if (inflated.occupied(cell)) continue;
        const sim::Vec2 p = inflated.centre(cell);
        double nearest = std::numeric_limits<double>::infinity();
        for (const auto& q : placed) nearest = std::min(nearest, std::hypot(p.x - q.x, p.y - q.y));
        if (nearest < o.min_distance || (!placed.empty() && nearest > o.casting_distance)) continue;
        if (placed.empty())
            reachable = component(inflated, cell);
        else if (!in_component(reachable, inflated, p))
            continue;
        placed.push_back(p);
    }
    if (placed.empty()) throw MapError("the map has no free cell the robot fits in");
    std::vector<ImportedWaypoint> out;
    for (std::size_t i = 0; i < placed.size(); ++i) {
        const sim::Vec2 w = frame.to_world(placed[i].x / frame.resolution, placed[i].y / frame.resolution);
        out.push_back({"wp" + std::to_string(i), w.x, w.y, 0});
    }
    return out;
}

// A free straight line on the grid, sampled every half cell.
bool line_of_sight(const sim::OccupancyGrid& grid, sim::Vec2 a, sim::Vec2 b) {
    const double length = std::hypot(b.x - a.x, b.y - a.y);
    const int steps = std::max(1, int(std::ceil(length / (grid.resolution() / 2))));
    for (int i = 0; i <= steps; ++i) {
        const double t = double(i) / steps;
        if (grid.occupied(sim::Vec2{a.x + t * (b.x - a.x), a.y + t * (b.y - a.y)})) return false;
    }
    return true;
}

struct Connection {
    std::size_t from, to;
    double distance;
};

// A roadmap's connections are create_prm's: waypoints within
// connecting_distance with a free straight line, that line's length. Given
// waypoints are all joined where a path exists, at its length (A* a pair).
std::vector<Connection> connect(const sim::OccupancyGrid& inflated, const std::vector<sim::Vec2>& at,
                                const std::optional<PrmOptions>& prm) {
    std::vector<Connection> out;
    for (std::size_t i = 0; i < at.size(); ++i)
        for (std::size_t j = i + 1; j < at.size(); ++j) {
            std::optional<double> d;
            if (!prm)
                d = sim::shortest_length(inflated, at[i], at[j]);
            else if (const double line = std::hypot(at[j].x - at[i].x, at[j].y - at[i].y);
                     line <= prm->connecting_distance && line_of_sight(inflated, at[i], at[j]))
                d = line;
            if (!d) continue;
            const double rounded = std::round(*d * 10) / 10;
            out.push_back({i, j, rounded});
            out.push_back({j, i, rounded});
        }
    std::sort(out.begin(), out.end(), [](const Connection& a, const Connection& b) {
        return std::pair(a.from, a.to) < std::pair(b.from, b.to);
    });
    return out;
}

std::string read_text(const fs::path& p) {
    std::ifstream in(p);
    if (!in) throw std::runtime_error("cannot read " + p.string());
    std::ostringstream s;
    s << in.rdbuf();
    return s.str();
}

std::string problem_text(const std::string& name, const std::vector<ImportedWaypoint>& wps,
                         const std::vector<Connection>& connections) {
    std::ostringstream p;
    p << ";; Generated by plansim-world import: kenny starts at " << wps.front().name
      << " and must notify every other waypoint; distances are shortest paths on the map (m).\n"
      << "(define (problem " << name << "_visit_all)\n  (:domain exam_reminder_distance)\n  (:objects\n   ";
    for (const auto& w : wps) p << " " << w.name;
    p << " - waypoint\n    kenny - robot)\n  (:init\n    (robot_at kenny " << wps.front().name
      << ")\n    (= (speed kenny) 0.2)\n";
    for (const auto& c : connections)
        p << "    (connected " << wps[c.from].name << " " << wps[c.to].name << ")\n";
    for (const auto& c : connections)
        p << "    (= (distance " << wps[c.from].name << " " << wps[c.to].name << ") " << c.distance << ")\n";
    p << "  )\n  (:goal (and";
    for (std::size_t i = 1; i < wps.size(); ++i) p << "\n    (notified " << wps[i].name << ")";
    p << "))\n  (:metric minimize (total-time)))\n";
    return p.str();
}

std::vector<ImportedRoom> default_rooms(const std::vector<ImportedWaypoint>& wps) {
    std::vector<ImportedRoom> rooms;
    for (std::size_t i = 1; i < wps.size(); ++i)  // the start is where kenny waits, not a place to notify
        rooms.push_back({"room_" + wps[i].name, wps[i].name, wps[i].name, wps[i].x - 1, wps[i].y - 1,
                         wps[i].x + 1, wps[i].y + 1, std::nullopt});
    return rooms;
}

// The overview: above the free area's centre, far enough back to see all of it.
json cameras(const std::vector<sim::Vec2>& free_corners) {
    double x0 = 1e300, y0 = 1e300, x1 = -1e300, y1 = -1e300;
    for (const auto& p : free_corners) {
        x0 = std::min(x0, p.x), y0 = std::min(y0, p.y), x1 = std::max(x1, p.x), y1 = std::max(y1, p.y);
    }
    const double cx = (x0 + x1) / 2, cy = (y0 + y1) / 2;
    const double half = std::max(x1 - x0, (y1 - y0) * 4 / 3) / 2;  // the frame is 4:3
    const double height = 1.15 * half / std::tan(30 * M_PI / 180);
    return json::array({
        {{"name", "overview"},
         {"eye", {cx, cy - 0.55 * height, 0.85 * height}},
         {"target", {cx, cy, 0.0}},
         {"fov_deg", 60}},
        {{"name", "top"}, {"eye", {cx, cy, height}}, {"target", {cx, cy + 0.01, 0.0}}, {"fov_deg", 60}},
    });
}

json world_file(const std::string& name, const ImportOptions& o, const MapImage& map, const MapFrame& frame,
                const std::vector<ImportedWaypoint>& wps, const std::vector<ImportedRoom>& rooms,
                const std::vector<sim::Vec2>& free_corners) {
    json j;
    j["name"] = name;
    j["description"] = "Imported from " + o.map_yaml.filename().string() + " (" + std::to_string(map.width) +
                       " x " + std::to_string(map.height) + " cells of " +
                       std::to_string(map.file.resolution) + " m) by plansim-world import.";
    j["meshes"] = json::array({{{"file", "world.glb"}, {"role", "static"}, {"walkable", {"floor"}}}});
    std::vector<sim::Vec2> corners = {frame.to_world(0, 0), frame.to_world(map.width, 0),
                                      frame.to_world(0, map.height), frame.to_world(map.width, map.height)};
    double x0 = 1e300, y0 = 1e300, x1 = -1e300, y1 = -1e300;
    for (const auto& p : corners)
        x0 = std::min(x0, p.x), y0 = std::min(y0, p.y), x1 = std::max(x1, p.x), y1 = std::max(y1, p.y);
    j["bounds"] = {{"min", {x0, y0}}, {"max", {x1, y1}}};
    j["robot"] = {{"name", "kenny"}, {"start", {wps.front().x, wps.front().y, wps.front().yaw}}};
    for (const auto& w : wps)
        j["waypoints"].push_back({{"name", w.name}, {"label", w.name}, {"pose", {w.x, w.y, w.yaw}}});
    j["rooms"] = json::array();
    for (const auto& r : rooms)
        j["rooms"].push_back({{"name", r.name},
                              {"label", r.label},
                              {"waypoint", r.waypoint},
                              {"min", {r.min_x, r.min_y}},
                              {"max", {r.max_x, r.max_y}}});
    for (std::size_t i = 0; i < rooms.size(); ++i)
        if (rooms[i].snr_db) j["rooms"][i]["snr_db"] = *rooms[i].snr_db;
    j["cameras"] = cameras(free_corners);
    j["domain"] = "domain.pddl";
    j["problem"] = "problem.pddl";
    wire_exam_reminder(j);
    return j;
}

// Every waypoint named as PDDL allows, on the map, in free space the robot
// fits in, and reachable from the first (`reachable`: the cells it reaches,
// found here when empty).
void check_waypoints(const std::vector<ImportedWaypoint>& wps, const MapImage& map, const MapFrame& frame,
                     const sim::OccupancyGrid& grid, const sim::OccupancyGrid& inflated,
                     std::vector<std::uint8_t> reachable) {
    if (wps.empty()) throw MapError("no waypoints: give --waypoints or --prm N");
    for (std::size_t i = 0; i < wps.size(); ++i) {
        const auto& w = wps[i];
        if (!pddl_name(w.name))
            throw MapError("waypoint " + w.name +
                           ": not a PDDL name (a letter, then letters, digits, - or _)");
        for (std::size_t k = 0; k < i; ++k)
            if (wps[k].name == w.name) throw MapError("waypoint " + w.name + ": named twice");
        const sim::Vec2 g = frame.to_grid(w.x, w.y);
        const std::string where =
            "waypoint " + w.name + " at (" + std::to_string(w.x) + ", " + std::to_string(w.y) + ")";
        if (!grid.inside(grid.cell(g))) throw MapError(where + ": outside the map");
        const CellState state = map.at(grid.cell(g).x, grid.cell(g).y);
        if (state != CellState::free)
            throw MapError(where + ": in an " + (state == CellState::occupied ? "occupied" : "unknown") +
                           " cell");
        if (inflated.occupied(g)) throw MapError(where + ": too close to an obstacle for the robot");
        if (i == 0 && reachable.empty()) reachable = component(inflated, inflated.cell(g));
        if (!in_component(reachable, inflated, g))
            throw MapError(where + ": no free path joins it to " + wps[0].name);
    }
}

}  // namespace

std::vector<ImportedWaypoint> read_waypoints(const fs::path& path) {
    const std::string file = path.filename().string();
    if (!fs::is_regular_file(path)) throw MapError(file + ": cannot be read");
    YAML::Node doc;
    try {
        doc = YAML::LoadFile(path.string());
    } catch (const YAML::Exception&) {
        return waypoints_of_text(path, file);
    }
    if (!doc.IsMap()) return waypoints_of_text(path, file);
    return waypoints_of(doc, file);
}

std::vector<ImportedRoom> read_rooms(const fs::path& path) {
    const std::string file = path.filename().string();
    nlohmann::json doc;
    try {
        doc = nlohmann::json::parse(read_text(path));
    } catch (const std::exception& e) {
        throw MapError(file + ": not JSON: " + e.what());
    }
    if (!doc.is_array()) throw MapError(file + ": must be a list of rooms");
    std::vector<ImportedRoom> rooms;
    for (std::size_t i = 0; i < doc.size(); ++i) {
        const std::string at = file + ": [" + std::to_string(i) + "]";
        try {
            const auto& r = doc[i];
            rooms.push_back({r.at("name"), r.value("label", r.at("name").get<std::string>()),
                             r.at("waypoint"), r.at("min").at(0), r.at("min").at(1), r.at("max").at(0),
                             r.at("max").at(1), std::nullopt});
            if (r.contains("snr_db")) rooms.back().snr_db = r.at("snr_db").get<double>();
        } catch (const nlohmann::json::exception&) {
            throw MapError(at +
                           ": a room needs name, waypoint, min [x, y] and max [x, y] (and snr_db a number)");
        }
        if (rooms.back().min_x >= rooms.back().max_x || rooms.back().min_y >= rooms.back().max_y)
            throw MapError(at + ": min must lie below max");
    }
    return rooms;
}

ImportSummary import_world(const ImportOptions& o, const fs::path& out) {
    const MapImage map = load_map(o.map_yaml);
    const MapFrame frame{map.file.origin_x, map.file.origin_y, map.file.origin_yaw, map.file.resolution};
    const sim::OccupancyGrid grid = grid_of(map);
    // As far from walls as the navigator keeps the robot: a waypoint it could not reach is refused here.
    const sim::SimulationOptions navigation;
    const sim::OccupancyGrid inflated =
        grid.inflated(navigation.robot.footprint_radius + navigation.clearance);

    std::vector<std::uint8_t> reachable;  // from the first waypoint, when the roadmap has found it
    std::vector<ImportedWaypoint> wps = o.waypoints ? read_waypoints(*o.waypoints)
                                        : o.prm     ? generate_prm(inflated, frame, *o.prm, reachable)
                                                    : std::vector<ImportedWaypoint>{};
    check_waypoints(wps, map, frame, grid, inflated, std::move(reachable));
    std::vector<sim::Vec2> at;
    for (const auto& w : wps) at.push_back(frame.to_grid(w.x, w.y));
    const auto connections = connect(inflated, at, o.prm && !o.waypoints ? o.prm : std::nullopt);
    std::vector<ImportedRoom> rooms = o.rooms ? read_rooms(*o.rooms) : default_rooms(wps);
    for (const auto& r : rooms)
        if (std::none_of(wps.begin(), wps.end(), [&](const auto& w) { return w.name == r.waypoint; }))
            throw MapError("room " + r.name + ": waypoint " + r.waypoint + " is not one of the map's");

    ImportSummary summary{map.width, map.height};
    Part floor{"floor", {0.78f, 0.76f, 0.72f}, {}}, walls{"walls", {0.92f, 0.91f, 0.86f}, {}};
    Part unknown{"unknown", {0.25f, 0.25f, 0.28f}, {}};
    std::vector<sim::Vec2> free_corners;
    for (const auto& r : merge_cells(map, CellState::free)) {
        floor.mesh.floor({r.x0 * frame.resolution, r.y0 * frame.resolution, r.x1 * frame.resolution,
                          r.y1 * frame.resolution},
                         0, frame.yaw, 0, 0);
        free_corners.push_back(frame.to_world(r.x0, r.y0));
        free_corners.push_back(frame.to_world(r.x1, r.y1));
        ++summary.floor_tiles;
    }
    // The floor was laid in the grid's axes about the grid's corner: move it to the origin.
    for (auto& v : floor.mesh.vertices) v += aiVector3D(float(frame.x), float(frame.y), 0);
    for (const auto& r : merge_cells(map, CellState::occupied))
        walls.mesh.box(box_of(r, frame, o.wall_height));
    summary.wall_boxes = walls.mesh.vertices.size() / 36;
    // Unknown space is an obstacle: low dark blocks, seen apart from walls and hit like them.
    for (const auto& r : merge_cells(map, CellState::unknown)) unknown.mesh.box(box_of(r, frame, 0.4));
    summary.unknown_boxes = unknown.mesh.vertices.size() / 36;
    summary.waypoints = wps.size();
    summary.connections = connections.size();

    const std::string name = o.name.empty() ? out.filename().string() : o.name;
    const fs::path building = out.parent_path() / (".importing-" + out.filename().string());
    fs::remove_all(building);
    fs::create_directories(building);
    try {
        std::vector<Part> parts = {floor, walls};
        if (!unknown.mesh.vertices.empty()) parts.push_back(unknown);
        write_glb(parts, name, building / "world.glb");
        std::ofstream(building / "world.json")
            << world_file(name, o, map, frame, wps, rooms, free_corners).dump(2) << "\n";
        std::ofstream(building / "domain.pddl")
            << read_text(fs::path(PLANSIM_SOURCE_DIR) / "pddl/exam_reminder/domain_distance.pddl");
        std::ofstream(building / "problem.pddl") << problem_text(name, wps, connections);
        fs::remove_all(out);
        fs::rename(building, out);
    } catch (...) {
        fs::remove_all(building);
        throw;
    }
    return summary;
}

}  // namespace plansim::assets
