#include "server/store/mission_store.hpp"

#include <sqlite3.h>

#include <algorithm>
#include <chrono>
#include <ctime>
#include <stdexcept>

#include "server/mission/events.hpp"

namespace plansim::server {

std::string wall_time_now() { return wall_time_at(std::chrono::system_clock::now()); }

std::string wall_time_at(std::chrono::system_clock::time_point at) {
    auto ms = std::chrono::duration_cast<std::chrono::milliseconds>(at.time_since_epoch()) % 1000;
    std::time_t t = std::chrono::system_clock::to_time_t(at);
    std::tm tm{};
    gmtime_r(&t, &tm);
    char buf[40];
    std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%S", &tm);
    char out[48];
    std::snprintf(out, sizeof out, "%s.%03dZ", buf, static_cast<int>(ms.count()));
    return out;
}

bool is_final_status(const std::string& s) {
    const auto status = mission::parse_mission_status(s);
    return status && mission::is_final(*status);
}

// A prepared statement of the store's cache, reset and given back on scope
// exit; bind() takes 1-based positions.
class MissionStore::Statement {
public:
    Statement(const Database& db, const std::string& sql) : db_(db), idle_(db.idle[sql]) {
        if (!idle_.empty()) {
            stmt_ = idle_.back();
            idle_.pop_back();
        } else if (sqlite3_prepare_v2(db, sql.c_str(), -1, &stmt_, nullptr) != SQLITE_OK) {
            fail("prepare");
        }
    }
    ~Statement() {
        sqlite3_reset(stmt_);
        sqlite3_clear_bindings(stmt_);
        idle_.push_back(stmt_);
    }
    Statement(const Statement&) = delete;
    Statement& operator=(const Statement&) = delete;

    Statement& bind(int i, const std::string& s) {
        sqlite3_bind_text(stmt_, i, s.data(), static_cast<int>(s.size()), SQLITE_TRANSIENT);
        return *this;
    }
    Statement& bind(int i, double d) {
        sqlite3_bind_double(stmt_, i, d);
        return *this;
    }
    Statement& bind(int i, std::int64_t v) {
        sqlite3_bind_int64(stmt_, i, v);
        return *this;
    }
    Statement& bind(int i, int v) { return bind(i, static_cast<std::int64_t>(v)); }

    bool step() {
        int rc = sqlite3_step(stmt_);
        if (rc == SQLITE_ROW) return true;
        if (rc != SQLITE_DONE) fail("step");
        return false;
    }
    void run() { step(); }
    // For the next run of the same statement.
    void reset() {
        sqlite3_reset(stmt_);
        sqlite3_clear_bindings(stmt_);
    }

