// The validator: one small domain per rule of PDDL 2.1 temporal semantics, and
// the comparison with the reference validator VAL over the benchmark plans.
#include "planning/validation/validator.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include "planning/pddl/parser.hpp"
#include "planning/plan/plan.hpp"

namespace {

using plansim::pddl::Domain;
using plansim::pddl::Problem;
using plansim::validation::validate;
using plansim::validation::ValidationResult;

struct Task {
    Domain domain;
    Problem problem;
};

Task task(const std::string& domain, const std::string& problem) {
    Task t;
    t.domain = plansim::pddl::parse_domain(domain, "domain.pddl");
    t.problem = plansim::pddl::parse_problem(problem, "problem.pddl", t.domain);
    return t;
}

ValidationResult check(const Task& t, const std::string& plan) {
    return validate(t.domain, t.problem, plansim::plan::parse_plan(plan, "plan.txt"));
}

// A robot that moves between locations (the duration from fluents, the battery
// drained at the start), inspects where it stands (over all), and a light that
// a switch must hold on while a photo is taken (required concurrency).
const char* kDomain = R"(
(define (domain rules)
  (:requirements :strips :typing :durative-actions :numeric-fluents :timed-initial-literals
                 :negative-preconditions :conditional-effects)
  (:types robot location)
  (:predicates (at ?r - robot ?l - location) (connected ?a ?b - location)
               (visited ?l - location) (light) (photo) (door-open) (done ?r - robot)
               (busy ?r - robot) (marked ?l - location))
  (:functions (distance ?a ?b - location) (speed ?r - robot) (battery ?r - robot)
              (moves) (fuel-used) (score))
  (:durative-action move
    :parameters (?r - robot ?from ?to - location)
    :duration (= ?duration (/ (distance ?from ?to) (speed ?r)))
    :condition (and (at start (at ?r ?from)) (over all (connected ?from ?to))
                    (at start (>= (battery ?r) (distance ?from ?to))))
    :effect (and (at start (not (at ?r ?from))) (at end (at ?r ?to))
                 (at start (decrease (battery ?r) (distance ?from ?to)))
                 (at end (increase (fuel-used) (* 2 ?duration)))))
  (:durative-action inspect
    :parameters (?r - robot ?l - location)
    :duration (and (>= ?duration 1) (<= ?duration 3))
    :condition (over all (at ?r ?l))
    :effect (at end (visited ?l)))
  (:durative-action hold-switch
    :parameters ()
    :duration (= ?duration 10)
    :effect (and (at start (light)) (at end (not (light)))))
  (:durative-action take-photo
    :parameters ()
    :duration (= ?duration 2)
    :condition (and (at start (light)) (over all (light)) (at end (light)))
    :effect (at end (photo)))
  (:durative-action walk-through
    :parameters (?r - robot)
    :duration (= ?duration 1)
    :condition (at start (door-open))
    :effect (at end (done ?r)))
  (:durative-action count-move
    :parameters (?r - robot)
    :duration (= ?duration 1)
    :effect (at start (increase (moves) 1)))
  (:durative-action reset-moves
    :parameters ()
    :duration (= ?duration 1)
    :effect (at start (assign (moves) 0)))
  (:durative-action mark
    :parameters (?r - robot ?l - location)
    :duration (= ?duration 1)
    :condition (at start (not (busy ?r)))
    :effect (and (at start (busy ?r))
                 (at end (not (busy ?r)))
                 (when (at start (at ?r ?l)) (at end (marked ?l)))))
  (:durative-action score-point
    :parameters ()
    :duration (= ?duration 1)
    :effect (at end (increase (score) 1)))
  (:action beep :parameters (?r - robot ?l - location) :precondition (at ?r ?l)
    :effect (done ?r)))
)";

