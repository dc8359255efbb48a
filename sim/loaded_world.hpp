// A loaded world: its spec, its static geometry and the map sliced from it.
// Loading reads the meshes once; missions share one World (it is immutable)
// and each runs its own Simulation on it.
#pragma once

#include <filesystem>
#include <memory>

#include "sim/map/occupancy_grid.hpp"
#include "sim/world/static_geometry.hpp"
#include "sim/world/world_spec.hpp"

namespace plansim::sim {

struct MapOptions {
    double resolution = 0.05;                   // m per cell
    double slice_low = 0.02, slice_high = 0.3;  // m: what the robot's body can hit
};

class World {
public:
    // Throws WorldFileError (the world file or its meshes are unusable).
    static std::shared_ptr<const World> load(const std::filesystem::path& world_file,
                                             MapOptions options = {});

    const WorldSpec& spec() const { return spec_; }
    const TriangleSoup& geometry() const { return geometry_; }
    // The static obstacles, not inflated.
    const OccupancyGrid& static_map() const { return static_map_; }

    World(WorldSpec spec, TriangleSoup geometry, OccupancyGrid map)
        : spec_(std::move(spec)), geometry_(std::move(geometry)), static_map_(std::move(map)) {}

private:
    WorldSpec spec_;
    TriangleSoup geometry_;
    OccupancyGrid static_map_;
};

}  // namespace plansim::sim
