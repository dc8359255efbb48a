// Issue 14, rows 1-4: hostile requests to the real server. Each gets a 4xx
// with a JSON body (or the right 416), and the server answers /health after.
#include <gtest/gtest.h>

#include <chrono>
#include <fstream>
#include <iterator>
#include <string>
#include <utility>
#include <vector>

#include "tests/http/server_process.hpp"

namespace plansim::http_test {
namespace {

using nlohmann::json;

Response send_text(const ServerProcess& s, const std::string& path, const std::string& text) {
    const fs::path file = s.dir() / "hostile.json";
    std::ofstream(file, std::ios::binary) << text;
    return s.curl(
        path, {"-X", "POST", "-H", "Content-Type: application/json", "--data-binary", "@" + file.string()});
}

void expect_alive(const ServerProcess& s) { EXPECT_EQ(s.get("/health").status, 200); }

std::string error_field(const Response& r) {
    const json j = json::parse(r.body, nullptr, false);
    return j.is_object() && j["error"].contains("field") ? j["error"]["field"].get<std::string>() : "";
}

TEST(HttpHostileInput, DeeplyNestedJsonIs400NotACrash) {
    ServerProcess s("hostile_nesting");
    const std::string deep = std::string(100000, '[') + std::string(100000, ']');
    const std::string body = R"({"faults": [{"type": "kidnap", "to": "wp4", "extra": )" + deep + "}]}";
    const Response r = send_text(s, "/missions", body);
    EXPECT_EQ(r.status, 400) << r.body.substr(0, 300);
    EXPECT_EQ(json::parse(r.body)["error"]["code"], "too_deep");
    EXPECT_EQ(error_field(r).rfind("faults[0].extra[0][0]", 0), 0u) << error_field(r).substr(0, 80);
    expect_alive(s);
    // Nesting the router's limit allows is read as before.
    EXPECT_EQ(send_text(s, "/missions", R"({"world": "exam_symbolic", "render": {}})").status, 202);
    expect_alive(s);
}

TEST(HttpHostileInput, ANumberBeyondADoubleIs400NamingTheField) {
    ServerProcess s("hostile_numbers");
    const std::pair<std::string, std::string> cases[] = {
        {R"({"seed": 1e400})", "seed"},
        {R"({"planner": {"time_limit_s": -1e400}})", "planner.time_limit_s"},
        {R"({"render": {"width": 1e400}})", "render.width"},
        {R"({"faults": [{"type": "kidnap", "to": "wp4"}, {"type": "kidnap", "to": "wp4", "at": 1e400}]})",
         "faults[1].at"},
    };
    for (const auto& [body, field] : cases) {
        const Response r = send_text(s, "/missions", body);
        EXPECT_EQ(r.status, 400) << body << ": " << r.body;
        EXPECT_EQ(error_field(r), field) << body << ": " << r.body;
    }
    const Response plan = send_text(s, "/plan", R"({"domain": "", "problem": "", "time_limit_s": 1e400})");
    EXPECT_EQ(plan.status, 400) << plan.body;
    EXPECT_EQ(error_field(plan), "time_limit_s");
    expect_alive(s);
}

// A finished symbolic mission's artifacts: ranges outside the file are 416
// with the size, numbers are read whole (not cut to 9 digits).
TEST(HttpHostileInput, RangesOutsideTheFileAre416AndArtifactNumbersAreReadWhole) {
    ServerProcess s("hostile_ranges");
    const Response created = s.post("/missions", {{"world", "exam_symbolic"}, {"seed", 3}});
    ASSERT_EQ(created.status, 202) << created.body;
    const std::string id = created.json()["id"];
    s.get("/missions/" + id + "/events", {"-N", "--max-time", "120", "-H", "Accept: text/event-stream"});
    const std::string base = "/missions/" + id + "/artifacts/";
    const Response whole = s.get(base + "1");
    ASSERT_EQ(whole.status, 200) << whole.body;
    const std::string size = std::to_string(whole.body.size());
    for (const std::string& range :
         std::vector<std::string>{"bytes=99999999-", "bytes=" + size + "-", "bytes=-0"}) {
        const Response r = s.get(base + "1", {"-H", "Range: " + range});
        EXPECT_EQ(r.status, 416) << range;
        EXPECT_EQ(r.header("content-range"), "bytes */" + size) << range;
    }
    const Response part = s.get(base + "1", {"-r", "0-3"});
    EXPECT_EQ(part.status, 206);
    EXPECT_EQ(part.body, whole.body.substr(0, 4));
    EXPECT_EQ(s.get(base + "0000000001").body, whole.body);
    EXPECT_EQ(s.get(base + "99999999999999999999999").status, 404);
    EXPECT_EQ(s.get("/missions/" + id + "/snapshots/0000000000001").status, 404);
    expect_alive(s);
}

// Rows 9, 10: media types and the auth scheme are case-insensitive; an empty
// goal is a PDDL error, not a goal that holds at once.
TEST(HttpHostileInput, CaseInsensitiveHeadersAndAnEmptyGoal) {
    ServerProcess s("hostile_headers", {"--token", "s3cret"});
    const std::vector<std::string> auth = {"-H", "Authorization: bearer s3cret"};
    EXPECT_EQ(s.get("/worlds", auth).status, 200);
    const fs::path file = s.dir() / "mission.json";
    auto submit = [&](const std::string& body, const std::string& type) {
        std::ofstream(file) << body;
        std::vector<std::string> args = auth;
        for (const std::string& a : std::vector<std::string>{"-X", "POST", "-H", "Content-Type: " + type,
                                                             "--data-binary", "@" + file.string()})
            args.push_back(a);
        return s.curl("/missions", args);
    };
    const Response mixed = submit(R"({"world": "exam_symbolic"})", "Application/JSON; Charset=UTF-8");
    EXPECT_EQ(mixed.status, 202) << mixed.body;
    const Response empty =
        submit(R"json({"world": "exam_symbolic", "goals": ["()"]})json", "application/json");
    EXPECT_EQ(empty.status, 422) << empty.body;
    EXPECT_EQ(error_field(empty), "goals[0]") << empty.body;
    expect_alive(s);
}

// Row 6: faults posted to a running campus mission each get their own id and
// the sim time they apply at; a door, room or waypoint the world does not
// have is refused at once, naming the field, not accepted and rejected later.
TEST(HttpHostileInput, PostedFaultsHaveTheirOwnIdsAndTimeAndUnknownNamesAreRefused) {
    ServerProcess s("hostile_faults");
    // Rendering a video slows the mission to a few seconds of wall time: time to post.
    const Response created = s.post("/missions", {{"render", {{"video", true}, {"fps", 5}}}});
    ASSERT_EQ(created.status, 202) << created.body;
    const std::string faults = "/missions/" + created.json()["id"].get<std::string>() + "/faults";
    Response first;
    for (int i = 0; i < 200; ++i) {  // until the mission runs and its clock has moved
        first = s.post(faults, {{"type", "noise"}, {"room", "room2"}, {"snr_db", 5}});
        if (first.status == 202 && first.json()["fault"]["at"].get<double>() > 0) break;
        std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
    ASSERT_EQ(first.status, 202) << first.body;
    expect_conforms("POST", faults, first);
    const Response second = s.post(faults, {{"type", "noise"}, {"room", "room4"}, {"snr_db", 5}});
    ASSERT_EQ(second.status, 202) << second.body;
    EXPECT_NE(first.json()["fault"]["id"], second.json()["fault"]["id"]);
    EXPECT_GT(first.json()["fault"]["at"].get<double>(), 0.0);
    EXPECT_GE(second.json()["fault"]["at"].get<double>(), first.json()["fault"]["at"].get<double>());
    const std::pair<json, std::string> unknown[] = {
        {{{"type", "close_door"}, {"door", "door9"}}, "door"},
        {{{"type", "noise"}, {"room", "attic"}, {"snr_db", 0}}, "room"},
        {{{"type", "block_path"}, {"from", "wp1"}, {"to", "wp99"}}, "to"},
    };
    for (const auto& [fault, field] : unknown) {
        const Response r = s.post(faults, fault);
        EXPECT_TRUE(r.status == 400 || r.status == 422) << fault << ": " << r.body;
        EXPECT_EQ(error_field(r), field) << fault << ": " << r.body;
    }
    expect_alive(s);
}

// Row 8: a Content-Length that is no number, or beyond any limit, is
// answered at once, not after the read timeout.
TEST(HttpHostileInput, ABadContentLengthIsAnsweredAtOnce) {
    ServerProcess s("hostile_length");
    for (const auto& [length, status] : std::vector<std::pair<std::string, int>>{
             {"-1", 400}, {"18446744073709551616", 413}, {"99999999999", 413}}) {
        const auto start = std::chrono::steady_clock::now();
        const Response r = s.curl("/missions", {"-X", "POST", "-H", "Content-Type: application/json", "-H",
                                                "Content-Length: " + length, "--data-binary", "{}"});
        const double seconds =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        EXPECT_EQ(r.status, status) << length << ": " << r.body;
        EXPECT_LT(seconds, 5.0) << length;  // the read timeout is 10 s
    }
    expect_alive(s);
}

// Item 4: /health says how full the data disk is, and a server whose disk
// has less free space than it needs refuses new missions with 507 (the
// threshold set above any disk's size stands in for a full disk).
TEST(HttpHostileInput, AFullDataDiskRefusesNewMissionsWith507) {
    ServerProcess s("hostile_disk", {"--min-free-disk", "1000000000000"});
    const Response health = s.get("/health");
    expect_conforms("GET", "/health", health);
    EXPECT_GT(health.json()["disk"]["total_bytes"].get<std::uint64_t>(), 0u);
    const Response refused = s.post("/missions", {{"world", "exam_symbolic"}});
    expect_conforms("POST", "/missions", refused);
    EXPECT_EQ(refused.status, 507) << refused.body;
    EXPECT_EQ(s.get("/missions").json()["total"], 0);  // nothing half-made is kept
    expect_alive(s);
}

// Row 10: text that holds no plan step is a 422 naming its first line, not
// an empty plan that is "not valid"; an empty plan is still judged.
TEST(HttpHostileInput, ValidateRefusesTextThatIsNoPlan) {
    ServerProcess s("hostile_validate");
    auto read = [](const std::string& path) {
        std::ifstream in(std::string(PLANSIM_SOURCE_DIR) + "/" + path);
        return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
    };
    const json model = {{"domain", read("pddl/exam_reminder/domain.pddl")},
                        {"problem", read("pddl/exam_reminder/problem.pddl")}};
    json noise = model;
    noise["plan"] = "; a comment\nthe quick brown fox\njumps over (the lazy dog)\n";
    const Response r = s.post("/validate", noise);
    EXPECT_EQ(r.status, 422) << r.body;
    EXPECT_EQ(json::parse(r.body)["error"]["line"], 2) << r.body;
    json empty = model;
    empty["plan"] = "; nothing to do\n";
    const Response judged = s.post("/validate", empty);
    EXPECT_EQ(judged.status, 200) << judged.body;
    EXPECT_EQ(judged.json()["valid"], false);
    expect_alive(s);
}

}  // namespace
}  // namespace plansim::http_test