    std::string text(int col) const {
        const unsigned char* s = sqlite3_column_text(stmt_, col);
        return s ? reinterpret_cast<const char*>(s) : "";
    }
    double real(int col) const { return sqlite3_column_double(stmt_, col); }
    std::int64_t integer(int col) const { return sqlite3_column_int64(stmt_, col); }

private:
    [[noreturn]] void fail(const char* what) const {
        throw std::runtime_error(std::string("sqlite ") + what + ": " + sqlite3_errmsg(db_));
    }
    const Database& db_;
    std::vector<sqlite3_stmt*>& idle_;  // stable: an unordered_map's elements do not move
    sqlite3_stmt* stmt_ = nullptr;
};

MissionStore::MissionStore(const std::filesystem::path& data_dir) : data_dir_(data_dir) {
    std::filesystem::create_directories(data_dir_ / "missions");
    std::filesystem::path file = data_dir_ / "plansim.db";
    if (sqlite3_open(file.c_str(), &db_.handle) != SQLITE_OK) {
        std::string msg = db_ ? sqlite3_errmsg(db_) : "out of memory";
        sqlite3_close(db_);
        throw std::runtime_error(file.string() + ": " + msg);
    }
    sqlite3_busy_timeout(db_, 5000);
    exec("PRAGMA journal_mode=WAL");
    exec("PRAGMA synchronous=NORMAL");
    exec("PRAGMA foreign_keys=ON");
    exec(R"(CREATE TABLE IF NOT EXISTS missions (
              num INTEGER PRIMARY KEY AUTOINCREMENT,
              id TEXT UNIQUE NOT NULL,
              status TEXT NOT NULL, reason TEXT NOT NULL DEFAULT '',
              world TEXT NOT NULL, spec TEXT NOT NULL,
              created_at TEXT NOT NULL, started_at TEXT NOT NULL DEFAULT '',
              finished_at TEXT NOT NULL DEFAULT '',
              sim_duration REAL NOT NULL DEFAULT 0, replans INTEGER NOT NULL DEFAULT 0,
              goals TEXT NOT NULL DEFAULT '[]');
            CREATE INDEX IF NOT EXISTS missions_status ON missions(status);
            CREATE TABLE IF NOT EXISTS events (
              mission TEXT NOT NULL REFERENCES missions(id), seq INTEGER NOT NULL,
              sim_time REAL NOT NULL, wall_time TEXT NOT NULL, type TEXT NOT NULL,
              data TEXT NOT NULL, PRIMARY KEY (mission, seq));
            CREATE TABLE IF NOT EXISTS plans (
              mission TEXT NOT NULL REFERENCES missions(id), idx INTEGER NOT NULL,
              data TEXT NOT NULL, PRIMARY KEY (mission, idx));
            CREATE TABLE IF NOT EXISTS artifacts (
              mission TEXT NOT NULL REFERENCES missions(id), num INTEGER NOT NULL,
              kind TEXT NOT NULL, path TEXT NOT NULL, sim_time REAL NOT NULL,
              PRIMARY KEY (mission, num));
            CREATE TABLE IF NOT EXISTS campaigns (
              num INTEGER PRIMARY KEY AUTOINCREMENT, id TEXT UNIQUE NOT NULL,
              status TEXT NOT NULL, name TEXT NOT NULL, spec TEXT NOT NULL,
              created_at TEXT NOT NULL, finished_at TEXT NOT NULL DEFAULT '');
            CREATE TABLE IF NOT EXISTS campaign_missions (
              campaign TEXT NOT NULL REFERENCES campaigns(id), idx INTEGER NOT NULL,
              key TEXT NOT NULL, planned TEXT NOT NULL, mission TEXT NOT NULL DEFAULT '',
              record TEXT NOT NULL DEFAULT '',
              PRIMARY KEY (campaign, idx));
            CREATE INDEX IF NOT EXISTS campaign_missions_mission ON campaign_missions(mission);)");
    add_column("missions", "goals", "TEXT NOT NULL DEFAULT '[]'");
    if (add_column("artifacts", "bytes", "INTEGER NOT NULL DEFAULT 0")) measure_artifacts();
    add_column("artifacts", "removed_at", "TEXT NOT NULL DEFAULT ''");
    add_column("artifacts", "removed_reason", "TEXT NOT NULL DEFAULT ''");
    Statement last(db_, "SELECT COALESCE(MAX(num), 0) FROM missions");
    last.step();
    last_num_ = last.integer(0);
    Statement last_campaign(db_, "SELECT COALESCE(MAX(num), 0) FROM campaigns");
    last_campaign.step();
    last_campaign_ = last_campaign.integer(0);
}

MissionStore::~MissionStore() {
    for (auto& [sql, statements] : db_.idle)
        for (sqlite3_stmt* s : statements) sqlite3_finalize(s);
    sqlite3_close(db_);
}

bool MissionStore::add_column(const char* table, const char* column, const char* declaration) {
    Statement columns(db_, "SELECT COUNT(*) FROM pragma_table_info(?) WHERE name = ?");
    columns.bind(1, std::string(table)).bind(2, std::string(column));
    columns.step();
    if (columns.integer(0) > 0) return false;
    exec(("ALTER TABLE " + std::string(table) + " ADD COLUMN " + column + " " + declaration).c_str());
    return true;
}

