// The validator on PDDL 2.2 derived predicates and PDDL 3 preferences and
// constraints. VAL cannot run here, so each case is small enough to check by
// hand; the expected verdicts and metrics follow the PDDL 2.2 / PDDL 3 papers.
#include <gtest/gtest.h>

#include <string>

#include "planning/pddl/parser.hpp"
#include "planning/plan/plan.hpp"
#include "planning/validation/validator.hpp"

namespace plansim::validation {
namespace {

struct Task {
    pddl::Domain domain;
    pddl::Problem problem;
};

Task task(const std::string& domain, const std::string& problem) {
    Task t;
    t.domain = pddl::parse_domain(domain, "domain.pddl");
    t.problem = pddl::parse_problem(problem, "problem.pddl", t.domain);
    return t;
}

ValidationResult check(const Task& t, const std::string& plan) {
    return validate(t.domain, t.problem, plan::parse_plan(plan, "plan.txt"));
}

// A robot on a graph of rooms. `reachable` is the transitive closure of open
// doors; `cut-off` reads its negation, so it sits a stratum above.
const char* kGraph = R"(
(define (domain graph) (:requirements :derived-predicates :negative-preconditions)
  (:predicates (door ?a ?b) (at ?a) (reachable ?a ?b) (cut-off ?a) (notified ?a))
  (:derived (reachable ?a ?b) (door ?a ?b))
  (:derived (reachable ?a ?b) (exists (?c) (and (door ?a ?c) (reachable ?c ?b))))
  (:derived (cut-off ?a) (exists (?h) (and (at ?h) (not (reachable ?h ?a)) (not (= ?h ?a)))))
  (:action teleport :parameters (?from ?to)
    :precondition (and (at ?from) (reachable ?from ?to))
    :effect (and (not (at ?from)) (at ?to)))
  (:action close :parameters (?a ?b) :precondition (door ?a ?b) :effect (not (door ?a ?b)))
  (:action notify :parameters (?a) :precondition (not (cut-off ?a)) :effect (notified ?a)))
)";

const char* kRooms = R"(
(define (problem rooms) (:domain graph) (:objects r1 r2 r3 r4)
  (:init (at r1) (door r1 r2) (door r2 r3))
  (:goal (at r3)))
)";

TEST(ValidatorDerived, ADerivedPredicateIsTheFixpointOfItsRules) {
    const Task t = task(kGraph, kRooms);
    // r1 -> r3 takes two doors: only the recursive rule gives it.
    const ValidationResult ok = check(t, "0.000: (teleport r1 r3)\n");
    EXPECT_TRUE(ok.valid) << ok.reason;
    EXPECT_TRUE(ok.final_state.holds({"reachable", {{"r1"}, {"r3"}}}));  // closed, not just stored
    // After the door r2-r3 closes, r3 is no longer reachable.
    const ValidationResult bad = check(t, "0.000: (close r2 r3)\n0.001: (teleport r1 r3)\n");
    EXPECT_FALSE(bad.valid);
    EXPECT_EQ(bad.step, 1u);
    EXPECT_EQ(bad.condition, "(reachable r1 r3)");
}

TEST(ValidatorDerived, NegationReadsALowerStratum) {
    const Task t = task(kGraph, R"(
(define (problem rooms) (:domain graph) (:objects r1 r2 r3 r4)
  (:init (at r1) (door r1 r2) (door r2 r3))
  (:goal (notified r3)))
)");
    EXPECT_TRUE(check(t, "0.000: (notify r3)\n").valid);
    const ValidationResult cut = check(t, "0.000: (notify r4)\n");
    EXPECT_FALSE(cut.valid);  // r4 has no door: cut off
    EXPECT_EQ(cut.condition, "(not (cut-off r4))");
}

TEST(ValidatorDerived, RulesThatNegateThemselvesAreRefused) {
    const Task t = task(R"(
(define (domain loop) (:predicates (p) (q) (r))
  (:derived (p) (not (q))) (:derived (q) (not (p)))
  (:action a :parameters () :precondition (p) :effect (r)))
)",
                        "(define (problem l) (:domain loop) (:init) (:goal (r)))");
    const ValidationResult r = check(t, "0.000: (a)\n");
    EXPECT_FALSE(r.valid);
    EXPECT_NE(r.reason.find("not stratified"), std::string::npos) << r.reason;
}

// Soft goals: "notify every room if you can; the dock is a must".
const char* kNotify = R"(
(define (domain notify) (:requirements :preferences :constraints)
  (:constants dock)
  (:predicates (at ?a) (notified ?a) (charged))
  (:action go :parameters (?a ?b) :precondition (at ?a) :effect (and (not (at ?a)) (at ?b)))
  (:action notify :parameters (?a)
    :precondition (and (at ?a) (preference charged-first (charged)))
    :effect (notified ?a))
  (:action charge :parameters () :precondition (at dock) :effect (charged)))
)";

