// The built-in temporal planner, one PDDL feature at a time: each test gives a
// small domain of its own, asks for a plan, checks it with the validator
// independently of the planner's own check, and, where the feature fixes it,
// the plan's shape (which actions, in what temporal relation) and makespan.
// The controls follow: unsolvable problems, the time limit, cancellation
// from another thread, determinism, and the exam-reminder scenario.
#include "planning/planner/planner.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "planning/grounding/grounder.hpp"
#include "planning/pddl/model.hpp"
#include "planning/plan/plan.hpp"
#include "planning/validation/validator.hpp"
#include "tests/planning/roads_fixture.hpp"

namespace {

using namespace plansim;
using planner::PlannerOptions;
using planner::PlanResult;
using planner::PlanStatus;
using Clock = std::chrono::steady_clock;
using pddl::Model;
using test_support::kRoadsDomain;

// Two happenings that interfere are this far apart in a plan (POPF's and VAL's epsilon).
constexpr double kEps = 0.001;

Model parse(const std::string& domain, const std::string& problem) {
    return pddl::load_model(domain, "domain.pddl", problem, "problem.pddl");
}

Model read_scenario(const std::string& domain_file, const std::string& problem_file) {
    const std::string dir = PLANSIM_SOURCE_DIR "/pddl/exam_reminder/";
    return pddl::load_model_files(dir + domain_file, dir + problem_file);
}

// Small problems: the anytime phase exhausts its bounded search long before
// this limit, so the plan returned is the best the search can find.
PlannerOptions quick(double time_limit_s = 10.0) {
    PlannerOptions o;
    o.time_limit_s = time_limit_s;
    return o;
}

struct Solution {
    PlanResult result;
    validation::ValidationResult check;  // our own run of the validator
    bool ok = false;                     // solved, non-empty, and valid
    const plan::Plan& plan() const { return *result.plan; }
};

// A truck that may leave only when every parcel in it is packed.
constexpr const char* kTruckDomain = R"(
(define (domain truck)
  (:requirements :adl :durative-actions)
  (:types parcel)
  (:predicates (in ?p - parcel) (packed ?p - parcel) (arrived))
  (:action pack :parameters (?p - parcel) :precondition (in ?p) :effect (packed ?p))
  (:action unload :parameters (?p - parcel) :precondition (in ?p) :effect (not (in ?p)))
  (:durative-action drive
    :parameters ()
    :duration (= ?duration 4)
    :condition (at start (forall (?p - parcel) (or (not (in ?p)) (packed ?p))))
    :effect (at end (arrived))))
)";

// `parcels` parcels in the truck, all packed but p3.
std::string truck_problem(int parcels) {
    std::string objects, init;
    for (int i = 1; i <= parcels; ++i) {
        const std::string p = "p" + std::to_string(i);
        objects += " " + p;
        init += " (in " + p + ")" + (i == 3 ? "" : " (packed " + p + ")");
    }
    return "(define (problem go) (:domain truck) (:objects" + objects + " - parcel) (:init" + init +
           ") (:goal (arrived)))";
}

// Solves and checks what every solved result must satisfy. The validator is
// run here again, on purpose: the test must not trust the planner's own check.
Solution solve_valid(const Model& m, const PlannerOptions& options = quick()) {
    Solution s;
    s.result = planner::solve(m.domain, m.problem, options);
    EXPECT_EQ(s.result.status, PlanStatus::SolvedSatisficing)
        << planner::to_string(s.result.status) << ": " << s.result.message;
    if (!s.result.plan) {
        ADD_FAILURE() << "no plan came back";
        return s;
    }
    s.check = validation::validate(m.domain, m.problem, *s.result.plan);
    EXPECT_TRUE(s.check.valid) << s.check.reason << "\n" << plan::to_text(*s.result.plan);
    EXPECT_FALSE(s.result.plan->steps.empty());
    EXPECT_NEAR(s.check.makespan, s.result.makespan, 1e-6);
    EXPECT_EQ(s.result.stats.rejected_plans, 0u) << s.result.message;
    s.ok = s.check.valid && !s.result.plan->steps.empty();
    return s;
}

std::string step_text(const plan::PlanStep& s) { return plan::to_text(s.action); }

// The steps whose ground action prints as `action`, e.g. "(drive a b)".
std::vector<plan::PlanStep> steps_of(const plan::Plan& p, const std::string& action) {
    std::vector<plan::PlanStep> out;
    for (const auto& s : p.steps)
        if (step_text(s) == action) out.push_back(s);
    return out;
}

size_t count_named(const plan::Plan& p, const std::string& name) {
    size_t n = 0;
    for (const auto& s : p.steps) n += s.action.name == name;
    return n;
}

// The one step of `action`; a failure (and a default step) when there is not exactly one.
plan::PlanStep only(const plan::Plan& p, const std::string& action) {
    const auto found = steps_of(p, action);
    EXPECT_EQ(found.size(), 1u) << action << " in\n" << plan::to_text(p);
    return found.empty() ? plan::PlanStep{} : found.front();
}

double end_of(const plan::PlanStep& s) { return s.time + s.duration.value_or(0.0); }

// `inner` starts after `outer` starts and ends before it ends.
bool strictly_inside(const plan::PlanStep& inner, const plan::PlanStep& outer) {
    return inner.time > outer.time && end_of(inner) < end_of(outer);
}

// An over-all condition must hold on the open interval of its action, so the
// happening that achieves it may be the action's start and the one that
// destroys it the action's end (VAL accepts both; the reference satellite
// plans do it). Relations that only protect an invariant are therefore
// checked with the ends allowed to touch.
bool within(const plan::PlanStep& inner, const plan::PlanStep& outer) {
    return inner.time >= outer.time && end_of(inner) <= end_of(outer);
}

bool disjoint(const plan::PlanStep& a, const plan::PlanStep& b) {
    return end_of(a) <= b.time || end_of(b) <= a.time;
}

bool holds(const Solution& s, const std::string& fact) {
    for (const auto& f : s.check.final_state.facts)
        if (plan::to_text(f) == fact) return true;
    return false;
}

double value_of(const Solution& s, const std::string& fluent) {
    for (const auto& [head, v] : s.check.final_state.fluents)
        if (plan::to_text(head) == fluent) return v;
    ADD_FAILURE() << fluent << " has no value at the end of the plan";
    return 0.0;
}

// ---------------------------------------------------------------------------
// Temporal structure
// ---------------------------------------------------------------------------

TEST(PlannerTemporal, SequentialChainIsScheduledBackToBack) {
    const Model m = parse(kRoadsDomain, R"(
(define (problem chain) (:domain roads)
  (:objects a b c d - place)
  (:init (at a) (road a b) (road b c) (road c d))
  (:goal (at d)))
)");
    const Solution s = solve_valid(m);
    ASSERT_TRUE(s.ok);
    ASSERT_EQ(s.plan().steps.size(), 3u) << plan::to_text(s.plan());
    const auto ab = only(s.plan(), "(drive a b)"), bc = only(s.plan(), "(drive b c)"),
               cd = only(s.plan(), "(drive c d)");
    EXPECT_NEAR(ab.time, 0.0, 1e-9);
    // Each drive starts one epsilon after the one it depends on ends: no slack.
    EXPECT_NEAR(bc.time, end_of(ab) + kEps, 1e-6);
    EXPECT_NEAR(cd.time, end_of(bc) + kEps, 1e-6);
    EXPECT_NEAR(s.result.makespan, 15.0 + 2 * kEps, 1e-6);
}