// The artifacts recorded before their sizes were: measured once, so that the
// total quota counts them too.
void MissionStore::measure_artifacts() {
    struct Row {
        std::string mission;
        std::int64_t num;
        std::int64_t bytes;
    };
    std::vector<Row> rows;
    {
        Statement q(db_, "SELECT mission, num, path FROM artifacts");
        while (q.step()) {
            std::error_code ec;
            const std::uintmax_t bytes = std::filesystem::file_size(artifact_dir(q.text(0)) / q.text(2), ec);
            rows.push_back({q.text(0), q.integer(1), ec ? 0 : static_cast<std::int64_t>(bytes)});
        }
    }
    exec("BEGIN IMMEDIATE");
    try {
        Statement update(db_, "UPDATE artifacts SET bytes = ? WHERE mission = ? AND num = ?");
        for (const Row& r : rows) {
            update.bind(1, r.bytes).bind(2, r.mission).bind(3, r.num).run();
            update.reset();
        }
        exec("COMMIT");
    } catch (...) {
        roll_back();
        throw;
    }
}

// After a failed statement: SQLite itself rolls back on some errors (a full
// disk, SQLITE_FULL), and a ROLLBACK then would throw over the real error.
void MissionStore::roll_back() const {
    if (!sqlite3_get_autocommit(db_)) exec("ROLLBACK");
}

void MissionStore::exec(const char* sql) const {
    char* err = nullptr;
    if (sqlite3_exec(db_, sql, nullptr, nullptr, &err) != SQLITE_OK) {
        std::string msg = err ? err : "unknown error";
        sqlite3_free(err);
        throw std::runtime_error((data_dir_ / "plansim.db").string() + ": " + msg);
    }
}

MissionRecord MissionStore::create(const std::string& world, const nlohmann::json& spec) {
    std::lock_guard lock(mutex_);
    MissionRecord r;
    r.status = "queued";
    r.world = world;
    r.spec = spec;
    r.created_at = wall_time_now();
    // Every insert goes through this connection, under this lock: the counter
    // is the table's, without asking it (one statement, one commit).
    const std::int64_t num = ++last_num_;
    char id[32];
    std::snprintf(id, sizeof id, "m%06lld", static_cast<long long>(num));
    r.id = id;
    Statement(db_,
              "INSERT INTO missions(num, id, status, world, spec, created_at) "
              "VALUES (?, ?, 'queued', ?, ?, ?)")
        .bind(1, num)
        .bind(2, r.id)
        .bind(3, world)
        .bind(4, spec.dump())
        .bind(5, r.created_at)
        .run();
    return r;
}

void MissionStore::discard(const std::string& id) {
    std::lock_guard lock(mutex_);
    Statement(db_, "DELETE FROM missions WHERE id = ?").bind(1, id).run();
    std::error_code ec;
    std::filesystem::remove_all(data_dir_ / "missions" / id, ec);
}

void MissionStore::finish(const std::string& id, const std::string& status, const std::string& reason,
                          double sim_duration, int replans, const nlohmann::json& goals) {
    std::lock_guard lock(mutex_);
    Statement(db_,
              "UPDATE missions SET status = ?, reason = ?, finished_at = ?, "
              "sim_duration = ?, replans = ?, goals = ? WHERE id = ?")
        .bind(1, status)
        .bind(2, reason)
        .bind(3, wall_time_now())
        .bind(4, sim_duration)
        .bind(5, replans)
        .bind(6, goals.dump())
        .bind(7, id)
        .run();
    close_event_log(id, {{"status", status},
                         {"reason", reason},
                         {"sim_duration", sim_duration},
                         {"replans", replans},
                         {"goals", goals}});
}

// Every final mission's log ends with one mission_finished: the loop writes
// it for a mission that ran to its end; one cancelled before it started, or
// stopped by a killed server, gets it here, after its last event.
void MissionStore::close_event_log(const std::string& id, const nlohmann::json& data) {
    Statement(db_,
              "INSERT INTO events(mission, seq, sim_time, wall_time, type, data) "
              "SELECT ?, COALESCE(last_seq, -1) + 1, COALESCE(last_time, 0), ?, 'mission_finished', ? "
              "FROM (SELECT MAX(seq) AS last_seq, MAX(sim_time) AS last_time FROM events WHERE mission = ?) "
              "WHERE NOT EXISTS (SELECT 1 FROM events WHERE mission = ? AND type = 'mission_finished')")
        .bind(1, id)
        .bind(2, wall_time_now())
        .bind(3, data.dump())
        .bind(4, id)
        .bind(5, id)
        .run();
}

