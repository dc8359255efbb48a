// plansim-bench-import: issue 16's numbers. A 4000 × 4000 map (200 m × 200 m
// at 5 cm) drawn as a building of 10 m rooms with doorways and clutter is
// saved as map_server saves it and imported with generated waypoints; prints
// the import's wall time, peak resident memory and mesh size (targets < 5 s,
// < 1 GB, < 20 MB), then OMPL's plan times on a 20 m × 20 m map between
// every pair of its waypoints (target median < 20 ms).
#include <sys/resource.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>
#include <vector>

#include <CLI/CLI.hpp>

#include "assets/importer/world_import.hpp"
#include "sim/loaded_world.hpp"
#include "sim/simulation.hpp"

namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

// A building `side` cells square: 10 m rooms (200 cells at 5 cm), walls 4
// cells thick with a 1.5 m doorway in each, and a few clutter blocks a room.
fs::path draw_building(const fs::path& dir, int side, unsigned seed) {
    std::vector<std::uint8_t> px(std::size_t(side) * std::size_t(side), 254);
    auto fill = [&](int x0, int y0, int x1, int y1, std::uint8_t v) {
        for (int y = std::max(0, y0); y < std::min(side, y1); ++y)
            for (int x = std::max(0, x0); x < std::min(side, x1); ++x) px[std::size_t(y) * side + x] = v;
    };
    const int room = 200;
    for (int at = 0; at <= side; at += room) {
        fill(at - 2, 0, at + 2, side, 0);
        fill(0, at - 2, side, at + 2, 0);
    }
    std::mt19937 random(seed);
    for (int ry = 0; ry < side; ry += room)
        for (int rx = 0; rx < side; rx += room) {
            fill(rx + 80, ry - 2, rx + 110, ry + 2, 254);  // a doorway south and west
            fill(rx - 2, ry + 80, rx + 2, ry + 110, 254);
            for (int k = 0; k < 3; ++k) {
                const int x = rx + 20 + int(random() % 150), y = ry + 20 + int(random() % 150);
                fill(x, y, x + 12, y + 8, 0);
            }
        }
    fill(0, 0, side, 4, 0), fill(0, side - 4, side, side, 0), fill(0, 0, 4, side, 0),
        fill(side - 4, 0, side, side, 0);
    fs::create_directories(dir);
    std::ofstream out(dir / "map.pgm", std::ios::binary);
    out << "P5\n" << side << " " << side << "\n255\n";
    out.write(reinterpret_cast<const char*>(px.data()), std::streamsize(px.size()));
    std::ofstream(dir / "map.yaml")
        << "image: map.pgm\nresolution: 0.05\norigin: [0.0, 0.0, 0.0]\nnegate: 0\n"
           "occupied_thresh: 0.65\nfree_thresh: 0.196\n";
    return dir / "map.yaml";
}

double median(std::vector<double> v) {
    std::sort(v.begin(), v.end());
    return v.empty() ? 0 : v[v.size() / 2];
}

}  // namespace

int main(int argc, char** argv) {
    CLI::App app{"plansim-bench-import: importing a large ROS map, navigating an imported one"};
    int side = 4000;
    app.add_option("--side", side, "cells a side of the large map")->capture_default_str();
    CLI11_PARSE(app, argc, argv);
    const fs::path root = fs::path(PLANSIM_BINARY_DIR) / "bench-import";
    fs::remove_all(root);
    using namespace plansim;

    assets::ImportOptions big;
    big.map_yaml = draw_building(root / "big", side, 1);
    big.prm = assets::PrmOptions{20, 5.0, 40.0, 15.0, 1};
    const auto start = Clock::now();
    const assets::ImportSummary s = assets::import_world(big, root / "worlds/big");
    const double seconds = std::chrono::duration<double>(Clock::now() - start).count();
    rusage usage{};
    getrusage(RUSAGE_SELF, &usage);
    const double rss_mib = double(usage.ru_maxrss) / 1024,
                 mesh_mib = double(fs::file_size(root / "worlds/big/world.glb")) / (1 << 20);
    std::printf(
        "%d x %d map: imported in %.2f s (target < 5), peak RSS %.0f MiB (target < 1024), mesh %.1f MiB "
        "(target < 20): %zu wall boxes, %zu floor tiles, %zu waypoints\n",
        side, side, seconds, rss_mib, mesh_mib, s.wall_boxes, s.floor_tiles, s.waypoints);
    int failures = (seconds >= 5) + (rss_mib >= 1024) + (mesh_mib >= 20);

    assets::ImportOptions small;
    small.map_yaml = draw_building(root / "small", 400, 2);
    small.prm = assets::PrmOptions{8, 3.0, 12.0, 8.0, 2};
    assets::import_world(small, root / "worlds/small");
    auto world = sim::World::load(root / "worlds/small/world.json");
    sim::Simulation sim(world);
    std::vector<double> plan_ms;
    int reached = 0, pairs = 0;
    for (const auto& from : world->spec().waypoints)
        for (const auto& to : world->spec().waypoints) {
            if (from.name == to.name) continue;
            sim.navigate_to(from.name);
            sim.run_navigation(600);
            const auto t = Clock::now();
            sim.navigate_to(to.name);
            plan_ms.push_back(std::chrono::duration<double, std::milli>(Clock::now() - t).count());
            reached += sim.run_navigation(600).state == sim::NavigationState::reached;
            ++pairs;
        }
    std::printf(
        "20 m x 20 m map: %d of %d waypoint pairs reached; plan time median %.1f ms (target < 20), max %.1f "
        "ms\n",
        reached, pairs, median(plan_ms), *std::max_element(plan_ms.begin(), plan_ms.end()));
    failures += (reached != pairs) + (median(plan_ms) >= 20);
    std::printf("%s\n", failures == 0 ? "all targets met" : "SOME TARGETS MISSED");
    return failures == 0 ? 0 : 1;
}
