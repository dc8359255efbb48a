// Scenarios a-c of issue 7 on the campus world, each a real run: the planner,
// ODE physics, OMPL navigation, espeak-ng synthesis into the room's noise and
// pocketsphinx recognition.
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <fstream>
#include <functional>
#include <thread>

#include "planning/pddl/parser.hpp"
#include "planning/plan/plan.hpp"
#include "planning/validation/validator.hpp"
#include "server/mission/mission_run.hpp"
#include "tests/mission/campus_run.hpp"
#include "tests/mission/mission_video.hpp"

namespace plansim::mission {
namespace {

using testing::CampusRun;
using testing::event_log;
using testing::kCampus;
using testing::RecordingSink;
using testing::run_campus;
using testing::source_text;

// a. The paper's mission: kenny visits the five exam rooms and notifies each.
// It is POST /missions {}, the demo: its video is rendered and checked too.
TEST(CampusScenario, FiveRoomsVisitedAndEveryNotificationRecognised) {
    CampusRun r;
    r.video = true;
    run_campus(nlohmann::json::object(), "campus_default", r);
    ASSERT_EQ(r.outcome.status, MissionStatus::succeeded) << r.outcome.reason << "\n" << r.trouble();
    testing::expect_video_moves_and_ends_with_its_card(r);
    EXPECT_EQ(r.outcome.replans, 0) << r.trouble();
    EXPECT_EQ(r.count("action_achieved", "(notify_waypoint"), 5u);
    EXPECT_EQ(r.count("action_failed", ""), 0u);
    // The speak controller refuses to speak outside the room; each message was heard back.
    for (const MissionEvent& e : r.sink.of_type("action_achieved"))
        if (e.data["action"].get<std::string>().rfind("(notify_waypoint", 0) == 0) {
            EXPECT_FALSE(e.data["details"]["heard"].get<std::string>().empty());
            EXPECT_LE(e.data["details"]["word_error_rate"].get<double>(), 0.2);
        }
    // And the sensed pose put kenny at each room's waypoint while it spoke.
    for (int i = 1; i <= 5; ++i) {
        const std::string wp = "wp" + std::to_string(i);
        double spoke = -1;
        for (const MissionEvent& e : r.sink.of_type("action_enabled"))
            if (e.data["action"] == "(notify_waypoint kenny " + wp + ")") spoke = e.sim_time;
        double arrived = -1;
        for (const MissionEvent& e : r.sink.of_type("fact_added"))
            if (e.data["fact"] == "(robot_at kenny " + wp + ")" && e.data["source"] == "sensor robot_pose" &&
                e.sim_time <= spoke)
                arrived = e.sim_time;
        EXPECT_GE(arrived, 0) << wp;
    }
    std::size_t transcripts = 0;
    for (const Artifact& a : r.artifacts)
        if (a.kind == "transcript") {
            ++transcripts;
            EXPECT_TRUE(std::filesystem::is_regular_file(a.path));
        }
    EXPECT_EQ(transcripts, 5u);
    EXPECT_GT(r.outcome.sim_duration, 300);
}

// The paper's own model (fixed 10 s drives, pddl/exam_reminder/domain.pddl)
// on the campus: the drives take longer than the model says, and a drive
// still getting closer to its room is not cancelled for it; the rest of the
// plan runs as late as the drives make it.
TEST(CampusScenario, ThePapersFixedDurationModelSucceeds) {
    CampusRun r;
    r.domain_file = "pddl/exam_reminder/domain.pddl";
    run_campus({{"domain", source_text("pddl/exam_reminder/domain.pddl")},
                {"problem", source_text("pddl/exam_reminder/problem.pddl")}},
               "campus_paper_model", r);
    ASSERT_EQ(r.outcome.status, MissionStatus::succeeded) << r.outcome.reason << "\n" << r.trouble();
    EXPECT_EQ(r.count("action_achieved", "(notify_waypoint"), 5u);
    // No drive is cancelled for running past the model's 10 s, and no drive
    // takes over another's navigation (the base is an exclusive controller),
    // though this model lets a plan start a second drive while the first is
    // on its way. One re-plan may remain: the model lets kenny drive off
    // while he still speaks, so the pose sensor, not the plan, says where he is.
    EXPECT_EQ(r.count("action_cancelled", ""), 0u) << r.trouble();
    EXPECT_LE(r.outcome.replans, 1) << r.trouble();
    // The model's estimate was wrong, and the log says so.
    EXPECT_FALSE(r.sink.of_type("action_late").empty());
}

// Same seed, same mission: the same event log, to the event (wall time aside),
// physics, navigation and speech included.
TEST(CampusScenario, SameSeedSameEventLog) {
    auto log_of = [](const nlohmann::json& body) {
        CampusRun r;
        run_campus(body, "campus_seeded", r);
        return event_log(r);
    };
    const nlohmann::json body = nlohmann::json::parse(
        R"json({"seed": 4, "goals": ["(notified wp2)", "(notified wp3)"],
            "faults": [{"at": 0, "type": "noise", "waypoint": "wp2", "snr_db": -5}]})json");
    const auto first = log_of(body);
    EXPECT_GT(first.size(), 20u);
    EXPECT_EQ(first, log_of(body));
}

// Algorithm 2 on the physical mission: the sensed facts never make the rest
// of a good plan look invalid, and a corridor blocked ahead is still handled.
TEST(CampusScenario, ValidateStrategyOnTheCampus) {
    CampusRun r;
    run_campus(nlohmann::json::parse(R"json({"replan": {"strategy": "validate"},
                   "faults": [{"at": 0, "type": "block_path", "from": "wp2", "to": "wp3"}]})json"),
               "campus_validate", r);
    ASSERT_EQ(r.outcome.status, MissionStatus::succeeded) << r.outcome.reason << "\n" << r.trouble();
    EXPECT_EQ(r.count("action_achieved", "(notify_waypoint"), 5u);
    // The block is only known once kenny meets it: one failure, no false alarm before.
    EXPECT_TRUE(r.sink.of_type("plan_invalid").empty()) << r.trouble();
}

