// MissionRun end to end with symbolic controllers: the loop on the sim clock,
// against the exam-reminder domain with distances and real planner runs.
#include "server/mission/mission_run.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <thread>

#include "planning/pddl/parser.hpp"
#include "planning/plan/plan.hpp"
#include "planning/validation/validator.hpp"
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
    const std::string domain_text = testing::read_file(std::filesystem::path(PLANSIM_SOURCE_DIR) /
                                                       "pddl/exam_reminder/domain_distance.pddl");
    const pddl::Domain domain = pddl::parse_domain(domain_text, "domain");
    for (const nlohmann::json& p : run.plans()) {
        if (!p.contains("plan_text")) continue;
        const pddl::Problem problem =
            pddl::parse_problem(p["problem_pddl"].get<std::string>(), "problem", domain);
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
            return kb.query_state(std::vector<std::string>{"(notified wp" + std::to_string(i) + ")"})
                .all_true;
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

namespace plansim::mission {
namespace {

using testing::RecordingSink;

const char* kTwoDomain = R"(
  (define (domain two) (:requirements :durative-actions :typing)
    (:types r)
    (:predicates (ready ?x - r) (done ?x - r))
    (:durative-action work :parameters (?x - r) :duration (= ?duration 5)
      :condition (at start (ready ?x)) :effect (at end (done ?x)))))";
const char* kTwoProblem = R"(
  (define (problem p) (:domain two) (:objects a b - r)
    (:init (ready a) (ready b)) (:goal (and (done a) (done b)))))";

MissionSpec two_spec() {
    MissionSpec spec;
    spec.world = "symbolic";
    spec.domain = kTwoDomain;
    spec.problem = kTwoProblem;
    return spec;
}

std::filesystem::path exam_world(const std::string& name, const nlohmann::json& controllers) {
    return testing::make_world(name, {{"domain", "pddl/exam_reminder/domain_distance.pddl"},
                                      {"problem", "pddl/exam_reminder/problem_distance.pddl"},
                                      {"controllers", controllers}});
}

// The events without their wall time, which alone may differ between runs.
std::vector<std::string> comparable(const std::vector<MissionEvent>& events) {
    std::vector<std::string> out;
    for (const MissionEvent& e : events) {
        nlohmann::json j = to_json(e);
        j.erase("wall_time");
        out.push_back(j.dump());
    }
    return out;
}

// The first step of `plan_text` whose action starts with `prefix`, after `skip` of them.
std::vector<std::string> step_args(const std::string& plan_text, const std::string& prefix, int skip) {
    const plan::Plan plan = plan::parse_plan(plan_text, "plan");
    for (const plan::PlanStep& s : plan.steps)
        if (s.action.name == prefix && skip-- == 0) {
            std::vector<std::string> args;
            for (const auto& t : s.action.args) args.push_back(t.name);
            return args;
        }
    return {};
}

TEST(Dispatcher, DispatchesEachActionAtItsPlannedTime) {
    RecordingSink sink;
    MissionRun run(exam_spec(), testing::test_world("exam_symbolic"), testing::artifact_dir("timing"), sink);
    ASSERT_EQ(run.run({}).status, MissionStatus::succeeded);
    const auto dispatched = sink.of_type("action_dispatched");
    ASSERT_EQ(dispatched.size(), 10u);
    for (const MissionEvent& e : dispatched)
        EXPECT_NEAR(e.sim_time, e.data["planned_time"].get<double>(), 1e-9) << e.data.dump();
    EXPECT_TRUE(sink.of_type("action_late").empty());
}

// The planner starts work exactly where heat ends, as an over-all condition's
// achiever may share the start's happening; but 0.101 + 0.2 is
// 0.30100000000000005 in floating point: heat's end must still come first,
// or work finds the room cold.
TEST(Dispatcher, AnEndAtTheSameInstantAsAStartComesFirst) {
    MissionSpec spec;
    spec.world = "symbolic";
    spec.domain = R"((define (domain lamp)
  (:requirements :durative-actions)
  (:predicates (ready) (hot) (worked))
  (:durative-action prepare :parameters () :duration (= ?duration 0.1)
    :condition () :effect (at end (ready)))
  (:durative-action heat :parameters () :duration (= ?duration 0.2)
    :condition (at start (ready)) :effect (at end (hot)))
  (:durative-action work :parameters () :duration (= ?duration 0.3)
    :condition (over all (hot)) :effect (at end (worked)))))";
    spec.problem = "(define (problem lamp2) (:domain lamp) (:init) (:goal (worked)))";
    RecordingSink sink;
    MissionRun run(spec, testing::test_world("symbolic"), testing::artifact_dir("same_instant"), sink);
    const MissionOutcome outcome = run.run({});
    ASSERT_EQ(outcome.status, MissionStatus::succeeded) << outcome.reason;
    EXPECT_EQ(outcome.replans, 0);
    EXPECT_TRUE(sink.of_type("action_failed").empty());
}

