// plansim-bench-resilience: issue 13's fault matrix. Every fault of the
// matrix x seeds x re-plan strategies is a whole campus mission (planner,
// physics, navigation, speech); the figures are what the issue asks for:
//   - every goal the final world still allows is achieved (per fault: the
//     goals it cannot take away);
//   - no mission ends failed while an achievable goal remained;
//   - every dropped goal has a cause naming the fault;
//   - validate sees an exogenous delete before the broken step is dispatched;
//   - recovery cost: median sim time of a recovered mission over the
//     fault-free one (same seed), and the median wall time of a re-plan.
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <map>
#include <mutex>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "server/mission/mission_run.hpp"

namespace {

using namespace plansim;
using mission::MissionEvent;
using mission::MissionRun;
using nlohmann::json;

class KeepingSink : public mission::EventSink {
public:
    std::function<void(const MissionEvent&)> on_each;
    void on_event(const MissionEvent& e) override {
        events.push_back(e);
        if (on_each) on_each(e);
    }
    std::vector<MissionEvent> events;
};

using Hook = std::function<void(MissionRun&, const MissionEvent&)>;

struct Fault {
    std::string name;
    json faults;                           // the spec's faults
    std::vector<std::string> required;     // rooms the final world still allows
    std::vector<std::string> cause_words;  // a dropped goal's cause names one of them
    // Faults that react to the mission: a fresh hook for each run, as a hook keeps state.
    std::function<Hook()> make_hook;
    bool may_fail = false;  // no goal is achievable: failed is the right end
};

// The noisy room quietens 60 s after its first failed notification.
Hook clear_noise_60_s_after_a_failure() {
    return [cleared = false](MissionRun& run, const MissionEvent& e) mutable {
        if (cleared || e.type != "action_failed" || e.data["action"] != "(notify_waypoint kenny wp3)") return;
        cleared = true;
        run.inject_fault(sim::faults::scheduled_at(e.sim_time + 60, sim::faults::clear("loud")));
    };
}

// Someone tells the knowledge base that wp3 and wp4 are no longer connected
// as kenny sets off towards wp3.
Hook delete_a_connection_ahead() {
    return [done = false](MissionRun& run, const MissionEvent& e) mutable {
        if (done || e.type != "action_dispatched" || e.data["action"] != "(goto_waypoint kenny wp2 wp3)")
            return;
        done = true;
        run.with_knowledge_base([](auto& kb) { kb.remove_fact("(connected wp3 wp4)"); });
    };
}

const std::vector<std::string> kAll = {"wp1", "wp2", "wp3", "wp4", "wp5"};

std::vector<Fault> matrix() {
    std::vector<Fault> m;
    m.push_back({"block_path wp2-wp3",
                 json::parse(R"([{"at": 1, "type": "block_path", "from": "wp2", "to": "wp3"}])"),
                 kAll,
                 {"blocked"},
                 {},
                 false});
    m.push_back({"close_door door3",
                 json::parse(R"([{"at": 100, "type": "close_door", "door": "door3"}])"),
                 {"wp1", "wp2", "wp4", "wp5"},
                 {"door3"},
                 {},
                 false});
    m.push_back({"noise -5 dB permanent",
                 json::parse(R"([{"type": "noise", "waypoint": "wp3", "snr_db": -5}])"),
                 {"wp1", "wp2", "wp4", "wp5"},
                 {"dB"},
                 {},
                 false});
    m.push_back({"noise -5 dB cleared after 60 s",
                 json::parse(R"([{"id": "loud", "type": "noise", "waypoint": "wp3", "snr_db": -5}])"),
                 kAll,
                 {"dB"},
                 clear_noise_60_s_after_a_failure,
                 false});
    m.push_back({"kidnap to wp4",
                 json::parse(R"([{"at": 120, "type": "kidnap", "to": "wp4"}])"),
                 kAll,
                 {"kidnap"},
                 {},
                 false});
    m.push_back({"motor 0.3",
                 json::parse(R"([{"at": 30, "type": "motor", "wheel": "left", "factor": 0.3}])"),
                 kAll,
                 {"motor"},
                 {},
                 false});
    m.push_back({"motor 0 (dead)",
                 json::parse(R"([{"at": 30, "type": "motor", "wheel": "left", "factor": 0}])"),
                 {},
                 {"motor"},
                 {},
                 true});
    m.push_back({"exogenous delete (connected wp3 wp4)",
                 json::array(),
                 kAll,
                 {"connected"},
                 delete_a_connection_ahead,
                 false});
    return m;
}

double median(std::vector<double> v) {
    if (v.empty()) return 0;
    std::sort(v.begin(), v.end());
    const std::size_t n = v.size();
    return n % 2 ? v[n / 2] : (v[n / 2 - 1] + v[n / 2]) / 2;
}

struct Run {
    mission::MissionOutcome outcome;
    std::vector<MissionEvent> events;
    std::vector<json> plans;
};

Run run_mission(const std::string& world, const json& faults, int seed, const std::string& strategy,
                Hook hook) {
    // No video: the bench measures how missions recover, not how they are drawn.
    json body = {{"seed", seed}, {"replan", {{"strategy", strategy}}}, {"render", {{"video", false}}}};
    if (!faults.empty()) body["faults"] = faults;
    KeepingSink sink;
    const auto artifacts = std::filesystem::temp_directory_path() / "plansim-bench-resilience";
    MissionRun run(mission::parse_mission_spec(body), world, artifacts, sink);
    if (hook) sink.on_each = [&](const MissionEvent& e) { hook(run, e); };
    Run out;
    out.outcome = run.run({});
    out.events = sink.events;
    out.plans = run.plans();
    return out;
}

std::string goal_status(const Run& r, const std::string& wp) {
    for (const json& g : r.outcome.goals)
        if (g["goal"] == "(notified " + wp + ")") return g["status"];
    return "missing";
}

// validate: the broken step's dispatch comes after a plan_invalid that follows the delete.
bool caught_before_dispatch(const Run& r) {
    double deleted = -1;
    bool invalid = false;
    for (const MissionEvent& e : r.events) {
        if (e.type == "fact_removed" && e.data["fact"] == "(connected wp3 wp4)" &&
            e.data["source"] == "exogenous")
            deleted = e.sim_time;
        if (deleted >= 0 && e.type == "plan_invalid") invalid = true;
        if (deleted >= 0 && e.type == "action_dispatched" &&
            e.data["action"] == "(goto_waypoint kenny wp3 wp4)")
            return invalid;
    }
    return deleted >= 0;  // the broken step was never dispatched
}

}  // namespace

