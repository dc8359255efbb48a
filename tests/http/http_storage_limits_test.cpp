// The storage limits of a shared server, on the real server process: a
// mission's own artifact quota (the video closed where it is, the mission
// goes on), the total quota (the oldest finished missions' videos removed
// first, 410 Gone for them), the number and age of stored missions (the
// oldest finished deleted whole, 404), and a data disk that fills while a
// mission runs (a small tmpfs: the mission ends failed, the store stays whole).
#include <sys/mount.h>

#include <gtest/gtest.h>

#include <cerrno>
#include <cstring>

#include "tests/http/server_process.hpp"

namespace plansim::http_test {
namespace {

using nlohmann::json;

// The campus mission of the README with a small video and a snapshot every 10 s of sim time.
const json kRecorded = {{"render",
                         {{"video", true},
                          {"fps", 5},
                          {"playback_speed", 8},
                          {"width", 320},
                          {"height", 240},
                          {"snapshot_every_s", 10}}}};
// The same with no periodic snapshots: the video is most of what it writes.
const json kVideo = {
    {"render", {{"video", true}, {"fps", 5}, {"playback_speed", 8}, {"width", 320}, {"height", 240}}}};
const json kQuick = {{"world", "exam_symbolic"}};
// Stays in planning until cancelled or stopped (its planner sleeps).
const json kSlow = {{"world", "exam_symbolic"},
                    {"planner", {{"command", "sleep 30; true {domain} {problem}"}, {"time_limit_s", 30}}}};

std::string submit(const ServerProcess& s, const json& spec) {
    Response r = s.post("/missions", spec);
    expect_conforms("POST", "/missions", r);
    EXPECT_EQ(r.status, 202) << r.body;
    return r.status == 202 ? r.json()["id"].get<std::string>() : "";
}

json mission(const ServerProcess& s, const std::string& id) { return s.get("/missions/" + id).json(); }

// Waits (up to `seconds`) until the mission's status is final; returns the mission.
json wait_final(const ServerProcess& s, const std::string& id, int seconds = 600) {
    const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(seconds);
    json m = mission(s, id);
    for (; std::chrono::steady_clock::now() < until; m = mission(s, id)) {
        const std::string status = m["status"];
        if (status != "queued" && status != "planning" && status != "executing" && status != "replanning")
            return m;
        std::this_thread::sleep_for(std::chrono::milliseconds(100));
    }
    return m;
}

bool wait_status(const ServerProcess& s, const std::string& id, const std::string& want) {
    for (int i = 0; i < 400; ++i) {
        if (mission(s, id)["status"] == want) return true;
        std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
    return false;
}

// The whole log, page by page.
json events(const ServerProcess& s, const std::string& id) {
    json all = json::array();
    for (std::int64_t after = -1;;) {
        const json page =
            s.get("/missions/" + id + "/events?limit=10000&after=" + std::to_string(after)).json()["events"];
        if (page.empty()) return all;
        for (const json& e : page) all.push_back(e);
        after = page.back()["seq"];
    }
}

std::vector<json> events_of_type(const json& log, const std::string& type) {
    std::vector<json> out;
    for (const json& e : log)
        if (e["type"] == type) out.push_back(e);
    return out;
}

std::uintmax_t folder_bytes(const fs::path& folder) {
    std::uintmax_t total = 0;
    for (const auto& f : fs::recursive_directory_iterator(folder))
        if (f.is_regular_file()) total += f.file_size();
    return total;
}

TEST(HttpStorageLimits, AMissionPastItsArtifactQuotaClosesItsVideoAndGoesOn) {
    const std::uint64_t quota = 256 << 10;  // 0.25 MiB
    ServerProcess s("quota_mission", {"--artifact-quota-mission", "0.25"});
    const std::string id = submit(s, kRecorded);
    const json m = wait_final(s, id);
    // Its outcome is its own: the quota stopped the recording, not the mission.
    ASSERT_EQ(m["status"], "succeeded") << m.dump();

    const json log = events(s, id);
    const auto reached = events_of_type(log, "artifact_quota_reached");
    ASSERT_EQ(reached.size(), 1u) << "the mission never reached the quota: make the test's recording larger";
    EXPECT_EQ(reached[0]["data"]["quota_bytes"], quota);
    EXPECT_GE(reached[0]["data"]["used_bytes"].get<std::uint64_t>(), quota);
    EXPECT_NE(reached[0]["data"]["message"].get<std::string>().find("0.25 MiB (262144 bytes)"),
              std::string::npos);
    EXPECT_LT(reached[0]["sim_time"].get<double>(), m["sim_duration"].get<double>());
    // Measured every 250 ms: the folder overshoots by what one interval writes, no more.
    EXPECT_LT(folder_bytes(s.data_dir() / "missions" / id), quota + (256 << 10));

    // The video was closed where the quota stopped it: it plays, and is shorter than the mission.
    Response video = s.get("/missions/" + id + "/video");
    ASSERT_EQ(video.status, 200);
    const fs::path file = s.dir() / "video.mp4";
    std::ofstream(file, std::ios::binary) << video.body;
    const double seconds = ffprobe_duration(file);
    EXPECT_GT(seconds, 0);
    EXPECT_LT(seconds, m["sim_duration"].get<double>() / 8 - 1);
}

TEST(HttpStorageLimits, OverTheTotalQuotaTheOldestFinishedVideoGoesFirstAndAnswers410) {
    ServerProcess s("quota_total");
    const std::string first = submit(s, kVideo);
    ASSERT_EQ(wait_final(s, first)["status"], "succeeded");
    const fs::path first_dir = s.data_dir() / "missions" / first;
    const std::uintmax_t one = folder_bytes(first_dir);
    ASSERT_TRUE(fs::exists(first_dir / "mission.mp4"));
    const std::uintmax_t video_bytes = fs::file_size(first_dir / "mission.mp4");

    // Room for two such missions but half a video: the second one's end puts
    // the total over, and the first one's video going is enough.
    const double quota_mib = static_cast<double>(2 * one - video_bytes / 2) / (1 << 20);
    EXPECT_EQ(s.stop(SIGTERM), 0);
    s.start({"--artifact-quota-total", std::to_string(quota_mib)});
    EXPECT_EQ(s.get("/missions/" + first + "/video").status, 200) << "under the quota nothing is removed";
    const std::string second = submit(s, kVideo);
    ASSERT_EQ(wait_final(s, second)["status"], "succeeded");

    Response gone;
    for (int i = 0; i < 100 && gone.status != 410; ++i) {
        gone = s.get("/missions/" + first + "/video");
        std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
    expect_conforms("GET", "/missions/" + first + "/video", gone);
    ASSERT_EQ(gone.status, 410) << gone.body;
    const json error = gone.json()["error"];
    EXPECT_EQ(error["code"], "artifact_removed");
    EXPECT_NE(error["reason"].get<std::string>().find("total quota"), std::string::npos) << error.dump();
    EXPECT_FALSE(error["removed_at"].get<std::string>().empty());
    EXPECT_FALSE(fs::exists(first_dir / "mission.mp4"));

    // The artifact list says which file went; its own URL is 410 too.
    Response list = s.get("/missions/" + first + "/artifacts");
    expect_conforms("GET", "/missions/" + first + "/artifacts", list);
    int removed = 0;
    const json artifacts = list.json()["artifacts"];
    for (const json& a : artifacts) {
        if (!a.contains("removed_at")) continue;
        ++removed;
        EXPECT_EQ(a["kind"], "video") << "one video was enough to come under the quota";
        Response by_number = s.get(a["url"].get<std::string>());
        expect_conforms("GET", "/missions/" + first + "/artifacts/" + std::to_string(a["n"].get<int>()),
                        by_number);
        EXPECT_EQ(by_number.status, 410);
    }
    EXPECT_EQ(removed, 1) << list.body;

    // The record, its events and plans stay; the newer mission keeps its video.
    EXPECT_EQ(mission(s, first)["status"], "succeeded");
    EXPECT_EQ(events_of_type(events(s, first), "mission_finished").size(), 1u);
    EXPECT_FALSE(s.get("/missions/" + first + "/plans").json()["plans"].empty());
    EXPECT_EQ(s.get("/missions/" + second + "/video").status, 200);
}

TEST(HttpStorageLimits, BeyondMaxMissionsTheOldestFinishedAreDeletedWholeNeverQueuedOrRunning) {
    ServerProcess s("max_missions", {"--max-missions", "2", "--workers", "1", "--allow-planner-command"});
    std::vector<std::string> done;
    for (int i = 0; i < 3; ++i) {
        done.push_back(submit(s, kQuick));
        ASSERT_EQ(wait_final(s, done.back(), 60)["status"], "succeeded");
    }
    // The third's end made three: the first is deleted, rows and folder.
    for (int i = 0; i < 100 && s.get("/missions/" + done[0]).status != 404; ++i)
        std::this_thread::sleep_for(std::chrono::milliseconds(50));
    Response deleted = s.get("/missions/" + done[0]);
    expect_conforms("GET", "/missions/" + done[0], deleted);
    EXPECT_EQ(deleted.status, 404);
    EXPECT_EQ(s.get("/missions/" + done[0] + "/events").status, 404);
    EXPECT_FALSE(fs::exists(s.data_dir() / "missions" / done[0]));
    EXPECT_EQ(s.get("/missions/" + done[1]).status, 200);

    // One running and one queued behind it, one cancelled (an end, so a
    // sweep): of the five only the three finished may go, and they do; the
    // live two stay, though still beyond the limit.
    const std::string running = submit(s, kSlow);
    ASSERT_TRUE(wait_status(s, running, "planning"));
    const std::string queued = submit(s, kQuick);
    const std::string cancelled = submit(s, kQuick);
    ASSERT_EQ(s.post("/missions/" + cancelled + "/cancel", json::object()).status, 202);
    for (int i = 0; i < 100 && s.get("/missions").json()["total"] != 2; ++i)
        std::this_thread::sleep_for(std::chrono::milliseconds(50));
    for (const std::string& id : {done[1], done[2], cancelled})
        EXPECT_EQ(s.get("/missions/" + id).status, 404);
    EXPECT_EQ(mission(s, running)["status"], "planning");
    EXPECT_EQ(mission(s, queued)["status"], "queued");
    EXPECT_EQ(s.get("/missions").json()["total"], 2);

    // Retention by age, at the next start: the mission the stop interrupted
    // finished more than a second before, and goes; the queued one stays and runs.
    EXPECT_EQ(s.stop(SIGTERM), 0);
    std::this_thread::sleep_for(std::chrono::milliseconds(1100));
    s.start({"--retention", "1s", "--workers", "1"});
    for (int i = 0; i < 100 && s.get("/missions/" + running).status != 404; ++i)
        std::this_thread::sleep_for(std::chrono::milliseconds(50));
    EXPECT_EQ(s.get("/missions/" + running).status, 404);
    EXPECT_FALSE(fs::exists(s.data_dir() / "missions" / running));
    EXPECT_EQ(wait_final(s, queued, 60)["status"], "succeeded");
    EXPECT_EQ(s.get("/missions").json()["total"], 1);
}

// A tmpfs of `mib` MiB mounted at `at` for the test's life; mounted() is
// false (with why()) where this machine refuses the mount.
class SmallDisk {
public:
    SmallDisk(const fs::path& at, int mib) : at_(at) {
        fs::create_directories(at_);
        const std::string options = "size=" + std::to_string(mib) + "m";
        if (mount("tmpfs", at_.c_str(), "tmpfs", 0, options.c_str()) == 0)
            mounted_ = true;
        else
            why_ = std::strerror(errno);
    }
    ~SmallDisk() {
        if (mounted_) umount2(at_.c_str(), MNT_DETACH);
        std::error_code ec;
        fs::remove_all(at_, ec);
    }
    bool mounted() const { return mounted_; }
    const std::string& why() const { return why_; }

    // Writes a file that leaves about `leave_mib` MiB free.
    void fill(const std::string& name, int leave_mib) const {
        const std::uintmax_t free = fs::space(at_).available;
        const std::uintmax_t keep = static_cast<std::uintmax_t>(leave_mib) << 20;
        std::ofstream out(at_ / name, std::ios::binary);
        const std::string block(1 << 20, 'x');
        for (std::uintmax_t written = 0; written + keep + block.size() <= free; written += block.size())
            out << block;
    }

private:
    fs::path at_;
    bool mounted_ = false;
    std::string why_;
};

TEST(HttpStorageLimits, ADiskThatFillsWhileAMissionRunsEndsItFailedAndTheStoreStaysWhole) {
    const fs::path at =
        fs::path(PLANSIM_BINARY_DIR) / "test-artifacts/http" / ("small-disk-" + std::to_string(getpid()));
    SmallDisk disk(at, 48);
    if (!disk.mounted()) GTEST_SKIP() << "mount -t tmpfs refused here (" << disk.why() << "): needs root";
    const std::vector<std::string> flags = {
        "--data", (at / "data").string(),   "--min-free-disk", "24", "--disk-floor", "12", "--workers",
        "2",      "--allow-planner-command"};
    ServerProcess s("disk_full", flags);
    const std::string planning = submit(s, kSlow);
    const std::string recording = submit(s, kRecorded);
    ASSERT_TRUE(wait_status(s, planning, "planning"));
    ASSERT_TRUE(wait_status(s, recording, "executing"));

    disk.fill("ballast", 6);  // below the 12 MiB floor: a real statvfs sees it
    for (const std::string& id : {planning, recording}) {
        const json m = wait_final(s, id, 30);
        EXPECT_EQ(m["status"], "failed") << m.dump();
        EXPECT_NE(m["reason"].get<std::string>().find("data disk is full"), std::string::npos) << m.dump();
    }
    Response refused = s.post("/missions", kQuick);
    expect_conforms("POST", "/missions", refused);
    EXPECT_EQ(refused.status, 507);

    // After a restart every record reads back, each final mission with one
    // mission_finished, last; the video closed by the failure still plays.
    EXPECT_EQ(s.stop(SIGKILL), -1);
    fs::remove(at / "ballast");
    s.start();
    for (const std::string& id : {planning, recording}) {
        EXPECT_EQ(mission(s, id)["status"], "failed") << id;
        const json log = events(s, id);
        EXPECT_EQ(events_of_type(log, "mission_finished").size(), 1u) << id;
        ASSERT_FALSE(log.empty());
        EXPECT_EQ(log.back()["type"], "mission_finished") << id;
        EXPECT_EQ(log.back()["data"]["status"], "failed") << id;
    }
    Response video = s.get("/missions/" + recording + "/video");
    ASSERT_EQ(video.status, 200);
    const fs::path file = s.dir() / "video.mp4";
    std::ofstream(file, std::ios::binary) << video.body;
    EXPECT_GT(ffprobe_duration(file), 0);
}

}  // namespace
}  // namespace plansim::http_test