TEST(Dispatcher, RunsOverlappingActionsConcurrently) {
    RecordingSink sink;
    MissionRun run(two_spec(), testing::test_world("symbolic"), testing::artifact_dir("concurrent"), sink);
    const MissionOutcome outcome = run.run({});
    ASSERT_EQ(outcome.status, MissionStatus::succeeded) << outcome.reason;
    const auto dispatched = sink.of_type("action_dispatched");
    const auto achieved = sink.of_type("action_achieved");
    ASSERT_EQ(dispatched.size(), 2u);
    ASSERT_EQ(achieved.size(), 2u);
    EXPECT_DOUBLE_EQ(dispatched[0].sim_time, 0);
    EXPECT_DOUBLE_EQ(dispatched[1].sim_time, 0);
    EXPECT_DOUBLE_EQ(achieved[0].sim_time, 5);
    EXPECT_DOUBLE_EQ(achieved[1].sim_time, 5);
    EXPECT_DOUBLE_EQ(outcome.sim_duration, 5);
}

TEST(Dispatcher, ReportsLateActionsWhenDurationsSpread) {
    RecordingSink sink;
    MissionSpec spec = exam_spec();
    spec.overrun_fraction = 1.0;  // let every stretched action finish
    spec.seed = 3;
    MissionRun run(spec, exam_world("spread", {{"*", {{"type", "symbolic"}, {"duration_spread", 0.3}}}}),
                   testing::artifact_dir("late"), sink);
    const MissionOutcome outcome = run.run({});
    ASSERT_EQ(outcome.status, MissionStatus::succeeded) << outcome.reason;
    // A drive that takes longer makes the notification after it late, never early.
    const auto late = sink.of_type("action_late");
    EXPECT_FALSE(late.empty());
    for (const MissionEvent& e : late) EXPECT_GT(e.data["delay"].get<double>(), 0);
    for (const MissionEvent& e : sink.of_type("action_dispatched"))
        EXPECT_GE(e.sim_time + 1e-9, e.data["planned_time"].get<double>());
    EXPECT_TRUE(sink.of_type("precondition_false").empty());
}

TEST(Dispatcher, CancelsAnActionThatOverrunsItsPlannedDuration) {
    RecordingSink sink;
    MissionSpec spec = two_spec();
    spec.overrun_fraction = 0.2;
    spec.max_replans = 10;
    MissionRun run(
        spec,
        testing::make_world("overrun",
                            {{"controllers", {{"*", {{"type", "symbolic"}, {"duration_spread", 1.0}}}}}}),
        testing::artifact_dir("overrun"), sink);
    const MissionOutcome outcome = run.run({});
    const auto cancelled = sink.of_type("action_cancelled");
    ASSERT_FALSE(cancelled.empty());
    for (const MissionEvent& e : cancelled) {
        EXPECT_NE(
            e.data["reason"].get<std::string>().find("ran past its planned duration of 5 s by more than 20%"),
            std::string::npos)
            << e.data.dump();
        // Cancelled exactly when 5 s * 1.2 had passed since its dispatch.
        for (const MissionEvent& d : sink.of_type("action_dispatched"))
            if (d.data["id"] == e.data["id"]) {
                EXPECT_NEAR(e.sim_time - d.sim_time, 6.0, 1e-9);
            }
    }
    const auto replans = sink.of_type("replan");
    ASSERT_FALSE(replans.empty());
    EXPECT_NE(replans[0].data["cause"].get<std::string>().find("timeout (work"), std::string::npos);
    EXPECT_EQ(outcome.status, MissionStatus::succeeded) << outcome.reason;
}