std::string notify_problem(const std::string& constraints) {
    return R"(
(define (problem n) (:domain notify) (:objects r1 r2)
  (:init (at dock))
  (:goal (and (at dock) (forall (?r) (preference everyone (notified ?r))) (preference (charged))))
)" + constraints +
           R"(
  (:metric minimize (+ (* 10 (is-violated everyone)) (is-violated charged-first))))
)";
}

TEST(ValidatorPreferences, ViolationsCountIntoTheMetric) {
    const Task t = task(kNotify, notify_problem(""));
    // Nothing notified: three instances of `everyone` violated (dock, r1, r2).
    const ValidationResult none = check(t, "");
    ASSERT_TRUE(none.valid) << none.reason;
    EXPECT_EQ(none.metric, 30.0);
    // r1 notified before charging (one violation of charged-first), r2 after.
    const ValidationResult some = check(t,
                                        "0: (go dock r1)\n1: (notify r1)\n2: (go r1 dock)\n3: (charge)\n"
                                        "4: (go dock r2)\n5: (notify r2)\n6: (go r2 dock)\n");
    ASSERT_TRUE(some.valid) << some.reason;
    EXPECT_EQ(some.metric, 10.0 * 1 + 1);  // dock itself never notified
    // The hard goal still counts: a plan that leaves the dock is invalid.
    EXPECT_FALSE(check(t, "0: (go dock r1)\n").valid);
}

TEST(ValidatorConstraints, HardConstraintsJudgeEveryStateOfThePlan) {
    const std::string plan = "0: (go dock r1)\n1: (notify r1)\n2: (go r1 r2)\n3: (go r2 dock)\n";
    EXPECT_TRUE(check(task(kNotify, notify_problem("(:constraints (sometime (at r2)))")), plan).valid);
    const ValidationResult always =
        check(task(kNotify, notify_problem("(:constraints (always (not (at r2))))")), plan);
    EXPECT_FALSE(always.valid);
    EXPECT_NE(always.reason.find("constraint (always (not (at r2))) is violated"), std::string::npos)
        << always.reason;
    // Two visits to the dock (start and end) are two separate runs.
    EXPECT_FALSE(check(task(kNotify, notify_problem("(:constraints (at-most-once (at dock)))")), plan).valid);
    EXPECT_TRUE(check(task(kNotify, notify_problem("(:constraints (at-most-once (at r1)))")), plan).valid);
    EXPECT_TRUE(check(task(kNotify, notify_problem("(:constraints (within 2 (at r1)))")), plan).valid);
    EXPECT_FALSE(check(task(kNotify, notify_problem("(:constraints (within 0.5 (at r2)))")), plan).valid);
    EXPECT_TRUE(
        check(task(kNotify, notify_problem("(:constraints (sometime-before (at r2) (notified r1)))")), plan)
            .valid);
    EXPECT_FALSE(
        check(task(kNotify, notify_problem("(:constraints (sometime-before (notified r1) (at r2)))")), plan)
            .valid);
    EXPECT_TRUE(
        check(task(kNotify, notify_problem("(:constraints (sometime-after (at r1) (at r2)))")), plan).valid);
    EXPECT_FALSE(
        check(task(kNotify, notify_problem("(:constraints (sometime-after (at r2) (at r1)))")), plan).valid);
    EXPECT_TRUE(
        check(task(kNotify, notify_problem("(:constraints (always-within 2 (at r1) (at r2)))")), plan).valid);
    EXPECT_FALSE(
        check(task(kNotify, notify_problem("(:constraints (always-within 0.5 (at r1) (at r2)))")), plan)
            .valid);
    EXPECT_TRUE(check(task(kNotify, notify_problem("(:constraints (hold-during 1 2 (at r1)))")), plan).valid);
    EXPECT_FALSE(
        check(task(kNotify, notify_problem("(:constraints (hold-during 1 3 (at r1)))")), plan).valid);
    EXPECT_TRUE(check(task(kNotify, notify_problem("(:constraints (hold-after 3 (at dock)))")), plan).valid);
    EXPECT_FALSE(check(task(kNotify, notify_problem("(:constraints (hold-after 2 (at dock)))")), plan).valid);
    EXPECT_TRUE(check(task(kNotify, notify_problem("(:constraints (at end (notified r1)))")), plan).valid);
}

TEST(ValidatorConstraints, AConstraintPreferenceIsCountedNotEnforced) {
    const Task t = task(kNotify, R"(
(define (problem n) (:domain notify) (:objects r1 r2)
  (:init (at dock))
  (:goal (at dock))
  (:constraints (forall (?r) (preference stay (always (not (at ?r))))))
  (:metric minimize (is-violated stay)))
)");
    const ValidationResult r = check(t, "0: (go dock r1)\n1: (go r1 r2)\n2: (go r2 dock)\n");
    ASSERT_TRUE(r.valid) << r.reason;
    EXPECT_EQ(r.metric, 3.0);  // each room, the dock included, was visited
}

}  // namespace
}  // namespace plansim::validation