void MissionStore::write_events(const std::vector<EventWrite>& writes) {
    std::lock_guard lock(mutex_);
    exec("BEGIN IMMEDIATE");
    try {
        Statement insert(db_,
                         "INSERT OR REPLACE INTO events(mission, seq, sim_time, wall_time, type, data) "
                         "VALUES (?, ?, ?, ?, ?, ?)");
        Statement status(db_,
                         "UPDATE missions SET status = ?, started_at = CASE "
                         "WHEN started_at = '' AND ? <> 'queued' THEN ? ELSE started_at END WHERE id = ?");
        for (const auto& w : writes) {
            const auto& e = w.event;
            insert.bind(1, w.mission)
                .bind(2, e.seq)
                .bind(3, e.sim_time)
                .bind(4, e.wall_time)
                .bind(5, e.type)
                .bind(6, e.data.dump())
                .run();
            insert.reset();
            if (w.status) {
                status.bind(1, *w.status).bind(2, *w.status).bind(3, e.wall_time).bind(4, w.mission).run();
                status.reset();
            }
        }
        exec("COMMIT");
    } catch (...) {
        roll_back();
        throw;
    }
}

void MissionStore::add_plan(const std::string& id, const nlohmann::json& plan) {
    std::lock_guard lock(mutex_);
    Statement(db_,
              "INSERT INTO plans(mission, idx, data) VALUES "
              "(?, (SELECT COUNT(*) FROM plans WHERE mission = ?), ?)")
        .bind(1, id)
        .bind(2, id)
        .bind(3, plan.dump())
        .run();
}

void MissionStore::add_artifact(const std::string& id, const ArtifactRecord& a) {
    std::error_code ec;
    const std::uintmax_t bytes = std::filesystem::file_size(artifact_dir(id) / a.path, ec);
    std::lock_guard lock(mutex_);
    Statement(db_,
              "INSERT INTO artifacts(mission, num, kind, path, sim_time, bytes) VALUES "
              "(?, (SELECT COUNT(*) FROM artifacts WHERE mission = ?), ?, ?, ?, ?)")
        .bind(1, id)
        .bind(2, id)
        .bind(3, a.kind)
        .bind(4, a.path.generic_string())
        .bind(5, a.sim_time)
        .bind(6, static_cast<std::int64_t>(ec ? 0 : bytes))
        .run();
}

namespace {

constexpr const char* kMissionColumns =
    "id, status, reason, world, spec, created_at, started_at, finished_at, sim_duration, replans, goals";

// "'succeeded', 'failed', ...": the statuses `pick` takes, for an SQL IN list.
template <class Pick>
std::string statuses_sql(Pick pick) {
    std::string out;
    for (mission::MissionStatus s : mission::kMissionStatuses)
        if (pick(s)) out += std::string(out.empty() ? "'" : ", '") + std::string(to_string(s)) + "'";
    return out;
}

const std::string& final_statuses_sql() {
    static const std::string list =
        statuses_sql([](mission::MissionStatus s) { return mission::is_final(s); });
    return list;
}

}  // namespace

MissionRecord MissionStore::record_of(Statement& q) {
    return {q.text(0),
            q.text(1),
            q.text(2),
            q.text(3),
            nlohmann::json::parse(q.text(4)),
            q.text(5),
            q.text(6),
            q.text(7),
            q.real(8),
            static_cast<int>(q.integer(9)),
            nlohmann::json::parse(q.text(10))};
}

std::optional<MissionRecord> MissionStore::get(const std::string& id) const {
    std::lock_guard lock(mutex_);
    Statement q(db_, (std::string("SELECT ") + kMissionColumns + " FROM missions WHERE id = ?").c_str());
    q.bind(1, id);
    if (!q.step()) return std::nullopt;
    return record_of(q);
}

