// MissionRun end to end with symbolic controllers: the loop on the sim clock,
// against the exam-reminder domain with distances and real planner runs.
#include <gtest/gtest.h>

#include <thread>

#include "planning/pddl/parser.hpp"
#include "planning/plan/plan.hpp"
#include "planning/validation/validator.hpp"
#include "server/mission/mission_run.hpp"
#include "tests/mission/mission_test_support.hpp"

namespace plansim::mission {
namespace {

using testing::RecordingSink;

MissionSpec exam_spec() {
    MissionSpec spec;
    spec.world = "exam_symbolic";
    return spec;
}

// Every plan the mission made is valid for the problem it was made from.
void expect_plans_valid(const MissionRun& run) {
    const std::string domain_text =
        testing::read_file(std::filesystem::path(PLANSIM_SOURCE_DIR) / "pddl/exam_reminder/domain_distance.pddl");
    const pddl::Domain domain = pddl::parse_domain(domain_text, "domain");
    for (const nlohmann::json& p : run.plans()) {
        if (!p.contains("plan_text")) continue;
        const pddl::Problem problem = pddl::parse_problem(p["problem_pddl"].get<std::string>(), "problem", domain);
        const plan::Plan plan = plan::parse_plan(p["plan_text"].get<std::string>(), "plan");
        const auto v = validation::validate(domain, problem, plan);
        EXPECT_TRUE(v.valid) << "plan " << p["index"] << ": " << v.reason;
    }
}

TEST(MissionRun, ExamReminderSucceedsWithEveryRoomNotified) {
    RecordingSink sink;
    MissionRun run(exam_spec(), testing::test_world("exam_symbolic"), testing::artifact_dir("exam"), sink);
    const MissionOutcome outcome = run.run({});
    EXPECT_EQ(outcome.status, MissionStatus::succeeded) << outcome.reason;
    EXPECT_EQ(outcome.replans, 0);
    for (int i = 1; i <= 5; ++i)
        EXPECT_TRUE(run.with_knowledge_base([&](auto& kb) {
            return kb.query_state(std::vector<std::string>{"(notified wp" + std::to_string(i) + ")"}).all_true;
        }));
    const auto plans = run.plans();
    ASSERT_EQ(plans.size(), 1u);
    // The mission lasts as long as its plan: the clock moved from event to event.
    EXPECT_NEAR(outcome.sim_duration, plans[0]["makespan"].get<double>(), 1e-6);
    EXPECT_EQ(sink.of_type("action_achieved").size(), 10u);
    EXPECT_TRUE(sink.of_type("action_failed").empty());
    EXPECT_EQ(sink.events().back().type, "mission_finished");
    expect_plans_valid(run);
}

}  // namespace
}  // namespace plansim::mission