// Matchcellar: a fuse can be mended only by the light of a burning match, so
// each mend_fuse must run inside a light_match. A match burns 8 s and a mend
// takes 5 s with the one free hand, so two fuses need two matches.
TEST(PlannerTemporal, RequiredConcurrencyMatchcellar) {
    const Model m = parse(R"(
(define (domain matchcellar)
  (:requirements :typing :durative-actions)
  (:types match fuse)
  (:predicates (handfree) (unused ?m - match) (light) (mended ?f - fuse))
  (:durative-action light_match
    :parameters (?m - match)
    :duration (= ?duration 8)
    :condition (at start (unused ?m))
    :effect (and (at start (not (unused ?m))) (at start (light)) (at end (not (light)))))
  (:durative-action mend_fuse
    :parameters (?f - fuse)
    :duration (= ?duration 5)
    :condition (and (at start (handfree)) (over all (light)))
    :effect (and (at start (not (handfree))) (at end (handfree)) (at end (mended ?f)))))
)",
                          R"(
(define (problem two_fuses) (:domain matchcellar)
  (:objects m1 m2 m3 - match f1 f2 - fuse)
  (:init (handfree) (unused m1) (unused m2) (unused m3))
  (:goal (and (mended f1) (mended f2))))
)");
    const Solution s = solve_valid(m);
    ASSERT_TRUE(s.ok);
    EXPECT_EQ(count_named(s.plan(), "light_match"), 2u) << plan::to_text(s.plan());
    for (const std::string fuse : {"f1", "f2"}) {
        const auto mend = only(s.plan(), "(mend_fuse " + fuse + ")");
        bool lit = false;
        for (const auto& step : s.plan().steps)
            lit |= step.action.name == "light_match" && within(mend, step);
        EXPECT_TRUE(lit) << fuse << " is mended in the dark:\n" << plan::to_text(s.plan());
    }
    // The second mend follows the first (one hand), and each lies inside an 8 s match.
    EXPECT_LT(s.result.makespan, 5.0 + 5.0 + 8.0);
}

// Turnandopen-style: the door opens only while the knob is held turned, which
// the door needs at its start and at its end (not throughout), and the robot
// can pass only once it is open.
TEST(PlannerTemporal, RequiredConcurrencyTurnAndOpen) {
    const Model m = parse(R"(
(define (domain turnandopen)
  (:requirements :strips :durative-actions)
  (:predicates (handfree) (turned) (door_open) (in_room1) (in_room2))
  (:durative-action turn_knob
    :parameters ()
    :duration (= ?duration 4)
    :condition (at start (handfree))
    :effect (and (at start (not (handfree))) (at start (turned))
                 (at end (not (turned))) (at end (handfree))))
  (:durative-action push_door
    :parameters ()
    :duration (= ?duration 2)
    :condition (and (at start (turned)) (at end (turned)))
    :effect (at end (door_open)))
  (:durative-action pass_door
    :parameters ()
    :duration (= ?duration 3)
    :condition (and (at start (in_room1)) (over all (door_open)))
    :effect (and (at start (not (in_room1))) (at end (in_room2)))))
)",
                          R"(
(define (problem through) (:domain turnandopen)
  (:init (handfree) (in_room1))
  (:goal (in_room2)))
)");
    const Solution s = solve_valid(m);
    ASSERT_TRUE(s.ok);
    const auto turn = only(s.plan(), "(turn_knob)"), push = only(s.plan(), "(push_door)"),
               pass = only(s.plan(), "(pass_door)");
    EXPECT_TRUE(within(push, turn)) << plan::to_text(s.plan());
    EXPECT_GE(pass.time, end_of(push)) << plan::to_text(s.plan());
    // The best schedule: turn at 0, push at eps, pass as the door opens.
    EXPECT_NEAR(s.result.makespan, kEps + 2.0 + 3.0, 1e-6) << plan::to_text(s.plan());
}

// Reading needs the lamp on throughout; two switches can each turn it off.
// Only the first to act after the reading changes anything, but the second
// must follow the reading as well: placed before it, it would turn the lamp
// off under the reader. Then the same for a fact that must stay false.
TEST(PlannerTemporal, EveryDeleteFollowsTheReaders) {
    const Model m = parse(R"(
(define (domain lamp)
  (:requirements :strips :negative-preconditions :durative-actions)
  (:predicates (lamp_on) (read_done) (off1) (off2))
  (:durative-action read
    :parameters ()
    :duration (= ?duration 5)
    :condition (over all (lamp_on))
    :effect (at end (read_done)))
  (:action switch1 :parameters () :precondition () :effect (and (not (lamp_on)) (off1)))
  (:action switch2 :parameters () :precondition () :effect (and (not (lamp_on)) (off2))))
)",
                          R"(
(define (problem night) (:domain lamp)
  (:init (lamp_on))
  (:goal (and (read_done) (off1) (off2))))
)");
    const Solution s = solve_valid(m);
    ASSERT_TRUE(s.ok);
    const auto read = only(s.plan(), "(read)");
    EXPECT_GE(only(s.plan(), "(switch1)").time, end_of(read)) << plan::to_text(s.plan());
    EXPECT_GE(only(s.plan(), "(switch2)").time, end_of(read)) << plan::to_text(s.plan());
}

TEST(PlannerTemporal, EveryAddFollowsTheReadersOfTheNegation) {
    const Model m = parse(R"(
(define (domain quiet)
  (:requirements :strips :negative-preconditions :durative-actions)
  (:predicates (noise) (slept) (bang1) (bang2))
  (:durative-action sleep
    :parameters ()
    :duration (= ?duration 5)
    :condition (over all (not (noise)))
    :effect (at end (slept)))
  (:action drum1 :parameters () :precondition () :effect (and (noise) (bang1)))
  (:action drum2 :parameters () :precondition () :effect (and (noise) (bang2))))
)",
                          R"(
(define (problem flat) (:domain quiet)
  (:init)
  (:goal (and (slept) (bang1) (bang2))))
)");
    const Solution s = solve_valid(m);
    ASSERT_TRUE(s.ok);
    const auto sleep = only(s.plan(), "(sleep)");
    EXPECT_GE(only(s.plan(), "(drum1)").time, end_of(sleep)) << plan::to_text(s.plan());
    EXPECT_GE(only(s.plan(), "(drum2)").time, end_of(sleep)) << plan::to_text(s.plan());
}

