#include "server/world_maps.hpp"

#include <unistd.h>

#include <fstream>
#include <sstream>

#include "sim/loaded_world.hpp"

namespace plansim::server {

std::string WorldMaps::png(const WorldEntry& world) {
    std::lock_guard lock(mutex_);
    if (auto it = cache_.find(world.name); it != cache_.end()) return it->second;
    if (!world.document.contains("meshes"))
        throw std::runtime_error("world " + world.name + " has no geometry, so no map");
    auto loaded = sim::World::load(world.folder / "world.json");
    // OccupancyGrid writes files only; a private temporary one is read back.
    auto file = std::filesystem::temp_directory_path() /
                ("plansim-map-" + std::to_string(getpid()) + "-" + world.name + ".png");
    loaded->static_map().write_png(file);
    std::ifstream in(file, std::ios::binary);
    std::ostringstream bytes;
    bytes << in.rdbuf();
    std::filesystem::remove(file);
    return cache_[world.name] = bytes.str();
}

void WorldMaps::forget(const std::string& world) {
    std::lock_guard lock(mutex_);
    cache_.erase(world);
}

}  // namespace plansim::server