nlohmann::json flaky_notify() {
    return {{"notify_waypoint", {{"type", "symbolic"}, {"failure_probability", 0.5}}},
            {"*", {{"type", "symbolic"}}}};
}

// Oversubscription: each goal can be reached on its own (ignoring deletes),
// the two together cannot. The goal that holds is kept, the other dropped
// with the planner's verdict, and the mission says partially_succeeded.
// A goal no action can reach from the start is dropped before the first
// plan, with the relaxed analysis as its cause; the other goals are planned.
TEST(Replanning, AGoalUnreachableFromTheStartIsDroppedAndTheRestPlanned) {
    RecordingSink sink;
    MissionSpec spec = two_spec();
    spec.problem = R"((define (problem p) (:domain two) (:objects a b c - r)
      (:init (ready a) (ready b)) (:goal (and (done a) (done c) (done b)))))";
    MissionRun run(spec, testing::test_world("symbolic"), testing::artifact_dir("unreachable"), sink);
    const MissionOutcome outcome = run.run({});
    ASSERT_EQ(outcome.status, MissionStatus::partially_succeeded) << outcome.reason;
    EXPECT_EQ(outcome.replans, 0);
    ASSERT_EQ(outcome.goals.size(), 3u);
    EXPECT_EQ(outcome.goals[1]["goal"], "(done c)");
    EXPECT_EQ(outcome.goals[1]["status"], "dropped");
    EXPECT_EQ(outcome.goals[1]["reason"],
              "unreachable: no sequence of actions reaches it from the current state, even ignoring deletes");
    EXPECT_EQ(outcome.goals[0]["status"], "achieved");
    EXPECT_EQ(outcome.goals[2]["status"], "achieved");
    EXPECT_EQ(sink.of_type("planning_failed").size(), 0u);  // the planner never saw (done c)
}

// A server's event limit ends a mission failed, saying why, with the
// running actions cancelled and one mission_finished after them.
TEST(MissionRun, TheEventLimitEndsTheMissionFailed) {
    RecordingSink sink;
    MissionRun run(exam_spec(), testing::test_world("exam_symbolic"), testing::artifact_dir("event_limit"),
                   sink);
    run.limit_events(40);
    const MissionOutcome outcome = run.run({});
    ASSERT_EQ(outcome.status, MissionStatus::failed);
    EXPECT_NE(outcome.reason.find("limit of 40 events"), std::string::npos) << outcome.reason;
    EXPECT_EQ(sink.of_type("mission_finished").size(), 1u);
    EXPECT_LT(sink.events().size(), 80u);
}

// At its artifact quota a mission writes no more files, says so once, and
// ends as it would have: the quota limits what is kept, not the mission.
TEST(MissionRun, AtItsArtifactQuotaAMissionWritesNoMoreFilesAndGoesOn) {
    RecordingSink sink;
    const auto dir = testing::artifact_dir("artifact_quota");
    MissionRun run(exam_spec(), testing::test_world("exam_symbolic"), dir, sink);
    run.limit_artifacts(1);  // the first file (the problem) reaches it
    const MissionOutcome outcome = run.run({});
    EXPECT_EQ(outcome.status, MissionStatus::succeeded) << outcome.reason;
    const auto reached = sink.of_type("artifact_quota_reached");
    ASSERT_EQ(reached.size(), 1u);
    EXPECT_EQ(reached[0].data["quota_bytes"], 1);
    const auto artifacts = run.artifacts();
    ASSERT_EQ(artifacts.size(), 1u);
    EXPECT_EQ(artifacts[0].kind, "problem");
    EXPECT_EQ(folder_bytes(dir), std::filesystem::file_size(artifacts[0].path));
    ASSERT_EQ(run.plans().size(), 1u);  // the plan itself is kept: the store's plans hold it
    EXPECT_FALSE(run.plans()[0]["plan_text"].get<std::string>().empty());
}