// The camera needs the platform steady throughout; drilling shakes it. The
// two may not overlap although both can start at 0, so they are serialised.
TEST(PlannerTemporal, OverAllInvariantForbidsOverlap) {
    const Model m = parse(R"(
(define (domain steady)
  (:requirements :strips :durative-actions)
  (:predicates (steady) (photo) (hole))
  (:durative-action photograph
    :parameters ()
    :duration (= ?duration 3)
    :condition (over all (steady))
    :effect (at end (photo)))
  (:durative-action drill
    :parameters ()
    :duration (= ?duration 4)
    :condition (at start (steady))
    :effect (and (at start (not (steady))) (at end (steady)) (at end (hole)))))
)",
                          R"(
(define (problem both) (:domain steady)
  (:init (steady))
  (:goal (and (photo) (hole))))
)");
    const Solution s = solve_valid(m);
    ASSERT_TRUE(s.ok);
    const auto photo = only(s.plan(), "(photograph)"), drill = only(s.plan(), "(drill)");
    EXPECT_TRUE(disjoint(photo, drill)) << plan::to_text(s.plan());
    EXPECT_NEAR(s.result.makespan, 3.0 + 4.0, 1e-6) << plan::to_text(s.plan());
}

// Cooking needs the lid on only at its end; the lid can go on only while the
// pot is cooking. So put_lid must run inside cook.
TEST(PlannerTemporal, AtEndConditionMetByAConcurrentAction) {
    const Model m = parse(R"(
(define (domain kitchen)
  (:requirements :strips :durative-actions)
  (:predicates (cooking) (lid_on) (cooked))
  (:durative-action cook
    :parameters ()
    :duration (= ?duration 10)
    :condition (at end (lid_on))
    :effect (and (at start (cooking)) (at end (not (cooking))) (at end (cooked))))
  (:durative-action put_lid
    :parameters ()
    :duration (= ?duration 1)
    :condition (at start (cooking))
    :effect (at end (lid_on))))
)",
                          R"(
(define (problem dinner) (:domain kitchen)
  (:init)
  (:goal (cooked)))
)");
    const Solution s = solve_valid(m);
    ASSERT_TRUE(s.ok);
    const auto cook = only(s.plan(), "(cook)"), lid = only(s.plan(), "(put_lid)");
    EXPECT_TRUE(strictly_inside(lid, cook)) << plan::to_text(s.plan());
    EXPECT_NEAR(s.result.makespan, 10.0, 1e-6) << plan::to_text(s.plan());
}

// ---------------------------------------------------------------------------
// Timed initial literals
// ---------------------------------------------------------------------------

// The shop is open from 10 to 20; buying takes 5 s and needs it open throughout.
TEST(PlannerTimedLiterals, ActionOnlyPossibleInsideWindow) {
    const Model m = parse(R"(
(define (domain shop)
  (:requirements :strips :durative-actions :timed-initial-literals)
  (:predicates (home) (at_shop) (shop_open) (bought))
  (:durative-action walk
    :parameters ()
    :duration (= ?duration 3)
    :condition (at start (home))
    :effect (and (at start (not (home))) (at end (at_shop))))
  (:durative-action buy
    :parameters ()
    :duration (= ?duration 5)
    :condition (and (at start (at_shop)) (at start (shop_open))
                    (over all (shop_open)) (at end (shop_open)))
    :effect (at end (bought))))
)",
                          R"(
(define (problem groceries) (:domain shop)
  (:init (home) (at 10 (shop_open)) (at 20 (not (shop_open))))
  (:goal (bought)))
)");
    const Solution s = solve_valid(m);
    ASSERT_TRUE(s.ok);
    const auto buy = only(s.plan(), "(buy)");
    EXPECT_GT(buy.time, 10.0 - 1e-9) << plan::to_text(s.plan());
    EXPECT_LT(end_of(buy), 20.0) << plan::to_text(s.plan());
    // As early as the window allows: the opening, then one epsilon.
    EXPECT_NEAR(s.result.makespan, 10.0 + kEps + 5.0, 1e-6) << plan::to_text(s.plan());
}

// The lamp goes out by itself at 20 and the goal wants it lit. The validator
// (as VAL) judges the goal after every timed literal, those after the plan's
// last action included, so the lamp must be switched on again after 20.
TEST(PlannerTimedLiterals, GoalHoldsAfterLaterTimedLiterals) {
    const Model m = parse(R"(
(define (domain lamp)
  (:requirements :strips :negative-preconditions :durative-actions :timed-initial-literals)
  (:predicates (light) (done))
  (:durative-action work
    :parameters ()
    :duration (= ?duration 5)
    :condition ()
    :effect (at end (done)))
  (:durative-action switch_on
    :parameters ()
    :duration (= ?duration 1)
    :condition (at start (not (light)))
    :effect (at end (light))))
)",
                          R"(
(define (problem evening) (:domain lamp)
  (:init (light) (at 20 (not (light))))
  (:goal (and (done) (light))))
)");
    const Solution s = solve_valid(m);
    ASSERT_TRUE(s.ok);
    EXPECT_GT(only(s.plan(), "(switch_on)").time, 20.0) << plan::to_text(s.plan());
    EXPECT_NEAR(s.result.makespan, 20.0 + kEps + 1.0, 1e-6) << plan::to_text(s.plan());
}

// The post office closes at 12. The direct delivery is one action of 13 s (too
// late); picking up first and delivering fast takes 5 + 5 s.
TEST(PlannerTimedLiterals, DeadlineRulesOutTheSlowRoute) {
    const Model m = parse(R"(
(define (domain post)
  (:requirements :strips :durative-actions :timed-initial-literals)
  (:predicates (office_open) (have_parcel) (delivered))
  (:durative-action deliver_slow
    :parameters ()
    :duration (= ?duration 13)
    :condition (at end (office_open))
    :effect (at end (delivered)))
  (:durative-action pick_up
    :parameters ()
    :duration (= ?duration 5)
    :condition ()
    :effect (at end (have_parcel)))
  (:durative-action deliver_fast
    :parameters ()
    :duration (= ?duration 5)
    :condition (and (at start (have_parcel)) (at end (office_open)))
    :effect (at end (delivered))))
)",
                          R"(
(define (problem parcel) (:domain post)
  (:init (office_open) (at 12 (not (office_open))))
  (:goal (delivered)))
)");
    const Solution s = solve_valid(m);
    ASSERT_TRUE(s.ok);
    EXPECT_EQ(count_named(s.plan(), "deliver_slow"), 0u) << plan::to_text(s.plan());
    const auto fast = only(s.plan(), "(deliver_fast)");
    EXPECT_LT(end_of(fast), 12.0);
    EXPECT_NEAR(s.result.makespan, 10.0 + kEps, 1e-6) << plan::to_text(s.plan());
}

// ---------------------------------------------------------------------------
// Numbers
// ---------------------------------------------------------------------------

