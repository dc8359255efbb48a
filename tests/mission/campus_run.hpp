// A mission on the campus world, run for real (planner, ODE physics, OMPL
// navigation, espeak-ng into the room's noise, pocketsphinx), with what it
// said kept for assertions; every plan it executed is checked with the
// validator against the problem it was made from.
#pragma once

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <functional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "planning/pddl/parser.hpp"
#include "planning/plan/plan.hpp"
#include "planning/validation/validator.hpp"
#include "server/mission/mission_run.hpp"
#include "tests/mission/mission_test_support.hpp"

namespace plansim::mission::testing {

inline const std::filesystem::path kCampus =
    std::filesystem::path(PLANSIM_SOURCE_DIR) / "assets/worlds/campus";

inline std::string source_text(const std::string& relative) {
    std::ifstream in(std::filesystem::path(PLANSIM_SOURCE_DIR) / relative);
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

struct CampusRun {
    // The domain the mission's plans are validated against.
    std::string domain_file = "pddl/exam_reminder/domain_distance.pddl";
    // Whether the mission renders its video as a spec without "render" does.
    // Off unless a test is about the video: rendering is most of a campus
    // mission's time, and what these tests check is what the mission did.
    bool video = false;
    RecordingSink sink;
    MissionOutcome outcome;
    std::vector<nlohmann::json> plans;
    std::vector<Artifact> artifacts;

    std::string trouble() const {
        std::string out;
        for (const MissionEvent& e : sink.events())
            if (e.type == "action_failed" || e.type == "precondition_false" || e.type == "action_cancelled" ||
                e.type == "planning_failed" || e.type == "replan" || e.type == "plan_invalid" ||
                e.type == "goal_dropped" || e.type == "goal_deferred" || e.type == "goal_restored" ||
                e.type.rfind("recovery_", 0) == 0 || e.type == "robot_lost")
                out += std::to_string(e.sim_time) + " " + e.type + " " + e.data.dump() + "\n";
        return out;
    }
    std::size_t count(const std::string& type, const std::string& action_prefix) const {
        std::size_t n = 0;
        for (const MissionEvent& e : sink.of_type(type))
            if (e.data.value("action", std::string()).rfind(action_prefix, 0) == 0) ++n;
        return n;
    }
};

inline void run_campus(nlohmann::json body, const std::string& name, CampusRun& out,
                       std::function<void(MissionRun&, const MissionEvent&)> hook = {}) {
    if (!out.video && !body.contains("render")) body["render"] = {{"video", false}};
    MissionRun run(parse_mission_spec(body), kCampus, testing::artifact_dir(name), out.sink);
    if (hook) out.sink.on_each = [&](const MissionEvent& e) { hook(run, e); };
    out.outcome = run.run({});
    out.plans = run.plans();
    out.artifacts = run.artifacts();
    // Every plan executed is valid for the problem it was made from.
    const pddl::Domain domain =
        pddl::read_domain_file(std::string(PLANSIM_SOURCE_DIR) + "/" + out.domain_file);
    for (const nlohmann::json& p : out.plans) {
        if (!p.contains("plan_text")) continue;
        const pddl::Problem problem =
            pddl::parse_problem(p["problem_pddl"].get<std::string>(), "problem", domain);
        const auto v = validation::validate(domain, problem,
                                            plan::parse_plan(p["plan_text"].get<std::string>(), "plan"));
        EXPECT_TRUE(v.valid) << "plan " << p["index"] << ": " << v.reason;
    }
}

// The mission's events as JSON lines without their wall-clock times: what
// the same seed must give again.
inline std::vector<std::string> event_log(const CampusRun& r) {
    std::vector<std::string> out;
    for (const MissionEvent& e : r.sink.events()) {
        nlohmann::json j = to_json(e);
        j.erase("wall_time");
        out.push_back(j.dump());
    }
    return out;
}

// The goal record of `goal` ("(notified wp3)") in the outcome, or null.
inline nlohmann::json goal_record(const MissionOutcome& outcome, const std::string& goal) {
    for (const nlohmann::json& g : outcome.goals)
        if (g["goal"] == goal) return g;
    return nullptr;
}

}  // namespace plansim::mission::testing
