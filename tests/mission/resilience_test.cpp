// Issue 13: the loop recovers. Each fault of the issue's table on the campus,
// a real run each: every goal that is still achievable is achieved, every
// goal that is not is dropped with a cause that names the fault, and the
// outcome says which of the two happened.
#include <gtest/gtest.h>

#include "server/mission/mission_run.hpp"
#include "tests/mission/campus_run.hpp"

namespace plansim::mission {
namespace {

using testing::CampusRun;
using testing::goal_record;
using testing::run_campus;

std::string reason_of(const CampusRun& r, const std::string& goal) {
    const nlohmann::json g = goal_record(r.outcome, goal);
    return g.is_object() && g["reason"].is_string() ? g["reason"].get<std::string>() : "";
}

void expect_achieved(const CampusRun& r, const std::vector<std::string>& rooms) {
    for (const std::string& wp : rooms) {
        const nlohmann::json g = goal_record(r.outcome, "(notified " + wp + ")");
        ASSERT_TRUE(g.is_object()) << wp << "\n" << r.outcome.goals.dump(1);
        EXPECT_EQ(g["status"], "achieved") << wp << "\n" << r.trouble();
        EXPECT_TRUE(g["achieved_at"].is_number()) << wp;
    }
}

// The door of room 3 closes while kenny is on his way round: room 3 cannot
// be reached, the other four rooms are still notified.
TEST(Resilience, ClosedDoorDropsTheRoomBehindItAndTheRestIsAchieved) {
    CampusRun r;
    run_campus(nlohmann::json::parse(
                   R"({"faults": [{"id": "shut", "type": "close_door", "door": "door3", "at": 100}]})"),
               "resilience_door", r);
    ASSERT_EQ(r.outcome.status, MissionStatus::partially_succeeded) << r.outcome.reason << "\n"
                                                                    << r.trouble();
    expect_achieved(r, {"wp1", "wp2", "wp4", "wp5"});
    EXPECT_EQ(goal_record(r.outcome, "(notified wp3)")["status"], "dropped");
    const std::string why = reason_of(r, "(notified wp3)");
    EXPECT_NE(why.find("behind door3, which is closed"), std::string::npos) << why;
    EXPECT_NE(why.find("shut"), std::string::npos) << why;
    EXPECT_NE(r.outcome.reason.find("(notified wp3)"), std::string::npos) << r.outcome.reason;
    EXPECT_EQ(r.sink.of_type("goal_dropped").size(), 1u) << r.trouble();
}

// The same under validate: the rest of a plan is judged against the goals
// that plan is for, not against a goal already dropped.
TEST(Resilience, ClosedDoorUnderValidateEndsTheSame) {
    CampusRun r;
    run_campus(nlohmann::json::parse(R"({"replan": {"strategy": "validate"},
                   "faults": [{"type": "close_door", "door": "door3", "at": 100}]})"),
               "resilience_door_validate", r);
    ASSERT_EQ(r.outcome.status, MissionStatus::partially_succeeded) << r.outcome.reason << "\n"
                                                                    << r.trouble();
    expect_achieved(r, {"wp1", "wp2", "wp4", "wp5"});
    EXPECT_TRUE(r.sink.of_type("plan_invalid").empty()) << r.trouble();
}

// Reopened once the goal was dropped: the map joins the rooms again, the
// goal comes back at the next re-plan and the mission succeeds after all.
TEST(Resilience, ReopenedDoorBringsTheDroppedGoalBack) {
    CampusRun r;
    run_campus(nlohmann::json::parse(
                   R"({"faults": [{"id": "shut", "type": "close_door", "door": "door3", "at": 100}]})"),
               "resilience_door_reopened", r, [](MissionRun& run, const MissionEvent& e) {
                   if (e.type != "goal_dropped") return;
                   // Posted without a time, a fault is answered with the sim time it applies at.
                   const sim::FaultSpec accepted = run.inject_fault(sim::faults::clear("shut"));
                   EXPECT_EQ(accepted.at, run.sim_time());
                   EXPECT_EQ(accepted.id, "fault2");
               });
    ASSERT_EQ(r.outcome.status, MissionStatus::succeeded) << r.outcome.reason << "\n" << r.trouble();
    expect_achieved(r, {"wp1", "wp2", "wp3", "wp4", "wp5"});
    ASSERT_EQ(r.sink.of_type("goal_restored").size(), 1u) << r.trouble();
    EXPECT_EQ(r.sink.of_type("goal_restored")[0].data["goal"], "(notified wp3)");
}

// Closed and cleared again before kenny needs the door: nothing is dropped.
TEST(Resilience, DoorClosedAndClearedBeforeItIsNeededDropsNothing) {
    CampusRun r;
    run_campus(nlohmann::json::parse(R"({"faults": [
                   {"id": "shut", "type": "close_door", "door": "door3", "at": 20},
                   {"type": "clear", "fault": "shut", "at": 60}]})"),
               "resilience_door_cleared", r);
    ASSERT_EQ(r.outcome.status, MissionStatus::succeeded) << r.outcome.reason << "\n" << r.trouble();
    expect_achieved(r, {"wp1", "wp2", "wp3", "wp4", "wp5"});
    EXPECT_TRUE(r.sink.of_type("goal_dropped").empty()) << r.trouble();
}