// Three legs of 4 fuel each with a tank of 8 that starts at 5: the robot must
// refuel at b, the only station, and only once.
TEST(PlannerNumeric, ConditionsAndIncreaseDecreaseAssign) {
    const Model m = parse(R"(
(define (domain fuel)
  (:requirements :typing :fluents :durative-actions)
  (:types place)
  (:predicates (at ?p - place) (road ?a ?b - place) (station ?p - place))
  (:functions (fuel) (capacity) (legs))
  (:durative-action move
    :parameters (?a ?b - place)
    :duration (= ?duration 2)
    :condition (and (at start (at ?a)) (at start (road ?a ?b)) (at start (>= (fuel) 4)))
    :effect (and (at start (not (at ?a))) (at start (decrease (fuel) 4))
                 (at end (at ?b)) (at end (increase (legs) 1))))
  (:durative-action refuel
    :parameters (?p - place)
    :duration (= ?duration 1)
    :condition (and (at start (station ?p)) (over all (at ?p)) (at start (< (fuel) (capacity))))
    :effect (at end (assign (fuel) (capacity)))))
)",
                          R"(
(define (problem trip) (:domain fuel)
  (:objects a b c d - place)
  (:init (at a) (road a b) (road b c) (road c d) (station b)
         (= (fuel) 5) (= (capacity) 8) (= (legs) 0))
  (:goal (and (at d) (>= (legs) 3))))
)");
    const Solution s = solve_valid(m);
    ASSERT_TRUE(s.ok);
    const auto refuel = only(s.plan(), "(refuel b)");
    EXPECT_GE(refuel.time, end_of(only(s.plan(), "(move a b)")));
    EXPECT_LT(end_of(refuel), only(s.plan(), "(move b c)").time);
    EXPECT_DOUBLE_EQ(value_of(s, "(fuel)"), 0.0);
    EXPECT_DOUBLE_EQ(value_of(s, "(legs)"), 3.0);
}

// A fluent undefined in the initial state and first assigned by an action
// (IPC settlers: a cart's space-in is assigned when the cart is built). The
// relaxation once kept it undefined through the assign and proved the goal
// unreachable.
TEST(PlannerNumeric, AFluentAssignedBeforeItIsReadIsReachable) {
    const Model m = parse(R"(
(define (domain carts)
  (:requirements :typing :fluents)
  (:types cart)
  (:predicates (potential ?c - cart) (built ?c - cart) (loaded))
  (:functions (space-in ?c - cart))
  (:action build
    :parameters (?c - cart)
    :precondition (potential ?c)
    :effect (and (not (potential ?c)) (built ?c) (assign (space-in ?c) 1)))
  (:action load
    :parameters (?c - cart)
    :precondition (and (built ?c) (> (space-in ?c) 0))
    :effect (and (loaded) (decrease (space-in ?c) 1))))
)",
                          R"(
(define (problem one) (:domain carts)
  (:objects c1 - cart)
  (:init (potential c1))
  (:goal (loaded)))
)");
    const Solution s = solve_valid(m);
    ASSERT_TRUE(s.ok);
    EXPECT_LT(only(s.plan(), "(build c1)").time, only(s.plan(), "(load c1)").time);
    EXPECT_DOUBLE_EQ(value_of(s, "(space-in c1)"), 0.0);
}

// Durations are distance over speed, both static fluents.
TEST(PlannerNumeric, DurationsFromFluents) {
    const Model m = parse(R"(
(define (domain distances)
  (:requirements :typing :fluents :durative-actions)
  (:types place)
  (:predicates (at ?p - place))
  (:functions (distance ?a ?b - place) (speed))
  (:durative-action drive
    :parameters (?a ?b - place)
    :duration (= ?duration (/ (distance ?a ?b) (speed)))
    :condition (at start (at ?a))
    :effect (and (at start (not (at ?a))) (at end (at ?b)))))
)",
                          R"(
(define (problem two_legs) (:domain distances)
  (:objects a b c - place)
  (:init (at a) (= (speed) 3) (= (distance a b) 30) (= (distance b c) 12))
  (:goal (at c)))
)");
    const Solution s = solve_valid(m);
    ASSERT_TRUE(s.ok);
    ASSERT_EQ(s.plan().steps.size(), 2u) << plan::to_text(s.plan());
    EXPECT_NEAR(only(s.plan(), "(drive a b)").duration.value_or(-1), 10.0, 1e-9);
    EXPECT_NEAR(only(s.plan(), "(drive b c)").duration.value_or(-1), 4.0, 1e-9);
    EXPECT_NEAR(s.result.makespan, 14.0 + kEps, 1e-6);
}

// Rovers' recharge: the duration is the missing energy over the charge rate,
// read in the state the recharge starts in, and the energy gained is
// ?duration times the rate. The station is at b, reached with 2 of 8 units
// left, so the recharge takes (10 - 2) / 2 = 4 s.
TEST(PlannerNumeric, StateDependentDuration) {
    const Model m = parse(R"(
(define (domain rover)
  (:requirements :typing :fluents :durative-actions)
  (:types place)
  (:predicates (at ?p - place) (road ?a ?b - place) (station ?p - place))
  (:functions (energy) (capacity) (rate))
  (:durative-action navigate
    :parameters (?a ?b - place)
    :duration (= ?duration 5)
    :condition (and (at start (at ?a)) (at start (road ?a ?b)) (at start (>= (energy) 6)))
    :effect (and (at start (not (at ?a))) (at start (decrease (energy) 6)) (at end (at ?b))))
  (:durative-action recharge
    :parameters (?p - place)
    :duration (= ?duration (/ (- (capacity) (energy)) (rate)))
    :condition (and (at start (station ?p)) (over all (at ?p)) (at start (< (energy) (capacity))))
    :effect (at end (increase (energy) (* ?duration (rate))))))
)",
                          R"(
(define (problem explore) (:domain rover)
  (:objects a b c - place)
  (:init (at a) (road a b) (road b c) (station b)
         (= (energy) 8) (= (capacity) 10) (= (rate) 2))
  (:goal (at c)))
)");
    const Solution s = solve_valid(m);
    ASSERT_TRUE(s.ok);
    EXPECT_NEAR(only(s.plan(), "(recharge b)").duration.value_or(-1), 4.0, 1e-9) << plan::to_text(s.plan());
    EXPECT_NEAR(value_of(s, "(energy)"), 4.0, 1e-9);
    EXPECT_NEAR(s.result.makespan, 5.0 + 4.0 + 5.0 + kEps, 1e-6) << plan::to_text(s.plan());
}

// ---------------------------------------------------------------------------
// Effects
// ---------------------------------------------------------------------------

