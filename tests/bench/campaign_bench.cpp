// plansim-bench-campaign: campaigns' throughput and their report's cost.
//   1. Campus missions (real physics, video off, random faults): missions per
//      second on one thread, then on every core; the figure is the ratio of
//      the second to cores x the first (target >= 0.9: parallel missions must
//      not serialise on a process-wide lock such as ODE's random state).
//   2. The report (report.json, report.html, four plots) over 1,000 finished
//      missions (the exam reminder with symbolic controllers, so they finish
//      in seconds): the median of 5 builds (target < 1 s).
//   3. --readme: the README's example campaign (3 variants x 30 seeds) timed.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <thread>

#include <CLI/CLI.hpp>

#include "server/campaign/campaign_folder.hpp"

namespace {

namespace campaign = plansim::campaign;
namespace fs = std::filesystem;
using nlohmann::json;

double seconds_since(std::chrono::steady_clock::time_point t) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
}

// Runs the campaign in a fresh folder on `jobs` threads; returns the wall time.
double run_campaign(const json& body, const fs::path& dir, const campaign::WorldLookup& lookup,
                    std::size_t jobs) {
    fs::remove_all(dir);
    const campaign::CampaignSpec spec = campaign::parse_campaign_spec(body);
    campaign::write_campaign(dir, spec, campaign::expand(spec, lookup));
    const auto t0 = std::chrono::steady_clock::now();
    campaign::run_local(dir, lookup, jobs, nullptr);
    return seconds_since(t0);
}

json campus(std::size_t seeds) {
    return {{"name", "bench campus"},
            {"template",
             {{"goals", {"(notified wp1)", "(notified wp2)"}},
              {"faults", json::array({{{"type", "block_path"},
                                       {"corridor", "random"},
                                       {"at", {{"uniform", json::array({0, 60})}}},
                                       {"probability", 0.8}},
                                      {{"type", "noise"},
                                       {"room", "random"},
                                       {"snr_db", {{"uniform", json::array({-10, 10})}}},
                                       {"probability", 0.5}}})}}},
            {"seeds", {{"from", 1}, {"count", seeds}}}};
}

}  // namespace

int main(int argc, char** argv) {
    CLI::App app{"Campaign throughput against cores x the single-mission rate, and the report's cost"};
    std::size_t missions = 200, report_missions = 1000;
    std::size_t cores = std::max(1u, std::thread::hardware_concurrency());
    bool readme = false;
    app.add_option("--missions", missions, "campus missions per throughput run")->check(CLI::PositiveNumber);
    app.add_option("--report-missions", report_missions, "finished missions the report is built over");
    app.add_option("--cores", cores, "threads of the parallel run")->check(CLI::PositiveNumber);
    app.add_flag("--readme", readme,
                 "also time the README's example campaign (assets/campaigns/strategies.json)");
    CLI11_PARSE(app, argc, argv);
    const fs::path src(PLANSIM_SOURCE_DIR), tmp = fs::temp_directory_path() / "plansim-bench-campaign";
    const campaign::WorldLookup worlds = [&](const std::string& w) { return src / "assets/worlds" / w; };

    // 1. Throughput. Each run has one fault-free baseline more than `missions`.
    const double one = run_campaign(campus(missions), tmp / "one", worlds, 1);
    const double all = run_campaign(campus(missions), tmp / "all", worlds, cores);
    const double n = static_cast<double>(missions + 1);
    const double single_rate = n / one, parallel_rate = n / all;
    std::printf("campus missions: %zu (+1 baseline)\n", missions);
    std::printf("  1 thread:   %.1f s, %.3f missions/s\n", one, single_rate);
    std::printf("  %zu threads: %.1f s, %.3f missions/s\n", cores, all, parallel_rate);
    std::printf("  throughput / (cores x single rate) = %.2f (target >= 0.90)\n",
                parallel_rate / (cores * single_rate));

    // 2. The report over finished missions.
    const fs::path world = tmp / "worlds/exam_flaky";
    fs::create_directories(world);
    std::ofstream(world / "world.json")
        << json{{"name", "exam_flaky"},
                {"domain", (src / "pddl/exam_reminder/domain_distance.pddl").string()},
                {"problem", (src / "pddl/exam_reminder/problem_distance.pddl").string()},
                {"controllers",
                 {{"notify_waypoint", {{"type", "symbolic"}, {"failure_probability", 0.3}}},
                  {"*", {{"type", "symbolic"}}}}}};
    const campaign::WorldLookup symbolic = [&](const std::string& w) { return tmp / "worlds" / w; };
    const json flaky = {
        {"name", "bench report"},
        {"template",
         {{"world", "exam_flaky"}, {"goals", {"(notified wp1)", "(notified wp2)", "(notified wp3)"}}}},
        {"seeds", {{"from", 1}, {"count", report_missions / 2}}},
        {"variants",
         json::array({{{"name", "none"}, {"patch", {{"replan", {{"strategy", "none"}}}}}},
                      {{"name", "alg1"}, {"patch", {{"replan", {{"strategy", "on_failure"}}}}}}})}};
    const double ran = run_campaign(flaky, tmp / "report", symbolic, cores);
    std::vector<double> builds;
    for (int i = 0; i < 5; ++i) {
        const auto t0 = std::chrono::steady_clock::now();
        campaign::write_report(tmp / "report");
        builds.push_back(seconds_since(t0));
    }
    std::sort(builds.begin(), builds.end());
    std::printf(
        "report over %zu finished missions (run in %.1f s): median %.3f s of 5 builds (target < 1 s)\n",
        report_missions / 2 * 2, ran, builds[2]);

    // 3. The README's example.
    if (readme) {
        std::ifstream in(src / "assets/campaigns/strategies.json");
        const double t = run_campaign(json::parse(in), tmp / "readme", worlds, cores);
        const json report = campaign::write_report(tmp / "readme");
        std::printf("README example (%s missions): %.1f s on %zu threads (target < 180 s)\n",
                    report["missions"].dump().c_str(), t, cores);
        for (const json& v : report["variants"])
            std::printf("  %s: %d succeeded, %d partially, %d failed\n", v["name"].get<std::string>().c_str(),
                        v["succeeded"]["count"].get<int>(), v["partially_succeeded"]["count"].get<int>(),
                        v["failed"]["count"].get<int>());
    }
    return 0;
}