// The render hook: a short mission with video and periodic snapshots.
TEST(CampusScenario, VideoAndSnapshotsAreArtifacts) {
    CampusRun r;
    run_campus(nlohmann::json::parse(R"json({"goals": ["(notified wp1)"],
                   "render": {"video": true, "width": 160, "height": 120, "fps": 2, "playback_speed": 20,
                              "snapshot_every_s": 30}})json"),
               "campus_render", r);
    ASSERT_EQ(r.outcome.status, MissionStatus::succeeded) << r.outcome.reason;
    std::size_t videos = 0, snapshots = 0;
    for (const Artifact& a : r.artifacts) {
        if (a.kind == "video") ++videos;
        if (a.kind == "snapshot") ++snapshots;
        if (a.kind == "video" || a.kind == "snapshot") {
            EXPECT_TRUE(std::filesystem::is_regular_file(a.path)) << a.path;
            EXPECT_GT(std::filesystem::file_size(a.path), 100u) << a.path;
        }
    }
    EXPECT_EQ(videos, 1u);
    // One every 30 s of a mission of about 90 s.
    EXPECT_GE(snapshots, 2u);
}

// A snapshot asked for from another thread (the HTTP server's) while the mission runs.
TEST(CampusScenario, SnapshotOnRequestWhileRunning) {
    RecordingSink sink;
    MissionRun run(parse_mission_spec(nlohmann::json::parse(R"json({"goals": ["(notified wp1)"],
                       "render": {"width": 160, "height": 120, "snapshot_every_s": 1000}})json")),
                   kCampus, testing::artifact_dir("campus_snapshot"), sink);
    std::atomic<bool> driving{false};
    sink.on_each = [&](const MissionEvent& e) {
        if (e.type == "action_enabled") driving = true;
    };
    MissionOutcome outcome;
    std::jthread worker([&] { outcome = run.run({}); });
    while (!driving) std::this_thread::yield();
    std::filesystem::path png;
    std::jthread asker([&] { png = run.render_snapshot_now(); });
    asker.join();
    worker.join();
    EXPECT_EQ(outcome.status, MissionStatus::succeeded);
    EXPECT_TRUE(std::filesystem::is_regular_file(png)) << png;
    EXPECT_THROW(run.render_snapshot_now(), std::runtime_error);  // the mission has ended
}

