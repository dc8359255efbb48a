// Missions that take time: the knowledge-base services while one runs, the
// queue's back-pressure, cancellation, and what survives SIGTERM and SIGKILL.
// "Slow" is real: the mission's external planner is a shell command that
// sleeps before it prints nothing, so the mission stays in planning until it
// is cancelled or the server stops.
#include <gtest/gtest.h>

#include "tests/http/server_process.hpp"

namespace plansim::http_test {
namespace {

using nlohmann::json;

const json kSlow = {{"world", "exam_symbolic"},
                    {"planner", {{"command", "sleep 30; true {domain} {problem}"}, {"time_limit_s", 30}}}};
const json kQuick = {{"world", "exam_symbolic"}};

const std::vector<std::string> kFlags = {"--allow-planner-command", "--workers", "1", "--queue", "1"};

std::string submit(const ServerProcess& s, const json& spec) {
    Response r = s.post("/missions", spec);
    expect_conforms("POST", "/missions", r);
    EXPECT_EQ(r.status, 202) << r.body;
    return r.status == 202 ? r.json()["id"].get<std::string>() : "";
}

std::string status_of(const ServerProcess& s, const std::string& id) {
    return s.get("/missions/" + id).json()["status"];
}

// Waits until the mission's status is `want`; false after ~20 s.
bool wait_status(const ServerProcess& s, const std::string& id, const std::string& want) {
    for (int i = 0; i < 400; ++i) {
        if (status_of(s, id) == want) return true;
        std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
    return false;
}

Response kb(const ServerProcess& s, const std::string& id, const std::string& rest) {
    std::string path = "/missions/" + id + "/kb/" + rest;
    Response r = s.get(path);
    expect_conforms("GET", path, r);
    return r;
}

TEST(HttpRunningMission, KnowledgeBaseServicesFaultsQueueAndCancel) {
    ServerProcess s("running", kFlags);
    std::string a = submit(s, kSlow);
    ASSERT_TRUE(wait_status(s, a, "planning"));

    EXPECT_EQ(kb(s, a, "domain").json()["name"], "exam_reminder_distance");
    EXPECT_FALSE(kb(s, a, "types").json()["types"].empty());
    EXPECT_FALSE(kb(s, a, "predicates").json()["predicates"].empty());
    EXPECT_EQ(kb(s, a, "functions").status, 200);
    EXPECT_EQ(kb(s, a, "operators").json()["operators"].size(), 2u);
    json op = kb(s, a, "operators/goto_waypoint").json();
    EXPECT_TRUE(op["durative"]);
    EXPECT_EQ(op["parameters"].size(), 3u);
    EXPECT_EQ(kb(s, a, "operators/fly").status, 404);
    EXPECT_EQ(kb(s, a, "instances?type=waypoint").json()["instances"].size(), 7u);  // the dock and wp0..wp5
    EXPECT_EQ(kb(s, a, "propositions?predicate=robot_at").json()["propositions"],
              json::array({"(robot_at kenny wp0)"}));
    EXPECT_EQ(kb(s, a, "fluents").status, 200);
    EXPECT_EQ(kb(s, a, "goals").json()["goals"].size(), 5u);
    EXPECT_EQ(kb(s, a, "metric").status, 200);

    std::string base = "/missions/" + a + "/kb/";
    Response q = s.post(base + "query", {{"items", {"(robot_at kenny wp0)", "(visited wp3)"}}});
    expect_conforms("POST", base + "query", q);
    EXPECT_EQ(q.json()["results"], json::array({true, false}));

    Response add = s.post(base + "facts", {{"fact", "(visited wp3)"}});
    expect_conforms("POST", base + "facts", add);
    EXPECT_EQ(add.status, 201) << add.body;
    EXPECT_EQ(kb(s, a, "propositions?predicate=visited").json()["propositions"],
              json::array({"(visited wp3)"}));
    Response del = s.curl(base + "facts?fact=%28visited%20wp3%29", {"-X", "DELETE"});
    expect_conforms("DELETE", base + "facts", del);
    EXPECT_EQ(del.status, 200) << del.body;
    EXPECT_TRUE(kb(s, a, "propositions?predicate=visited").json()["propositions"].empty());
    Response wrong = s.post(base + "facts", {{"fact", "(flying kenny)"}});
    expect_conforms("POST", base + "facts", wrong);
    EXPECT_EQ(wrong.status, 422);
    EXPECT_EQ(s.post(base + "facts", json::object()).json()["error"]["field"], "fact");
    Response goal = s.send("DELETE", base + "goals", {{"goal", "(notified wp5)"}});
    EXPECT_EQ(goal.status, 200) << goal.body;
    EXPECT_EQ(kb(s, a, "goals").json()["goals"].size(), 4u);
    EXPECT_EQ(s.post(base + "goals", {{"goal", "(notified wp5)"}}).status, 201);

    // A symbolic world has no simulation to put a fault in, and a mission
    // whose spec asks for no video or snapshots renders nothing: both say so.
    Response fault =
        s.post("/missions/" + a + "/faults", {{"type", "block_path"}, {"from", "wp1"}, {"to", "wp2"}});
    expect_conforms("POST", "/missions/" + a + "/faults", fault);
    EXPECT_EQ(fault.status, 400) << fault.body;
    EXPECT_EQ(s.post("/missions/" + a + "/faults", {{"type", "earthquake"}}).status, 400);
    Response shot = s.post("/missions/" + a + "/snapshots", json::object());
    expect_conforms("POST", "/missions/" + a + "/snapshots", shot);
    EXPECT_EQ(shot.status, 409) << shot.body;

    // One worker busy, a queue of one: the third is turned away with Retry-After.
    std::string b = submit(s, kQuick);
    EXPECT_EQ(status_of(s, b), "queued");
    Response full = s.post("/missions", kQuick);
    expect_conforms("POST", "/missions", full);
    EXPECT_EQ(full.status, 503);
    EXPECT_FALSE(full.header("retry-after").empty());
    EXPECT_EQ(s.post("/missions/" + b + "/faults", {{"type", "motor"}}).status, 409);

    Response cb = s.post("/missions/" + b + "/cancel", json::object());
    expect_conforms("POST", "/missions/" + b + "/cancel", cb);
    EXPECT_EQ(cb.status, 202);
    EXPECT_EQ(cb.json()["status"], "cancelled");
    EXPECT_EQ(s.post("/missions/" + b + "/cancel", json::object()).status, 409);

    EXPECT_EQ(s.curl("/missions/" + a + "/cancel", {"-X", "POST"}).status, 202);  // curl -X POST, no body
    ASSERT_TRUE(wait_status(s, a, "cancelled"));
    // Its knowledge base as it ended can still be read, no longer changed.
    EXPECT_EQ(kb(s, a, "domain").status, 200);
    EXPECT_EQ(s.post("/missions/" + a + "/kb/facts", {{"fact", "(visited wp2)"}}).status, 409);

    // The worker is free again, and the cancelled one never ran: its log is
    // the one mission_finished every final mission ends with.
    std::string c = submit(s, kQuick);
    EXPECT_TRUE(wait_status(s, c, "succeeded"));
    const json never_ran = s.get("/missions/" + b + "/events").json()["events"];
    ASSERT_EQ(never_ran.size(), 1u) << never_ran.dump();
    EXPECT_EQ(never_ran[0]["type"], "mission_finished");
    EXPECT_EQ(never_ran[0]["data"]["status"], "cancelled");
}

TEST(HttpRestart, SigkillLosesNoAnsweredRecordAndRunningMissionsBecomeInterrupted) {
    ServerProcess s("restart", kFlags);
    std::string done = submit(s, kQuick);
    ASSERT_TRUE(wait_status(s, done, "succeeded"));
    json events_before = s.get("/missions/" + done + "/events").json()["events"];
    std::string running = submit(s, kSlow);
    ASSERT_TRUE(wait_status(s, running, "planning"));
    std::string queued = submit(s, kQuick);

    s.stop(SIGKILL);
    s.start();

    EXPECT_EQ(status_of(s, done), "succeeded");
    EXPECT_EQ(s.get("/missions/" + done + "/events").json()["events"], events_before);
    EXPECT_EQ(s.get("/missions/" + done + "/plans").json()["plans"].size(), 1u);
    EXPECT_EQ(status_of(s, running), "interrupted");
    // The queued one was answered 202: it runs now.
    EXPECT_TRUE(wait_status(s, queued, "succeeded"));
    Response list = s.get("/missions");
    EXPECT_EQ(list.json()["total"], 3);

    // SIGTERM: the running mission is stopped and recorded as interrupted.
    std::string again = submit(s, kSlow);
    ASSERT_TRUE(wait_status(s, again, "planning"));
    EXPECT_EQ(s.stop(SIGTERM), 0);
    s.start();
    EXPECT_EQ(status_of(s, again), "interrupted");

    // Every final mission's log ends with exactly one mission_finished, the
    // killed one's too (written at restart, after its last event).
    for (const std::string& id : {done, running, queued, again}) {
        const json events = s.get("/missions/" + id + "/events?limit=1000").json()["events"];
        int finished = 0;
        for (const json& e : events) finished += e["type"] == "mission_finished";
        EXPECT_EQ(finished, 1) << id;
        ASSERT_FALSE(events.empty()) << id;
        EXPECT_EQ(events.back()["type"], "mission_finished") << id;
    }
}

}  // namespace
}  // namespace plansim::http_test
