// plansim-server: binds, serves the API, and on SIGINT/SIGTERM stops taking
// requests, stops the running missions (recorded as interrupted) and exits.
#include <pthread.h>
#include <sys/resource.h>

#include <algorithm>
#include <csignal>
#include <thread>

#include <spdlog/spdlog.h>

#include "server/app/config.hpp"
#include "server/campaigns.hpp"
#include "server/mission_manager.hpp"
#include "server/store/mission_store.hpp"
#include "server/world_catalog.hpp"
#include "web_api/api_server.hpp"

namespace {

// Signals are blocked in every thread and taken by this one, so the shutdown
// runs as ordinary code and not inside a signal handler.
sigset_t shutdown_signals() {
    sigset_t set;
    sigemptyset(&set);
    sigaddset(&set, SIGINT);
    sigaddset(&set, SIGTERM);
    return set;
}

// Each connection is a file descriptor: let --max-connections of them be open
// beside the database, the artifacts and the workers' files, as far as the
// hard limit allows.
void raise_file_limit(std::size_t connections) {
    rlimit limit{};
    if (getrlimit(RLIMIT_NOFILE, &limit) != 0) return;
    const rlim_t want = std::min<rlim_t>(limit.rlim_max, connections + 512);
    if (want <= limit.rlim_cur) return;
    limit.rlim_cur = want;
    setrlimit(RLIMIT_NOFILE, &limit);
    if (want < connections + 512)
        spdlog::warn("the file limit ({}) is below --max-connections + 512", static_cast<std::size_t>(want));
}

}  // namespace

int main(int argc, char** argv) {
    using namespace plansim;
    server::ServerConfig config = server::parse_config(argc, argv);
    spdlog::set_level(spdlog::level::from_str(config.log_level));
    spdlog::set_pattern("%Y-%m-%dT%H:%M:%S.%eZ %^%l%$ %v", spdlog::pattern_time_type::utc);

    sigset_t signals = shutdown_signals();
    pthread_sigmask(SIG_BLOCK, &signals, nullptr);
    // A client closing its connection mid-response must not kill the server.
    std::signal(SIGPIPE, SIG_IGN);
    raise_file_limit(config.api.connections.max_connections);

    try {
        // Worlds uploaded over HTTP live beside the missions, under --data.
        server::WorldCatalog worlds(config.worlds_dirs, config.data_dir / "worlds");
        server::MissionStore store(config.data_dir);
        spdlog::info("data in {}", config.data_dir.string());
        std::string names;
        for (const auto& w : worlds.all()) names += (names.empty() ? "" : ", ") + w->name;
        spdlog::info("worlds: {}", names.empty() ? "none" : names);
        server::MissionManager missions(store, worlds, server::manager_options(config));
        server::Campaigns campaigns(store, missions, config.campaign_import_dir);
        web_api::ApiServer api(config.api, worlds, missions, &campaigns);
        int port = api.bind();
        spdlog::info("plansim-server listening on http://{}:{} ({} worker(s), token {})", config.api.host,
                     port, config.workers, config.api.token.empty() ? "off" : "required");

        std::thread waiter([&] {
            int sig = 0;
            sigwait(&signals, &sig);
            spdlog::info("{}: stopping", sig == SIGINT ? "SIGINT" : "SIGTERM");
            api.stop();
        });
        api.listen();
        // listen() also returns when the socket fails: wake the waiter then.
        pthread_kill(waiter.native_handle(), SIGTERM);
        waiter.join();
        campaigns.shutdown();  // first: it would submit missions into a stopping manager
        missions.shutdown();
        spdlog::info("stopped");
    } catch (const std::exception& e) {
        spdlog::critical("{}", e.what());
        return 1;
    }
    return 0;
}
