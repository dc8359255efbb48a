// The planner on PDDL 2.2 derived predicates and PDDL 3 preferences and
// constraints: what it plans for is planned and validated on the original
// problem; what it cannot plan for is refused by name, never planned around.
#include <gtest/gtest.h>

#include <string>

#include "planning/pddl/parser.hpp"
#include "planning/planner/planner.hpp"

namespace plansim::planner {
namespace {

PlanResult plan_for(const std::string& domain, const std::string& problem, bool anytime = true) {
    const pddl::Domain d = pddl::parse_domain(domain, "domain.pddl");
    const pddl::Problem p = pddl::parse_problem(problem, "problem.pddl", d);
    PlannerOptions o;
    o.time_limit_s = 5;
    o.anytime = anytime;
    return solve(d, p, o);
}

// `ready` is derived, from a base fact and the negation of another derived
// predicate (a higher layer of the rules).
const char* kDerived = R"(
(define (domain lab) (:requirements :derived-predicates :negative-preconditions)
  (:predicates (charged) (door-open) (blocked) (ready) (done))
  (:derived (blocked) (not (door-open)))
  (:derived (ready) (and (charged) (not (blocked))))
  (:action charge :parameters () :effect (charged))
  (:action open :parameters () :effect (door-open))
  (:action work :parameters () :precondition (ready) :effect (done)))
)";

TEST(PlannerDerived, NonRecursiveDerivedPredicatesArePlannedThrough) {
    const PlanResult r = plan_for(kDerived, "(define (problem p) (:domain lab) (:init) (:goal (done)))");
    ASSERT_EQ(r.status, PlanStatus::SolvedSatisficing) << r.message;
    ASSERT_TRUE(r.plan);
    EXPECT_EQ(r.plan->steps.size(), 3u);  // charge, open, work
    EXPECT_EQ(r.plan->steps.back().action.name, "work");
}

// Rooms reachable through doors, a transitive closure: no unfolding is
// finite, so the planner evaluates the rules in each state.
const char* kDoors = R"(
(define (domain g) (:predicates (door ?a ?b) (reachable ?a ?b) (at ?a))
  (:derived (reachable ?a ?b) (door ?a ?b))
  (:derived (reachable ?a ?b) (exists (?c) (and (door ?a ?c) (reachable ?c ?b))))
  (:action teleport :parameters (?a ?b) :precondition (and (at ?a) (reachable ?a ?b))
    :effect (and (not (at ?a)) (at ?b)))
  (:action build :parameters (?a ?b) :precondition (at ?a) :effect (door ?a ?b)))
)";

TEST(PlannerDerived, RecursiveDerivedPredicatesArePlannedThroughAxioms) {
    const PlanResult r =
        plan_for(kDoors,
                 "(define (problem p) (:domain g) (:objects a b c d) (:init (at a) (door a b) "
                 "(door b c) (door c d)) (:goal (at d)))");
    ASSERT_EQ(r.status, PlanStatus::SolvedSatisficing) << r.message;
    ASSERT_EQ(r.plan->steps.size(), 1u);
    EXPECT_EQ(r.plan->steps[0].action.name, "teleport");
    EXPECT_EQ(r.plan->steps[0].action.args[1].name, "d");
}

// The relaxed graph runs through the rules: a goal that is a derived fact
// is reached by building what its body needs.
TEST(PlannerDerived, ADerivedGoalIsReachedThroughItsBody) {
    const PlanResult r =
        plan_for(kDoors,
                 "(define (problem p) (:domain g) (:objects a b c) (:init (at a) (door b c)) "
                 "(:goal (reachable a c)))");
    ASSERT_EQ(r.status, PlanStatus::SolvedSatisficing) << r.message;
    ASSERT_EQ(r.plan->steps.size(), 1u);  // a door from a to b or to c
    EXPECT_EQ(r.plan->steps[0].action.name, "build");
}

TEST(PlannerDerived, RulesThatNegateThemselvesAreRefusedByName) {
    const PlanResult r = plan_for(R"(
(define (domain liar) (:requirements :derived-predicates :negative-preconditions)
  (:predicates (p) (q))
  (:derived (p) (not (p)))
  (:action a :parameters () :precondition (p) :effect (q)))
)",
                                  "(define (problem x) (:domain liar) (:init) (:goal (q)))");
    EXPECT_EQ(r.status, PlanStatus::UnsupportedProblem);
    EXPECT_NE(r.message.find("not stratified"), std::string::npos) << r.message;
}

