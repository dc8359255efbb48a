// The web viewer as the server serves it: every file of web/ compiled in and
// served byte for byte with its Content-Type, a strict CSP and nosniff, the
// pages open without the token (the API behind them does not), nothing in
// web/ that would need 'unsafe-inline'; and the pause/resume the page's
// buttons call.
#include <gtest/gtest.h>

#include <regex>

#include "tests/http/server_process.hpp"

namespace plansim::http_test {
namespace {

using nlohmann::json;

const fs::path kWeb = fs::path(PLANSIM_SOURCE_DIR) / "web";

std::vector<fs::path> web_files() {
    std::vector<fs::path> files;
    for (const auto& entry : fs::directory_iterator(kWeb)) {
        const std::string ext = entry.path().extension().string();
        if (ext == ".html" || ext == ".js" || ext == ".css") files.push_back(entry.path());
    }
    return files;
}

void expect_page_headers(const Response& r) {
    EXPECT_NE(r.header("content-security-policy").find("default-src 'self'"), std::string::npos);
    EXPECT_EQ(r.header("content-security-policy").find("unsafe-inline"), std::string::npos);
    EXPECT_EQ(r.header("x-content-type-options"), "nosniff");
}

TEST(HttpWebViewer, EveryFileOfWebIsServedAsItIsWithItsType) {
    ServerProcess s("web-files");
    const std::map<std::string, std::string> types = {
        {".html", "text/html"}, {".js", "text/javascript"}, {".css", "text/css"}};
    const auto files = web_files();
    ASSERT_GE(files.size(), 10u);
    for (const fs::path& file : files) {
        Response r = s.get("/web/" + file.filename().string());
        EXPECT_EQ(r.status, 200) << file;
        EXPECT_EQ(r.body, read_file(file)) << file;
        EXPECT_EQ(r.header("content-type").rfind(types.at(file.extension().string()), 0), 0u) << file;
        expect_page_headers(r);
    }
    EXPECT_EQ(s.get("/web/nothing.js").status, 404);
    EXPECT_EQ(s.get("/web/../CMakeLists.txt").status, 404);
}

TEST(HttpWebViewer, ThePageIsServedAtTheRootAndEveryUiPath) {
    ServerProcess s("web-page");
    const std::string page = read_file(kWeb / "index.html");
    for (const char* path : {"/", "/ui/new", "/ui/missions/m000001"}) {
        Response r = s.get(path);
        EXPECT_EQ(r.status, 200) << path;
        EXPECT_EQ(r.body, page) << path;
        EXPECT_EQ(r.header("content-type").rfind("text/html", 0), 0u);
        expect_page_headers(r);
    }
}

TEST(HttpWebViewer, NothingInWebNeedsUnsafeInlineOrWritesHtml) {
    const std::regex inline_script(R"(<script(?![^>]*\bsrc=)[^>]*>)");
    const std::regex inline_style(R"(<style|\sstyle=|\son[a-z]+=)");
    const std::regex html_sink(
        R"(innerHTML|outerHTML|insertAdjacentHTML|document\.write|eval\(|new Function)");
    for (const fs::path& file : web_files()) {
        const std::string text = read_file(file);
        if (file.extension() == ".html") {
            EXPECT_FALSE(std::regex_search(text, inline_script)) << file;
            EXPECT_FALSE(std::regex_search(text, inline_style)) << file;
        }
        if (file.extension() == ".js") {
            EXPECT_FALSE(std::regex_search(text, html_sink)) << file;
        }
    }
}

TEST(HttpWebViewer, WithATokenThePagesOpenButTheApiStaysClosed) {
    ServerProcess s("web-token", {"--token", "s3cret"});
    EXPECT_EQ(s.get("/").status, 200);
    EXPECT_EQ(s.get("/web/app.js").status, 200);
    EXPECT_EQ(s.get("/ui/missions/m000001").status, 200);
    EXPECT_EQ(s.get("/missions").status, 401);
    EXPECT_EQ(s.get("/missions", {"-H", "Authorization: Bearer s3cret"}).status, 200);
}

// Polls until the mission has a live run (planning or executing).
void wait_until_running(const ServerProcess& s, const std::string& id) {
    for (int i = 0; i < 400; ++i) {
        const std::string status = s.get("/missions/" + id).json()["status"];
        if (status != "queued") return;
        std::this_thread::sleep_for(std::chrono::milliseconds(25));
    }
    FAIL() << "mission " << id << " did not start";
}

json events_after(const ServerProcess& s, const std::string& id, std::int64_t after) {
    return s.get("/missions/" + id + "/events?after=" + std::to_string(after)).json()["events"];
}

TEST(HttpWebViewer, PauseHoldsTheMissionsClockAndResumeLetsItGoOn) {
    ServerProcess s("web-pause");
    const std::string id =
        s.post("/missions", {{"goals", {"(notified wp3)", "(notified wp4)"}}, {"render", {{"video", false}}}})
            .json()["id"];
    wait_until_running(s, id);
    Response paused = s.post("/missions/" + id + "/pause", json::object());
    expect_conforms("POST", "/missions/" + id + "/pause", paused);
    ASSERT_EQ(paused.status, 202) << paused.body;
    EXPECT_EQ(paused.json(), json({{"id", id}, {"paused", true}}));
    json events;
    for (int i = 0; i < 200 && events.empty(); ++i) {
        for (const auto& e : events_after(s, id, -1))
            if (e["type"] == "mission_paused") events.push_back(e);
        std::this_thread::sleep_for(std::chrono::milliseconds(25));
    }
    ASSERT_FALSE(events.empty()) << "no mission_paused event";
    // Paused: whatever the loop still logs, its clock stands still.
    std::this_thread::sleep_for(std::chrono::milliseconds(300));
    const json before = events_after(s, id, -1);
    std::this_thread::sleep_for(std::chrono::milliseconds(500));
    const json later = events_after(s, id, -1);
    EXPECT_EQ(later.back()["sim_time"], before.back()["sim_time"]);

    Response resumed = s.post("/missions/" + id + "/resume", json::object());
    expect_conforms("POST", "/missions/" + id + "/resume", resumed);
    EXPECT_EQ(resumed.status, 202);
    EXPECT_EQ(resumed.json()["paused"], false);
    EXPECT_EQ(s.post("/missions/" + id + "/cancel", json::object()).status, 202);
    for (int i = 0; i < 400 && s.get("/missions/" + id).json()["status"] != "cancelled"; ++i)
        std::this_thread::sleep_for(std::chrono::milliseconds(25));
    Response finished = s.post("/missions/" + id + "/pause", json::object());
    expect_conforms("POST", "/missions/" + id + "/pause", finished);
    EXPECT_EQ(finished.status, 409);
    EXPECT_EQ(s.post("/missions/m999999/resume", json::object()).status, 404);
}

}  // namespace
}  // namespace plansim::http_test