std::vector<MissionRecord> MissionStore::list(const MissionFilter& f, std::int64_t& total) const {
    std::lock_guard lock(mutex_);
    // Empty filters match everything: (? = '' OR column = ?).
    const std::string where =
        " FROM missions WHERE (? = '' OR status = ?) AND (? = '' OR world = ?) AND (? = '' OR id IN "
        "(SELECT mission FROM campaign_missions WHERE campaign = ?))";
    auto bind_filters = [&](Statement& s) {
        s.bind(1, f.status.value_or("")).bind(2, f.status.value_or(""));
        s.bind(3, f.world.value_or("")).bind(4, f.world.value_or(""));
        s.bind(5, f.campaign.value_or("")).bind(6, f.campaign.value_or(""));
    };
    Statement count(db_, ("SELECT COUNT(*)" + where).c_str());
    bind_filters(count);
    count.step();
    total = count.integer(0);
    Statement q(
        db_,
        (std::string("SELECT ") + kMissionColumns + where + " ORDER BY num DESC LIMIT ? OFFSET ?").c_str());
    bind_filters(q);
    q.bind(7, f.limit).bind(8, f.offset);
    std::vector<MissionRecord> out;
    while (q.step()) out.push_back(record_of(q));
    return out;
}

std::vector<StoredEvent> MissionStore::events(const std::string& id, std::int64_t after_seq,
                                              std::int64_t limit) const {
    std::lock_guard lock(mutex_);
    Statement q(db_,
                "SELECT seq, sim_time, wall_time, type, data FROM events "
                "WHERE mission = ? AND seq > ? ORDER BY seq LIMIT ?");
    q.bind(1, id).bind(2, after_seq).bind(3, limit);
    std::vector<StoredEvent> out;
    while (q.step())
        out.push_back({q.integer(0), q.real(1), q.text(2), q.text(3), nlohmann::json::parse(q.text(4))});
    return out;
}

std::vector<StoredEvent> MissionStore::events_of_type(const std::string& id, const std::string& type) const {
    std::lock_guard lock(mutex_);
    Statement q(db_,
                "SELECT seq, sim_time, wall_time, type, data FROM events WHERE mission = ? AND type = ? "
                "ORDER BY seq");
    q.bind(1, id).bind(2, type);
    std::vector<StoredEvent> out;
    while (q.step())
        out.push_back({q.integer(0), q.real(1), q.text(2), q.text(3), nlohmann::json::parse(q.text(4))});
    return out;
}

CampaignRecord MissionStore::create_campaign(
    const std::string& name, const nlohmann::json& spec,
    const std::vector<std::pair<std::string, nlohmann::json>>& planned, const std::string& status,
    const std::vector<nlohmann::json>& records) {
    std::lock_guard lock(mutex_);
    CampaignRecord r{"", status, name, wall_time_now(), status == "running" ? "" : wall_time_now(), spec};
    const std::int64_t num = ++last_campaign_;
    char id[32];
    std::snprintf(id, sizeof id, "c%06lld", static_cast<long long>(num));
    r.id = id;
    exec("BEGIN IMMEDIATE");
    try {
        Statement(db_,
                  "INSERT INTO campaigns(num, id, status, name, spec, created_at, finished_at) "
                  "VALUES (?, ?, ?, ?, ?, ?, ?)")
            .bind(1, num)
            .bind(2, r.id)
            .bind(3, r.status)
            .bind(4, name)
            .bind(5, spec.dump())
            .bind(6, r.created_at)
            .bind(7, r.finished_at)
            .run();
        Statement insert(
            db_, "INSERT INTO campaign_missions(campaign, idx, key, planned, record) VALUES (?, ?, ?, ?, ?)");
        for (std::size_t i = 0; i < planned.size(); ++i) {
            insert.bind(1, r.id)
                .bind(2, static_cast<std::int64_t>(i))
                .bind(3, planned[i].first)
                .bind(4, planned[i].second.dump())
                .bind(5, i < records.size() && !records[i].is_null() ? records[i].dump() : std::string())
                .run();
            insert.reset();
        }
        exec("COMMIT");
    } catch (...) {
        roll_back();
        throw;
    }
    return r;
}

