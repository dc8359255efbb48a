// Scenario e, and issue 7's "every benchmark domain runs to its goal": the
// first problem of each domain under ../shared/benchmarks, planned by the
// built-in planner and executed by symbolic controllers until every goal holds
// in the knowledge base. Skipped where the benchmarks are absent.
#include <gtest/gtest.h>

#include <filesystem>

#include "planning/pddl/parser.hpp"
#include "planning/plan/plan.hpp"
#include "planning/validation/validator.hpp"
#include "server/mission/mission_run.hpp"
#include "tests/mission/mission_test_support.hpp"

namespace plansim::mission {
namespace {

namespace fs = std::filesystem;
using testing::RecordingSink;

const fs::path kBenchmarks = fs::path(PLANSIM_SHARED_DIR) / "benchmarks";

std::vector<std::string> domains() {
    std::vector<std::string> out;
    if (fs::is_directory(kBenchmarks))
        for (const auto& entry : fs::directory_iterator(kBenchmarks))
            if (fs::is_regular_file(entry.path() / "p01.pddl"))
                out.push_back(entry.path().filename().string());
    std::sort(out.begin(), out.end());
    if (out.empty()) out.push_back("");  // one case, which skips
    return out;
}

struct Outcome {
    MissionOutcome outcome;
    std::vector<nlohmann::json> plans;
    std::size_t achieved = 0;
    std::string trouble;  // the events that explain a re-plan or a failure
};

Outcome run_benchmark(const std::string& name, MissionSpec spec, const fs::path& world) {
    const fs::path dir = kBenchmarks / name;
    const fs::path domain =
        fs::exists(dir / "domain-p01.pddl") ? dir / "domain-p01.pddl" : dir / "domain.pddl";
    spec.world = world.filename().string();
    spec.domain = testing::read_file(domain);
    spec.problem = testing::read_file(dir / "p01.pddl");
    RecordingSink sink;
    MissionRun run(spec, world, testing::artifact_dir("benchmark_" + name), sink);
    Outcome out;
    out.outcome = run.run({});
    out.plans = run.plans();
    out.achieved = sink.of_type("action_achieved").size();
    for (const MissionEvent& e : sink.events())
        if (e.type == "action_failed" || e.type == "precondition_false" || e.type == "action_cancelled" ||
            e.type == "plan_invalid" || e.type == "planning_failed" || e.type == "replan")
            out.trouble += std::to_string(e.sim_time) + " " + e.type + " " + e.data.dump() + "\n";
    // Every plan the mission executed is valid for the problem it was made from.
    const pddl::Domain d = pddl::parse_domain(*spec.domain, domain.string());
    for (const nlohmann::json& p : out.plans) {
        if (!p.contains("plan_text")) continue;
        const pddl::Problem problem = pddl::parse_problem(p["problem_pddl"].get<std::string>(), "problem", d);
        const auto v =
            validation::validate(d, problem, plan::parse_plan(p["plan_text"].get<std::string>(), "plan"));
        EXPECT_TRUE(v.valid) << name << " plan " << p["index"] << ": " << v.reason;
    }
    return out;
}

class BenchmarkDomain : public ::testing::TestWithParam<std::string> {};

TEST_P(BenchmarkDomain, FirstProblemRunsToItsGoal) {
    if (GetParam().empty()) GTEST_SKIP() << kBenchmarks << " is absent";
    MissionSpec spec;
    const Outcome r = run_benchmark(GetParam(), spec, testing::test_world("symbolic"));
    ASSERT_EQ(r.outcome.status, MissionStatus::succeeded) << r.outcome.reason << "\n" << r.trouble;
    EXPECT_EQ(r.outcome.replans, 0) << r.trouble;
    const plan::Plan plan = plan::parse_plan(r.plans.at(0)["plan_text"].get<std::string>(), "plan");
    EXPECT_EQ(r.achieved, plan.steps.size());
    EXPECT_NEAR(r.outcome.sim_duration, r.plans[0]["makespan"].get<double>(), 1e-6);
}

INSTANTIATE_TEST_SUITE_P(Shared, BenchmarkDomain, ::testing::ValuesIn(domains()),
                         [](const ::testing::TestParamInfo<std::string>& info) {
                             std::string name = info.param.empty() ? "none" : info.param;
                             std::replace(name.begin(), name.end(), '-', '_');
                             return name;
                         });

// Rovers whose camera work fails now and then: the mission re-plans from what
// the knowledge base holds and still reaches its goal.
TEST(BenchmarkScenario, RoversReachesItsGoalThroughFailures) {
    if (!fs::is_directory(kBenchmarks / "rovers-time-2002")) GTEST_SKIP() << "no rovers-time-2002";
    MissionSpec spec;
    spec.max_replans = 30;
    spec.seed = 5;
    // Only operators whose failure leaves nothing half done (no at-start
    // deletes): a symbolic world has no sensing to tell where a rover stopped.
    const nlohmann::json flaky = {{"type", "symbolic"}, {"failure_probability", 0.4}};
    const fs::path world = testing::make_world(
        "rovers_flaky",
        {{"controllers", {{"take_image", flaky}, {"calibrate", flaky}, {"*", {{"type", "symbolic"}}}}}});
    const Outcome r = run_benchmark("rovers-time-2002", spec, world);
    ASSERT_EQ(r.outcome.status, MissionStatus::succeeded) << r.outcome.reason << "\n" << r.trouble;
    EXPECT_GT(r.outcome.replans, 0);
}

}  // namespace
}  // namespace plansim::mission