// One announcement notifies every occupied room and no other (forall + when);
// a photo is good only when taken with the lights on, which the planner must
// arrange first (a conditional effect it has to enable).
TEST(PlannerEffects, ConditionalAndUniversalEffects) {
    const Model m = parse(R"(
(define (domain announce)
  (:requirements :typing :conditional-effects :durative-actions)
  (:types room)
  (:predicates (occupied ?r - room) (notified ?r - room) (lights_on) (photo_good) (photo_taken))
  (:action switch_lights
    :parameters ()
    :precondition (not (lights_on))
    :effect (lights_on))
  (:action take_photo
    :parameters ()
    :precondition ()
    :effect (and (photo_taken) (when (lights_on) (photo_good))))
  (:durative-action announce
    :parameters ()
    :duration (= ?duration 3)
    :condition ()
    :effect (forall (?r - room) (when (at end (occupied ?r)) (at end (notified ?r))))))
)",
                          R"(
(define (problem rooms) (:domain announce)
  (:objects r1 r2 r3 - room)
  (:init (occupied r1) (occupied r2))
  (:goal (and (notified r1) (notified r2) (photo_good))))
)");
    const Solution s = solve_valid(m);
    ASSERT_TRUE(s.ok);
    EXPECT_EQ(count_named(s.plan(), "announce"), 1u) << plan::to_text(s.plan());
    EXPECT_FALSE(holds(s, "(notified r3)")) << "r3 is empty and must not be notified";
    const auto lights = only(s.plan(), "(switch_lights)");
    bool good_photo = false;  // some photo taken after the lights came on
    for (const auto& p : steps_of(s.plan(), "(take_photo)")) good_photo |= p.time > lights.time;
    EXPECT_TRUE(good_photo) << plan::to_text(s.plan());
}

// A conditional increase whose condition is a disjunction with both disjuncts
// true must apply once, not once per disjunct: the goal is exactly 1.
TEST(PlannerEffects, ConditionalEffectWithDisjunctiveConditionAppliesOnce) {
    const Model m = parse(R"(
(define (domain tally)
  (:requirements :fluents :conditional-effects :disjunctive-preconditions)
  (:predicates (red) (big) (counted))
  (:functions (score))
  (:action count
    :parameters ()
    :precondition (not (counted))
    :effect (and (counted) (when (or (red) (big)) (increase (score) 1)))))
)",
                          R"(
(define (problem once) (:domain tally)
  (:init (red) (big) (= (score) 0))
  (:goal (and (counted) (= (score) 1))))
)");
    const Solution s = solve_valid(m);
    ASSERT_TRUE(s.ok);
    EXPECT_DOUBLE_EQ(value_of(s, "(score)"), 1.0);
}

// ---------------------------------------------------------------------------
// Conditions
// ---------------------------------------------------------------------------

// The door opens with the key or once the janitor has unlocked it; calling the
// janitor (2 s) is quicker than fetching the key (5 s).
TEST(PlannerConditions, DisjunctivePrecondition) {
    const Model m = parse(R"(
(define (domain door)
  (:requirements :strips :disjunctive-preconditions :durative-actions)
  (:predicates (has_key) (unlocked) (inside))
  (:durative-action fetch_key
    :parameters ()
    :duration (= ?duration 5)
    :condition ()
    :effect (at end (has_key)))
  (:durative-action call_janitor
    :parameters ()
    :duration (= ?duration 2)
    :condition ()
    :effect (at end (unlocked)))
  (:durative-action enter
    :parameters ()
    :duration (= ?duration 1)
    :condition (at start (or (has_key) (unlocked)))
    :effect (at end (inside))))
)",
                          R"(
(define (problem get_in) (:domain door)
  (:init)
  (:goal (inside)))
)");
    const Solution s = solve_valid(m);
    ASSERT_TRUE(s.ok);
    EXPECT_EQ(count_named(s.plan(), "fetch_key"), 0u) << plan::to_text(s.plan());
    const auto janitor = only(s.plan(), "(call_janitor)"), enter = only(s.plan(), "(enter)");
    EXPECT_GT(enter.time, end_of(janitor));
    EXPECT_NEAR(s.result.makespan, 2.0 + kEps + 1.0, 1e-6);
}

// "Every parcel in the truck is packed", over twelve parcels that may be
// unloaded, is 2^12 disjuncts once the quantifier is expanded: far past
// what splitting into ground actions allows. Each parcel's disjunction
// becomes a derived fact, and the truck waits for the unpacked parcel.
TEST(PlannerConditions, AQuantifiedDisjunctionPastTheSplitLimitIsPlannedThroughDerivedFacts) {
    const Model m = parse(kTruckDomain, truck_problem(12));
    const grounding::Task task = grounding::ground(m.domain, m.problem);
    EXPECT_EQ(std::count_if(task.actions.begin(), task.actions.end(),
                            [](const grounding::GroundAction& a) { return a.schema == "drive"; }),
              1);
    EXPECT_EQ(task.axioms.size(), 24u);  // (not (in p)) or (packed p), a fact a parcel
    const Solution s = solve_valid(m);
    ASSERT_TRUE(s.ok);
    ASSERT_EQ(s.plan().steps.size(), 2u) << plan::to_text(s.plan());
    EXPECT_EQ(s.plan().steps[0].action.args.at(0).name, "p3");  // packed or unloaded
    EXPECT_EQ(s.plan().steps[1].action.name, "drive");
    EXPECT_GT(s.plan().steps[1].time, s.plan().steps[0].time);
}

// Work needs the robot not busy and leaves it dirty; the goal wants it clean.
TEST(PlannerConditions, NegativePreconditionsAndGoal) {
    const Model m = parse(R"(
(define (domain chores)
  (:requirements :strips :negative-preconditions :durative-actions)
  (:predicates (busy) (dirty) (done))
  (:durative-action finish_call
    :parameters ()
    :duration (= ?duration 2)
    :condition (at start (busy))
    :effect (at end (not (busy))))
  (:durative-action work
    :parameters ()
    :duration (= ?duration 3)
    :condition (and (at start (not (busy))) (over all (not (busy))))
    :effect (and (at end (done)) (at end (dirty))))
  (:durative-action wash
    :parameters ()
    :duration (= ?duration 1)
    :condition (at start (dirty))
    :effect (at end (not (dirty)))))
)",
                          R"(
(define (problem day) (:domain chores)
  (:init (busy))
  (:goal (and (done) (not (dirty)) (not (busy)))))
)");
    const Solution s = solve_valid(m);
    ASSERT_TRUE(s.ok);
    const auto call = only(s.plan(), "(finish_call)"), work = only(s.plan(), "(work)"),
               wash = only(s.plan(), "(wash)");
    EXPECT_GT(work.time, end_of(call));
    EXPECT_GT(wash.time, end_of(work));
    EXPECT_NEAR(s.result.makespan, 2.0 + 3.0 + 1.0 + 2 * kEps, 1e-6);
}

// The vault opens when every key is turned and some guard is present; only g2
// can be called.
TEST(PlannerConditions, UniversalAndExistentialPreconditions) {
    const Model m = parse(R"(
(define (domain vault)
  (:requirements :typing :universal-preconditions :existential-preconditions :durative-actions)
  (:types key guard)
  (:predicates (turned ?k - key) (on_call ?g - guard) (present ?g - guard) (vault_open))
  (:durative-action turn
    :parameters (?k - key)
    :duration (= ?duration 1)
    :condition ()
    :effect (at end (turned ?k)))
  (:action call_guard
    :parameters (?g - guard)
    :precondition (on_call ?g)
    :effect (present ?g))
  (:action open_vault
    :parameters ()
    :precondition (and (forall (?k - key) (turned ?k)) (exists (?g - guard) (present ?g)))
    :effect (vault_open)))
)",
                          R"(
(define (problem heist) (:domain vault)
  (:objects k1 k2 k3 - key g1 g2 - guard)
  (:init (on_call g2))
  (:goal (vault_open)))
)");
    const Solution s = solve_valid(m);
    ASSERT_TRUE(s.ok);
    const auto open = only(s.plan(), "(open_vault)");
    for (const std::string k : {"k1", "k2", "k3"})
        EXPECT_LT(end_of(only(s.plan(), "(turn " + k + ")")), open.time) << plan::to_text(s.plan());
    EXPECT_LT(only(s.plan(), "(call_guard g2)").time, open.time);
    EXPECT_TRUE(steps_of(s.plan(), "(call_guard g1)").empty());
}

