// plansim-server's configuration: flags, each with an environment variable
// (PLANSIM_HOST, PLANSIM_PORT, ...) for containers and scripts.
#pragma once

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "web_api/api_server.hpp"

namespace plansim::server {

struct ServerConfig {
    web_api::ApiOptions api;
    std::filesystem::path data_dir = "plansim-data";
    // Folders of worlds (<name>/world.json); default: assets/worlds here, else
    // in the source tree.
    std::vector<std::filesystem::path> worlds_dirs;
    std::size_t workers = 0;           // 0: the number of cores
    std::size_t queue_capacity = 256;  // missions waiting beyond the running ones
    bool allow_planner_command = false;
    std::uint64_t min_free_disk_mb = 256;  // below it, new missions get 507
    std::size_t max_events = 500000;       // per mission; beyond, it ends failed
    std::string log_level = "info";
};

// Parses argv (CLI11); exits the process for --help and on a bad flag, as CLI11 does.
ServerConfig parse_config(int argc, char** argv);

}  // namespace plansim::server
