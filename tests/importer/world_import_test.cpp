// Issue 16: worlds from ROS maps. The maps are drawn here, in code (rooms,
// a wall with a doorway, unknown space), and saved as map_server saves them:
// PGM (P5 8- and 16-bit, P2) or PNG with a YAML beside it, negate 0 and 1,
// an origin turned or not. Each is read cell for cell, imported, driven
// through between every pair of waypoints, and one runs the exam reminder
// end to end with video.
#include "assets/importer/world_import.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <string>
#include <vector>

#include <opencv2/imgcodecs.hpp>

#include "server/mission/mission_run.hpp"
#include "server/mission/mission_spec.hpp"
#include "sim/loaded_world.hpp"
#include "sim/simulation.hpp"
#include "tests/mission/mission_test_support.hpp"

namespace plansim::assets {
namespace {

namespace fs = std::filesystem;

// A map as lightness (0 black .. 255 white), the image's top row first.
struct Drawing {
    int width = 160, height = 100;  // 8 m × 5 m at 5 cm
    std::vector<int> pixels = std::vector<int>(std::size_t(width * height), 254);

    void fill(int x0, int y0, int x1, int y1, int value) {
        for (int y = y0; y < y1; ++y)
            for (int x = x0; x < x1; ++x) pixels[std::size_t(y * width + x)] = value;
    }
    int at(int x, int y) const { return pixels[std::size_t(y * width + x)]; }
};

// Two rooms: an outer wall, a wall between them with a doorway, a patch of
// unknown space (205, map_server's grey) in the right-hand room.
Drawing two_rooms() {
    Drawing d;
    d.fill(0, 0, d.width, 4, 0);
    d.fill(0, d.height - 4, d.width, d.height, 0);
    d.fill(0, 0, 4, d.height, 0);
    d.fill(d.width - 4, 0, d.width, d.height, 0);
    d.fill(78, 0, 82, 60, 0);  // the doorway is below, 36 cells (1.8 m) wide
    d.fill(120, 10, 150, 30, 205);
    return d;
}

CellState expected(int lightness) {
    const double occupancy = 1 - lightness / 255.0;
    if (occupancy > 0.65) return CellState::occupied;
    if (occupancy < 0.196) return CellState::free;
    return CellState::unknown;
}

enum class Format { p5, p5_16bit, p2, png };

fs::path folder(const std::string& name) {
    fs::path dir = fs::path(PLANSIM_BINARY_DIR) / "test-artifacts/importer" / name;
    fs::remove_all(dir);
    fs::create_directories(dir);
    return dir;
}

// Writes the drawing (inverted when `negate`) and its YAML; returns the YAML.
fs::path save(const Drawing& d, const fs::path& dir, Format format, bool negate,
              const std::string& origin = "[-1.0, -2.0, 0.0]") {
    auto value = [&](int x, int y) { return negate ? 255 - d.at(x, y) : d.at(x, y); };
    std::string image = "map.pgm";
    if (format == Format::png) {
        image = "map.png";
        cv::Mat m(d.height, d.width, CV_8UC1);
        for (int y = 0; y < d.height; ++y)
            for (int x = 0; x < d.width; ++x) m.at<std::uint8_t>(y, x) = std::uint8_t(value(x, y));
        cv::imwrite((dir / image).string(), m);
    } else {
        std::ofstream out(dir / image, std::ios::binary);
        const bool wide = format == Format::p5_16bit;
        out << (format == Format::p2 ? "P2" : "P5") << "\n# CREATOR: a test, like map_saver's comment\n"
            << d.width << " " << d.height << "\n"
            << (wide ? 65535 : 255) << "\n";
        for (int y = 0; y < d.height; ++y)
            for (int x = 0; x < d.width; ++x) {
                const int v = value(x, y);
                if (format == Format::p2)
                    out << v << (x + 1 == d.width ? "\n" : " ");
                else if (wide)
                    out.put(char((v * 257) >> 8)).put(char((v * 257) & 0xff));
                else
                    out.put(char(v));
            }
    }
    std::ofstream(dir / "map.yaml") << "image: " << image << "\nresolution: 0.050000\norigin: " << origin
                                    << "\nnegate: " << (negate ? 1 : 0)
                                    << "\noccupied_thresh: 0.65\nfree_thresh: 0.196\n";
    return dir / "map.yaml";
}

void expect_cells(const MapImage& map, const Drawing& d) {
    ASSERT_EQ(map.width, d.width);
    ASSERT_EQ(map.height, d.height);
    int wrong = 0;
    for (int y = 0; y < d.height; ++y)
        for (int x = 0; x < d.width; ++x)  // the image's top row is the map's last
            wrong += map.at(x, d.height - 1 - y) != expected(d.at(x, y));
    EXPECT_EQ(wrong, 0);
}

TEST(MapFile, EveryFormatIsReadCellForCell) {
    const Drawing d = two_rooms();
    for (const auto& [format, negate, name] :
         std::vector<std::tuple<Format, bool, std::string>>{{Format::p5, false, "p5"},
                                                            {Format::p5, true, "p5_negate"},
                                                            {Format::p5_16bit, false, "p5_16bit"},
                                                            {Format::p2, false, "p2"},
                                                            {Format::png, true, "png_negate"}}) {
        SCOPED_TRACE(name);
        const MapImage map = load_map(save(d, folder("format_" + name), format, negate));
        expect_cells(map, d);
        EXPECT_EQ(map.file.resolution, 0.05);
        EXPECT_EQ(map.file.origin_y, -2.0);
    }
}

TEST(MapFile, BadMapsAreRefusedNamingTheFileAndField) {
    const fs::path dir = folder("bad_maps");
    save(two_rooms(), dir, Format::p5, false);
    auto refusal = [&](const std::string& yaml) -> std::string {
        std::ofstream(dir / "bad.yaml") << yaml;
        try {
            load_map(dir / "bad.yaml");
        } catch (const MapError& e) {
            return e.what();
        }
        return "accepted";
    };
    EXPECT_EQ(refusal("image: nothere.pgm\nresolution: 0.05\norigin: [0, 0, 0]\n"),
              "bad.yaml: image: nothere.pgm does not exist");
    EXPECT_EQ(refusal("image: map.pgm\nresolution: 0\norigin: [0, 0, 0]\n"),
              "bad.yaml: resolution: must be more than 0 metres per cell");
    EXPECT_EQ(refusal("image: map.pgm\nresolution: 0.05\n"), "bad.yaml: origin: missing");
    EXPECT_EQ(refusal("image: map.pgm\nresolution: 0.05\norigin: [0, 0, 0]\nmode: fuzzy\n"),
              "bad.yaml: mode: must be trinary, scale or raw, not 'fuzzy'");
    std::ofstream(dir / "text.pgm") << "P7 not an image";
    EXPECT_EQ(refusal("image: text.pgm\nresolution: 0.05\norigin: [0, 0, 0]\n"),
              "text.pgm: not a PGM (P5 or P2) or PNG image");
    // A header claiming 20000 × 20000 is refused before anything is decoded.
    std::ofstream(dir / "huge.pgm") << "P5\n20000 20000\n255\n";
    EXPECT_NE(refusal("image: huge.pgm\nresolution: 0.05\norigin: [0, 0, 0]\n").find("over the limit"),
              std::string::npos);
}

// The campus-sized check of a world: every ordered pair of waypoints is
// driven between on the world the importer wrote, physics and OMPL as in a mission.
void drive_every_pair(const fs::path& world_dir, std::size_t waypoints) {
    auto world = sim::World::load(world_dir / "world.json");
    ASSERT_EQ(world->spec().waypoints.size(), waypoints);
    sim::Simulation sim(world);
    for (const auto& from : world->spec().waypoints)
        for (const auto& to : world->spec().waypoints) {
            if (from.name == to.name) continue;
            sim.navigate_to(from.name);
            ASSERT_EQ(sim.run_navigation(400).state, sim::NavigationState::reached) << from.name;
            sim.navigate_to(to.name);
            EXPECT_EQ(sim.run_navigation(400).state, sim::NavigationState::reached)
                << from.name << " -> " << to.name << ": " << sim.navigation().reason;
        }
}

TEST(WorldImport, ATurnedMapIsImportedWithItsWaypointsAndDrivenThrough) {
    const fs::path dir = folder("turned");
    const fs::path yaml = save(two_rooms(), dir, Format::p5, false, "[2.0, 1.0, 0.5]");
    // Waypoints in the map frame: the rooms' middles and the doorway, turned with the map.
    auto at = [](double u, double v) {
        return std::pair{2.0 + std::cos(0.5) * u - std::sin(0.5) * v,
                         1.0 + std::sin(0.5) * u + std::cos(0.5) * v};
    };
    std::ofstream wp(dir / "waypoints.yaml");
    wp << "waypoint_frameid: map\nrosplan_demo_waypoints:\n";
    for (const auto& [name, u, v] : std::vector<std::tuple<std::string, double, double>>{
             {"wp0", 1.5, 2.5}, {"wp1", 3.0, 4.0}, {"wp2", 6.5, 2.0}})
        wp << "  " << name << ": [" << at(u, v).first << ", " << at(u, v).second << ", 0.0]\n";
    wp.close();
    ImportOptions o;
    o.map_yaml = yaml;
    o.waypoints = dir / "waypoints.yaml";
    const ImportSummary s = import_world(o, dir / "worlds/turned");
    EXPECT_EQ(s.waypoints, 3u);
    EXPECT_EQ(s.connections, 6u);
    EXPECT_LE(s.wall_boxes, 8u);  // five wall strokes, not 2,000 cells
    EXPECT_EQ(s.unknown_boxes, 1u);
    // The walls the navigator sees stand where the image has them: a point
    // inside the middle wall is occupied, one in a room is free.
    auto world = sim::World::load(dir / "worlds/turned/world.json");
    const auto wall = at(80 * 0.05, (100 - 30) * 0.05), room = at(1.5, 2.5);
    EXPECT_TRUE(world->static_map().occupied(sim::Vec2{wall.first, wall.second}));
    EXPECT_FALSE(world->static_map().occupied(sim::Vec2{room.first, room.second}));
    drive_every_pair(dir / "worlds/turned", 3);
}

TEST(WorldImport, TextWaypointsAndBadOnesNamingTheWaypointLeaveNothingBehind) {
    const fs::path dir = folder("waypoint_errors");
    const fs::path yaml = save(two_rooms(), dir, Format::p5, false);
    ImportOptions o;
    o.map_yaml = yaml;
    o.waypoints = dir / "waypoints.txt";
    auto refusal = [&](const std::string& text) -> std::string {
        std::ofstream(dir / "waypoints.txt") << text;
        try {
            import_world(o, dir / "worlds/lab");
        } catch (const MapError& e) {
            return e.what();
        }
        return "accepted";
    };
    EXPECT_EQ(refusal("wp0[0.5,0.5,0.0]\nwp1[2.5,1.0,0]\n"), "accepted");
    EXPECT_TRUE(fs::exists(dir / "worlds/lab/world.json"));
    EXPECT_NE(refusal("wp0[0.5,0.5,0.0]\nwp9[40,1,0]\n")
                  .find("waypoint wp9 at (40.000000, 1.000000): outside the map"),
              std::string::npos);
    EXPECT_NE(refusal("wp0[0.5,0.5,0.0]\nwp1[-0.95,0.5,0]\n").find("waypoint wp1"), std::string::npos);
    // A closed room: the waypoint inside it cannot be reached.
    EXPECT_NE(refusal("wp0[0.5,0.5,0.0]\nwp1[5.0,1.0,0]\nwp1[1,1,0]\n").find("named twice"),
              std::string::npos);
    EXPECT_NE(refusal("wp0[0.5,0.5,0.0]\nnot a waypoint\n").find("waypoints.txt:2: not a waypoint"),
              std::string::npos);
    // A refused import leaves the world that was there, and nothing half-written beside it.
    EXPECT_TRUE(fs::exists(dir / "worlds/lab/world.json"));
    for (const auto& entry : fs::directory_iterator(dir / "worlds"))
        EXPECT_EQ(entry.path().filename(), "lab");
}

TEST(WorldImport, UnreachableWaypointsAreRefused) {
    Drawing d = two_rooms();
    d.fill(78, 0, 82, d.height, 0);  // the doorway walled up
    const fs::path dir = folder("unreachable");
    ImportOptions o;
    o.map_yaml = save(d, dir, Format::p5, false);
    std::ofstream(dir / "waypoints.yaml") << "wp0: [0.5, 0.5, 0.0]\nwp1: [5.0, 0.5, 0.0]\n";
    o.waypoints = dir / "waypoints.yaml";
    try {
        import_world(o, dir / "worlds/closed");
        FAIL() << "accepted";
    } catch (const MapError& e) {
        EXPECT_NE(std::string(e.what()).find("wp1 at (5.000000, 0.500000): no free path joins it to wp0"),
                  std::string::npos)
            << e.what();
    }
    EXPECT_FALSE(fs::exists(dir / "worlds/closed"));
}

TEST(WorldImport, GeneratedWaypointsFollowCreatePrmAndTheSeed) {
    const fs::path dir = folder("prm");
    ImportOptions o;
    o.map_yaml = save(two_rooms(), dir, Format::png, false);
    o.prm = PrmOptions{6, 1.0, 3.0, 4.0, 7};
    o.name = "prm";
    const ImportSummary first = import_world(o, dir / "worlds/a");
    import_world(o, dir / "worlds/b");
    EXPECT_EQ(first.waypoints, 6u);
    EXPECT_GT(first.connections, 0u);
    auto text = [](const fs::path& p) {
        std::ifstream in(p);
        return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
    };
    EXPECT_EQ(text(dir / "worlds/a/problem.pddl"),
              text(dir / "worlds/b/problem.pddl"));  // same seed, same roadmap
    auto world = sim::World::load(dir / "worlds/a/world.json");
    const auto& wps = world->spec().waypoints;
    for (std::size_t i = 0; i < wps.size(); ++i)
        for (std::size_t j = i + 1; j < wps.size(); ++j)
            EXPECT_GE(std::hypot(wps[i].pose.x - wps[j].pose.x, wps[i].pose.y - wps[j].pose.y), 1.0);
    drive_every_pair(dir / "worlds/a", 6);
}

TEST(WorldImport, TheExamReminderRunsOnAnImportedMapWithVideo) {
    const fs::path dir = folder("mission");
    ImportOptions o;
    o.map_yaml = save(two_rooms(), dir, Format::p5_16bit, false);
    std::ofstream(dir / "waypoints.yaml")
        << "wp0: [0.5, 0.5, 0.0]\nwp1: [1.5, 1.5, 0.0]\nwp2: [5.0, 0.5, 1.57]\n";
    o.waypoints = dir / "waypoints.yaml";
    // A room of its own for each: the first is loud (12 dB), the second quiet.
    std::ofstream(dir / "rooms.json") << R"json([
        {"name": "office", "waypoint": "wp1", "min": [0.5, 0.5], "max": [2.5, 2.5], "snr_db": 12},
        {"name": "lab", "label": "The lab", "waypoint": "wp2", "min": [4.0, -0.5], "max": [6.0, 1.5]}])json";
    o.rooms = dir / "rooms.json";
    import_world(o, dir / "worlds/lab");
    mission::testing::RecordingSink sink;
    mission::MissionRun run(
        mission::parse_mission_spec({{"world", "lab"}, {"render", {{"video", true}, {"fps", 5}}}}),
        dir / "worlds/lab", mission::testing::artifact_dir("imported_mission"), sink);
    const mission::MissionOutcome outcome = run.run({});
    EXPECT_EQ(outcome.status, mission::MissionStatus::succeeded) << outcome.reason;
    bool video = false;
    for (const auto& a : run.artifacts()) video |= a.kind == "video" && fs::file_size(a.path) > 10000;
    EXPECT_TRUE(video);
    // Each notification was spoken into its room's noise.
    std::map<std::string, double> snr;
    for (const auto& e : sink.of_type("action_achieved"))
        if (e.data.contains("details") && e.data["details"].contains("snr_db"))
            snr[e.data["action"].get<std::string>().find("wp1") != std::string::npos ? "wp1" : "wp2"] =
                e.data["details"]["snr_db"].get<double>();
    EXPECT_EQ(snr["wp1"], 12.0);
    EXPECT_EQ(snr["wp2"], 30.0);  // a quiet room
}

}  // namespace
}  // namespace plansim::assets