// Hopping needs two different places; resting is "staying" at a place, an
// action whose two parameters must be equal.
TEST(PlannerConditions, Equality) {
    const Model m = parse(R"(
(define (domain hops)
  (:requirements :typing :equality :durative-actions)
  (:types place)
  (:predicates (at ?p - place) (rested ?p - place))
  (:durative-action hop
    :parameters (?a ?b - place)
    :duration (= ?duration 2)
    :condition (and (at start (at ?a)) (at start (not (= ?a ?b))))
    :effect (and (at start (not (at ?a))) (at end (at ?b))))
  (:durative-action stay
    :parameters (?a ?b - place)
    :duration (= ?duration 1)
    :condition (and (over all (at ?a)) (at start (= ?a ?b)))
    :effect (at end (rested ?b))))
)",
                          R"(
(define (problem nap) (:domain hops)
  (:objects a b c - place)
  (:init (at a))
  (:goal (and (rested c) (at c))))
)");
    const Solution s = solve_valid(m);
    ASSERT_TRUE(s.ok);
    for (const auto& step : s.plan().steps) {
        if (step.action.name != "hop") continue;
        EXPECT_NE(step.action.args[0].name, step.action.args[1].name) << plan::to_text(s.plan());
    }
    const auto stay = only(s.plan(), "(stay c c)");
    EXPECT_GE(stay.time, end_of(only(s.plan(), "(hop a c)")));
}

// ---------------------------------------------------------------------------
// Instantaneous and durative actions together
// ---------------------------------------------------------------------------

// The printer must be switched on for the whole print and switched off after.
TEST(PlannerMixed, InstantaneousActionsAroundADurativeOne) {
    const Model m = parse(R"(
(define (domain office)
  (:requirements :strips :negative-preconditions :durative-actions)
  (:predicates (power) (printed))
  (:action switch_on :parameters () :precondition (not (power)) :effect (power))
  (:action switch_off :parameters () :precondition (power) :effect (not (power)))
  (:durative-action print
    :parameters ()
    :duration (= ?duration 4)
    :condition (over all (power))
    :effect (at end (printed))))
)",
                          R"(
(define (problem paper) (:domain office)
  (:init)
  (:goal (and (printed) (not (power)))))
)");
    const Solution s = solve_valid(m);
    ASSERT_TRUE(s.ok);
    const auto on = only(s.plan(), "(switch_on)"), print = only(s.plan(), "(print)"),
               off = only(s.plan(), "(switch_off)");
    EXPECT_FALSE(on.duration.has_value());
    EXPECT_FALSE(off.duration.has_value());
    EXPECT_LE(on.time, print.time);
    EXPECT_GE(off.time, end_of(print));
    EXPECT_NEAR(s.result.makespan, 4.0, 1e-6) << plan::to_text(s.plan());
}

// ---------------------------------------------------------------------------
// Metrics and goals
// ---------------------------------------------------------------------------

// A fast route (3 s, cost 5, energy 1) and a slow one (10 s, cost 1, energy 2).
const char* kRoutesDomain = R"(
(define (domain routes)
  (:requirements :strips :fluents :durative-actions)
  (:predicates (arrived))
  (:functions (cost) (energy_used))
  (:durative-action fast
    :parameters ()
    :duration (= ?duration 3)
    :condition ()
    :effect (and (at end (arrived)) (at end (increase (cost) 5)) (at end (increase (energy_used) 1))))
  (:durative-action slow
    :parameters ()
    :duration (= ?duration 10)
    :condition ()
    :effect (and (at end (arrived)) (at end (increase (cost) 1)) (at end (increase (energy_used) 2)))))
)";

std::string routes_problem(const std::string& metric) {
    return "(define (problem go) (:domain routes) (:init (= (cost) 0) (= (energy_used) 0))"
           " (:goal (arrived)) (:metric " +
           metric + "))";
}

// The first plan, before any improvement: what the heuristic chose.
Solution solve_first_plan_only(const Model& m) {
    PlannerOptions options = quick();
    options.anytime = false;
    return solve_valid(m, options);
}

// Two couriers wait at the hub with four letters; each round trip takes 10 s.
// Every courier costs the relaxed plan the same, so a heuristic that only
// counts actions hands all four letters to the first one (40 s). The
// time-aware one sees the second courier free at 0 and the first busy until
// 10, and the first plan, before any improvement, shares the work (20 s).
TEST(PlannerMakespan, FirstPlanSharesTheWorkBetweenIdleAgents) {
    const Model m = parse(R"(
(define (domain couriers)
  (:requirements :typing :durative-actions)
  (:types courier letter)
  (:predicates (free ?c - courier) (waiting ?l - letter) (delivered ?l - letter))
  (:durative-action deliver
    :parameters (?c - courier ?l - letter)
    :duration (= ?duration 10)
    :condition (and (at start (free ?c)) (at start (waiting ?l)))
    :effect (and (at start (not (free ?c))) (at start (not (waiting ?l)))
                 (at end (free ?c)) (at end (delivered ?l)))))
)",
                          R"(
(define (problem four_letters) (:domain couriers)
  (:objects c1 c2 - courier l1 l2 l3 l4 - letter)
  (:init (free c1) (free c2) (waiting l1) (waiting l2) (waiting l3) (waiting l4))
  (:goal (and (delivered l1) (delivered l2) (delivered l3) (delivered l4))))
)");
    const Solution s = solve_first_plan_only(m);
    ASSERT_TRUE(s.ok);
    EXPECT_LE(s.result.makespan, 20.0 + 2 * kEps) << plan::to_text(s.plan());
}

// Camera c1 is calibrated, c2 is not; each shot takes 10 s, a calibration 1 s.
// Counting actions, c1 takes both shots (20 s): c2 would need one action
// more. A graph ordered by time sees c2 calibrated and shooting by 11 s, while
// c1 is still busy with the first shot, and the first plan uses both (11 s).
TEST(PlannerMakespan, FirstPlanUsesAnIdleAgentThatNeedsMoreActions) {
    const Model m = parse(R"(
(define (domain cameras)
  (:requirements :typing :durative-actions)
  (:types camera target)
  (:predicates (ready ?c - camera) (calibrated ?c - camera) (shot ?t - target))
  (:durative-action calibrate
    :parameters (?c - camera)
    :duration (= ?duration 1)
    :condition (at start (ready ?c))
    :effect (at end (calibrated ?c)))
  (:durative-action shoot
    :parameters (?c - camera ?t - target)
    :duration (= ?duration 10)
    :condition (and (at start (ready ?c)) (at start (calibrated ?c)))
    :effect (and (at start (not (ready ?c))) (at end (ready ?c)) (at end (shot ?t)))))
)",
                          R"(
(define (problem two_shots) (:domain cameras)
  (:objects c1 c2 - camera t1 t2 - target)
  (:init (ready c1) (calibrated c1) (ready c2))
  (:goal (and (shot t1) (shot t2))))
)");
    const Solution s = solve_first_plan_only(m);
    ASSERT_TRUE(s.ok);
    EXPECT_LE(s.result.makespan, 11.0 + 2 * kEps) << plan::to_text(s.plan());
}

