// plansim-sim: the simulation without a mission, headless.
//   plansim-sim drive --world W --seed N wp1 wp3 wp0   drive through waypoints, one result line per leg
//   plansim-sim map --world W --out map.png [--inflated]
//   plansim-sim distances --world W [--fault JSON]...
#include <chrono>
#include <cstdio>
#include <iostream>

#include <CLI/CLI.hpp>

#include "sim/simulation.hpp"

namespace {

using namespace plansim::sim;

std::vector<FaultSpec> parse_faults(const std::vector<std::string>& texts) {
    std::vector<FaultSpec> faults;
    for (std::size_t i = 0; i < texts.size(); ++i) {
        nlohmann::json j;
        try {
            j = nlohmann::json::parse(texts[i]);
        } catch (const nlohmann::json::parse_error& e) {
            throw FaultError("--fault " + std::to_string(i + 1), std::string("not valid JSON: ") + e.what());
        }
        faults.push_back(parse_fault(j, "--fault " + std::to_string(i + 1)));
    }
    return faults;
}

int drive(const std::string& world_file, SimulationOptions options, const std::vector<std::string>& legs,
          const std::vector<std::string>& fault_texts, double leg_limit) {
    const auto world = World::load(world_file);
    Simulation sim(world, options);
    for (auto& f : parse_faults(fault_texts)) sim.inject(f);
    int failures = 0;
    double total_wall = 0;
    for (const auto& goal : legs) {
        const double t0 = sim.time();
        const auto wall0 = std::chrono::steady_clock::now();
        sim.navigate_to(goal);
        const NavigationStatus s = sim.run_navigation(leg_limit);
        const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
        total_wall += wall;
        const Pose2 p = sim.true_pose();
        std::printf("%-6s %-11s sim %7.2f s  wall %6.3f s  x%6.0f  replans %d  pose %.17g %.17g %.17g  %s\n",
                    goal.c_str(), std::string(to_string(s.state)).c_str(), sim.time() - t0, wall,
                    (sim.time() - t0) / std::max(wall, 1e-9), s.replans, p.x, p.y, p.yaw, s.reason.c_str());
        for (const auto& e : sim.take_events())
            if (e.type != "navigation_started" && e.type != "navigation_finished")
                std::printf("         %8.2f %s: %s\n", e.time, e.type.c_str(), e.detail.c_str());
        if (s.state != NavigationState::reached) ++failures;
    }
    std::printf("total  sim %.2f s  wall %.3f s  real-time factor %.0f\n", sim.time(), total_wall,
                sim.time() / std::max(total_wall, 1e-9));
    return failures == 0 ? 0 : 1;
}

int map(const std::string& world_file, const std::string& out, bool inflated,
        const std::vector<std::string>& faults) {
    const auto world = World::load(world_file);
    Simulation sim(world);
    for (auto& f : parse_faults(faults)) sim.inject(f);
    if (inflated)
        sim.true_map().write_png(out);
    else {
        OccupancyGrid grid = world->static_map();
        for (const auto& f : sim.active_faults())
            for (const auto& b : f.boxes) grid.fill_rectangle(b.pose, {b.length, b.width});
        grid.write_png(out);
    }
    std::printf("wrote %s (%d × %d cells of %.3f m, origin %.2f %.2f)\n", out.c_str(),
                world->static_map().width(), world->static_map().height(), world->static_map().resolution(),
                world->static_map().origin().x, world->static_map().origin().y);
    return 0;
}

int distances(const std::string& world_file, const std::vector<std::string>& faults) {
    const auto world = World::load(world_file);
    Simulation sim(world);
    for (auto& f : parse_faults(faults)) sim.inject(f);
    const DistanceTable t = sim.distances();
    std::printf("%-6s", "");
    for (const auto& w : t.waypoints) std::printf("%8s", w.c_str());
    std::printf("\n");
    for (std::size_t i = 0; i < t.waypoints.size(); ++i) {
        std::printf("%-6s", t.waypoints[i].c_str());
        for (const auto& d : t.metres[i])
            if (d)
                std::printf("%8.2f", *d);
            else
                std::printf("%8s", "-");
        std::printf("\n");
    }
    return 0;
}

}  // namespace

int main(int argc, char** argv) {
    CLI::App app{"plansim-sim: drive kenny in a simulated world, headless"};
    app.require_subcommand(1);
    std::string world_file = "assets/worlds/campus/world.json";
    std::vector<std::string> faults;
    SimulationOptions options;
    double leg_limit = 600;
    double noise = 0;
    std::vector<std::string> legs;
    std::string out = "map.png";
    bool inflated = false;

    auto* drive_cmd = app.add_subcommand("drive", "Drive through waypoints; one line per leg");
    drive_cmd->add_option("waypoints", legs, "Waypoints in order")->required();
    drive_cmd->add_option("--seed", options.seed, "Seed");
    drive_cmd->add_option("--planner", options.navigation.planner.algorithm,
                          "rrtconnect, rrt, rrtstar, prm, kpiece");
    drive_cmd->add_option("--leg-limit", leg_limit, "Sim seconds per leg at most");
    drive_cmd->add_option("--pose-noise", noise, "Pose sensor sigma in m (yaw: a tenth of it in rad)");
    auto* map_cmd = app.add_subcommand("map", "Write the occupancy grid as a PNG");
    map_cmd->add_option("--out", out, "PNG file");
    map_cmd->add_flag("--inflated", inflated, "Grow obstacles by the robot's radius and clearance");
    auto* dist_cmd =
        app.add_subcommand("distances", "Shortest collision-free path lengths between all waypoints");
    for (auto* cmd : {drive_cmd, map_cmd, dist_cmd}) {
        cmd->add_option("--world", world_file, "World file");
        // One value per --fault, so the waypoints after it stay positional.
        cmd->add_option_function<std::string>(
               "--fault", [&faults](const std::string& f) { faults.push_back(f); },
               "A fault as JSON, e.g. {\"type\":\"block_path\",\"from\":\"wp2\",\"to\":\"wp3\"}; repeatable")
            ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll)
            ->trigger_on_parse();
    }
    CLI11_PARSE(app, argc, argv);
    options.pose_sensor.sigma_xy = noise;
    options.pose_sensor.sigma_yaw = noise / 10;
    try {
        if (*drive_cmd) return drive(world_file, options, legs, faults, leg_limit);
        if (*map_cmd) return map(world_file, out, inflated, faults);
        return distances(world_file, faults);
    } catch (const std::exception& e) {
        std::cerr << "plansim-sim: " << e.what() << "\n";
        return 2;
    }
}