// end_failed (the server's disk is full) ends the mission failed with the
// reason given, its log closed by one mission_finished.
TEST(MissionRun, EndFailedEndsTheMissionFailedWithItsReason) {
    RecordingSink sink;
    MissionRun run(exam_spec(), testing::test_world("exam_symbolic"), testing::artifact_dir("end_failed"),
                   sink);
    EXPECT_TRUE(run.end_failed("the data disk is full"));
    EXPECT_FALSE(run.end_failed("a later reason"));  // the first one stays
    const MissionOutcome outcome = run.run({});
    EXPECT_EQ(outcome.status, MissionStatus::failed);
    EXPECT_EQ(outcome.reason, "the data disk is full");
    EXPECT_TRUE(sink.of_type("action_dispatched").empty());
    ASSERT_EQ(sink.of_type("mission_finished").size(), 1u);
    EXPECT_EQ(sink.events().back().type, "mission_finished");
}

TEST(Replanning, GoalsThatCannotHoldTogetherAreDroppedNotFatal) {
    RecordingSink sink;
    MissionSpec spec;
    spec.world = "symbolic";
    spec.domain = R"((define (domain lamp) (:requirements :strips :typing) (:types lamp)
      (:predicates (on ?l - lamp) (off ?l - lamp))
      (:action switch_on :parameters (?l - lamp) :precondition (off ?l) :effect (and (on ?l) (not (off ?l))))
      (:action switch_off :parameters (?l - lamp) :precondition (on ?l) :effect (and (off ?l) (not (on ?l))))))";
    spec.problem = R"((define (problem both) (:domain lamp) (:objects l - lamp) (:init (off l))
      (:goal (and (off l) (on l)))))";
    MissionRun run(spec, testing::test_world("symbolic"), testing::artifact_dir("oversubscribed"), sink);
    const MissionOutcome outcome = run.run({});
    ASSERT_EQ(outcome.status, MissionStatus::partially_succeeded) << outcome.reason;
    ASSERT_EQ(outcome.goals.size(), 2u);
    EXPECT_EQ(outcome.goals[0]["goal"], "(off l)");
    EXPECT_EQ(outcome.goals[0]["status"], "achieved");
    EXPECT_EQ(outcome.goals[1]["status"], "dropped");
    EXPECT_NE(outcome.goals[1]["reason"].get<std::string>().find(
                  "no plan achieves it together with the goals kept"),
              std::string::npos)
        << outcome.goals.dump(1);
}

TEST(Replanning, OnFailureReplansAfterAFailedAction) {
    RecordingSink sink;
    MissionSpec spec = exam_spec();
    spec.max_replans = 40;
    spec.max_attempts_per_goal = 20;
    MissionRun run(spec, exam_world("flaky", flaky_notify()), testing::artifact_dir("on_failure"), sink);
    const MissionOutcome outcome = run.run({});
    ASSERT_EQ(outcome.status, MissionStatus::succeeded) << outcome.reason;
    const auto failed = sink.of_type("action_failed");
    ASSERT_FALSE(failed.empty());
    EXPECT_EQ(outcome.replans + 1, static_cast<int>(run.plans().size()));
    // One re-plan per failure; the others bring a deferred room back once the rest are notified.
    std::size_t after_failure = 0;
    for (const nlohmann::json& p : run.plans())
        if (p["cause"].get<std::string>().find("action_failed (notify_waypoint") != std::string::npos)
            ++after_failure;
    EXPECT_EQ(after_failure, failed.size());
    for (const MissionEvent& e : failed) {
        EXPECT_EQ(e.data["reason"], "the symbolic controller drew a failure");
        EXPECT_TRUE(e.data["applied"]["add"].empty());  // notify applies nothing before its end
    }
    // Each re-plan starts from the knowledge base as it is: the rooms notified
    // before the failure are facts of its initial state.
    const pddl::Domain domain =
        pddl::read_domain_file(std::string(PLANSIM_SOURCE_DIR) + "/pddl/exam_reminder/domain_distance.pddl");
    for (const nlohmann::json& p : run.plans()) {
        if (p["index"].get<int>() == 0) continue;
        const pddl::Problem problem =
            pddl::parse_problem(p["problem_pddl"].get<std::string>(), "problem", domain);
        const auto notified = std::count_if(problem.init.begin(), problem.init.end(),
                                            [](const pddl::Atom& a) { return a.name == "notified"; });
        long before = 0;
        for (const MissionEvent& e : sink.of_type("action_achieved"))
            if (e.sim_time <= p["sim_time"].get<double>() &&
                e.data["action"].get<std::string>().rfind("(notify_waypoint", 0) == 0)
                ++before;
        EXPECT_EQ(notified, before) << p["problem_pddl"];
    }
    expect_plans_valid(run);
}