bool removed_by_controller(const CampusRun& r, const std::string& fact) {
    for (const MissionEvent& e : r.sink.of_type("fact_removed"))
        if (e.data["fact"] == fact &&
            e.data["source"].get<std::string>().find("learned") != std::string::npos)
            return true;
    return false;
}

// b. The east corridor (wp2-wp3) blocked once the plan is made (a block there
// at 0 s would already lengthen the distances the plan is made from): the
// drive fails, the knowledge base learns the two are not connected, and the
// re-plan goes round by wp4.
TEST(CampusScenario, BlockedCorridorIsDrivenRound) {
    CampusRun r;
    run_campus(
        nlohmann::json::parse(R"({"faults": [{"at": 1, "type": "block_path", "from": "wp2", "to": "wp3"}]})"),
        "campus_blocked", r);
    ASSERT_FALSE(r.plans.empty());
    ASSERT_NE(r.plans[0].value("plan_text", std::string()).find("(goto_waypoint kenny wp2 wp3)"),
              std::string::npos)
        << "the scenario needs a first plan through the east corridor:\n"
        << r.plans[0].value("plan_text", std::string());
    ASSERT_EQ(r.outcome.status, MissionStatus::succeeded) << r.outcome.reason << "\n" << r.trouble();
    bool blocked = false;
    for (const MissionEvent& e : r.sink.of_type("action_failed"))
        blocked |= e.data["action"] == "(goto_waypoint kenny wp2 wp3)" &&
                   e.data["reason"].get<std::string>().find("blocked") != std::string::npos;
    EXPECT_TRUE(blocked) << r.trouble();
    EXPECT_TRUE(removed_by_controller(r, "(connected wp2 wp3)"));
    EXPECT_TRUE(removed_by_controller(r, "(connected wp3 wp2)"));
    EXPECT_GE(r.outcome.replans, 1);
    EXPECT_EQ(r.count("action_achieved", "(goto_waypoint kenny wp2 wp3)"), 0u);
    EXPECT_EQ(r.count("action_achieved", "(notify_waypoint"), 5u);
}

// b. With both corridors into wp3 blocked there is no way round: room 3 is
// dropped, naming the blocked corridors, and the other rooms are notified.
TEST(CampusScenario, NoWayRoundDropsTheRoomWithTheReason) {
    CampusRun r;
    run_campus(nlohmann::json::parse(R"({"faults": [
                   {"at": 0, "type": "block_path", "from": "wp2", "to": "wp3"},
                   {"at": 0, "type": "block_path", "from": "wp3", "to": "wp4"}]})"),
               "campus_no_way_round", r);
    ASSERT_EQ(r.outcome.status, MissionStatus::partially_succeeded) << r.outcome.reason << "\n"
                                                                    << r.trouble();
    EXPECT_EQ(r.count("action_achieved", "(notify_waypoint kenny wp3)"), 0u);
    EXPECT_EQ(r.count("action_achieved", "(notify_waypoint"), 4u);
    const nlohmann::json wp3 = testing::goal_record(r.outcome, "(notified wp3)");
    ASSERT_EQ(wp3["status"], "dropped") << r.outcome.goals.dump(1);
    const std::string why = wp3["reason"];
    EXPECT_NE(why.find("the corridor from wp2 to wp3 is blocked"), std::string::npos) << why;
    EXPECT_NE(why.find("the corridor from wp3 to wp4 is blocked"), std::string::npos) << why;
}

