// plansim-bench-mission: how much faster than its simulated duration the
// paper's five-room mission runs on this machine, without rendering and with
// speech synthesis and recognition included. Each run is a whole MissionRun
// (planning, physics, navigation, speech); the figure is the median over the
// runs of simulated seconds per wall-clock second. Target: at least 100x.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <vector>

#include <CLI/CLI.hpp>

#include "server/mission/mission_run.hpp"

namespace {

class CountingSink : public plansim::mission::EventSink {
public:
    void on_event(const plansim::mission::MissionEvent&) override { ++events; }
    std::size_t events = 0;
};

double median(std::vector<double> v) {
    std::sort(v.begin(), v.end());
    const std::size_t n = v.size();
    return n % 2 ? v[n / 2] : (v[n / 2 - 1] + v[n / 2]) / 2;
}

}  // namespace

int main(int argc, char** argv) {
    CLI::App app{"The five-room exam-reminder mission on the campus, timed"};
    int runs = 5;
    std::string world = std::string(PLANSIM_SOURCE_DIR) + "/assets/worlds/campus";
    app.add_option("--runs", runs, "missions to run")->check(CLI::PositiveNumber);
    app.add_option("--world", world, "world folder");
    CLI11_PARSE(app, argc, argv);

    const auto artifacts = std::filesystem::temp_directory_path() / "plansim-bench-mission";
    std::vector<double> ratios, walls;
    double sim = 0;
    for (int i = 0; i < runs; ++i) {
        CountingSink sink;
        plansim::mission::MissionSpec spec;
        spec.render.video = false;  // the simulation's speed, not the renderer's
        const auto start = std::chrono::steady_clock::now();
        plansim::mission::MissionRun run(spec, world, artifacts, sink);
        const plansim::mission::MissionOutcome outcome = run.run({});
        const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        if (outcome.status != plansim::mission::MissionStatus::succeeded) {
            std::fprintf(stderr, "run %d: %s: %s\n", i + 1, std::string(to_string(outcome.status)).c_str(),
                         outcome.reason.c_str());
            return 1;
        }
        sim = outcome.sim_duration;
        walls.push_back(wall);
        ratios.push_back(outcome.sim_duration / wall);
        std::printf("run %d: simulated %.1f s in %.3f s wall (%.0fx), %zu events\n", i + 1,
                    outcome.sim_duration, wall, outcome.sim_duration / wall, sink.events);
    }
    std::filesystem::remove_all(artifacts);
    std::printf(
        "five-room mission: simulated %.1f s, median wall %.3f s, median speed-up %.0fx (target >= 100x)\n",
        sim, median(walls), median(ratios));
    return 0;
}