const char* kProblem = R"(
(define (problem rules1) (:domain rules)
  (:objects r1 r2 - robot a b c - location)
  (:init (at r1 a) (at r2 b) (connected a b) (connected b a) (connected b c) (connected c b)
    (= (distance a b) 10) (= (distance b a) 10) (= (distance b c) 6) (= (distance c b) 6)
    (= (speed r1) 2) (= (speed r2) 1) (= (battery r1) 100) (= (battery r2) 12)
    (= (moves) 0) (= (fuel-used) 0)
    (at 5 (door-open)) (at 8 (not (door-open))))
  (:goal (and))
  (:metric minimize (+ (total-time) (fuel-used))))
)";

std::string with_goal(const std::string& goal) {
    std::string p = kProblem;
    p.replace(p.find("(:goal (and))"), 13, "(:goal " + goal + ")");
    return p;
}

Task rules(const std::string& goal = "(and)") { return task(kDomain, with_goal(goal)); }

TEST(Validator, AcceptsAPlanAndReportsMakespanAndMetric) {
    const auto r = check(rules("(and (at r2 c) (visited c))"),
                         "0.000: (move r2 b c) [6.000]\n6.001: (inspect r2 c) [2.000]\n");
    EXPECT_TRUE(r.valid) << r.reason;
    EXPECT_NEAR(r.makespan, 8.001, 1e-9);
    ASSERT_TRUE(r.metric);
    EXPECT_NEAR(*r.metric, 8.001 + 12.0, 1e-9);  // fuel-used = 2 * 6
    EXPECT_TRUE(r.final_state.holds({"visited", {{"c"}}}));
    EXPECT_DOUBLE_EQ(*r.final_state.value({"battery", {{"r2"}}}), 6.0);
}

TEST(Validator, DurationFromFluentsWithinTolerance) {
    // 10 / 2 = 5; VAL accepts a duration that misses it by less than 0.001.
    EXPECT_TRUE(check(rules(), "0: (move r1 a b) [5.0009]").valid);
    const auto r = check(rules(), "0: (move r1 a b) [5.002]");
    EXPECT_FALSE(r.valid);
    EXPECT_NE(r.reason.find("duration"), std::string::npos) << r.reason;
    EXPECT_EQ(r.step, 0u);
}

TEST(Validator, DurationInequalities) {
    EXPECT_TRUE(check(rules(), "0: (inspect r1 a) [3]").valid);
    EXPECT_TRUE(check(rules(), "0: (inspect r1 a) [1]").valid);
    EXPECT_FALSE(check(rules(), "0: (inspect r1 a) [3.01]").valid);
    EXPECT_FALSE(check(rules(), "0: (inspect r1 a) [0.5]").valid);
}

TEST(Validator, GoalUnmetNamesTheGoal) {
    const auto r = check(rules("(and (at r1 b) (visited c))"), "0: (move r1 a b) [5]");
    EXPECT_FALSE(r.valid);
    EXPECT_EQ(r.condition, "(visited c)");
    EXPECT_NE(r.reason.find("goal"), std::string::npos);
}

TEST(Validator, OverAllViolated) {
    // r2 leaves b at 0 while still inspecting it.
    const auto r = check(rules(), "0: (inspect r2 b) [2]\n1: (move r2 b c) [6]");
    EXPECT_FALSE(r.valid);
    EXPECT_EQ(r.step, 0u);
    EXPECT_EQ(r.condition, "(at r2 b)");
    ASSERT_TRUE(r.time);
    EXPECT_DOUBLE_EQ(*r.time, 1.0);
    EXPECT_NE(r.reason.find("over all"), std::string::npos) << r.reason;
}

TEST(Validator, OverAllCheckedRightAfterTheStart) {
    // r1 is not at c at all: the first state inside inspect already fails.
    const auto r = check(rules(), "0: (inspect r1 c) [2]");
    EXPECT_FALSE(r.valid);
    EXPECT_NE(r.reason.find("over all"), std::string::npos) << r.reason;
}