// A durative action needs the room lit throughout, and the goal wants lamp 1
// off. Lamp 1's switch-off reads no derived fact, but it changes what
// decides `lit`: it must be ordered after the inspection ends, which the
// validator checks of the schedule.
TEST(PlannerDerived, ADerivedInvariantOrdersWhatDecidesIt) {
    const PlanResult r = plan_for(R"(
(define (domain lamps) (:requirements :durative-actions :derived-predicates :negative-preconditions)
  (:predicates (lamp1-on) (lamp2-on) (lit) (inspected))
  (:derived (lit) (or (lamp1-on) (lamp2-on)))
  (:durative-action inspect :parameters () :duration (= ?duration 10)
    :condition (over all (lit)) :effect (at end (inspected)))
  (:durative-action switch-off :parameters () :duration (= ?duration 1)
    :condition (at start (lamp1-on)) :effect (at end (not (lamp1-on)))))
)",
                                  "(define (problem p) (:domain lamps) (:init (lamp1-on)) "
                                  "(:goal (and (inspected) (not (lamp1-on)))))");
    ASSERT_EQ(r.status, PlanStatus::SolvedSatisficing) << r.message;
    ASSERT_EQ(r.plan->steps.size(), 2u);
    const auto& inspect = r.plan->steps[r.plan->steps[0].action.name == "inspect" ? 0 : 1];
    const auto& off = r.plan->steps[r.plan->steps[0].action.name == "inspect" ? 1 : 0];
    EXPECT_GE(off.time + *off.duration, inspect.time + *inspect.duration - 1e-6);
}

const char* kNotify = R"(
(define (domain notify) (:requirements :preferences :constraints)
  (:constants dock)
  (:predicates (at ?a) (notified ?a))
  (:action go :parameters (?a ?b) :precondition (at ?a) :effect (and (not (at ?a)) (at ?b)))
  (:action notify :parameters (?a) :precondition (at ?a) :effect (notified ?a)))
)";

TEST(PlannerPreferences, HardGoalsFirstThenSoftGoalsImproveTheMetric) {
    const std::string problem = R"(
(define (problem n) (:domain notify) (:objects r1 r2)
  (:init (at dock))
  (:goal (and (at dock) (preference n1 (notified r1)) (preference n2 (notified r2))))
  (:metric minimize (+ (is-violated n1) (is-violated n2))))
)";
    const PlanResult first = plan_for(kNotify, problem, false);
    ASSERT_EQ(first.status, PlanStatus::SolvedSatisficing) << first.message;
    EXPECT_EQ(first.metric, 2.0);  // the hard goal holds at once: nothing notified
    const PlanResult better = plan_for(kNotify, problem, true);
    ASSERT_EQ(better.status, PlanStatus::SolvedSatisficing) << better.message;
    EXPECT_EQ(better.metric, 0.0);
}

TEST(PlannerConstraints, AlwaysAndSometimeAreCompiled) {
    // always: every state of the plan is checked, so a goal that needs r1
    // visited cannot be met.
    const PlanResult never = plan_for(kNotify, R"(
(define (problem n) (:domain notify) (:objects r1)
  (:init (at dock)) (:goal (notified r1))
  (:constraints (always (not (at r1)))))
)");
    EXPECT_EQ(never.status, PlanStatus::UnsolvableProven) << never.message;
    // sometime: the plan must pass r2 on its way to r1; the monitor action is
    // not written in it.
    const PlanResult via = plan_for(kNotify, R"(
(define (problem n) (:domain notify) (:objects r1 r2)
  (:init (at dock)) (:goal (at r1))
  (:constraints (and (sometime (at r2)) (always (not (notified r2))))))
)");
    ASSERT_EQ(via.status, PlanStatus::SolvedSatisficing) << via.message;
    bool passed = false;
    for (const auto& step : via.plan->steps) {
        EXPECT_EQ(step.action.name.rfind("plansim-", 0), std::string::npos);
        passed |= step.action.name == "go" && step.action.args.at(1).name == "r2";
    }
    EXPECT_TRUE(passed);
}

TEST(PlannerConstraints, OtherHardConstraintsAreRefusedByName) {
    const PlanResult r = plan_for(kNotify, R"(
(define (problem n) (:domain notify) (:objects r1)
  (:init (at dock)) (:goal (notified r1))
  (:constraints (within 5 (at r1))))
)");
    EXPECT_EQ(r.status, PlanStatus::UnsupportedProblem);
    EXPECT_NE(r.message.find("constraint (within ...)"), std::string::npos) << r.message;
}

TEST(PlannerConstraints, ASoftConstraintIsCountedNotPlannedAround) {
    const PlanResult r = plan_for(kNotify, R"(
(define (problem n) (:domain notify) (:objects r1)
  (:init (at dock)) (:goal (notified r1))
  (:constraints (preference stay (always (at dock))))
  (:metric minimize (is-violated stay)))
)");
    ASSERT_EQ(r.status, PlanStatus::SolvedSatisficing) << r.message;
    EXPECT_EQ(r.metric, 1.0);  // r1 must be visited to notify it
}

}  // namespace
}  // namespace plansim::planner
