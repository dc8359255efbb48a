// The durable record of every mission: SQLite in WAL mode at
// <data>/plansim.db (missions, their events, plans and artifacts), with the
// artifact files themselves under <data>/missions/<id>/. Each write is its own
// committed transaction before the call returns, so what the server has
// answered survives a SIGKILL (WAL with synchronous=NORMAL loses nothing on a
// process crash, only possibly on power loss).
//
// Thread-safe: one connection behind a mutex.
#pragma once

#include <chrono>
#include <cstdint>
#include <filesystem>
#include <mutex>
#include <optional>
#include <string>
#include <unordered_map>
#include <vector>

#include <nlohmann/json.hpp>

struct sqlite3;
struct sqlite3_stmt;

namespace plansim::server {

struct MissionRecord {
    std::string id;
    std::string status;  // queued, planning, executing, replanning, succeeded, partially_succeeded, failed,
                         // cancelled, interrupted
    std::string reason;
    std::string world;
    nlohmann::json spec;
    std::string created_at, started_at, finished_at;  // ISO-8601 UTC; empty until then
    double sim_duration = 0;
    int replans = 0;
    nlohmann::json goals = nlohmann::json::array();  // [{goal, status, reason, achieved_at, attempts}]
};

struct StoredEvent {
    std::int64_t seq = 0;
    double sim_time = 0;
    std::string wall_time;
    std::string type;
    nlohmann::json data;
};

// One event of a mission to store, and the status it moves the mission to, if any.
struct EventWrite {
    std::string mission;
    StoredEvent event;
    std::optional<std::string> status;
};

struct ArtifactRecord {
    std::string kind;            // video, snapshot, audio, problem, plan, transcript
    std::filesystem::path path;  // relative to the mission's artifact folder
    double sim_time = 0;
    std::uint64_t bytes = 0;  // the file's size when it was recorded
    // Set when the file was deleted to keep the artifacts under the server's
    // total quota: the record stays, so the API can say 410 and why.
    std::string removed_at{}, removed_reason{};
};

// A stored artifact file that may be removed to bring the total under its
// quota: of a finished mission, not removed yet.
struct RemovableArtifact {
    std::string mission;
    std::int64_t num = 0;  // its index among the mission's artifacts
    std::filesystem::path path;
    std::uint64_t bytes = 0;
};

// A campaign (server/campaign/campaign_spec.hpp) the server runs: its spec,
// and its missions as planned, each with the server mission that runs it.
struct CampaignRecord {
    std::string id;      // "c" and a number
    std::string status;  // running, finished, cancelled, imported
    std::string name, created_at, finished_at;
    nlohmann::json spec;
};
struct CampaignMission {
    std::string key;         // the planned mission's id within the campaign ("v0-s17")
    nlohmann::json planned;  // campaign::to_json(PlannedMission)
    std::string mission;     // the server mission running it; empty until submitted
    std::string status;      // that mission's status; empty until submitted
    nlohmann::json record;   // an imported campaign's: the mission's record.json; null otherwise
};

struct MissionFilter {
    std::optional<std::string> status, world, campaign;
    std::int64_t limit = 50, offset = 0;
};

class MissionStore {
public:
    // Creates the folder and the schema when they are missing; throws
    // std::runtime_error naming the file when the database cannot be opened.
    explicit MissionStore(const std::filesystem::path& data_dir);
    ~MissionStore();
    MissionStore(const MissionStore&) = delete;
    MissionStore& operator=(const MissionStore&) = delete;

    // A new mission, queued; returns its id ("m" and a number).
    MissionRecord create(const std::string& world, const nlohmann::json& spec);
    // Forgets a mission whose submission failed after create() (never answered).
    void discard(const std::string& id);
    void finish(const std::string& id, const std::string& status, const std::string& reason,
                double sim_duration, int replans, const nlohmann::json& goals = nlohmann::json::array());
    // Events (and the status changes they make) in one transaction.
    void write_events(const std::vector<EventWrite>& writes);
    void add_plan(const std::string& id, const nlohmann::json& plan);
    void add_artifact(const std::string& id, const ArtifactRecord& artifact);