TEST(Replanning, NoneFailsTheMissionAtTheFirstFailure) {
    RecordingSink sink;
    MissionSpec spec = exam_spec();
    spec.replan_strategy = ReplanStrategy::none;
    MissionRun run(spec, exam_world("flaky", flaky_notify()), testing::artifact_dir("none"), sink);
    const MissionOutcome outcome = run.run({});
    EXPECT_EQ(outcome.status, MissionStatus::failed);
    EXPECT_NE(outcome.reason.find("action_failed (notify_waypoint"), std::string::npos) << outcome.reason;
    EXPECT_EQ(outcome.replans, 0);
    EXPECT_TRUE(sink.of_type("replan").empty());
}

TEST(Replanning, TheReplanLimitEndsAHopelessMission) {
    RecordingSink sink;
    MissionSpec spec = exam_spec();
    spec.max_replans = 2;
    MissionRun run(
        spec,
        exam_world("hopeless", {{"notify_waypoint", {{"type", "symbolic"}, {"failure_probability", 1.0}}},
                                {"*", {{"type", "symbolic"}}}}),
        testing::artifact_dir("limit"), sink);
    const MissionOutcome outcome = run.run({});
    EXPECT_EQ(outcome.status, MissionStatus::failed);
    EXPECT_EQ(outcome.replans, 2);
    EXPECT_EQ(outcome.reason.rfind("re-plan limit of 2 reached", 0), 0u) << outcome.reason;
    EXPECT_EQ(sink.of_type("replan").size(), 2u);
}

// Scenario d: an exogenous change posted to the knowledge base mid-mission
// (the corridor to the next room closed) is caught by validate before the
// affected action is dispatched; on_failure only finds out when it is.
struct ExogenousRun {
    std::vector<std::string> closed;  // from, to
    RecordingSink sink;
    MissionOutcome outcome;
    std::vector<nlohmann::json> plans;
};

void run_with_corridor_closed(ReplanStrategy strategy, ExogenousRun& out) {
    MissionSpec spec = exam_spec();
    spec.replan_strategy = strategy;
    MissionRun run(spec, testing::test_world("exam_symbolic"),
                   testing::artifact_dir("exogenous_" + std::string(to_string(strategy))), out.sink);
    bool posted = false;
    out.sink.on_each = [&](const MissionEvent& e) {
        if (e.type == "plan_found" && out.closed.empty())
            out.closed = step_args(e.data["plan"].get<std::string>(), "goto_waypoint", 1);
        if (e.type == "action_achieved" && !posted) {
            posted = true;
            run.with_knowledge_base(
                [&](auto& kb) { kb.remove_fact("(connected " + out.closed[1] + " " + out.closed[2] + ")"); });
        }
    };
    out.outcome = run.run({});
    out.plans = run.plans();
}

