// The GoalLedger's policy without a world: achieved goals are recorded with
// their time, a goal whose achiever failed is deferred behind the others and
// dropped after its attempts, and a dropped unreachable goal can come back.
#include "server/mission/goal_ledger.hpp"

#include <gtest/gtest.h>

#include "planning/pddl/parser.hpp"
#include "planning/plan/plan.hpp"
#include "tests/mission/mission_test_support.hpp"

namespace plansim::mission {
namespace {

const char* kDomain = R"((define (domain rooms)
  (:requirements :strips :durative-actions)
  (:predicates (notified ?r) (room ?r))
  (:durative-action notify :parameters (?r) :duration (= ?duration 1)
    :condition (at start (room ?r)) :effect (at end (notified ?r)))))";

struct Fixture {
    pddl::Domain domain = pddl::parse_domain(kDomain, "rooms");
    pddl::Problem problem = pddl::parse_problem(
        "(define (problem p) (:domain rooms) (:objects r1 r2) (:init (room r1) (room r2))"
        " (:goal (and (notified r1) (notified r2))))",
        "p", domain);
    testing::RecordingSink sink;
    EventLog log{sink};
    std::vector<pddl::Condition> goals = problem.goal.children;
    // Step 0 notifies r1, step 1 notifies r2.
    plan::Plan plan = plan::parse_plan("0.000: (notify r1) [1.000]\n0.000: (notify r2) [1.000]\n", "plan");
    PlanGraph graph{domain, problem, plan};
};

TEST(GoalLedger, AFailedGoalWaitsBehindTheOthersAndIsDroppedAfterItsAttempts) {
    Fixture f;
    GoalLedger ledger(2, f.log);
    ledger.update(f.goals, f.goals, 0);
    EXPECT_EQ(ledger.plan_goals().size(), 2u);
    ledger.action_failed(f.graph, 0, "not heard", 1);
    ledger.plan_ended();
    ASSERT_EQ(ledger.plan_goals(), std::vector{f.goals[1]});  // r1 waits while r2 is pending
    ledger.update(f.goals, {f.goals[0]}, 2);                  // r2 achieved at 2
    ledger.plan_ended();
    EXPECT_EQ(ledger.plan_goals().size(), 2u);  // r1 back; r2 kept as a goal to hold
    ledger.action_failed(f.graph, 0, "not heard", 3);
    EXPECT_EQ(ledger.goals()[0].status, GoalStatus::dropped);
    EXPECT_EQ(ledger.goals()[0].reason, "not achieved after 2 attempts; last: not heard");
    EXPECT_EQ(ledger.goals()[1].achieved_at, 2.0);
    EXPECT_TRUE(ledger.pending().empty());
    EXPECT_EQ(ledger.to_json()[0]["status"], "dropped");
    EXPECT_EQ(ledger.dropped_summary(), "(notified r1): not achieved after 2 attempts; last: not heard");
}

TEST(GoalLedger, OnlyTheGoalTheFailedStepAchievesCountsAnAttempt) {
    Fixture f;
    GoalLedger ledger(1, f.log);
    ledger.update(f.goals, f.goals, 0);
    f.plan = plan::parse_plan("0.000: (notify r2) [1.000]\n", "plan");
    const PlanGraph only_r2(f.domain, f.problem, f.plan);
    ledger.action_failed(only_r2, 0, "not heard", 1);
    EXPECT_EQ(ledger.goals()[0].status, GoalStatus::pending);
    EXPECT_EQ(ledger.goals()[1].status, GoalStatus::dropped);
}

TEST(GoalLedger, AnUnreachableGoalComesBackAndAGoalPostedLaterJoins) {
    Fixture f;
    GoalLedger ledger(3, f.log);
    ledger.update({f.goals[0]}, {f.goals[0]}, 0);
    ledger.drop(0, "unreachable: door closed", true, 1);
    EXPECT_EQ(ledger.unreachable(), std::vector<std::size_t>{0});
    ledger.restore(0, "it can be reached again", 2);
    EXPECT_EQ(ledger.pending(), std::vector<std::size_t>{0});
    ledger.update(f.goals, f.goals, 3);
    EXPECT_EQ(ledger.goals().size(), 2u);
    EXPECT_EQ(f.sink.of_type("goal_restored").size(), 1u);
}

// "Notify r2, then r1": r1 is left out of the plans until r2 has been
// achieved once, and stays released if r2 stops holding.
TEST(GoalLedger, AGoalOrderedLaterWaitsForTheEarlierOne) {
    Fixture f;
    GoalLedger ledger(3, f.log);
    ledger.set_order({{"(notified r2)", "(notified r1)"}});
    ledger.update(f.goals, f.goals, 0);
    EXPECT_EQ(ledger.plan_goals(), std::vector{f.goals[1]});
    EXPECT_EQ(ledger.held_by_order(), std::vector<std::size_t>{0});
    ledger.update(f.goals, {f.goals[0]}, 5);  // r2 achieved
    EXPECT_TRUE(ledger.held_by_order().empty());
    EXPECT_EQ(ledger.plan_goals().size(), 2u);
    ledger.update(f.goals, f.goals, 6);  // r2 no longer holds
    EXPECT_TRUE(ledger.held_by_order().empty());
}

// A goal held back is no "other goal" for a deferred one to wait behind.
TEST(GoalLedger, ADeferredGoalIsRetriedWhenWhatWaitsForItIsHeld) {
    Fixture f;
    GoalLedger ledger(3, f.log);
    ledger.set_order({{"(notified r1)", "(notified r2)"}});
    ledger.update(f.goals, f.goals, 0);
    ledger.action_failed(f.graph, 0, "not heard", 1);
    ledger.plan_ended();
    EXPECT_TRUE(ledger.only_deferred_pending());
    EXPECT_EQ(ledger.plan_goals(), std::vector{f.goals[0]});
}

}  // namespace
}  // namespace plansim::mission
