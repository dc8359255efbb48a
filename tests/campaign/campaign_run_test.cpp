// Campaigns run for real, on the exam reminder with a flaky notify action
// (symbolic controllers: seconds for the whole campaign): the report's numbers
// are recomputed here from the missions' own event logs; the tools' exit
// statuses and files.
#include <sys/wait.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <map>
#include <sstream>

#include "server/campaign/campaign_folder.hpp"
#include "server/campaign/report_page.hpp"

namespace plansim::campaign {
namespace {

using nlohmann::json;
namespace fs = std::filesystem;

// Per process: ctest -j runs the cases of this file at once, each in its own process.
std::string per_process(const std::string& name) { return name + "-" + std::to_string(getpid()); }

fs::path worlds() { return fs::path(PLANSIM_BINARY_DIR) / "test-worlds" / per_process("campaign"); }
const WorldLookup kLookup = [](const std::string& world) { return worlds() / world; };

// The exam reminder whose notifications fail this often.
void make_exam_world(const std::string& name, double failure_probability) {
    const fs::path dir = worlds() / name;
    fs::create_directories(dir);
    const fs::path pddl = fs::path(PLANSIM_SOURCE_DIR) / "pddl/exam_reminder";
    std::ofstream(dir / "world.json") << json{
        {"name", name},
        {"domain", (pddl / "domain_distance.pddl").string()},
        {"problem", (pddl / "problem_distance.pddl").string()},
        {"controllers",
         {{"notify_waypoint", {{"type", "symbolic"}, {"failure_probability", failure_probability}}},
          {"*", {{"type", "symbolic"}}}}}}.dump(2);
}

void make_flaky_world() {
    make_exam_world("exam_flaky", 0.4);
    make_exam_world("exam_broken", 1.0);
}

json flaky_campaign() {
    return json::parse(R"json({
      "name": "flaky notify",
      "template": {"world": "exam_flaky", "goals": ["(notified wp1)", "(notified wp2)", "(notified wp3)"],
                   "replan": {"max_replans": 4, "max_attempts_per_goal": 2, "retry_delay_s": 5}},
      "seeds": {"from": 1, "count": 8},
      "variants": [{"name": "none", "patch": {"replan": {"strategy": "none"}}},
                   {"name": "alg1", "patch": {"replan": {"strategy": "on_failure"}}}]})json");
}

fs::path fresh_dir(const std::string& name) {
    const fs::path dir = fs::path(PLANSIM_BINARY_DIR) / "test-artifacts/campaign" / per_process(name);
    fs::remove_all(dir);
    return dir;
}

json read_json(const fs::path& file) {
    std::ifstream in(file);
    return json::parse(in);
}

std::vector<json> read_events(const fs::path& file) {
    std::vector<json> out;
    std::ifstream in(file);
    for (std::string line; std::getline(in, line);) out.push_back(json::parse(line));
    return out;
}

// A tool's exit status, its stdout in `out`.
int run_tool(const std::string& command, std::string* out = nullptr) {
    const fs::path capture =
        fs::path(PLANSIM_BINARY_DIR) / "test-artifacts/campaign" / per_process("stdout.txt");
    fs::create_directories(capture.parent_path());
    const int rc = std::system((command + " > " + capture.string()).c_str());
    if (out) {
        std::ifstream in(capture);
        std::ostringstream s;
        s << in.rdbuf();
        *out = s.str();
    }
    return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

std::string tool(const std::string& name) { return std::string(PLANSIM_BINARY_DIR) + "/server/" + name; }

class CampaignRun : public ::testing::Test {
protected:
    static void SetUpTestSuite() {
        make_flaky_world();
        dir_ = fresh_dir("flaky");
        const CampaignSpec spec = parse_campaign_spec(flaky_campaign());
        write_campaign(dir_, spec, expand(spec, kLookup));
        run_local(dir_, kLookup, 2, nullptr);
        report_ = write_report(dir_);
    }
    static fs::path dir_;
    static json report_;
};
fs::path CampaignRun::dir_;
json CampaignRun::report_;

// What a mission did, read from its event log alone (not from record.json).
struct FromEvents {
    std::string status, reason;
    double sim_duration = 0;
    int replans = 0, achieved = 0;
    std::vector<std::string> replan_causes;
};

FromEvents from_events(const fs::path& mission_dir) {
    FromEvents out;
    for (const json& e : read_events(mission_dir / "events.jsonl")) {
        if (e["type"] == "replan") {
            ++out.replans;
            out.replan_causes.push_back(e["data"]["cause"]);
        }
        if (e["type"] == "mission_finished") {
            out.status = e["data"]["status"];
            out.reason = e["data"]["reason"];
            out.sim_duration = e["data"]["sim_duration"];
            for (const json& g : e["data"]["goals"]) out.achieved += g["status"] == "achieved";
        }
    }
    return out;
}

double nearest_rank(std::vector<double> xs, double p) {
    std::sort(xs.begin(), xs.end());
    return xs[static_cast<std::size_t>(std::ceil(p / 100 * xs.size())) - 1];
}

TEST_F(CampaignRun, TheReportsNumbersAreTheMissions) {
    ASSERT_EQ(report_["missions"], 16);
    ASSERT_EQ(report_["finished"], 16);
    const json missions = read_json(dir_ / "missions.json");
    for (const json& v : report_["variants"]) {
        const std::string name = v["name"];
        double baseline = 0;
        std::vector<FromEvents> ms;
        for (const json& m : missions) {
            if (m["variant"] != name) continue;
            const FromEvents e = from_events(dir_ / "missions" / m["id"].get<std::string>());
            ASSERT_FALSE(e.status.empty()) << m["id"] << " has no mission_finished event";
            if (m["baseline"])
                baseline = e.sim_duration;
            else
                ms.push_back(e);
        }
        ASSERT_EQ(ms.size(), 8u);
        ASSERT_GT(baseline, 0);
        std::map<std::string, int> statuses;
        std::map<std::string, int> failure_causes, replan_causes;
        double goals = 0, replans = 0;
        std::vector<double> relative;
        for (const FromEvents& e : ms) {
            ++statuses[e.status];
            goals += e.achieved;
            replans += e.replans;
            relative.push_back(e.sim_duration / baseline);
            if (e.status != "succeeded") ++failure_causes[cause_class(e.reason)];
            for (const std::string& c : e.replan_causes) ++replan_causes[cause_class(c)];
        }
        EXPECT_EQ(v["missions"], 8);
        for (const char* s : {"succeeded", "partially_succeeded", "failed"}) {
            const int k = statuses[s];
            EXPECT_EQ(v[s]["count"], k) << name << " " << s;
            EXPECT_DOUBLE_EQ(v[s]["rate"].get<double>(), k / 8.0);
            // Wilson, written out once more: centre (p + z²/2n)/(1 + z²/n), half-width z/(1 + z²/n)
            // sqrt(p(1-p)/n + z²/4n²).
            const double p = k / 8.0, z = 1.96, n = 8;
            const double centre = (p + z * z / (2 * n)) / (1 + z * z / n);
            const double half = z / (1 + z * z / n) * std::sqrt(p * (1 - p) / n + z * z / (4 * n * n));
            EXPECT_NEAR(v[s]["ci95"][0].get<double>(), std::max(0.0, centre - half), 1e-12);
            EXPECT_NEAR(v[s]["ci95"][1].get<double>(), std::min(1.0, centre + half), 1e-12);
        }
        EXPECT_NEAR(v["goals_achieved"]["mean"].get<double>(), goals / 8, 1e-12);
        EXPECT_NEAR(v["replans"]["mean"].get<double>(), replans / 8, 1e-12);
        EXPECT_NEAR(v["sim_duration"]["median_relative"].get<double>(), nearest_rank(relative, 50), 1e-12);
        EXPECT_NEAR(v["sim_duration"]["p90_relative"].get<double>(), nearest_rank(relative, 90), 1e-12);
        EXPECT_NEAR(v["sim_duration"]["baseline_s"].get<double>(), baseline, 1e-12);
        int ranked_failures = 0;
        for (const json& c : v["failure_causes"]) {
            EXPECT_EQ(c["count"], failure_causes[c["cause"]]) << c["cause"];
            ranked_failures += c["count"].get<int>();
        }
        EXPECT_EQ(ranked_failures, 8 - statuses["succeeded"]);
        for (std::size_t i = 1; i < v["failure_causes"].size(); ++i)
            EXPECT_GE(v["failure_causes"][i - 1]["count"], v["failure_causes"][i]["count"]);
        int ranked_replans = 0;
        for (const json& c : v["replan_causes"]) {
            EXPECT_EQ(c["count"], replan_causes[c["cause"]]);
            ranked_replans += c["count"].get<int>();
        }
        EXPECT_EQ(ranked_replans, replans);
    }
    // The behaviour the campaign is for: without re-planning a failed
    // notification fails the mission; with it, the loop recovers.
    const json& none = report_["variants"][0];
    const json& alg1 = report_["variants"][1];
    EXPECT_EQ(none["replans"]["mean"], 0.0);
    EXPECT_GT(none["failed"]["count"], 0);
    EXPECT_GT(alg1["replans"]["mean"].get<double>(), 0);
    EXPECT_GT(alg1["succeeded"]["count"], none["succeeded"]["count"]);
}

TEST_F(CampaignRun, ThePageIsSelfContainedAndHoldsThePlots) {
    std::ifstream in(dir_ / "report.html");
    std::ostringstream s;
    s << in.rdbuf();
    const std::string html = s.str();
    std::size_t svgs = 0;
    for (std::size_t at = 0; (at = html.find("<svg", at)) != std::string::npos; ++at) ++svgs;
    EXPECT_EQ(svgs, std::size(kPlotNames));
    for (const char* fetched : {"<script", "<link", " src=", "<img", "url("})
        EXPECT_EQ(html.find(fetched), std::string::npos) << fetched;
    EXPECT_NE(html.find("flaky notify"), std::string::npos);
    for (const char* name : kPlotNames) {
        const fs::path plot = dir_ / "plots" / (std::string(name) + ".svg");
        ASSERT_TRUE(fs::exists(plot)) << plot;
        EXPECT_EQ(plot_svg(report_, name).rfind("<svg xmlns=\"http://www.w3.org/2000/svg\"", 0), 0u);
    }
    // One bar per variant in the success-rate plot, its height the rate.
    const std::string bars = plot_svg(report_, "success_rate");
    EXPECT_NE(
        bars.find(">" + std::to_string(report_["variants"][1]["succeeded"]["count"].get<int>()) + " of 8<"),
        std::string::npos);
}

TEST_F(CampaignRun, ARunAgainResumesAndRunsNothingTwice) {
    const fs::path record = dir_ / "missions/v1-s3/record.json";
    const auto before = fs::last_write_time(record);
    std::size_t calls = 0;
    run_local(dir_, kLookup, 2, [&](const Progress&) { ++calls; });
    EXPECT_EQ(calls, 0u);
    EXPECT_EQ(fs::last_write_time(record), before);
}

// plansim-run: a mission into a folder; exit 0 / 4 / 1 / 2.
TEST(PlansimRun, ExitStatusesAndFiles) {
    make_flaky_world();
    const fs::path dir = fresh_dir("plansim_run");
    fs::create_directories(dir);
    auto spec = [&](const std::string& name, const json& body) {
        const fs::path file = dir / (name + ".json");
        std::ofstream(file) << body.dump();
        return tool("plansim-run") + " " + file.string() + " --out " + (dir / name).string() +
               " --world-dir " + (worlds() / body["world"].get<std::string>()).string();
    };
    const json ok = {{"world", "exam_flaky"},
                     {"goals", {"(notified wp1)"}},
                     {"seed", 2},
                     {"replan", {{"max_replans", 20}, {"max_attempts_per_goal", 20}}}};
    std::string out;
    EXPECT_EQ(run_tool(spec("ok", ok), &out), 0) << out;
    const json record = read_json(dir / "ok/record.json");
    EXPECT_EQ(record["status"], "succeeded");
    EXPECT_EQ(record["goals_achieved"], 1);
    const auto events = read_events(dir / "ok/events.jsonl");
    ASSERT_FALSE(events.empty());
    EXPECT_EQ(events.back()["type"], "mission_finished");
    for (std::size_t i = 0; i < events.size(); ++i) EXPECT_EQ(events[i]["seq"], i);
    EXPECT_FALSE(read_json(dir / "ok/plans.json").empty());
    for (const json& a : read_json(dir / "ok/artifacts.json"))
        EXPECT_TRUE(fs::exists(dir / "ok" / a["path"].get<std::string>())) << a;

    // Partly: a goal no action reaches is dropped, the others achieved.
    json partly = ok;
    partly.erase("goals");
    partly["domain"] = R"((define (domain two) (:requirements :durative-actions :typing) (:types r)
        (:predicates (ready ?x - r) (done ?x - r))
        (:durative-action work :parameters (?x - r) :duration (= ?duration 5)
          :condition (at start (ready ?x)) :effect (at end (done ?x)))))";
    partly["problem"] = R"((define (problem p) (:domain two) (:objects a b c - r)
        (:init (ready a) (ready b)) (:goal (and (done a) (done c) (done b)))))";
    EXPECT_EQ(run_tool(spec("partly", partly), &out), 4) << out;
    EXPECT_EQ(read_json(dir / "partly/record.json")["status"], "partially_succeeded");

    json failed = ok;  // every notification fails, and no re-plan
    failed["world"] = "exam_broken";
    failed["replan"] = {{"strategy", "none"}};
    EXPECT_EQ(run_tool(spec("failed", failed), &out), 1) << out;
    EXPECT_EQ(read_json(dir / "failed/record.json")["status"], "failed");

    json bad = ok;
    bad["replan"] = {{"strategy", "pray"}};
    EXPECT_EQ(run_tool(spec("bad", bad) + " 2> " + (dir / "bad.err").string()), 2);
    std::ifstream err(dir / "bad.err");
    std::string message((std::istreambuf_iterator<char>(err)), std::istreambuf_iterator<char>());
    EXPECT_NE(message.find("replan.strategy"), std::string::npos) << message;
    EXPECT_FALSE(fs::exists(dir / "bad/record.json"));
}