CampaignRecord MissionStore::campaign_of(Statement& q) {
    return {q.text(0), q.text(1), q.text(2), q.text(4), q.text(5), nlohmann::json::parse(q.text(3))};
}

std::optional<CampaignRecord> MissionStore::campaign(const std::string& id) const {
    std::lock_guard lock(mutex_);
    Statement q(db_, "SELECT id, status, name, spec, created_at, finished_at FROM campaigns WHERE id = ?");
    q.bind(1, id);
    if (!q.step()) return std::nullopt;
    return campaign_of(q);
}

std::vector<CampaignRecord> MissionStore::campaigns() const {
    std::lock_guard lock(mutex_);
    Statement q(db_,
                "SELECT id, status, name, spec, created_at, finished_at FROM campaigns ORDER BY num DESC");
    std::vector<CampaignRecord> out;
    while (q.step()) out.push_back(campaign_of(q));
    return out;
}

void MissionStore::set_campaign_status(const std::string& id, const std::string& status) {
    std::lock_guard lock(mutex_);
    Statement(db_, "UPDATE campaigns SET status = ?, finished_at = ? WHERE id = ?")
        .bind(1, status)
        .bind(2, status == "running" ? std::string() : wall_time_now())
        .bind(3, id)
        .run();
}

std::vector<CampaignMission> MissionStore::campaign_missions(const std::string& id) const {
    std::lock_guard lock(mutex_);
    Statement q(
        db_,
        "SELECT c.key, c.planned, c.mission, COALESCE(m.status, ''), c.record FROM campaign_missions c "
        "LEFT JOIN missions m ON m.id = c.mission WHERE c.campaign = ? ORDER BY c.idx");
    q.bind(1, id);
    std::vector<CampaignMission> out;
    while (q.step())
        out.push_back({q.text(0), nlohmann::json::parse(q.text(1)), q.text(2), q.text(3),
                       q.text(4).empty() ? nlohmann::json() : nlohmann::json::parse(q.text(4))});
    return out;
}

void MissionStore::assign_campaign_mission(const std::string& campaign, const std::string& key,
                                           const std::string& mission) {
    std::lock_guard lock(mutex_);
    Statement(db_, "UPDATE campaign_missions SET mission = ? WHERE campaign = ? AND key = ?")
        .bind(1, mission)
        .bind(2, campaign)
        .bind(3, key)
        .run();
}

std::vector<nlohmann::json> MissionStore::plans(const std::string& id) const {
    std::lock_guard lock(mutex_);
    Statement q(db_, "SELECT data FROM plans WHERE mission = ? ORDER BY idx");
    q.bind(1, id);
    std::vector<nlohmann::json> out;
    while (q.step()) out.push_back(nlohmann::json::parse(q.text(0)));
    return out;
}

std::vector<ArtifactRecord> MissionStore::artifacts(const std::string& id) const {
    std::lock_guard lock(mutex_);
    Statement q(db_,
                "SELECT kind, path, sim_time, bytes, removed_at, removed_reason FROM artifacts "
                "WHERE mission = ? ORDER BY num");
    q.bind(1, id);
    std::vector<ArtifactRecord> out;
    while (q.step())
        out.push_back({q.text(0), q.text(1), q.real(2), static_cast<std::uint64_t>(q.integer(3)), q.text(4),
                       q.text(5)});
    return out;
}

std::uint64_t MissionStore::finished_artifact_bytes() const {
    std::lock_guard lock(mutex_);
    Statement q(db_, ("SELECT COALESCE(SUM(a.bytes), 0) FROM artifacts a JOIN missions m ON m.id = a.mission "
                      "WHERE a.removed_at = '' AND m.status IN (" +
                      final_statuses_sql() + ")")
                         .c_str());
    q.step();
    return static_cast<std::uint64_t>(q.integer(0));
}

