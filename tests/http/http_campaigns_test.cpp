// /campaigns over HTTP on the real server: spec errors name the field, a
// campaign's missions run as ordinary missions (GET /missions?campaign=ID)
// without filling the queue, cancel stops it, and a restart mid-campaign keeps
// what finished and runs the rest.
#include <gtest/gtest.h>

#include <chrono>
#include <fstream>
#include <functional>
#include <map>
#include <set>
#include <thread>

#include "tests/http/server_process.hpp"

namespace plansim::http_test {
namespace {

using nlohmann::json;

// The campus (real physics) with a corridor blocked at random: seconds a mission.
json campus_campaign(int seeds) {
    return {{"name", "campus over HTTP"},
            {"template",
             {{"goals", {"(notified wp1)"}},
              {"faults", json::array({{{"type", "block_path"},
                                       {"corridor", "random"},
                                       {"at", {{"uniform", json::array({0, 20})}}},
                                       {"probability", 0.5}}})}}},
            {"seeds", {{"from", 1}, {"count", seeds}}},
            {"variants",
             json::array({{{"name", "alg1"}, {"patch", {{"replan", {{"strategy", "on_failure"}}}}}}})}};
}

json wait_for(const ServerProcess& s, const std::string& id, const std::function<bool(const json&)>& done,
              int seconds = 240) {
    json c;
    for (int i = 0; i < seconds * 10; ++i) {
        c = s.get("/campaigns/" + id).json();
        if (done(c)) return c;
        std::this_thread::sleep_for(std::chrono::milliseconds(100));
    }
    ADD_FAILURE() << "campaign " << id << " did not get there: " << c.dump();
    return c;
}

TEST(HttpCampaigns, SpecErrorsAre400WithTheField) {
    ServerProcess s("campaigns_errors");
    auto field_of = [&](const json& body) {
        const Response r = s.post("/campaigns", body);
        EXPECT_EQ(r.status, 400) << r.body;
        expect_conforms("POST", "/campaigns", r);
        return r.json()["error"].value("field", "");
    };
    json c = campus_campaign(2);
    EXPECT_EQ(field_of(json::object()), "name");
    json bad = c;
    bad["seeds"] = json::array({1, 1});
    EXPECT_EQ(field_of(bad), "seeds[1]");
    bad = c;
    bad["template"]["faults"][0]["at"] = {{"uniform", json::array({20, 0})}};
    EXPECT_EQ(field_of(bad), "template.faults[0].at.uniform");
    bad = c;
    bad["variants"][0]["patch"]["replan"]["strategy"] = "pray";
    EXPECT_EQ(field_of(bad), "variants[0].patch.replan.strategy");
    bad = c;
    bad["template"]["world"] = "atlantis";
    EXPECT_EQ(field_of(bad), "template.world");
    bad = c;
    bad["template"]["planner"] = {{"time_limit_s", 3000}};  // beyond this server's --max-planner-time
    EXPECT_EQ(field_of(bad), "template.planner.time_limit_s");
    EXPECT_EQ(s.get("/campaigns").json()["campaigns"].size(), 0u);
    EXPECT_EQ(s.get("/campaigns/c000009").status, 404);
}

TEST(HttpCampaigns, CancelStopsTheCampaignAndItsMissions) {
    ServerProcess s("campaigns_cancel", {"--workers", "1"});
    const Response posted = s.post("/campaigns", campus_campaign(20));
    ASSERT_EQ(posted.status, 201) << posted.body;
    const std::string id = posted.json()["id"];
    EXPECT_EQ(posted.header("location"), "/campaigns/" + id);
    EXPECT_EQ(posted.json()["total"], 20);
    // One of the campaign's counted missions executing: the fault-free
    // reference run, which goes first, is not one of them.
    wait_for(s, id, [&](const json& c) { return c["statuses"].value("executing", 0) == 1; });
    const Response cancelled = s.post("/campaigns/" + id + "/cancel", json::object());
    ASSERT_EQ(cancelled.status, 200) << cancelled.body;
    expect_conforms("POST", "/campaigns/" + id + "/cancel", cancelled);
    expect_conforms("POST", "/campaigns", posted);
    EXPECT_EQ(cancelled.json()["status"], "cancelled");
    EXPECT_EQ(s.post("/campaigns/" + id + "/cancel", json::object()).status, 409);
    // Every submitted mission ends, and none is submitted after the cancel.
    const json c = wait_for(s, id, [&](const json& c) {
        const json& st = c["statuses"];
        return st.value("queued", 0) + st.value("planning", 0) + st.value("executing", 0) +
                   st.value("replanning", 0) ==
               0;
    });
    EXPECT_GT(c["statuses"].value("not_submitted", 0), 10) << c.dump();
    EXPECT_GE(c["statuses"].value("cancelled", 0), 1) << c.dump();
    std::this_thread::sleep_for(std::chrono::milliseconds(600));  // two feeder ticks
    EXPECT_EQ(s.get("/campaigns/" + id).json()["statuses"], c["statuses"]);
}

TEST(HttpCampaigns, ARestartMidCampaignKeepsWhatFinishedAndRunsTheRest) {
    ServerProcess s("campaigns_restart", {"--workers", "1"});
    const Response posted = s.post("/campaigns", campus_campaign(5));
    ASSERT_EQ(posted.status, 201) << posted.body;
    const std::string id = posted.json()["id"];
    // Back-pressure: no more of the campaign queued than there are workers
    // (one more may show as queued: popped, its first status not yet committed).
    json mid = wait_for(s, id, [&](const json& c) {
        EXPECT_LE(s.get("/missions?campaign=" + id + "&status=queued").json()["total"], 2);
        return c["done"] >= 2;
    });
    ASSERT_LT(mid["done"], 5) << "the campaign ended before the restart";
    EXPECT_FALSE(mid["eta_s"].is_null());
    std::map<std::string, std::string> finished_before;  // mission id -> status
    const json before =
        s.get("/missions?campaign=" + id + "&limit=100").json();  // held: the loop reads into it
    for (const json& m : before["missions"])
        if (m["finished_at"].is_string()) finished_before[m["id"]] = m["status"];
    ASSERT_EQ(s.stop(SIGTERM), 0);
    s.start({"--workers", "1"});
    const json done = wait_for(s, id, [](const json& c) { return c["status"] == "finished"; });
    EXPECT_EQ(done["done"], 5);
    const json missions = s.get("/missions?campaign=" + id + "&limit=100").json();
    std::size_t interrupted = 0;
    for (const json& m : missions["missions"]) {
        interrupted += m["status"] == "interrupted";
        if (finished_before.count(m["id"])) {
            EXPECT_EQ(finished_before[m["id"]], m["status"]) << m["id"];
        }
    }
    // The 6 (5 and the baseline) that count, plus any the stop interrupted, kept as they were.
    EXPECT_EQ(missions["total"].get<std::size_t>(), 6 + interrupted);
    const Response report = s.get("/campaigns/" + id + "/report");
    ASSERT_EQ(report.status, 200) << report.body;
    expect_conforms("GET", "/campaigns/" + id + "/report", report);
    expect_conforms("GET", "/campaigns", s.get("/campaigns"));
    expect_conforms("GET", "/campaigns/" + id, s.get("/campaigns/" + id));
    const json v = report.json()["variants"][0];
    EXPECT_EQ(v["missions"], 5);
    EXPECT_EQ(v["succeeded"]["count"].get<int>() + v["partially_succeeded"]["count"].get<int>() +
                  v["failed"]["count"].get<int>(),
              5);
    const Response page = s.get("/campaigns/" + id + "/report.html");
    EXPECT_EQ(page.status, 200);
    EXPECT_EQ(page.header("content-type").rfind("text/html", 0), 0u);
    EXPECT_NE(page.body.find("<svg"), std::string::npos);
    const Response plot = s.get("/campaigns/" + id + "/plots/success_rate.svg");
    EXPECT_EQ(plot.status, 200);
    EXPECT_EQ(plot.header("content-type"), "image/svg+xml");
    EXPECT_EQ(s.get("/campaigns/" + id + "/plots/pie_chart.svg").status, 404);
    const json list = s.get("/campaigns").json()["campaigns"];
    ASSERT_EQ(list.size(), 1u);
    EXPECT_EQ(list[0]["id"], id);
}

// A campaign run elsewhere (on Slurm, or here with plansim-campaign) is
// imported from its folder: the server's report equals the folder's.
TEST(HttpCampaigns, AFinishedCampaignFolderIsImported) {
    const fs::path root = fs::path(PLANSIM_BINARY_DIR) / "test-artifacts/http" /
                          ("campaigns_import_root-" + std::to_string(getpid()));
    fs::remove_all(root);
    fs::create_directories(root);
    json c = campus_campaign(1);
    c["template"] = {{"world", "exam_symbolic"}, {"goals", {"(notified wp1)", "(notified wp2)"}}};
    c["seeds"] = json::array({3, 4, 5});
    std::ofstream(root / "campaign.json") << c.dump();
    ASSERT_EQ(run({std::string(PLANSIM_BINARY_DIR) + "/server/plansim-campaign", "run",
                   (root / "campaign.json").string(), "--out", (root / "done").string(), "--worlds",
                   std::string(PLANSIM_SOURCE_DIR) + "/tests/mission/worlds"}),
              0);
    ServerProcess s("campaigns_import", {"--campaign-import-dir", root.string()});
    const Response r = s.post("/campaigns/import", {{"dir", "done"}});
    ASSERT_EQ(r.status, 201) << r.body;
    expect_conforms("POST", "/campaigns/import", r);
    const std::string id = r.json()["id"];
    EXPECT_EQ(r.json()["status"], "imported");
    EXPECT_EQ(r.json()["done"], 3);
    json served = s.get("/campaigns/" + id + "/report").json();
    json local = json::parse(read_file(root / "done/report.json"));
    for (json* report : {&served, &local}) {
        report->erase("wall_time_s");
        report->erase("id");
    }
    EXPECT_EQ(served, local);
    EXPECT_EQ(s.post("/campaigns/" + id + "/cancel", json::object()).status, 409);
    // Only folders under the import folder, and only campaign folders.
    for (const char* dir : {"../", "/etc", "nothing-here"}) {
        const Response bad = s.post("/campaigns/import", {{"dir", dir}});
        EXPECT_EQ(bad.status, 400) << dir;
        EXPECT_EQ(bad.json()["error"]["field"], "dir") << dir;
        EXPECT_EQ(bad.body.find(root.string()), std::string::npos) << "no server path in the answer";
    }
}

}  // namespace
}  // namespace plansim::http_test