TEST(Validator, OverAllMayEndWhenTheConditionEnds) {
    // The over-all interval is open: deleting at the very end is fine.
    EXPECT_TRUE(check(rules(), "0: (inspect r2 b) [2]\n2.001: (move r2 b c) [6]").valid);
    EXPECT_TRUE(check(rules(), "0: (inspect r2 b) [2]\n2: (move r2 b c) [6]").valid);
}

TEST(Validator, RequiredConcurrencyAccepted) {
    EXPECT_TRUE(check(rules("(photo)"), "0: (hold-switch) [10]\n1: (take-photo) [2]").valid);
}

TEST(Validator, AtEndConditionChecked) {
    // The photo ends after the light went out.
    const auto r = check(rules("(photo)"), "0: (hold-switch) [10]\n9: (take-photo) [2]");
    EXPECT_FALSE(r.valid);
    EXPECT_EQ(r.step, 1u);
}

TEST(Validator, AtEndConditionBeforeTheEndsOwnHappening) {
    // The photo's end and the switch's end at the same time: the photo's at-end
    // condition reads (light) that the switch's end deletes: a mutex.
    const auto r = check(rules("(photo)"), "0: (hold-switch) [10]\n8: (take-photo) [2]");
    EXPECT_FALSE(r.valid);
    EXPECT_NE(r.reason.find("mutex"), std::string::npos) << r.reason;
}

TEST(Validator, MutexAtTheSameTimeRejectedAndAMillisecondApartAccepted) {
    // (move r1 a b) ends at 5, adding (at r1 b); beep needs (at r1 a), no
    // interaction. A second move of r1 from b needs what the first one adds.
    const auto same = check(rules(), "0: (move r1 a b) [5]\n5: (move r1 b a) [5]");
    EXPECT_FALSE(same.valid);
    EXPECT_TRUE(check(rules(), "0: (move r1 a b) [5]\n5.001: (move r1 b a) [5]").valid);
    // Closer than tolerance / 10 is the same happening.
    EXPECT_FALSE(check(rules(), "0: (move r1 a b) [5]\n5.00005: (move r1 b a) [5]").valid);
}

TEST(Validator, MutexWhenOneDeletesWhatTheOtherRequires) {
    // Both conditions hold before the happening, but the move deletes the
    // (at r1 a) that beep requires.
    const auto r = check(rules("(done r1)"), "0: (beep r1 a)\n0: (move r1 a b) [5]");
    EXPECT_FALSE(r.valid);
    EXPECT_NE(r.reason.find("mutex"), std::string::npos) << r.reason;
    EXPECT_NE(r.reason.find("(at r1 a)"), std::string::npos) << r.reason;
    EXPECT_TRUE(check(rules("(done r1)"), "0: (beep r1 a)\n0.001: (move r1 a b) [5]").valid);
    // The same durative action twice at once.
    EXPECT_FALSE(check(rules(), "0: (move r1 a b) [5]\n0: (move r1 a b) [5]").valid);
}

TEST(Validator, NumericWriteWriteConflicts) {
    // Two increases commute; an assignment and an increase do not.
    EXPECT_TRUE(check(rules(), "0: (count-move r1) [1]\n0: (count-move r2) [1]").valid);
    const auto r = check(rules(), "0: (count-move r1) [1]\n0: (reset-moves) [1]");
    EXPECT_FALSE(r.valid);
    EXPECT_NE(r.reason.find("mutex"), std::string::npos) << r.reason;
    EXPECT_TRUE(check(rules(), "0: (count-move r1) [1]\n0.001: (reset-moves) [1]").valid);
}

TEST(Validator, NumericReadWriteConflicts) {
    // The second move reads r1's battery (its precondition) that the first decreases.
    const auto r = check(rules(), "0: (move r1 a b) [5]\n0: (move r1 a b) [5]");
    EXPECT_FALSE(r.valid);
}

