#include "sim/loaded_world.hpp"

namespace plansim::sim {

std::shared_ptr<const World> World::load(const std::filesystem::path& world_file, MapOptions options) {
    WorldSpec spec = load_world_spec(world_file);
    TriangleSoup geometry = load_static_geometry(spec);
    OccupancyGrid map = OccupancyGrid::slice(geometry, spec.bounds_min, spec.bounds_max, options.resolution,
                                             options.slice_low, options.slice_high);
    for (const auto& w : spec.waypoints)
        if (map.occupied(Vec2{w.pose.x, w.pose.y}))
            throw WorldFileError(spec.file.string() + ": waypoints: '" + w.name +
                                 "' lies inside an obstacle");
    return std::make_shared<const World>(std::move(spec), std::move(geometry), std::move(map));
}

}  // namespace plansim::sim
