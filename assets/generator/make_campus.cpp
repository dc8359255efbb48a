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
#include <assimp/Exporter.hpp>
#include <assimp/scene.h>
#include <nlohmann/json.hpp>

namespace {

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

struct Box {  // an axis-aligned box resting on the floor
    double cx, cy, sx, sy, height;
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

// Triangle soup for one material: boxes (walls, furniture) or floor quads.
struct MeshBuilder {
    std::vector<aiVector3D> vertices, normals;
    void quad(aiVector3D a, aiVector3D b, aiVector3D c, aiVector3D d, aiVector3D n) {
        for (const auto& v : {a, b, c, a, c, d}) {
            vertices.push_back(v);
            normals.push_back(n);
        }
    }
    void box(const Box& bx) {
        const float x0 = float(bx.cx - bx.sx / 2), x1 = float(bx.cx + bx.sx / 2);
        const float y0 = float(bx.cy - bx.sy / 2), y1 = float(bx.cy + bx.sy / 2);
        const float z0 = 0.0f, z1 = float(bx.height);
        using V = aiVector3D;
        quad(V(x0, y0, z1), V(x1, y0, z1), V(x1, y1, z1), V(x0, y1, z1), V(0, 0, 1));
        quad(V(x0, y0, z0), V(x0, y1, z0), V(x1, y1, z0), V(x1, y0, z0), V(0, 0, -1));
        quad(V(x0, y0, z0), V(x1, y0, z0), V(x1, y0, z1), V(x0, y0, z1), V(0, -1, 0));
        quad(V(x1, y1, z0), V(x0, y1, z0), V(x0, y1, z1), V(x1, y1, z1), V(0, 1, 0));
        quad(V(x0, y1, z0), V(x0, y0, z0), V(x0, y0, z1), V(x0, y1, z1), V(-1, 0, 0));
        quad(V(x1, y0, z0), V(x1, y1, z0), V(x1, y1, z1), V(x1, y0, z1), V(1, 0, 0));
    }
    void floor(const Rect& r) {
        using V = aiVector3D;
        quad(V(float(r.x0), float(r.y0), 0), V(float(r.x1), float(r.y0), 0), V(float(r.x1), float(r.y1), 0),
             V(float(r.x0), float(r.y1), 0), V(0, 0, 1));
    }
};

struct Part {
    std::string name;  // node and mesh name; the world file's "meshes" role says what collides
    aiColor3D colour;
    MeshBuilder mesh;
};

aiMesh* to_ai_mesh(const Part& part, unsigned material) {
    auto* m = new aiMesh;
    m->mName = part.name;
    m->mPrimitiveTypes = aiPrimitiveType_TRIANGLE;
    m->mMaterialIndex = material;
    m->mNumVertices = unsigned(part.mesh.vertices.size());
    m->mVertices = new aiVector3D[m->mNumVertices];
    m->mNormals = new aiVector3D[m->mNumVertices];
    std::copy(part.mesh.vertices.begin(), part.mesh.vertices.end(), m->mVertices);
    std::copy(part.mesh.normals.begin(), part.mesh.normals.end(), m->mNormals);
    m->mNumFaces = m->mNumVertices / 3;
    m->mFaces = new aiFace[m->mNumFaces];
    for (unsigned f = 0; f < m->mNumFaces; ++f) {
        m->mFaces[f].mNumIndices = 3;
        m->mFaces[f].mIndices = new unsigned[3]{3 * f, 3 * f + 1, 3 * f + 2};
    }
    return m;
}

// The vertices are in world coordinates, z up, as the world file contract
// says (glTF's own convention is y up: a generic viewer shows the building
// lying on its back). Every node transform is the identity, so a loader may
// read the meshes' vertices as they are.
aiScene* to_scene(const std::vector<Part>& parts) {
    auto* scene = new aiScene;
    scene->mRootNode = new aiNode("campus");
    const unsigned n = unsigned(parts.size());
    scene->mNumMeshes = scene->mNumMaterials = n;
    scene->mMeshes = new aiMesh*[n];
    scene->mMaterials = new aiMaterial*[n];
    scene->mRootNode->mNumChildren = n;
    scene->mRootNode->mChildren = new aiNode*[n];
    for (unsigned i = 0; i < n; ++i) {
        scene->mMeshes[i] = to_ai_mesh(parts[i], i);
        auto* material = new aiMaterial;
        aiString name(parts[i].name);
        material->AddProperty(&name, AI_MATKEY_NAME);
        aiColor4D colour(parts[i].colour.r, parts[i].colour.g, parts[i].colour.b, 1.0f);
        material->AddProperty(&colour, 1, AI_MATKEY_COLOR_DIFFUSE);
        material->AddProperty(&colour, 1, AI_MATKEY_BASE_COLOR);
        scene->mMaterials[i] = material;
        auto* node = new aiNode(parts[i].name);
        node->mParent = scene->mRootNode;
        node->mNumMeshes = 1;
        node->mMeshes = new unsigned[1]{i};
        scene->mRootNode->mChildren[i] = node;
    }
    return scene;
}

std::vector<Part> parts(const Layout& l) {
    Part floor{"floor", {0.78f, 0.76f, 0.72f}, {}}, wall{"walls", {0.92f, 0.91f, 0.86f}, {}};
    Part desks{"desks", {0.55f, 0.38f, 0.22f}, {}}, cabinets{"cabinets", {0.45f, 0.5f, 0.56f}, {}};
    for (const auto& r : all_areas(l)) floor.mesh.floor(r);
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
    j["controllers"] = {
        {"goto_waypoint", {{"type", "navigate"}}},
        {"notify_waypoint", {{"type", "speak"}, {"message", "The exam ends in {minutes} minutes."}}},
        {"*", {{"type", "symbolic"}}}};
    j["sensing"] = json::array({{{"predicate", "robot_at"}, {"from", "robot_pose"}, {"tolerance", 0.3}}});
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
    const auto scene = std::unique_ptr<aiScene>(to_scene(parts(layout)));
    Assimp::Exporter exporter;
    const auto glb = std::filesystem::path(out) / "campus.glb";
    if (exporter.Export(scene.get(), "glb2", glb.string()) != aiReturn_SUCCESS) {
        std::cerr << "plansim-make-campus: cannot write " << glb << ": " << exporter.GetErrorString() << "\n";
        return 1;
    }
    const auto world = std::filesystem::path(out) / "world.json";
    std::ofstream(world) << world_file(layout).dump(2) << "\n";
    std::cout << "wrote " << glb.string() << " and " << world.string() << "\n";
    return 0;
}
