// plansim-bench-sim: the simulation's speed goals (issue 4), measured in one run.
//   navigation without rendering: real-time factor (target ≥ 200×)
//   OMPL global plan on the campus: median time (target < 20 ms)
// Run: cmake --build BUILD --target bench-sim   (or BUILD/tests/bench/plansim-bench-sim --repeat 5)
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <ctime>
#include <vector>

#include <CLI/CLI.hpp>

#include "sim/map/geodesic.hpp"
#include "sim/simulation.hpp"

namespace {

using namespace plansim::sim;
using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t0) {
    return std::chrono::duration<double>(Clock::now() - t0).count();
}

// This thread's CPU time: on a shared machine, wall time also counts the
// other processes' turns.
double cpu_seconds() {
    timespec t{};
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
    return double(t.tv_sec) + 1e-9 * double(t.tv_nsec);
}

double median(std::vector<double> v) {
    std::sort(v.begin(), v.end());
    return v.size() % 2 ? v[v.size() / 2] : (v[v.size() / 2 - 1] + v[v.size() / 2]) / 2;
}

double quantile(std::vector<double> v, double q) {
    std::sort(v.begin(), v.end());
    return v[std::min(v.size() - 1, std::size_t(q * double(v.size())))];
}

// The exam-reminder tour, driven with navigation and physics, no rendering.
struct Factor {
    double wall = 0, cpu = 0;  // sim seconds per wall second, per CPU second
};

Factor navigation_real_time_factor(const std::shared_ptr<const World>& world, std::uint32_t seed,
                                   int& failures) {
    SimulationOptions options;
    options.seed = seed;
    Simulation sim(world, options);
    const auto t0 = Clock::now();
    const double c0 = cpu_seconds();
    for (const char* goal : {"wp1", "wp2", "wp3", "wp4", "wp5", "wp0"}) {
        sim.navigate_to(goal);
        if (sim.run_navigation(600).state != NavigationState::reached) ++failures;
    }
    return {sim.time() / seconds_since(t0), sim.time() / (cpu_seconds() - c0)};
}

// ODE alone: the robot driving a slow circle in the lobby.
Factor physics_real_time_factor(const std::shared_ptr<const World>& world) {
    PhysicsWorld physics(world->geometry(), RobotSpec{}, {0, 0, 0}, 1);
    physics.set_wheel_speeds(3.0, 4.0);
    const int steps = 20000;
    const auto t0 = Clock::now();
    const double c0 = cpu_seconds();
    for (int i = 0; i < steps; ++i) physics.step(0.005);
    return {steps * 0.005 / seconds_since(t0), steps * 0.005 / (cpu_seconds() - c0)};
}

void print_factor(const char* what, const std::vector<Factor>& runs, const char* target) {
    std::vector<double> wall, cpu;
    for (const auto& f : runs) {
        wall.push_back(f.wall);
        cpu.push_back(f.cpu);
    }
    std::printf("%s real-time factor median %5.0f× wall (min %.0f, max %.0f), %5.0f× CPU time; %zu runs%s\n",
                what, median(wall), *std::min_element(wall.begin(), wall.end()),
                *std::max_element(wall.begin(), wall.end()), median(cpu), runs.size(), target);
}

}  // namespace

int main(int argc, char** argv) {
    CLI::App app{"plansim-bench-sim: navigation real-time factor and global plan time on the campus"};
    std::string world_file = std::string(PLANSIM_SOURCE_DIR) + "/assets/worlds/campus/world.json";
    int repeat = 5;
    std::string algorithm = "rrtconnect";
    app.add_option("--world", world_file, "World file");
    app.add_option("--repeat", repeat, "Tours driven and plans made per pair")->check(CLI::PositiveNumber);
    app.add_option("--planner", algorithm, "Global planner to time");
    CLI11_PARSE(app, argc, argv);

    const auto t_load = Clock::now();
    const auto world = World::load(world_file);
    std::printf("world %s: loaded with its map in %.1f ms\n", world->spec().name.c_str(),
                1e3 * seconds_since(t_load));

    std::vector<Factor> physics, navigation;
    int failures = 0;
    for (int i = 0; i < repeat; ++i) {
        physics.push_back(physics_real_time_factor(world));
        navigation.push_back(navigation_real_time_factor(world, std::uint32_t(i + 1), failures));
    }
    print_factor("physics alone (ODE, 5 ms steps):     ", physics, "");
    print_factor("navigation, no rendering (6-leg tour):", navigation, "; target ≥ 200×");
    std::printf("  legs not reached: %d\n", failures);

    const Simulation sim(world);
    GlobalPlannerOptions options;
    options.algorithm = algorithm;
    const GlobalPlanner planner(sim.robot_map(), options);
    std::vector<double> plan_ms, plan_cpu_ms, lengths_ratio;
    int no_path = 0;
    const auto& wps = world->spec().waypoints;
    for (std::size_t a = 0; a < wps.size(); ++a)
        for (std::size_t b = 0; b < wps.size(); ++b) {
            if (a == b) continue;
            const auto shortest = DistanceField(sim.robot_map(), {wps[a].pose.x, wps[a].pose.y})
                                      .to({wps[b].pose.x, wps[b].pose.y});
            for (int s = 0; s < repeat; ++s) {
                const auto t0 = Clock::now();
                const double c0 = cpu_seconds();
                const auto path =
                    planner.plan(wps[a].pose, wps[b].pose, std::uint32_t(1000 * a + 10 * b + s + 1));
                plan_cpu_ms.push_back(1e3 * (cpu_seconds() - c0));
                plan_ms.push_back(1e3 * seconds_since(t0));
                if (!path)
                    ++no_path;
                else if (shortest)
                    lengths_ratio.push_back(path_length(*path) / *shortest);
            }
        }
    std::printf("global plan (%s + simplification), %zu plans between %zu waypoints:\n", algorithm.c_str(),
                plan_ms.size(), wps.size());
    std::printf(
        "  time median %.2f ms, p90 %.2f ms, max %.2f ms (target median < 20 ms); %d without a path\n",
        median(plan_ms), quantile(plan_ms, 0.9), *std::max_element(plan_ms.begin(), plan_ms.end()), no_path);
    std::printf("  CPU time median %.2f ms, p90 %.2f ms\n", median(plan_cpu_ms), quantile(plan_cpu_ms, 0.9));
    if (!lengths_ratio.empty())
        std::printf("  path length / grid-shortest length: median %.3f, p90 %.3f\n", median(lengths_ratio),
                    quantile(lengths_ratio, 0.9));

    const auto t_dist = Clock::now();
    const DistanceTable table = sim.distances();
    std::printf("waypoint distance table (%zu × %zu, Dijkstra on the grid): %.1f ms\n",
                table.waypoints.size(), table.waypoints.size(), 1e3 * seconds_since(t_dist));
    return failures == 0 && no_path == 0 ? 0 : 1;
}
