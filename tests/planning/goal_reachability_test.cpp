// Per-goal relaxed reachability, the first step of dropping goals no plan can
// achieve: a goal cut off from the start is unreachable, one merely far away
// is not, and a compound goal is judged on its own.
#include "planning/planner/goal_reachability.hpp"

#include <gtest/gtest.h>

#include "planning/pddl/parser.hpp"
#include "tests/planning/roads_fixture.hpp"

namespace plansim::planner {
namespace {

// a - b - c, and d with no road in: d cannot be reached, c can (two drives).
const char* kProblem = R"((define (problem islands) (:domain roads)
  (:objects a b c d - place)
  (:init (at a) (road a b) (road b c) (road c b))
  (:goal (and (at c) (at d)))))";

std::vector<bool> judge(const std::vector<std::string>& goals) {
    const pddl::Domain domain = pddl::parse_domain(test_support::kRoadsDomain, "roads");
    const pddl::Problem problem = pddl::parse_problem(kProblem, "islands", domain);
    std::vector<pddl::Condition> conditions;
    for (const std::string& g : goals) {
        const std::string text =
            "(define (problem g) (:domain roads) (:objects a b c d - place) (:init) (:goal " + g + "))";
        conditions.push_back(pddl::parse_problem(text, "goal", domain).goal);
    }
    return relaxed_reachable(domain, problem, conditions);
}

TEST(GoalReachability, AGoalWithNoWayInIsUnreachableAndOneFarAwayIsNot) {
    EXPECT_EQ(judge({"(at c)", "(at d)", "(at a)"}), (std::vector<bool>{true, false, true}));
}

TEST(GoalReachability, CompoundGoalsAreJudgedOnTheirOwn) {
    EXPECT_EQ(judge({"(or (at d) (at b))", "(and (at b) (at d))"}), (std::vector<bool>{true, false}));
}

TEST(GoalReachability, DeletesAreIgnored) {
    // Being at a and at c at once is impossible, but reachable once deletes are ignored.
    EXPECT_EQ(judge({"(and (at a) (at c))"}), (std::vector<bool>{true}));
}

}  // namespace
}  // namespace plansim::planner