TEST(Validator, NumericConditionFails) {
    // r2 has 12 battery: b->c (6) then c->b (6) leaves 0, a third move fails.
    const auto r = check(rules(),
                         "0: (move r2 b c) [6]\n6.001: (move r2 c b) [6]\n"
                         "12.002: (move r2 b c) [6]");
    EXPECT_FALSE(r.valid);
    EXPECT_EQ(r.step, 2u);
    EXPECT_EQ(r.condition, "(>= (battery r2) (distance b c))");
}

TEST(Validator, TimedInitialLiteralEnablesAnAction) {
    EXPECT_FALSE(check(rules("(done r1)"), "1: (walk-through r1) [1]").valid);
    EXPECT_TRUE(check(rules("(done r1)"), "5.001: (walk-through r1) [1]").valid);
    // At the literal's own time: the same happening, and a mutex with it.
    EXPECT_FALSE(check(rules("(done r1)"), "5: (walk-through r1) [1]").valid);
    // After the door closes again.
    EXPECT_FALSE(check(rules("(done r1)"), "8.5: (walk-through r1) [1]").valid);
}

TEST(Validator, ConditionalEffectReadsTheStartState) {
    // r1 is at a when mark starts; it leaves before mark ends.
    EXPECT_TRUE(check(rules("(marked a)"), "0: (mark r1 a) [1]").valid);
    EXPECT_TRUE(check(rules("(marked a)"), "0: (mark r1 a) [1]\n0.5: (move r1 a b) [5]").valid);
    EXPECT_FALSE(check(rules("(marked b)"), "0: (mark r1 b) [1]").valid);
}

TEST(Validator, InstantaneousAction) {
    EXPECT_TRUE(check(rules("(done r1)"), "0: (beep r1 a)").valid);
    const auto r = check(rules("(done r2)"), "0: (beep r2 a)");
    EXPECT_FALSE(r.valid);
    EXPECT_EQ(r.condition, "(at r2 a)");
}

TEST(Validator, UnusablePlanContentIsInvalidAndNamesTheStep) {
    const Task t = rules();
    const char* cases[] = {
        "0: (fly r1 a b) [5]",   // unknown action
        "0: (move r1 a) [5]",    // wrong arity
        "0: (move r1 a z) [5]",  // unknown object
        "0: (move a r1 b) [5]",  // wrong type
        "0: (move r1 a b)",      // no duration
    };
    for (const char* plan : cases) {
        const auto r = check(t, std::string("; header\n") + plan);
        EXPECT_FALSE(r.valid) << plan;
        EXPECT_EQ(r.step, 0u) << plan;
        EXPECT_NE(r.reason.find("line 2"), std::string::npos) << r.reason;
    }
}

TEST(Validator, UpdatingAnUndefinedFluentStartsItAtZero) {
    // As VAL: (score) has no initial value; increasing it makes it 1.
    const auto r = check(rules("(>= (score) 1)"), "0: (score-point) [1]");
    EXPECT_TRUE(r.valid) << r.reason;
    EXPECT_DOUBLE_EQ(*r.final_state.value({"score", {}}), 1.0);
}

TEST(Validator, NoMetricWithoutOne) {
    const std::string metric = "(:metric minimize (+ (total-time) (fuel-used)))";
    std::string problem = kProblem;
    problem.erase(problem.find(metric), metric.size());
    const Task t = task(kDomain, problem);
    const auto r = check(t, "0: (move r1 a b) [5]");
    EXPECT_TRUE(r.valid) << r.reason;
    EXPECT_FALSE(r.metric);
    EXPECT_DOUBLE_EQ(r.makespan, 5.0);
}

TEST(Validator, EmptyPlan) {
    EXPECT_TRUE(check(rules(), "").valid);
    EXPECT_FALSE(check(rules("(visited a)"), "").valid);
}

// ---------------------------------------------------------------------------
// The comparison with VAL.

namespace fs = std::filesystem;

struct Row {
    std::string domain, problem, plan, mutation, verdict, makespan, value;
};