// Issue 13's table: a robot carried off mid-drive is re-localised (the pose
// sensor reports the jump), the running drive is cancelled and the next plan
// starts from where the sensor puts him; a weak wheel makes the drives slow,
// not cancelled (the progress-aware watchdog).
TEST(CampusScenario, KidnappedRobotReplansFromWhereTheSensorPutsHim) {
    CampusRun r;
    run_campus(nlohmann::json::parse(R"({"faults": [{"type": "kidnap", "to": "wp4", "at": 120}]})"),
               "campus_kidnap", r);
    ASSERT_EQ(r.outcome.status, MissionStatus::succeeded) << r.outcome.reason << "\n" << r.trouble();
    EXPECT_EQ(r.count("action_achieved", "(notify_waypoint"), 5u);
    EXPECT_FALSE(r.sink.of_type("sim_kidnap_detected").empty());
    EXPECT_GE(r.count("action_cancelled", "(goto_waypoint"), 1u) << r.trouble();
    ASSERT_GE(r.plans.size(), 2u) << r.trouble();
    const nlohmann::json& replanned = r.plans[1];
    EXPECT_NE(replanned["cause"].get<std::string>().find("kenny was moved"), std::string::npos)
        << replanned["cause"];
    EXPECT_NE(replanned["problem_pddl"].get<std::string>().find("(robot_at kenny wp4)"), std::string::npos);
}

TEST(CampusScenario, WeakWheelMakesDrivesSlowNotCancelled) {
    CampusRun r;
    run_campus(
        nlohmann::json::parse(R"({"faults": [{"type": "motor", "wheel": "left", "factor": 0.3, "at": 30}]})"),
        "campus_weak_wheel", r);
    ASSERT_EQ(r.outcome.status, MissionStatus::succeeded) << r.outcome.reason << "\n" << r.trouble();
    EXPECT_EQ(r.count("action_achieved", "(notify_waypoint"), 5u);
    EXPECT_EQ(r.count("action_cancelled", ""), 0u) << r.trouble();
    EXPECT_EQ(r.outcome.replans, 0) << r.trouble();
}

// c. A noisy room: the notification is not recognised, the action fails, the
// re-plan notifies the other rooms first and comes back to it; the room is
// quiet by then, and it is heard.
TEST(CampusScenario, NoisyRoomIsNotifiedAgainOnceQuiet) {
    CampusRun r;
    run_campus(
        nlohmann::json::parse(
            R"({"faults": [{"id": "loud", "at": 0, "type": "noise", "waypoint": "wp3", "snr_db": -5}]})"),
        "campus_noisy", r, [](MissionRun& run, const MissionEvent& e) {
            if (e.type == "action_failed" && e.data["action"] == "(notify_waypoint kenny wp3)")
                run.inject_fault(sim::faults::clear("loud"));
        });
    ASSERT_EQ(r.outcome.status, MissionStatus::succeeded) << r.outcome.reason << "\n" << r.trouble();
    const auto failed = r.sink.of_type("action_failed");
    ASSERT_EQ(failed.size(), 1u) << r.trouble();
    EXPECT_EQ(failed[0].data["action"], "(notify_waypoint kenny wp3)");
    EXPECT_NE(failed[0].data["reason"].get<std::string>().find("did not hear"), std::string::npos);
    EXPECT_EQ(r.outcome.replans, 2) << r.trouble();  // the others first, then back to wp3
    EXPECT_EQ(r.sink.of_type("goal_deferred").size(), 1u) << r.trouble();
    EXPECT_EQ(r.count("action_achieved", "(notify_waypoint kenny wp3)"), 1u);
}

}  // namespace
}  // namespace plansim::mission