TEST(Replanning, ValidateCatchesAnExogenousChangeBeforeDispatch) {
    ExogenousRun r;
    run_with_corridor_closed(ReplanStrategy::validate, r);
    ASSERT_EQ(r.outcome.status, MissionStatus::succeeded) << r.outcome.reason;
    ASSERT_EQ(r.closed.size(), 3u);
    const std::string corridor = "(connected " + r.closed[1] + " " + r.closed[2] + ")";
    int exogenous = 0;
    for (const MissionEvent& e : r.sink.of_type("fact_removed"))
        if (e.data["fact"] == corridor) {
            EXPECT_EQ(e.data["source"], "exogenous");
            ++exogenous;
        }
    EXPECT_EQ(exogenous, 1);
    ASSERT_EQ(r.sink.of_type("plan_invalid").size(), 1u);
    EXPECT_TRUE(r.sink.of_type("precondition_false").empty());
    EXPECT_TRUE(r.sink.of_type("action_failed").empty());
    const std::string blocked = "(goto_waypoint kenny " + r.closed[1] + " " + r.closed[2] + ")";
    for (const MissionEvent& e : r.sink.of_type("action_dispatched")) EXPECT_NE(e.data["action"], blocked);
    ASSERT_EQ(r.plans.size(), 2u);
    EXPECT_NE(r.plans[1]["cause"].get<std::string>().find("no longer holds"), std::string::npos);
}

TEST(Replanning, OnFailureFindsTheSameChangeOnlyAtDispatch) {
    ExogenousRun r;
    run_with_corridor_closed(ReplanStrategy::on_failure, r);
    ASSERT_EQ(r.outcome.status, MissionStatus::succeeded) << r.outcome.reason;
    const auto refused = r.sink.of_type("precondition_false");
    ASSERT_EQ(refused.size(), 1u);
    EXPECT_EQ(refused[0].data["action"], "(goto_waypoint kenny " + r.closed[1] + " " + r.closed[2] + ")");
    EXPECT_EQ(refused[0].data["condition"], "(connected " + r.closed[1] + " " + r.closed[2] + ")");
    EXPECT_TRUE(r.sink.of_type("plan_invalid").empty());
}

TEST(MissionRun, SameSeedSameEventLog) {
    auto once = [](std::uint64_t seed) {
        RecordingSink sink;
        MissionSpec spec = exam_spec();
        spec.seed = seed;
        spec.max_replans = 20;
        MissionRun run(
            spec,
            exam_world("seeded", {{"notify_waypoint", {{"type", "symbolic"}, {"failure_probability", 0.3}}},
                                  {"*", {{"type", "symbolic"}, {"duration_spread", 0.2}}}}),
            testing::artifact_dir("seeded"), sink);
        run.run({});
        EXPECT_EQ(comparable(sink.events()), comparable(run.events()));
        return comparable(sink.events());
    };
    const auto first = once(11);
    EXPECT_EQ(first, once(11));
    EXPECT_NE(first, once(12));
}

TEST(MissionRun, CancelStopsTheRunningAction) {
    RecordingSink sink;
    std::stop_source stop;
    MissionRun run(exam_spec(), testing::test_world("exam_symbolic"), testing::artifact_dir("cancel"), sink);
    sink.on_each = [&](const MissionEvent& e) {
        if (e.type == "action_enabled") stop.request_stop();
    };
    const MissionOutcome outcome = run.run(stop.get_token());
    EXPECT_EQ(outcome.status, MissionStatus::cancelled);
    EXPECT_EQ(run.status(), MissionStatus::cancelled);
    ASSERT_EQ(sink.of_type("action_cancelled").size(), 1u);
    EXPECT_EQ(sink.of_type("action_cancelled")[0].data["reason"], "mission cancelled");
}

TEST(MissionRun, PauseHoldsTheClockUntilResume) {
    RecordingSink sink;
    MissionRun run(exam_spec(), testing::test_world("exam_symbolic"), testing::artifact_dir("pause"), sink);
    std::atomic<bool> paused{false};
    sink.on_each = [&](const MissionEvent& e) {
        if (e.type == "action_achieved" && !paused.exchange(true)) run.pause();
    };
    MissionOutcome outcome;
    std::jthread worker([&] { outcome = run.run({}); });
    while (!paused) std::this_thread::yield();
    const double held = run.sim_time();
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    EXPECT_EQ(run.sim_time(), held);
    EXPECT_EQ(run.status(), MissionStatus::executing);
    run.resume();
    worker.join();
    EXPECT_EQ(outcome.status, MissionStatus::succeeded);
    EXPECT_EQ(sink.of_type("mission_paused").size(), 1u);
    EXPECT_EQ(sink.of_type("mission_resumed").size(), 1u);
}