std::vector<Row> read_verdicts(const fs::path& file) {
    std::ifstream in(file);
    std::vector<Row> rows;
    std::string line;
    std::getline(in, line);  // header
    while (std::getline(in, line)) {
        std::istringstream fields(line);
        Row r;
        std::getline(fields, r.domain, '\t');
        std::getline(fields, r.problem, '\t');
        std::getline(fields, r.plan, '\t');
        std::getline(fields, r.mutation, '\t');
        std::getline(fields, r.verdict, '\t');
        std::getline(fields, r.makespan, '\t');
        std::getline(fields, r.value, '\t');
        if (!r.plan.empty()) rows.push_back(r);
    }
    return rows;
}

fs::path domain_file(const fs::path& benchmarks, const Row& r) {
    const fs::path own = benchmarks / r.domain / ("domain-" + r.problem + ".pddl");
    return fs::exists(own) ? own : benchmarks / r.domain / "domain.pddl";
}

// The disagreement with VAL on one row, or "" when there is none.
std::string compare_with_val(const fs::path& benchmarks, const Row& row) {
    const Domain d = plansim::pddl::read_domain_file(domain_file(benchmarks, row).string());
    const Problem p =
        plansim::pddl::read_problem_file((benchmarks / row.domain / (row.problem + ".pddl")).string(), d);
    const auto plan = plansim::plan::read_plan_file((benchmarks / "plans" / row.plan).string());
    const ValidationResult r = validate(d, p, plan);
    if (std::getenv("PLANSIM_VALIDATOR_VERBOSE"))  // to study the verdicts while iterating
        std::cout << row.plan << "\t" << row.mutation << "\t" << row.verdict << "\t"
                  << (r.valid ? "valid" : r.reason) << "\n";
    const bool val_valid = row.verdict == "valid";
    if (r.valid != val_valid)
        return std::string("VAL says ") + row.verdict + ", we say " +
               (r.valid ? "valid" : "invalid: " + r.reason);
    if (!r.valid) return {};
    if (std::fabs(r.makespan - std::stod(row.makespan)) > 0.001)
        return "makespan " + std::to_string(r.makespan) + " vs VAL's " + row.makespan;
    // The table's value is VAL's with -m (makespan as the metric): it equals the
    // makespan on every row, also where the problem's metric weighs fuel (VAL
    // without -m would print the step count for a problem with no metric).
    // So it is checked against our makespan; where the metric is (total-time)
    // alone, our metric must give it too.
    if (std::fabs(r.makespan - std::stod(row.value)) > 0.001)
        return "makespan " + std::to_string(r.makespan) + " vs VAL's value " + row.value;
    if (p.metric && p.metric->expression.kind == plansim::pddl::NumericExpr::Kind::Fluent &&
        (!r.metric || std::fabs(*r.metric - std::stod(row.value)) > 0.001))
        return "metric (total-time) " + (r.metric ? std::to_string(*r.metric) : "none") + " vs VAL's " +
               row.value;
    return {};
}

TEST(ValidatorVsVal, AgreesOnEveryBenchmarkPlan) {
    const fs::path benchmarks = fs::path(PLANSIM_SHARED_DIR) / "benchmarks";
    const fs::path verdicts = benchmarks / "plans" / "verdicts.tsv";
    if (!fs::exists(verdicts)) GTEST_SKIP() << "no " << verdicts;
    const auto rows = read_verdicts(verdicts);
    ASSERT_FALSE(rows.empty());
    int disagreements = 0;
    for (const Row& row : rows) {
        std::string why;
        try {
            why = compare_with_val(benchmarks, row);
        } catch (const std::exception& e) {
            why = std::string("error: ") + e.what();
        }
        if (why.empty()) continue;
        ++disagreements;
        ADD_FAILURE() << row.plan << " (" << row.mutation << "): " << why;
    }
    std::cout << "validator vs VAL: " << rows.size() - disagreements << " of " << rows.size()
              << " plans agree\n";
    EXPECT_EQ(disagreements, 0);
}

}  // namespace
