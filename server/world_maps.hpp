// The occupancy map of a world as a PNG (GET /worlds/{world}/map.png): sim/
// slices it from the world's static meshes, the first time it is asked for;
// the image is kept for the server's lifetime. Black occupied, white free,
// north up.
#pragma once

#include <map>
#include <mutex>
#include <string>

#include "server/world_catalog.hpp"

namespace plansim::server {

class WorldMaps {
public:
    // The PNG bytes; throws std::runtime_error when the world has no geometry
    // to slice (a purely symbolic world) or its meshes cannot be read.
    std::string png(const WorldEntry& world);
    // Drops the image of a world that was removed (a new upload may take its name).
    void forget(const std::string& world);

private:
    std::mutex mutex_;
    std::map<std::string, std::string> cache_;  // by world name
};

}  // namespace plansim::server
