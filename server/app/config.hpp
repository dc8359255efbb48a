// plansim-server's configuration: flags, each with an environment variable
// (PLANSIM_HOST, PLANSIM_PORT, ...) for containers and scripts.
#pragma once

#include <chrono>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "server/mission_manager.hpp"
#include "web_api/api_server.hpp"

namespace plansim::server {

struct ServerConfig {
    web_api::ApiOptions api;
    std::filesystem::path data_dir = "plansim-data";
    // Folders of worlds (<name>/world.json); default: assets/worlds here, else
    // in the source tree.
    std::vector<std::filesystem::path> worlds_dirs;
    // POST /campaigns/import reads campaign folders under this one only; empty: no import.
    std::filesystem::path campaign_import_dir;
    std::size_t workers = 0;           // 0: the number of cores
    std::size_t queue_capacity = 256;  // missions waiting beyond the running ones
    bool allow_planner_command = false;
    std::uint64_t min_free_disk_mb = 256;     // below it, new missions get 507
    std::size_t max_events = 500000;          // per mission; beyond, it ends failed
    std::uint64_t disk_floor_mb = 64;         // below it while missions run, they end failed
    double artifact_quota_mission_mb = 1024;  // beyond, the mission writes no more artifacts
    double artifact_quota_total_mb = 20480;   // beyond, the oldest finished missions' files go
    std::int64_t max_missions = 100000;       // beyond, the oldest finished missions are deleted
    std::chrono::seconds retention{0};        // finished missions older are deleted; 0: kept
    std::string log_level = "info";
};

// What the MissionManager takes of it.
ManagerOptions manager_options(const ServerConfig& config);

// Parses argv (CLI11); exits the process for --help and on a bad flag, as CLI11 does.
ServerConfig parse_config(int argc, char** argv);

}  // namespace plansim::server