std::vector<RemovableArtifact> MissionStore::removable_artifacts() const {
    std::lock_guard lock(mutex_);
    Statement q(db_, ("SELECT a.mission, a.num, a.path, a.bytes FROM artifacts a "
                      "JOIN missions m ON m.id = a.mission WHERE a.removed_at = '' "
                      "AND a.kind IN ('video', 'snapshot', 'audio') AND m.status IN (" +
                      final_statuses_sql() + ") ORDER BY a.kind <> 'video', m.finished_at, m.num, a.num")
                         .c_str());
    std::vector<RemovableArtifact> out;
    while (q.step())
        out.push_back({q.text(0), q.integer(1), q.text(2), static_cast<std::uint64_t>(q.integer(3))});
    return out;
}

void MissionStore::mark_artifact_removed(const std::string& id, std::int64_t num, const std::string& reason) {
    std::lock_guard lock(mutex_);
    Statement(db_, "UPDATE artifacts SET removed_at = ?, removed_reason = ? WHERE mission = ? AND num = ?")
        .bind(1, wall_time_now())
        .bind(2, reason)
        .bind(3, id)
        .bind(4, num)
        .run();
}

std::vector<std::string> MissionStore::expired_missions(std::int64_t keep,
                                                        const std::string& finished_before) const {
    std::lock_guard lock(mutex_);
    Statement count(db_, "SELECT COUNT(*) FROM missions");
    count.step();
    const std::int64_t excess = keep > 0 ? std::max<std::int64_t>(0, count.integer(0) - keep) : 0;
    const std::string final_in = "status IN (" + final_statuses_sql() + ")";
    Statement q(
        db_, ("SELECT id FROM missions WHERE " + final_in + " AND (num IN (SELECT num FROM missions WHERE " +
              final_in + " ORDER BY num LIMIT ?) OR (? <> '' AND finished_at < ?)) ORDER BY num")
                 .c_str());
    q.bind(1, excess).bind(2, finished_before).bind(3, finished_before);
    std::vector<std::string> out;
    while (q.step()) out.push_back(q.text(0));
    return out;
}

void MissionStore::remove_mission(const std::string& id) {
    {
        std::lock_guard lock(mutex_);
        exec("BEGIN IMMEDIATE");
        try {
            for (const char* sql :
                 {"DELETE FROM events WHERE mission = ?", "DELETE FROM plans WHERE mission = ?",
                  "DELETE FROM artifacts WHERE mission = ?", "DELETE FROM missions WHERE id = ?"})
                Statement(db_, sql).bind(1, id).run();
            exec("COMMIT");
        } catch (...) {
            roll_back();
            throw;
        }
    }
    // The rows first: a folder left by a crash here is only disk, never a
    // mission whose files are gone.
    std::error_code ec;
    std::filesystem::remove_all(artifact_dir(id), ec);
}

int MissionStore::mark_unfinished_interrupted() {
    // Started and not final: planning, executing, replanning.
    const std::string started = statuses_sql([](mission::MissionStatus s) {
        return s != mission::MissionStatus::queued && !mission::is_final(s);
    });
    std::lock_guard lock(mutex_);
    std::vector<std::string> ids;
    Statement left(db_, ("SELECT id FROM missions WHERE status IN (" + started + ")").c_str());
    while (left.step()) ids.push_back(left.text(0));
    const std::string reason = "the server stopped before the mission finished";
    for (const std::string& id : ids) {
        Statement(db_, "UPDATE missions SET status = 'interrupted', reason = ?, finished_at = ? WHERE id = ?")
            .bind(1, reason)
            .bind(2, wall_time_now())
            .bind(3, id)
            .run();
        close_event_log(id, {{"status", "interrupted"}, {"reason", reason}});
    }
    return static_cast<int>(ids.size());
}

std::vector<MissionRecord> MissionStore::queued() const {
    std::lock_guard lock(mutex_);
    Statement q(db_, (std::string("SELECT ") + kMissionColumns +
                      " FROM missions WHERE status = 'queued' ORDER BY num")
                         .c_str());
    std::vector<MissionRecord> out;
    while (q.step()) out.push_back(record_of(q));
    return out;
}

std::filesystem::path MissionStore::artifact_dir(const std::string& id) const {
    return data_dir_ / "missions" / id;
}

}  // namespace plansim::server