TEST(PlannerMetric, MinimizeTotalTimeTakesTheFastRoute) {
    const Model m = parse(kRoutesDomain, routes_problem("minimize (total-time)"));
    const Solution s = solve_valid(m);
    ASSERT_TRUE(s.ok);
    EXPECT_EQ(plan::to_text(s.plan()), "0.000: (fast)  [3.000]\n");
    EXPECT_NEAR(s.result.makespan, 3.0, 1e-9);
    ASSERT_TRUE(s.result.metric.has_value());
    EXPECT_NEAR(*s.result.metric, 3.0, 1e-9);
}

TEST(PlannerMetric, LinearMetricOverFluentsTakesTheCheapRoute) {
    const Model m = parse(kRoutesDomain, routes_problem("minimize (+ (* 2 (cost)) (energy_used))"));
    const Solution s = solve_valid(m);
    ASSERT_TRUE(s.ok);
    EXPECT_EQ(plan::to_text(s.plan()), "0.000: (slow)  [10.000]\n");
    ASSERT_TRUE(s.result.metric.has_value());
    EXPECT_NEAR(*s.result.metric, 2 * 1 + 2, 1e-9);  // fast would score 2 * 5 + 1
}

// Either place will do; b cannot be reached at all.
TEST(PlannerGoals, DisjunctiveGoal) {
    const Model m = parse(kRoadsDomain, R"(
(define (problem either) (:domain roads)
  (:objects a b c - place)
  (:init (at a) (road a c))
  (:goal (or (at b) (at c))))
)");
    const Solution s = solve_valid(m);
    ASSERT_TRUE(s.ok);
    EXPECT_EQ(plan::to_text(s.plan()), "0.000: (drive a c)  [5.000]\n");
    EXPECT_TRUE(holds(s, "(at c)"));
}

// ---------------------------------------------------------------------------
// No plan
// ---------------------------------------------------------------------------

TEST(PlannerUnsolvable, RelaxedUnreachableGoalIsProven) {
    const Model m = parse(kRoadsDomain, R"(
(define (problem island) (:domain roads)
  (:objects a b z - place)
  (:init (at a) (road a b) (road b a))
  (:goal (at z)))
)");
    const PlanResult r = planner::solve(m.domain, m.problem, quick());
    EXPECT_EQ(r.status, PlanStatus::UnsolvableProven) << planner::to_string(r.status) << ": " << r.message;
    EXPECT_FALSE(r.plan.has_value());
    EXPECT_FALSE(r.message.empty());
}

// Ignoring deletes, the robot can be at b and at c; really it can drive to only
// one of them (one-way roads), and the few states are soon exhausted.
TEST(PlannerUnsolvable, RelaxedSolvableButReallyNotIsIncomplete) {
    const Model m = parse(kRoadsDomain, R"(
(define (problem fork) (:domain roads)
  (:objects a b c - place)
  (:init (at a) (road a b) (road a c))
  (:goal (and (at b) (at c))))
)");
    const auto t0 = Clock::now();
    const PlanResult r = planner::solve(m.domain, m.problem, quick());
    const double seconds = std::chrono::duration<double>(Clock::now() - t0).count();
    EXPECT_EQ(r.status, PlanStatus::UnsolvableIncompletely)
        << planner::to_string(r.status) << ": " << r.message;
    EXPECT_FALSE(r.plan.has_value());
    EXPECT_LT(seconds, 5.0) << "a handful of states should be exhausted at once";
}

// The same fork with two-way roads and a cost per drive: driving back and
// forth gives the same two places at ever higher cost. States that differ in
// total-cost alone are one state to the search (nothing reads it but the
// metric), so it exhausts two of them instead of counting costs forever.
TEST(PlannerUnsolvable, TotalCostAloneMakesNoNewState) {
    const Model m = parse(R"(
(define (domain paid-roads) (:requirements :typing :action-costs)
  (:types place)
  (:predicates (at ?p - place) (road ?from ?to - place))
  (:functions (total-cost) - number)
  (:action drive :parameters (?from ?to - place)
    :precondition (and (at ?from) (road ?from ?to))
    :effect (and (not (at ?from)) (at ?to) (increase (total-cost) 1))))
)",
                          R"(
(define (problem paid-fork) (:domain paid-roads)
  (:objects a b - place)
  (:init (at a) (road a b) (road b a) (= (total-cost) 0))
  (:goal (and (at a) (at b)))
  (:metric minimize (total-cost)))
)");
    const PlanResult r = planner::solve(m.domain, m.problem, quick(3.0));
    EXPECT_EQ(r.status, PlanStatus::UnsolvableIncompletely)
        << planner::to_string(r.status) << ": " << r.message;
}

// ---------------------------------------------------------------------------
// Controls
// ---------------------------------------------------------------------------

// Relaxed, making (a) and making (b) gets both; really each destroys the
// other, and twenty independent switches make the space far too large to
// exhaust, so a search only stops when it is told to.
Model hard_model() {
    std::string objects, init;
    for (int i = 0; i < 20; ++i) {
        objects += " s" + std::to_string(i);
        init += " (off s" + std::to_string(i) + ")";
    }
    return parse(R"(
(define (domain switches)
  (:requirements :typing :durative-actions)
  (:types switch)
  (:predicates (off ?s - switch) (on ?s - switch) (a) (b))
  (:durative-action flip_on
    :parameters (?s - switch)
    :duration (= ?duration 1)
    :condition (at start (off ?s))
    :effect (and (at start (not (off ?s))) (at end (on ?s))))
  (:durative-action flip_off
    :parameters (?s - switch)
    :duration (= ?duration 1)
    :condition (at start (on ?s))
    :effect (and (at start (not (on ?s))) (at end (off ?s))))
  (:durative-action make_a
    :parameters ()
    :duration (= ?duration 2)
    :condition ()
    :effect (and (at end (a)) (at end (not (b)))))
  (:durative-action make_b
    :parameters ()
    :duration (= ?duration 2)
    :condition ()
    :effect (and (at end (b)) (at end (not (a))))))
)",
                 "(define (problem never) (:domain switches) (:objects" + objects + " - switch) (:init" +
                     init + ") (:goal (and (a) (b))))");
}

