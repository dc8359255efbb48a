// The API as curl sees it: every endpoint, its success and its error cases,
// each response checked against web_api/openapi.json.
#include <gtest/gtest.h>

#include "server/mission/events.hpp"
#include "tests/http/server_process.hpp"

namespace plansim::http_test {
namespace {

using nlohmann::json;

// One server for the tests that need no special flags.
const ServerProcess& shared() {
    static ServerProcess server("contract", {"--max-body", "300000", "--workers", "2"});
    return server;
}

Response checked(const std::string& method, const std::string& path, const Response& r) {
    expect_conforms(method, path, r);
    return r;
}
Response get(const std::string& path) { return checked("GET", path, shared().get(path)); }
Response post(const std::string& path, const json& body) {
    return checked("POST", path, shared().post(path, body));
}

json exam_problem() { return {{"domain", pddl("domain.pddl")}, {"problem", pddl("problem.pddl")}}; }

// Polls the event list until the mission has finished; returns every event.
json follow(const ServerProcess& s, const std::string& id) {
    json all = json::array();
    std::int64_t after = -1;
    for (int i = 0; i < 600; ++i) {
        Response r = s.get("/missions/" + id + "/events?after=" + std::to_string(after));
        expect_conforms("GET", "/missions/" + id + "/events", r);
        json page = r.json();
        for (const auto& e : page["events"]) all.push_back(e);
        after = page["next_after"];
        if (page["finished"]) return all;
        if (page["events"].empty()) std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
    ADD_FAILURE() << "mission " << id << " did not finish";
    return all;
}

TEST(HttpService, HealthAndTheOpenApiDocument) {
    Response h = get("/health");
    EXPECT_EQ(h.status, 200);
    EXPECT_EQ(h.json()["status"], "ok");
    Response doc = get("/openapi.json");
    ASSERT_EQ(doc.status, 200);
    EXPECT_EQ(doc.json(), openapi().json());
    EXPECT_EQ(doc.json()["openapi"].get<std::string>().substr(0, 2), "3.");
}

TEST(HttpService, TheDocumentsStatusesAreTheLoopsStatuses) {
    std::vector<std::string> ours;
    for (mission::MissionStatus s : mission::kMissionStatuses) ours.emplace_back(to_string(s));
    EXPECT_EQ(
        openapi().json()["components"]["schemas"]["MissionStatus"]["enum"].get<std::vector<std::string>>(),
        ours);
}

TEST(HttpService, UnknownPathIs404AndWrongMethodIs405WithAllow) {
    // Neither is an operation of the document; their bodies are its Error.
    const json error_schema = {{"$ref", "#/components/schemas/Error"}};
    Response r = shared().get("/no/such/thing");
    EXPECT_EQ(r.status, 404);
    EXPECT_EQ(r.json()["error"]["code"], "not_found");
    EXPECT_TRUE(openapi().check(error_schema, r.json()).empty());
    Response m = shared().curl("/health", {"-X", "DELETE"});
    EXPECT_EQ(m.status, 405);
    EXPECT_TRUE(openapi().check(error_schema, m.json()).empty());
    EXPECT_EQ(m.header("allow"), "GET");
    Response p = shared().get("/plan");
    EXPECT_EQ(p.status, 405);
    EXPECT_EQ(p.header("allow"), "POST");
}

TEST(HttpPlanning, PlanSolvesTheExamReminderAndValidateAcceptsThePlan) {
    json req = exam_problem();
    req["time_limit_s"] = 10;
    Response r = post("/plan", req);
    ASSERT_EQ(r.status, 200) << r.body;
    json plan = r.json();
    EXPECT_TRUE(plan["solved"]);
    EXPECT_EQ(plan["status"], "solved_satisficing");
    EXPECT_EQ(plan["steps"].size(), 10u);  // five goto_waypoint, five notify_waypoint
    json check = exam_problem();
    check["plan"] = plan["plan"];
    Response v = post("/validate", check);
    ASSERT_EQ(v.status, 200) << v.body;
    EXPECT_TRUE(v.json()["valid"]);
    EXPECT_NEAR(v.json()["makespan"].get<double>(), plan["makespan"].get<double>(), 1e-6);
}

TEST(HttpPlanning, ValidateNamesTheFirstFault) {
    json check = exam_problem();
    check["plan"] = "0.000: (goto_waypoint kenny wp0 wp1)  [10.000]\n";
    Response v = post("/validate", check);
    ASSERT_EQ(v.status, 200) << v.body;
    EXPECT_FALSE(v.json()["valid"]);
    EXPECT_NE(v.json()["reason"].get<std::string>().find("goal"), std::string::npos) << v.body;
    check["plan"] = "0.000: (goto_waypoint kenny wp0 wp1  [10.000]\n";
    Response bad = post("/validate", check);
    EXPECT_EQ(bad.status, 422);
    EXPECT_EQ(bad.json()["error"]["item"], "plan");
    EXPECT_EQ(bad.json()["error"]["line"], 1);
}

TEST(HttpPlanning, BadRequestsGetTheRightStatusAndNameTheField) {
    json req = exam_problem();
    req["problem"] =
        "(define (problem p) (:domain exam_reminder)\n  (:objects kenny - robot)\n  (:init (robot_at kenny "
        "nowhere)) (:goal (and)))";
    Response pddl_bad = post("/plan", req);
    EXPECT_EQ(pddl_bad.status, 422) << pddl_bad.body;
    EXPECT_EQ(pddl_bad.json()["error"]["item"], "problem");
    EXPECT_EQ(pddl_bad.json()["error"]["line"], 3);
    EXPECT_GT(pddl_bad.json()["error"]["column"].get<int>(), 0);

    Response missing = post("/plan", {{"domain", pddl("domain.pddl")}});
    EXPECT_EQ(missing.status, 400);
    EXPECT_EQ(missing.json()["error"]["field"], "problem");

    json unknown = exam_problem();
    unknown["timelimit"] = 3;
    EXPECT_EQ(post("/plan", unknown).json()["error"]["field"], "timelimit");

    json slow = exam_problem();
    slow["time_limit_s"] = 100000;
    Response limit = post("/plan", slow);
    EXPECT_EQ(limit.status, 400);
    EXPECT_EQ(limit.json()["error"]["field"], "time_limit_s");

    Response not_json = checked(
        "POST", "/plan", shared().curl("/plan", {"-H", "Content-Type: application/json", "-d", "{nope"}));
    EXPECT_EQ(not_json.status, 400);
    EXPECT_EQ(not_json.json()["error"]["code"], "invalid_json");

    Response form = checked("POST", "/plan", shared().curl("/plan", {"-d", "domain=x"}));
    EXPECT_EQ(form.status, 415);

    json big = exam_problem();
    big["domain"] = std::string(400000, ' ') + pddl("domain.pddl");
    Response too_large = post("/plan", big);
    EXPECT_EQ(too_large.status, 413);
    EXPECT_EQ(too_large.json()["error"]["code"], "too_large");
}

TEST(HttpWorlds, ListAndDetailsAnd404) {
    Response list = get("/worlds");
    ASSERT_EQ(list.status, 200);
    const json worlds = list.json()["worlds"];
    bool found = false;
    for (const auto& w : worlds) found |= w["name"] == "exam_symbolic";
    EXPECT_TRUE(found) << list.body;
    Response w = get("/worlds/exam_symbolic");
    EXPECT_EQ(w.status, 200);
    EXPECT_EQ(w.json()["name"], "exam_symbolic");
    EXPECT_EQ(get("/worlds/atlantis").status, 404);
    Response campus = get("/worlds/campus");
    ASSERT_EQ(campus.status, 200);
    EXPECT_EQ(campus.json()["rooms"].size(), 5u);
    const json waypoints = campus.json()["waypoints"];
    bool wp3 = false;
    for (const auto& wp : waypoints)
        wp3 |= wp["name"] == "wp3" && wp["pose"][0] == 28.0 && wp["pose"][1] == -4.0;
    EXPECT_TRUE(wp3) << campus.body;
}

TEST(HttpWorlds, TheMapIsAPngOfTheOccupancyGrid) {
    Response map = get("/worlds/campus/map.png");
    ASSERT_EQ(map.status, 200);
    EXPECT_EQ(map.header("content-type"), "image/png");
    ASSERT_GT(map.body.size(), 1000u);
    EXPECT_EQ(map.body.substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8));
    EXPECT_EQ(get("/worlds/exam_symbolic/map.png").status, 404);  // no geometry
    EXPECT_EQ(get("/worlds/atlantis/map.png").status, 404);
}

TEST(HttpMissions, ASymbolicMissionRunsToSuccessAndIsRecorded) {
    Response created = post("/missions", {{"world", "exam_symbolic"}, {"seed", 7}});
    ASSERT_EQ(created.status, 202) << created.body;
    std::string id = created.json()["id"];
    EXPECT_EQ(created.header("location"), "/missions/" + id);

    json events = follow(shared(), id);
    ASSERT_FALSE(events.empty());
    EXPECT_EQ(events.front()["seq"], 0);
    EXPECT_EQ(events.back()["type"], "mission_finished");
    int achieved = 0;
    for (const auto& e : events) achieved += e["type"] == "action_achieved";
    EXPECT_EQ(achieved, 10);

    Response m = get("/missions/" + id);
    ASSERT_EQ(m.status, 200);
    EXPECT_EQ(m.json()["status"], "succeeded");
    EXPECT_FALSE(m.json()["live"]);
    EXPECT_GT(m.json()["sim_duration"].get<double>(), 0);

    Response plans = get("/missions/" + id + "/plans");
    ASSERT_EQ(plans.status, 200);
    ASSERT_EQ(plans.json()["plans"].size(), 1u);

    Response list = get("/missions?status=succeeded&world=exam_symbolic&limit=1");
    ASSERT_EQ(list.status, 200);
    EXPECT_EQ(list.json()["missions"].size(), 1u);
    EXPECT_GE(list.json()["total"].get<int>(), 1);

    EXPECT_EQ(post("/missions/" + id + "/cancel", json::object()).status, 409);
    // The knowledge base's last state stays readable; it no longer changes.
    const Response kb_after = get("/missions/" + id + "/kb/goals");
    expect_conforms("GET", "/missions/" + id + "/kb/goals", kb_after);
    ASSERT_EQ(kb_after.status, 200) << kb_after.body;
    EXPECT_FALSE(kb_after.json()["goals"].empty());
    EXPECT_EQ(get("/missions/" + id + "/kb/domain").status, 200);
    EXPECT_EQ(post("/missions/" + id + "/kb/facts", {{"fact", "(visited wp1)"}}).status, 409);
    EXPECT_EQ(get("/missions/" + id + "/snapshots").json()["snapshots"].size(), 0u);
    EXPECT_EQ(get("/missions/" + id + "/video").status, 404);
    EXPECT_EQ(get("/missions/" + id + "/snapshots/0").status, 404);

    // The loop's files (problem, plan...) are artifacts, served with Range.
    Response artifacts = get("/missions/" + id + "/artifacts");
    ASSERT_EQ(artifacts.status, 200);
    const json files = artifacts.json()["artifacts"];
    ASSERT_FALSE(files.empty());
    std::string url = files[0]["url"];
    Response whole = get(url);
    ASSERT_EQ(whole.status, 200);
    ASSERT_GT(whole.body.size(), 20u);
    Response part = checked("GET", url, shared().get(url, {"-r", "5-14"}));
    EXPECT_EQ(part.status, 206);
    EXPECT_EQ(part.body, whole.body.substr(5, 10));
    EXPECT_EQ(part.header("content-range"), "bytes 5-14/" + std::to_string(whole.body.size()));
    EXPECT_EQ(get("/missions/" + id + "/artifacts/999").status, 404);
}

TEST(HttpMissions, TheEventStreamDeliversEveryEventThenEnds) {
    Response created = post("/missions", {{"world", "exam_symbolic"}});
    ASSERT_EQ(created.status, 202);
    std::string id = created.json()["id"];
    Response stream = shared().get("/missions/" + id + "/events", {"-N", "-H", "Accept: text/event-stream"});
    expect_conforms("GET", "/missions/" + id + "/events", stream);
    ASSERT_EQ(stream.status, 200);
    EXPECT_NE(stream.header("content-type").find("text/event-stream"), std::string::npos);
    EXPECT_NE(stream.body.find("id: 0\nevent: status_changed\n"), std::string::npos)
        << stream.body.substr(0, 300);
    EXPECT_NE(stream.body.find("event: mission_finished"), std::string::npos);
    EXPECT_NE(stream.body.find("event: end\ndata: {\"status\":\"succeeded\"}"), std::string::npos);
    // Resuming after the last event gives only the end.
    Response rest =
        shared().get("/missions/" + id + "/events?stream=true", {"-N", "-H", "Last-Event-ID: 100000"});
    EXPECT_EQ(rest.body.find("id: "), std::string::npos);
}

TEST(HttpMissions, SpecErrorsNameTheField) {
    Response unknown = post("/missions", {{"wrld", "campus"}});
    EXPECT_EQ(unknown.status, 400);
    EXPECT_EQ(unknown.json()["error"]["field"], "wrld");
    Response world = post("/missions", {{"world", "atlantis"}});
    EXPECT_EQ(world.status, 400);
    EXPECT_EQ(world.json()["error"]["field"], "world");
    Response goal =
        post("/missions", {{"world", "exam_symbolic"}, {"goals", {"(visited wp1)", "(visited wp99)"}}});
    EXPECT_EQ(goal.status, 422) << goal.body;
    EXPECT_EQ(goal.json()["error"]["field"], "goals[1]");
    EXPECT_EQ(goal.json()["error"]["item"], "goals[1]");
    EXPECT_EQ(goal.json()["error"]["line"], 1);
    EXPECT_EQ(goal.json()["error"]["column"], 10);
    Response time = post("/missions", {{"world", "exam_symbolic"}, {"planner", {{"time_limit_s", 1e6}}}});
    EXPECT_EQ(time.status, 400);
    EXPECT_EQ(time.json()["error"]["field"], "planner.time_limit_s");
    Response command = post(
        "/missions", {{"world", "exam_symbolic"}, {"planner", {{"command", "popf {domain} {problem}"}}}});
    EXPECT_EQ(command.status, 400);
    EXPECT_EQ(command.json()["error"]["field"], "planner.command");
    // Faults and the camera are checked against the world when they are given,
    // not by a mission that fails later.
    for (const auto& [body, field] : std::vector<std::pair<json, std::string>>{
             {{{"faults", {{{"type", "close_door"}, {"door", "door9"}}}}}, "faults[0].door"},
             {{{"faults", {{{"type", "block_path"}, {"from", "wp1"}, {"to", "wp99"}}}}}, "faults[0].to"},
             {{{"faults", {{{"type", "noise"}, {"room", "attic"}, {"snr_db", 0}}}}}, "faults[0].room"},
             {{{"faults", {{{"type", "close_door"}, {"door", "door3"}, {"dor", "door3"}}}}}, "faults[0].dor"},
             {{{"render", {{"camera", "nowhere"}}}}, "render.camera"}}) {
        Response r = post("/missions", body);
        EXPECT_EQ(r.status, 400) << body.dump() << " -> " << r.body;
        EXPECT_EQ(r.json()["error"]["field"], field) << r.body;
    }
    EXPECT_EQ(get("/missions/m999999").status, 404);
    EXPECT_EQ(post("/missions/m999999/cancel", json::object()).status, 404);
    EXPECT_EQ(get("/missions?limit=0").status, 400);
    EXPECT_EQ(get("/missions?status=sleeping").json()["error"]["field"], "status");
}

TEST(HttpSecurity, ATokenGuardsEverythingButHealth) {
    ServerProcess s("token", {"--token", "s3cret"});
    EXPECT_EQ(s.get("/health").status, 200);
    Response no = s.get("/worlds");
    expect_conforms("GET", "/worlds", no);
    EXPECT_EQ(no.status, 401);
    EXPECT_EQ(no.header("www-authenticate"), "Bearer");
    EXPECT_EQ(s.get("/worlds", {"-H", "Authorization: Bearer wrong"}).status, 401);
    EXPECT_EQ(s.get("/worlds", {"-H", "Authorization: Bearer s3cret"}).status, 200);
    // No CORS header unless asked for.
    EXPECT_EQ(s.get("/health").header("access-control-allow-origin"), "");
}

TEST(HttpSecurity, ANonLoopbackAddressWithoutATokenIsRefused) {
    int rc = run({std::string(PLANSIM_BINARY_DIR) + "/server/plansim-server", "--host", "0.0.0.0", "--port",
                  "0", "--data", (fs::path(PLANSIM_BINARY_DIR) / "test-artifacts/http/open").string(),
                  "--log-level", "error"});
    EXPECT_EQ(rc, 1);
}

}  // namespace
}  // namespace plansim::http_test
