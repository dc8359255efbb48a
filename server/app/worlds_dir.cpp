#include "server/app/worlds_dir.hpp"

namespace plansim::server {

std::filesystem::path default_worlds_dir() {
    if (std::filesystem::is_directory("assets/worlds")) return "assets/worlds";
    return std::filesystem::path(PLANSIM_SOURCE_DIR) / "assets" / "worlds";
}

}  // namespace plansim::server
