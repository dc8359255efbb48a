// MissionStore's side of the storage limits, on a real SQLite file: what the
// StorageKeeper may remove or delete (only final missions, in which order),
// the removal marks, deleting a mission whole, and a database from before
// the artifacts had sizes.
#include <sqlite3.h>

#include <gtest/gtest.h>

#include <fstream>
#include <thread>

#include "server/storage_keeper.hpp"
#include "server/store/mission_store.hpp"

namespace plansim::server {
namespace {

namespace fs = std::filesystem;

fs::path fresh_dir(const std::string& test) {
    const fs::path dir = fs::path(PLANSIM_BINARY_DIR) / "test-artifacts/store" / test;
    fs::remove_all(dir);
    return dir;
}

// A file of `bytes` bytes in the mission's folder, recorded as an artifact.
void add_file(MissionStore& store, const std::string& id, const std::string& kind, const fs::path& name,
              std::size_t bytes) {
    const fs::path file = store.artifact_dir(id) / name;
    fs::create_directories(file.parent_path());
    std::ofstream(file, std::ios::binary) << std::string(bytes, 'x');
    store.add_artifact(id, {kind, name, 0});
}

// A finished mission with a video of `video` bytes and a snapshot of `snapshot`.
std::string finished_mission(MissionStore& store, std::size_t video, std::size_t snapshot) {
    const std::string id = store.create("campus", nlohmann::json::object()).id;
    add_file(store, id, "video", "mission.mp4", video);
    add_file(store, id, "snapshot", "snapshots/snapshot_0000.png", snapshot);
    add_file(store, id, "plan", "plan_0.txt", 10);
    store.finish(id, "succeeded", "every goal holds", 1, 0);
    return id;
}

TEST(MissionStoreLimits, OnlyFinishedMissionsAreOfferedOldestFirstAndVideosBeforeSnapshots) {
    MissionStore store(fresh_dir("offered"));
    const std::string a = finished_mission(store, 1000, 100);
    const std::string b = finished_mission(store, 2000, 200);
    const std::string queued = store.create("campus", nlohmann::json::object()).id;
    add_file(store, queued, "video", "mission.mp4", 5000);

    EXPECT_EQ(store.finished_artifact_bytes(), 1000u + 100 + 10 + 2000 + 200 + 10);
    const std::vector<RemovableArtifact> removable = store.removable_artifacts();
    ASSERT_EQ(removable.size(), 4u);  // no plan, nothing of the queued mission
    EXPECT_EQ(removable[0].mission, a);
    EXPECT_EQ(removable[0].path, "mission.mp4");
    EXPECT_EQ(removable[0].bytes, 1000u);
    EXPECT_EQ(removable[1].mission, b);
    EXPECT_EQ(removable[1].path, "mission.mp4");
    EXPECT_EQ(removable[2].mission, a);
    EXPECT_EQ(removable[2].path, "snapshots/snapshot_0000.png");
    EXPECT_EQ(removable[3].mission, b);

    store.mark_artifact_removed(a, removable[0].num, "over the quota");
    const auto artifacts = store.artifacts(a);
    EXPECT_EQ(artifacts[removable[0].num].removed_reason, "over the quota");
    EXPECT_FALSE(artifacts[removable[0].num].removed_at.empty());
    EXPECT_EQ(store.finished_artifact_bytes(), 100u + 10 + 2000 + 200 + 10);
    EXPECT_EQ(store.removable_artifacts().size(), 3u);
}

TEST(MissionStoreLimits, TheKeeperRemovesUntilTheTotalFitsAndDeletesBeyondTheCountWhole) {
    const fs::path dir = fresh_dir("keeper");
    MissionStore store(dir);
    const std::string a = finished_mission(store, 1000, 100);
    const std::string b = finished_mission(store, 2000, 200);
    const std::string running = store.create("campus", nlohmann::json::object()).id;
    store.write_events(
        {{running, {0, 0, wall_time_now(), "status_changed", {{"to", "executing"}}}, "executing"}});

    // 3320 bytes stored, 500 running: removing a's video (1000) is not
    // enough under 2500; b's video is next.
    StorageKeeper(store, {2500, 0, std::chrono::seconds(0)}).sweep(500);
    const auto of_a = store.artifacts(a), of_b = store.artifacts(b);
    EXPECT_FALSE(of_a[0].removed_at.empty());
    EXPECT_FALSE(of_b[0].removed_at.empty());
    EXPECT_TRUE(of_a[1].removed_at.empty()) << "the snapshots stay once the total fits";
    EXPECT_FALSE(fs::exists(store.artifact_dir(a) / "mission.mp4"));
    EXPECT_TRUE(fs::exists(store.artifact_dir(a) / "snapshots/snapshot_0000.png"));

    // Two kept of three: the oldest finished goes whole; the running one never.
    StorageKeeper(store, {0, 2, std::chrono::seconds(0)}).sweep(0);
    EXPECT_FALSE(store.get(a));
    EXPECT_TRUE(store.events(a, -1, 10).empty());
    EXPECT_FALSE(fs::exists(store.artifact_dir(a)));
    EXPECT_TRUE(store.get(b));
    StorageKeeper(store, {0, 1, std::chrono::seconds(0)}).sweep(0);
    EXPECT_FALSE(store.get(b));
    ASSERT_TRUE(store.get(running));
    StorageKeeper(store, {0, 1, std::chrono::seconds(1)}).sweep(0);
    EXPECT_EQ(store.get(running)->status, "executing");
}

TEST(MissionStoreLimits, RetentionDeletesTheMissionsThatFinishedLongerAgo) {
    MissionStore store(fresh_dir("retention"));
    const std::string old = finished_mission(store, 10, 10);
    std::this_thread::sleep_for(std::chrono::milliseconds(1100));
    const std::string recent = finished_mission(store, 10, 10);
    StorageKeeper(store, {0, 0, std::chrono::seconds(1)}).sweep(0);
    EXPECT_FALSE(store.get(old));
    EXPECT_TRUE(store.get(recent));
}

// A database whose artifacts table predates sizes and removal marks gains
// the columns, each artifact measured from its file, so the quota counts it.
TEST(MissionStoreLimits, AnOlderDatabaseGainsTheColumnsWithItsArtifactsMeasured) {
    const fs::path dir = fresh_dir("older");
    fs::create_directories(dir / "missions/m000001");
    std::ofstream(dir / "missions/m000001/mission.mp4", std::ios::binary) << std::string(1234, 'v');
    sqlite3* db = nullptr;
    ASSERT_EQ(sqlite3_open((dir / "plansim.db").c_str(), &db), SQLITE_OK);
    const char* schema = R"sql(
        CREATE TABLE missions (num INTEGER PRIMARY KEY AUTOINCREMENT, id TEXT UNIQUE NOT NULL,
          status TEXT NOT NULL, reason TEXT NOT NULL DEFAULT '', world TEXT NOT NULL, spec TEXT NOT NULL,
          created_at TEXT NOT NULL, started_at TEXT NOT NULL DEFAULT '', finished_at TEXT NOT NULL DEFAULT '',
          sim_duration REAL NOT NULL DEFAULT 0, replans INTEGER NOT NULL DEFAULT 0);
        CREATE TABLE artifacts (mission TEXT NOT NULL REFERENCES missions(id), num INTEGER NOT NULL,
          kind TEXT NOT NULL, path TEXT NOT NULL, sim_time REAL NOT NULL, PRIMARY KEY (mission, num));
        INSERT INTO missions(id, status, world, spec, created_at, finished_at)
          VALUES ('m000001', 'succeeded', 'campus', '{}', '2026-01-01T00:00:00.000Z', '2026-01-01T00:01:00.000Z');
        INSERT INTO artifacts VALUES ('m000001', 0, 'video', 'mission.mp4', 60);)sql";
    ASSERT_EQ(sqlite3_exec(db, schema, nullptr, nullptr, nullptr), SQLITE_OK) << sqlite3_errmsg(db);
    sqlite3_close(db);

    MissionStore store(dir);
    const auto artifacts = store.artifacts("m000001");
    ASSERT_EQ(artifacts.size(), 1u);
    EXPECT_EQ(artifacts[0].bytes, 1234u);
    EXPECT_TRUE(artifacts[0].removed_at.empty());
    EXPECT_EQ(store.finished_artifact_bytes(), 1234u);
    EXPECT_EQ(store.get("m000001")->goals, nlohmann::json::array());
}

}  // namespace
}  // namespace plansim::server
