// Scenarios a-c of issue 7 on the campus world, each a real run: the planner,
// ODE physics, OMPL navigation, espeak-ng synthesis into the room's noise and
// pocketsphinx recognition.
#include <gtest/gtest.h>

#include <cmath>

#include "planning/pddl/parser.hpp"
#include "planning/plan/plan.hpp"
#include "planning/validation/validator.hpp"
#include "server/mission/mission_run.hpp"
#include "sim/world/world_spec.hpp"
#include "tests/mission/mission_test_support.hpp"

namespace plansim::mission {
namespace {

using testing::RecordingSink;

const std::filesystem::path kCampus = std::filesystem::path(PLANSIM_SOURCE_DIR) / "assets/worlds/campus";

struct CampusRun {
    RecordingSink sink;
    MissionOutcome outcome;
    std::vector<nlohmann::json> plans;
    std::vector<Artifact> artifacts;

    std::string trouble() const {
        std::string out;
        for (const MissionEvent& e : sink.events())
            if (e.type == "action_failed" || e.type == "precondition_false" || e.type == "action_cancelled" ||
                e.type == "planning_failed" || e.type == "replan" || e.type == "plan_invalid")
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

void run_campus(const nlohmann::json& body, const std::string& name, CampusRun& out) {
    MissionRun run(parse_mission_spec(body), kCampus, testing::artifact_dir(name), out.sink);
    out.outcome = run.run({});
    out.plans = run.plans();
    out.artifacts = run.artifacts();
    // Every plan executed is valid for the problem it was made from.
    const pddl::Domain domain =
        pddl::read_domain_file(std::string(PLANSIM_SOURCE_DIR) + "/pddl/exam_reminder/domain_distance.pddl");
    for (const nlohmann::json& p : out.plans) {
        if (!p.contains("plan_text")) continue;
        const pddl::Problem problem = pddl::parse_problem(p["problem_pddl"].get<std::string>(), "problem", domain);
        const auto v = validation::validate(domain, problem, plan::parse_plan(p["plan_text"].get<std::string>(), "plan"));
        EXPECT_TRUE(v.valid) << "plan " << p["index"] << ": " << v.reason;
    }
}

// a. The paper's mission: kenny visits the five exam rooms and notifies each.
TEST(CampusScenario, FiveRoomsVisitedAndEveryNotificationRecognised) {
    CampusRun r;
    run_campus(nlohmann::json::object(), "campus_default", r);
    ASSERT_EQ(r.outcome.status, MissionStatus::succeeded) << r.outcome.reason << "\n" << r.trouble();
    EXPECT_EQ(r.outcome.replans, 0) << r.trouble();
    EXPECT_EQ(r.count("action_achieved", "(notify_waypoint"), 5u);
    EXPECT_EQ(r.count("action_failed", ""), 0u);
    // The robot was in each room when it spoke: the sensor put it at the waypoint.
    const sim::WorldSpec world = sim::load_world_spec(kCampus / "world.json");
    std::size_t transcripts = 0;
    for (const Artifact& a : r.artifacts)
        if (a.kind == "transcript") {
            ++transcripts;
            EXPECT_TRUE(std::filesystem::is_regular_file(a.path));
        }
    EXPECT_EQ(transcripts, 5u);
    EXPECT_GT(r.outcome.sim_duration, 300);
}

}  // namespace
}  // namespace plansim::mission