// plansim-campaign run and report: the same report as the library's, on stdout too.
TEST(PlansimCampaign, RunThenReport) {
    make_flaky_world();
    const fs::path dir = fresh_dir("cli");
    fs::create_directories(dir);
    json c = flaky_campaign();
    c["seeds"] = json::array({4, 5});
    std::ofstream(dir / "campaign.json") << c.dump();
    const std::string worlds_flag = " --worlds " + worlds().string();
    std::string out;
    ASSERT_EQ(run_tool(tool("plansim-campaign") + " run " + (dir / "campaign.json").string() + " --out " +
                           (dir / "run").string() + " --jobs 2" + worlds_flag,
                       &out),
              0)
        << out;
    EXPECT_NE(out.find("report: "), std::string::npos) << out;
    ASSERT_EQ(run_tool(tool("plansim-campaign") + " report " + (dir / "run").string(), &out), 0);
    const json printed = json::parse(out);
    EXPECT_EQ(printed, read_json(dir / "run/report.json"));
    EXPECT_EQ(printed["finished"], 4);
    EXPECT_TRUE(fs::exists(dir / "run/report.html"));

    c["variants"][1]["patch"]["replan"]["strategy"] = "pray";
    std::ofstream(dir / "bad.json") << c.dump();
    EXPECT_EQ(run_tool(tool("plansim-campaign") + " run " + (dir / "bad.json").string() + " --out " +
                       (dir / "bad").string() + worlds_flag + " 2> " + (dir / "bad.err").string()),
              2);
    std::ifstream err(dir / "bad.err");
    std::string message((std::istreambuf_iterator<char>(err)), std::istreambuf_iterator<char>());
    EXPECT_NE(message.find("variants[1].patch.replan.strategy"), std::string::npos) << message;
}

}  // namespace
}  // namespace plansim::campaign
