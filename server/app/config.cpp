#include "server/app/config.hpp"

#include <algorithm>
#include <thread>

#include <CLI/CLI.hpp>

#include "server/app/worlds_dir.hpp"

namespace plansim::server {
namespace {

// "30d", "12h", "90m", "45s"; a bare number is days. Throws std::invalid_argument.
std::chrono::seconds parse_age(const std::string& text) {
    std::size_t used = 0;
    const double n = std::stod(text, &used);
    const std::string unit = text.substr(used);
    const double seconds_per = unit == "s" ? 1 : unit == "m" ? 60 : unit == "h" ? 3600 : 86400;
    if (n < 0 || (!unit.empty() && unit != "s" && unit != "m" && unit != "h" && unit != "d"))
        throw std::invalid_argument(text);
    return std::chrono::seconds(static_cast<std::int64_t>(n * seconds_per));
}

std::uint64_t mib(double m) { return static_cast<std::uint64_t>(m * (1 << 20)); }

}  // namespace

ManagerOptions manager_options(const ServerConfig& c) {
    ManagerOptions o;
    o.workers = c.workers;
    o.queue_capacity = c.queue_capacity;
    o.max_planner_time_s = c.api.planning.max_time_limit_s;
    o.allow_planner_command = c.allow_planner_command;
    o.min_free_disk_bytes = c.min_free_disk_mb << 20;
    o.max_events_per_mission = c.max_events;
    o.disk_floor_bytes = c.disk_floor_mb << 20;
    o.artifact_quota_mission_bytes = mib(c.artifact_quota_mission_mb);
    o.storage = {mib(c.artifact_quota_total_mb), c.max_missions, c.retention};
    return o;
}

ServerConfig parse_config(int argc, char** argv) {
    ServerConfig c;
    CLI::App app{"plansim-server: plan, simulate and record robot missions over HTTP"};
    auto& a = c.api;
    app.add_option("--host", a.host, "address to bind (a non-loopback one needs --token)")
        ->envname("PLANSIM_HOST")
        ->capture_default_str();
    app.add_option("--port", a.port, "port to bind; 0 picks a free one")
        ->envname("PLANSIM_PORT")
        ->check(CLI::Range(0, 65535))
        ->capture_default_str();
    app.add_option("--data", c.data_dir, "folder of the database and the mission artifacts")
        ->envname("PLANSIM_DATA")
        ->capture_default_str();
    app.add_option("--workers", c.workers, "missions run at once (0: one per core)")
        ->envname("PLANSIM_WORKERS")
        ->capture_default_str();
    app.add_option("--token", a.token, "bearer token every request but /health must carry")
        ->envname("PLANSIM_TOKEN");
    app.add_option("--worlds", c.worlds_dirs, "a folder of worlds (<name>/world.json); repeatable")
        ->envname("PLANSIM_WORLDS");
    app.add_option("--queue", c.queue_capacity, "missions that may wait; beyond, 503")
        ->envname("PLANSIM_QUEUE")
        ->check(CLI::Range(1, 100000))
        ->capture_default_str();
    app.add_option("--min-free-disk", c.min_free_disk_mb,
                   "MiB the data disk must have free for a new mission (507 below)")
        ->envname("PLANSIM_MIN_FREE_DISK")
        ->capture_default_str();
    app.add_option("--max-events", c.max_events, "events a mission may log; beyond, it ends failed")
        ->envname("PLANSIM_MAX_EVENTS")
        ->check(CLI::Range(100ul, 100000000ul))
        ->capture_default_str();
    CLI::Option* disk_floor =
        app.add_option("--disk-floor", c.disk_floor_mb,
                       "MiB free below which running missions end failed (at most --min-free-disk)")
            ->envname("PLANSIM_DISK_FLOOR")
            ->capture_default_str();
    app.add_option("--artifact-quota-mission", c.artifact_quota_mission_mb,
                   "MiB of artifacts a mission may write; beyond, it writes no more (0: no limit)")
        ->envname("PLANSIM_ARTIFACT_QUOTA_MISSION")
        ->check(CLI::NonNegativeNumber)
        ->capture_default_str();
    app.add_option("--artifact-quota-total", c.artifact_quota_total_mb,
                   "MiB of artifacts of all missions; beyond, the oldest finished missions' videos, then "
                   "snapshots and audio, are removed (0: no limit)")
        ->envname("PLANSIM_ARTIFACT_QUOTA_TOTAL")
        ->check(CLI::NonNegativeNumber)
        ->capture_default_str();
    app.add_option("--max-missions", c.max_missions,
                   "missions kept; beyond, the oldest finished ones are deleted (0: no limit)")
        ->envname("PLANSIM_MAX_MISSIONS")
        ->check(CLI::NonNegativeNumber)
        ->capture_default_str();
    std::string retention = "0";
    app.add_option("--retention", retention,
                   "age (30d, 12h, 90m, 45s; a bare number is days) after which a finished mission is "
                   "deleted (0: kept)")
        ->envname("PLANSIM_RETENTION")
        ->check(
            [](const std::string& text) {
                try {
                    parse_age(text);
                    return std::string();
                } catch (const std::exception&) {
                    return "not an age like 30d, 12h, 90m or 45s: " + text;
                }
            },
            "AGE")
        ->capture_default_str();
    app.add_option("--campaign-import-dir", c.campaign_import_dir,
                   "POST /campaigns/import may read finished campaign folders (a Slurm run's) under this one")
        ->envname("PLANSIM_CAMPAIGN_IMPORT_DIR");
    app.add_flag("--allow-planner-command", c.allow_planner_command,
                 "let missions run an external planner command line (a shell command: trusted clients only)")
        ->envname("PLANSIM_ALLOW_PLANNER_COMMAND");
    app.add_option("--cors-origin", a.cors_origin, "allow this origin (CORS); off by default")
        ->envname("PLANSIM_CORS_ORIGIN");
    app.add_option("--max-body", a.max_body_bytes, "largest request body in bytes (413 beyond)")
        ->envname("PLANSIM_MAX_BODY")
        ->capture_default_str();
    app.add_option("--http-threads", a.http_threads, "requests served at once (idle connections hold none)")
        ->envname("PLANSIM_HTTP_THREADS")
        ->check(CLI::Range(1, 4096))
        ->capture_default_str();
    app.add_option("--max-streams", a.max_streams, "live event streams at once")
        ->envname("PLANSIM_MAX_STREAMS")
        ->check(CLI::Range(1, 4096))
        ->capture_default_str();
    app.add_option("--max-streams-per-client", a.max_streams_per_client,
                   "live event streams one client address may hold (429 beyond)")
        ->envname("PLANSIM_MAX_STREAMS_PER_CLIENT")
        ->check(CLI::Range(1, 4096))
        ->capture_default_str();
    auto& conn = a.connections;
    app.add_option("--max-connections", conn.max_connections, "connections open at once (503 beyond)")
        ->envname("PLANSIM_MAX_CONNECTIONS")
        ->check(CLI::Range(1, 1000000))
        ->capture_default_str();
    app.add_option("--max-connections-per-client", conn.max_per_client,
                   "connections one client address may hold open (503 beyond)")
        ->envname("PLANSIM_MAX_CONNECTIONS_PER_CLIENT")
        ->check(CLI::Range(1, 1000000))
        ->capture_default_str();
    app.add_option("--header-timeout", conn.head_timeout_s,
                   "seconds a request's line and headers may take to arrive (408 beyond)")
        ->envname("PLANSIM_HEADER_TIMEOUT")
        ->check(CLI::Range(0.1, 3600.0))
        ->capture_default_str();
    app.add_option("--body-timeout", conn.body_timeout_s,
                   "seconds a request's body may take to arrive after its headers (408 beyond)")
        ->envname("PLANSIM_BODY_TIMEOUT")
        ->check(CLI::Range(0.1, 3600.0))
        ->capture_default_str();
    app.add_option("--idle-timeout", conn.idle_timeout_s,
                   "seconds a keep-alive connection may wait for its next request")
        ->envname("PLANSIM_IDLE_TIMEOUT")
        ->check(CLI::Range(0.1, 3600.0))
        ->capture_default_str();
    app.add_option("--max-planner-time", a.planning.max_time_limit_s,
                   "largest planner time limit (s) a request may ask for")
        ->envname("PLANSIM_MAX_PLANNER_TIME")
        ->check(CLI::Range(0.1, 3600.0))
        ->capture_default_str();
    app.add_option("--log-level", c.log_level, "trace, debug, info, warn, error")
        ->envname("PLANSIM_LOG_LEVEL")
        ->check(CLI::IsMember({"trace", "debug", "info", "warn", "error"}))
        ->capture_default_str();
    try {
        app.parse(argc, argv);
        // The default floor follows a --min-free-disk set below it; one asked for must fit.
        if (disk_floor->count() == 0)
            c.disk_floor_mb = std::min(c.disk_floor_mb, c.min_free_disk_mb);
        else if (c.disk_floor_mb > c.min_free_disk_mb)
            throw CLI::ValidationError("--disk-floor", "must be at most --min-free-disk (" +
                                                           std::to_string(c.min_free_disk_mb) + " MiB)");
    } catch (const CLI::ParseError& e) {
        std::exit(app.exit(e));
    }
    c.retention = parse_age(retention);
    if (c.worlds_dirs.empty()) c.worlds_dirs.push_back(default_worlds_dir());
    if (c.workers == 0) c.workers = std::max(1u, std::thread::hardware_concurrency());
    return c;
}

}  // namespace plansim::server
