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
// predicate: the planner unfolds both into the conditions.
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

TEST(PlannerDerived, RecursiveDerivedPredicatesAreRefusedByName) {
    const PlanResult r = plan_for(R"(
(define (domain g) (:predicates (door ?a ?b) (reachable ?a ?b) (at ?a))
  (:derived (reachable ?a ?b) (door ?a ?b))
  (:derived (reachable ?a ?b) (exists (?c) (and (door ?a ?c) (reachable ?c ?b))))
  (:action go :parameters (?a ?b) :precondition (and (at ?a) (reachable ?a ?b))
    :effect (and (not (at ?a)) (at ?b))))
)",
                                  "(define (problem p) (:domain g) (:objects a b c) (:init (at a) (door a b) "
                                  "(door b c)) (:goal (at c)))");
    EXPECT_EQ(r.status, PlanStatus::UnsupportedProblem);
    EXPECT_NE(r.message.find("recursive derived predicate reachable"), std::string::npos) << r.message;
    EXPECT_FALSE(r.plan);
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
