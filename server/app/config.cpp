#include "server/app/config.hpp"

#include <thread>

#include <CLI/CLI.hpp>

namespace plansim::server {
namespace {

std::filesystem::path default_worlds_dir() {
    if (std::filesystem::is_directory("assets/worlds")) return "assets/worlds";
    return std::filesystem::path(PLANSIM_SOURCE_DIR) / "assets" / "worlds";
}

}  // namespace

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
    } catch (const CLI::ParseError& e) {
        std::exit(app.exit(e));
    }
    if (c.worlds_dirs.empty()) c.worlds_dirs.push_back(default_worlds_dir());
    if (c.workers == 0) c.workers = std::max(1u, std::thread::hardware_concurrency());
    return c;
}

}  // namespace plansim::server