TEST(MissionRun, GoalsOfTheSpecReplaceTheProblemsGoals) {
    RecordingSink sink;
    MissionSpec spec = exam_spec();
    spec.goals = {"(notified wp3)"};
    MissionRun run(spec, testing::test_world("exam_symbolic"), testing::artifact_dir("goals"), sink);
    ASSERT_EQ(run.run({}).status, MissionStatus::succeeded);
    EXPECT_EQ(sink.of_type("action_achieved").size(), 2u);
}

TEST(MissionRun, BadInputNamesTheField) {
    RecordingSink sink;
    MissionSpec spec = exam_spec();
    spec.goals = {"(notified wp1)", "(notified wp9)"};
    try {
        MissionRun run(spec, testing::test_world("exam_symbolic"), testing::artifact_dir("bad"), sink);
        FAIL();
    } catch (const SpecError& e) {
        EXPECT_EQ(e.field(), "goals[1]");
        EXPECT_NE(std::string(e.what()).find("wp9"), std::string::npos) << e.what();
        ASSERT_TRUE(e.where().has_value());
        EXPECT_EQ(e.where()->line, 1);
        EXPECT_GT(e.where()->column, 1);
    }
    MissionSpec broken = two_spec();
    broken.domain =
        "(define (domain two) (:predicates (p ?x)) (:action a :parameters (?x) :precondition (q ?x)))";
    try {
        MissionRun run(broken, testing::test_world("symbolic"), testing::artifact_dir("bad"), sink);
        FAIL();
    } catch (const SpecError& e) {
        EXPECT_EQ(e.field(), "domain");
        EXPECT_NE(std::string(e.what()).find(":1:"), std::string::npos) << e.what();
        ASSERT_TRUE(e.where().has_value());
        EXPECT_EQ(e.where()->line, 1);
    }
    EXPECT_THROW(MissionRun(exam_spec(),
                            testing::make_world("navigating",
                                                {{"controllers", {{"goto_waypoint", {{"type", "navigate"}}}}},
                                                 {"domain", "pddl/exam_reminder/domain_distance.pddl"},
                                                 {"problem", "pddl/exam_reminder/problem_distance.pddl"}}),
                            testing::artifact_dir("bad"), sink),
                 WorldError);
    EXPECT_THROW(MissionRun(exam_spec(),
                            testing::make_world(
                                "typo", {{"controllers", {{"*", {{"type", "symbolic"}, {"spread", 1}}}}},
                                         {"domain", "pddl/exam_reminder/domain_distance.pddl"},
                                         {"problem", "pddl/exam_reminder/problem_distance.pddl"}}),
                            testing::artifact_dir("bad"), sink),
                 WorldError);
}

TEST(MissionRun, PlansAndProblemsAreArtifacts) {
    RecordingSink sink;
    MissionRun run(exam_spec(), testing::test_world("exam_symbolic"), testing::artifact_dir("artifacts"),
                   sink);
    run.run({});
    std::vector<std::string> kinds;
    for (const Artifact& a : run.artifacts()) {
        kinds.push_back(a.kind);
        EXPECT_TRUE(std::filesystem::is_regular_file(a.path)) << a.path;
    }
    // ... and the knowledge base as it ended, domain and problem.
    EXPECT_EQ(kinds, (std::vector<std::string>{"problem", "plan", "plan_graph", "knowledge", "knowledge"}));
    const nlohmann::json plan = run.plans()[0];
    EXPECT_EQ(plan["cause"], "initial");
    EXPECT_TRUE(plan["graph"]["edges"].is_array());
}

}  // namespace
}  // namespace plansim::mission