// A room that stays noisy: its notification is tried, the other rooms are
// notified before it is tried again, and after the attempts a goal allows it
// is dropped with the failure as its cause.
TEST(Resilience, PermanentNoiseDropsThatRoomAfterItsAttempts) {
    CampusRun r;
    run_campus(nlohmann::json::parse(R"({"faults": [{"type": "noise", "waypoint": "wp3", "snr_db": -5}]})"),
               "resilience_noise", r);
    ASSERT_EQ(r.outcome.status, MissionStatus::partially_succeeded) << r.outcome.reason << "\n"
                                                                    << r.trouble();
    expect_achieved(r, {"wp1", "wp2", "wp4", "wp5"});
    const nlohmann::json wp3 = goal_record(r.outcome, "(notified wp3)");
    EXPECT_EQ(wp3["status"], "dropped");
    EXPECT_EQ(wp3["attempts"], 3);
    const std::string why = reason_of(r, "(notified wp3)");
    EXPECT_NE(why.find("after 3 attempts"), std::string::npos) << why;
    EXPECT_NE(why.find("-5 dB"), std::string::npos) << why;
    EXPECT_EQ(r.count("action_failed", "(notify_waypoint kenny wp3)"), 3u) << r.trouble();
    // Deferred, not retried at once: rooms 4 and 5 were notified between the first and second try.
    const auto failed = r.sink.of_type("action_failed");
    const double second_try = failed.size() >= 2 ? failed[1].sim_time : 0;
    for (const std::string wp : {"wp4", "wp5"})
        EXPECT_LT(goal_record(r.outcome, "(notified " + wp + ")")["achieved_at"].get<double>(), second_try)
            << wp;
}

// The room quietens 60 s after the first failed notification: the other
// rooms first, a wait when room 3 is the only one left, and it is heard.
TEST(Resilience, NoiseClearedAMinuteLaterIsWaitedOut) {
    CampusRun r;
    bool cleared = false;
    run_campus(
        nlohmann::json::parse(
            R"({"faults": [{"id": "loud", "type": "noise", "waypoint": "wp3", "snr_db": -5}]})"),
        "resilience_noise_cleared", r, [&](MissionRun& run, const MissionEvent& e) {
            if (cleared || e.type != "action_failed" || e.data["action"] != "(notify_waypoint kenny wp3)")
                return;
            cleared = true;
            run.inject_fault(sim::faults::scheduled_at(e.sim_time + 60, sim::faults::clear("loud")));
        });
    ASSERT_EQ(r.outcome.status, MissionStatus::succeeded) << r.outcome.reason << "\n" << r.trouble();
    expect_achieved(r, {"wp1", "wp2", "wp3", "wp4", "wp5"});
    EXPECT_LE(goal_record(r.outcome, "(notified wp3)")["attempts"].get<int>(), 2);
}

// The re-plan limit still caps the mission: a goal still worth trying when
// it is reached makes the mission failed, not partially_succeeded.
TEST(Resilience, ReplanLimitBeforeTheAttemptsAreUsedFails) {
    CampusRun r;
    run_campus(nlohmann::json::parse(R"({"replan": {"max_replans": 1},
                   "faults": [{"type": "noise", "waypoint": "wp3", "snr_db": -5}]})"),
               "resilience_noise_limit", r);
    ASSERT_EQ(r.outcome.status, MissionStatus::failed) << r.trouble();
    EXPECT_EQ(r.outcome.reason.rfind("re-plan limit of 1 reached", 0), 0u) << r.outcome.reason;
    EXPECT_EQ(goal_record(r.outcome, "(notified wp3)")["status"], "pending");
    expect_achieved(r, {"wp1", "wp2", "wp4", "wp5"});
}

// A dead wheel at 30 s, on the way to room 1: kenny stops between
// waypoints. The drive is cancelled once it makes no progress, the recovery
// drives to the nearest waypoints fail too, and every goal is dropped naming
// where kenny is stuck and the wheel; no goal was achieved, so: failed.
TEST(Resilience, DeadMotorDropsWhatTheRobotCanNoLongerReach) {
    CampusRun r;
    run_campus(
        nlohmann::json::parse(R"({"faults": [{"type": "motor", "wheel": "left", "factor": 0, "at": 30}]})"),
        "resilience_dead_motor", r);
    ASSERT_EQ(r.outcome.status, MissionStatus::failed) << r.outcome.reason << "\n" << r.trouble();
    EXPECT_EQ(r.outcome.reason.rfind("no goal could be achieved", 0), 0u) << r.outcome.reason;
    EXPECT_FALSE(r.sink.of_type("recovery_drive_failed").empty()) << r.trouble();
    for (const nlohmann::json& g : r.outcome.goals) {
        if (g["status"] != "dropped") continue;
        const std::string why = g["reason"];
        EXPECT_NE(why.find("kenny is at no waypoint"), std::string::npos) << why;
        EXPECT_NE(why.find("left wheel's motor is at 0 %"), std::string::npos) << why;
    }
    EXPECT_EQ(r.outcome.reason.find("re-plan limit"), std::string::npos) << r.outcome.reason;
}

}  // namespace
}  // namespace plansim::mission