    std::optional<MissionRecord> get(const std::string& id) const;
    // Newest first; `total` is the count before limit/offset.
    std::vector<MissionRecord> list(const MissionFilter& filter, std::int64_t& total) const;
    std::vector<StoredEvent> events(const std::string& id, std::int64_t after_seq, std::int64_t limit) const;
    std::vector<nlohmann::json> plans(const std::string& id) const;
    std::vector<ArtifactRecord> artifacts(const std::string& id) const;

    // Storage limits (MissionManager's housekeeping). Only final missions are
    // counted here or touched: queued and running ones are never removed.
    // The bytes of the finished missions' artifacts not removed.
    std::uint64_t finished_artifact_bytes() const;
    // Videos first, then snapshots and audio; within each, the missions that
    // finished first. Plans, problems and transcripts are small and stay.
    std::vector<RemovableArtifact> removable_artifacts() const;
    void mark_artifact_removed(const std::string& id, std::int64_t num, const std::string& reason);
    // Final missions, oldest first: those beyond the newest `keep` of all
    // missions, or that finished before `finished_before` (ISO-8601 UTC; empty: no age limit).
    std::vector<std::string> expired_missions(std::int64_t keep, const std::string& finished_before) const;
    // The mission's rows (events, plans, artifacts) and its artifact folder.
    void remove_mission(const std::string& id);

    // At start: every mission a previous process left running becomes
    // interrupted; returns how many. Queued ones stay queued (queued()), to run now.
    int mark_unfinished_interrupted();
    std::vector<MissionRecord> queued() const;  // oldest first

    // The events of one type of a mission, in order (a report's re-plan causes).
    std::vector<StoredEvent> events_of_type(const std::string& id, const std::string& type) const;

    // Campaigns: the record and its planned missions in one transaction.
    // `records`: an imported campaign's, by planned mission (null: not finished); empty otherwise.
    CampaignRecord create_campaign(const std::string& name, const nlohmann::json& spec,
                                   const std::vector<std::pair<std::string, nlohmann::json>>& planned,
                                   const std::string& status = "running",
                                   const std::vector<nlohmann::json>& records = {});
    std::optional<CampaignRecord> campaign(const std::string& id) const;
    std::vector<CampaignRecord> campaigns() const;  // newest first
    void set_campaign_status(const std::string& id, const std::string& status);
    std::vector<CampaignMission> campaign_missions(const std::string& id) const;
    // `mission` empty: the planned mission is to be submitted (again).
    void assign_campaign_mission(const std::string& campaign, const std::string& key,
                                 const std::string& mission);

    std::filesystem::path artifact_dir(const std::string& id) const;
    const std::filesystem::path& data_dir() const { return data_dir_; }

private:
    class Statement;
    // The connection and its prepared statements: each SQL text is prepared
    // once and reset after each use (preparing was a fifth of the time of a
    // GET /missions/{id}). Used under mutex_ only.
    struct Database {
        sqlite3* handle = nullptr;
        operator sqlite3*() const { return handle; }
        // Idle statements by their SQL: a Statement takes one and gives it back.
        mutable std::unordered_map<std::string, std::vector<sqlite3_stmt*>> idle;
    };
    void exec(const char* sql) const;
    void roll_back() const;
    // A database made by an older version gains the columns added since;
    // returns whether the column is new.
    bool add_column(const char* table, const char* column, const char* declaration);
    void measure_artifacts();
    void close_event_log(const std::string& id, const nlohmann::json& data);
    static MissionRecord record_of(Statement& row);
    static CampaignRecord campaign_of(Statement& row);

    std::filesystem::path data_dir_;
    Database db_;
    mutable std::mutex mutex_;   // guards db_ and last_num_
    std::int64_t last_num_ = 0;  // the highest mission number given
    std::int64_t last_campaign_ = 0;
};

// Now, as ISO-8601 UTC with milliseconds: "2026-12-12T15:04:05.123Z".
std::string wall_time_now();
std::string wall_time_at(std::chrono::system_clock::time_point t);

bool is_final_status(const std::string& status);

}  // namespace plansim::server