TEST(PlannerControls, TimeLimitGivesTimeout) {
    const Model m = hard_model();
    const auto t0 = Clock::now();
    const PlanResult r = planner::solve(m.domain, m.problem, quick(0.2));
    const double seconds = std::chrono::duration<double>(Clock::now() - t0).count();
    std::printf("[ info     ] 0.2 s limit: returned after %.3f s (%zu states evaluated)\n", seconds,
                r.stats.evaluated);
    EXPECT_EQ(r.status, PlanStatus::Timeout) << planner::to_string(r.status) << ": " << r.message;
    EXPECT_FALSE(r.plan.has_value());
    EXPECT_GE(seconds, 0.2 - 0.01);
    // Ten times the limit: a loaded CI machine must not fail it, an ignored limit does.
    EXPECT_LT(seconds, 2.0);
}

// Sets the cancel flag after `after_ms` of search and measures how long the
// planner takes to return from then.
void expect_prompt_cancellation(int after_ms) {
    const Model m = hard_model();
    std::atomic<bool> cancel{false};
    PlannerOptions options = quick(60.0);
    options.cancel = &cancel;
    Clock::time_point set_at;
    std::thread canceller([&] {
        std::this_thread::sleep_for(std::chrono::milliseconds(after_ms));
        set_at = Clock::now();
        cancel.store(true);
    });
    const PlanResult r = planner::solve(m.domain, m.problem, options);
    const auto returned_at = Clock::now();
    canceller.join();
    const double latency = std::chrono::duration<double>(returned_at - set_at).count();
    std::printf(
        "[ info     ] cancelled after %d ms of search: returned %.1f ms after the flag was set"
        " (%zu states evaluated)\n",
        after_ms, latency * 1000, r.stats.evaluated);
    EXPECT_EQ(r.status, PlanStatus::Cancelled) << planner::to_string(r.status) << ": " << r.message;
    EXPECT_FALSE(r.plan.has_value());
    EXPECT_GE(latency, 0.0) << "returned before the flag was set";
    // The goal is 100 ms; a loaded test machine gets the slack.
    EXPECT_LT(latency, 1.0);
}

TEST(PlannerControls, CancellationFromAnotherThread) { expect_prompt_cancellation(300); }

// After seconds of search the stored states take as long again to free; the
// search leaves that to another thread, so the answer still comes at once.
TEST(PlannerControls, CancellationAfterALongSearch) { expect_prompt_cancellation(5000); }

TEST(PlannerControls, SameSeedSameInputSamePlan) {
    const Model m = read_scenario("domain.pddl", "problem.pddl");
    PlannerOptions options = quick();
    options.anytime = false;
    options.seed = 42;
    const Solution first = solve_valid(m, options);
    const Solution second = solve_valid(m, options);
    ASSERT_TRUE(first.ok && second.ok);
    EXPECT_EQ(plan::to_text(first.plan()), plan::to_text(second.plan()));
}

// ---------------------------------------------------------------------------
// Classical IPC problems of ../shared/pddl-corpus (skipped without it)
// ---------------------------------------------------------------------------

// The pair's model, or nothing when the corpus is not there.
std::optional<Model> read_corpus(const std::string& domain, const std::string& problem) {
    const std::filesystem::path dir = std::filesystem::path(PLANSIM_SHARED_DIR) / "pddl-corpus" / domain;
    if (!std::filesystem::exists(dir)) return std::nullopt;
    return pddl::load_model_files((dir / "domain.pddl").string(), (dir / (problem + ".pddl")).string());
}

// A gluten-free sandwich made for a child who could eat any leaves an
// allergic child hungry: a dead end the relaxation cannot see. FF's lists
// alone avoid it; the exploring lists led the search into it (300,000
// states and no plan in 10 s), so they only join after FF's lists alone.
TEST(PlannerCorpus, ChildSnackIsSolvedBeforeTheSearchExplores) {
    const auto m = read_corpus("ipc-2014-child-snack-sequential-satisficing", "p01");
    if (!m) GTEST_SKIP() << "no " << PLANSIM_SHARED_DIR << "/pddl-corpus";
    PlannerOptions options = quick();
    options.anytime = false;
    EXPECT_TRUE(solve_valid(*m, options).ok);
}

// Tetris 2014 p01 takes FF's lists longer than they get alone, and is
// solved once the type buckets' seeded random draws join them: the same
// seed gives the same plan.
TEST(PlannerCorpus, SameSeedSamePlanWhenTheSearchExplores) {
    const auto m = read_corpus("ipc-2014-tetris-sequential-satisficing", "p01");
    if (!m) GTEST_SKIP() << "no " << PLANSIM_SHARED_DIR << "/pddl-corpus";
    PlannerOptions options = quick(20.0);
    options.anytime = false;
    options.seed = 3;
    const Solution first = solve_valid(*m, options);
    const Solution second = solve_valid(*m, options);
    ASSERT_TRUE(first.ok && second.ok);
    EXPECT_EQ(plan::to_text(first.plan()), plan::to_text(second.plan()));
}

// Power supply restoration (IPC 2004): which lines are fed is derived
// through `upstream`, a recursive closure over the network's closed
// breakers, and what a wait opens depends on `affected`, a higher layer.
TEST(PlannerCorpus, PsrPlansThroughRecursiveDerivedPredicates) {
    for (const char* problem : {"p01", "p02"}) {
        const auto m = read_corpus("ipc-2004-psr-middle-derived-predicates-adl", problem);
        if (!m) GTEST_SKIP() << "no " << PLANSIM_SHARED_DIR << "/pddl-corpus";
        PlannerOptions options = quick(10.0);
        options.anytime = false;
        EXPECT_TRUE(solve_valid(*m, options).ok) << problem;
    }
}

// Promela's `blocked` rules compare queue sizes (numeric comparisons in a
// rule), and the goal is a deadlock: every process blocked.
TEST(PlannerCorpus, PromelaDeadlockIsFoundThroughNumericRules) {
    const auto m = read_corpus("ipc-2004-promela-optical-telegraph-fluents-derived-predicates-adl", "p01");
    if (!m) GTEST_SKIP() << "no " << PLANSIM_SHARED_DIR << "/pddl-corpus";
    PlannerOptions options = quick(10.0);
    options.anytime = false;
    EXPECT_TRUE(solve_valid(*m, options).ok);
}

// ---------------------------------------------------------------------------
// The exam-reminder scenario
// ---------------------------------------------------------------------------

void expect_every_room_notified(const Solution& s) {
    for (int i = 1; i <= 5; ++i) EXPECT_TRUE(holds(s, "(notified wp" + std::to_string(i) + ")")) << "wp" << i;
}

TEST(PlannerExamReminder, PaperDomainSolves) {
    const Model m = read_scenario("domain.pddl", "problem.pddl");
    const Solution s = solve_valid(m, quick(3.0));
    ASSERT_TRUE(s.ok);
    expect_every_room_notified(s);
    EXPECT_EQ(count_named(s.plan(), "notify_waypoint"), 5u) << plan::to_text(s.plan());
}

TEST(PlannerExamReminder, DistanceDomainSolves) {
    const Model m = read_scenario("domain_distance.pddl", "problem_distance.pddl");
    const Solution s = solve_valid(m, quick(3.0));
    ASSERT_TRUE(s.ok);
    expect_every_room_notified(s);
}

}  // namespace