int main(int argc, char** argv) {
    CLI::App app{"Issue 13's fault matrix on the campus: recovery rates and costs"};
    int seeds = 10;
    std::string world = std::string(PLANSIM_SOURCE_DIR) + "/assets/worlds/campus";
    app.add_option("--seeds", seeds, "seeds 1..N")->check(CLI::PositiveNumber);
    app.add_option("--world", world, "world folder");
    std::string only;
    app.add_option("--only", only, "run the faults whose name contains this");
    CLI11_PARSE(app, argc, argv);
    std::setvbuf(stdout, nullptr, _IOLBF, 0);  // a row as soon as it is measured

    std::map<std::pair<int, std::string>, double> fault_free;
    for (const std::string strategy : {"on_failure", "validate"})
        for (int seed = 1; seed <= seeds; ++seed)
            fault_free[{seed, strategy}] =
                run_mission(world, json::array(), seed, strategy, {}).outcome.sim_duration;

    std::printf(
        "| fault | strategy | runs | allowed goals achieved | failed with a goal achievable | dropped goals "
        "naming the fault | median sim time / fault-free |\n|---|---|---|---|---|---|---|\n");
    std::vector<double> replan_ms;
    int validate_runs = 0, validate_caught = 0, bad = 0;
    for (const Fault& fault : matrix())
        for (const std::string strategy : {"on_failure", "validate"}) {
            if (fault.name.find(only) == std::string::npos) continue;
            int all_allowed = 0, failed_achievable = 0, dropped = 0, named = 0;
            std::vector<double> ratios;
            for (int seed = 1; seed <= seeds; ++seed) {
                const Run r = run_mission(world, fault.faults, seed, strategy,
                                          fault.make_hook ? fault.make_hook() : Hook{});
                const bool ok =
                    std::all_of(fault.required.begin(), fault.required.end(),
                                [&](const std::string& wp) { return goal_status(r, wp) == "achieved"; });
                all_allowed += ok;
                if (r.outcome.status == mission::MissionStatus::failed && !fault.may_fail) {
                    ++failed_achievable;
                    std::fprintf(stderr, "%s, %s, seed %d: failed: %s\n", fault.name.c_str(),
                                 strategy.c_str(), seed, r.outcome.reason.c_str());
                }
                for (const json& g : r.outcome.goals) {
                    if (g["status"] != "dropped") continue;
                    ++dropped;
                    const std::string why = g["reason"];
                    const bool names =
                        std::any_of(fault.cause_words.begin(), fault.cause_words.end(),
                                    [&](const std::string& w) { return why.find(w) != std::string::npos; });
                    named += names;
                    if (!names)
                        std::fprintf(stderr, "%s, seed %d: cause names no fault: %s\n", fault.name.c_str(),
                                     seed, why.c_str());
                }
                if (!ok)
                    std::fprintf(stderr, "%s, %s, seed %d: %s: %s\n", fault.name.c_str(), strategy.c_str(),
                                 seed, std::string(to_string(r.outcome.status)).c_str(),
                                 r.outcome.reason.c_str());
                bad += !ok || (r.outcome.status == mission::MissionStatus::failed && !fault.may_fail);
                if (r.outcome.status != mission::MissionStatus::failed)
                    ratios.push_back(r.outcome.sim_duration / fault_free[{seed, strategy}]);
                for (const json& p : r.plans)
                    if (p["index"].get<int>() > 0 && p.contains("statistics"))
                        replan_ms.push_back(1000 * (p["statistics"]["grounding_s"].get<double>() +
                                                    p["statistics"]["search_s"].get<double>()));
                if (strategy == "validate" && fault.name.rfind("exogenous", 0) == 0) {
                    ++validate_runs;
                    validate_caught += caught_before_dispatch(r);
                }
            }
            // A mission that failed has no recovered duration to compare.
            char ratio[32] = "n/a: every run failed";
            if (!ratios.empty()) std::snprintf(ratio, sizeof ratio, "%.2f", median(ratios));
            std::printf("| %s | %s | %d | %d/%d | %d | %d/%d | %s |\n", fault.name.c_str(), strategy.c_str(),
                        seeds, all_allowed, seeds, failed_achievable, named, dropped, ratio);
        }
    std::printf("\nvalidate saw the exogenous delete before the broken step was dispatched: %d/%d\n",
                validate_caught, validate_runs);
    std::printf("re-planning wall time: median %.1f ms over %zu re-plans (target < 50 ms)\n",
                median(replan_ms), replan_ms.size());
    std::filesystem::remove_all(std::filesystem::temp_directory_path() / "plansim-bench-resilience");
    return bad ? 1 : 0;
}
