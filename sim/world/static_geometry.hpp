// The static campus as one triangle soup in world coordinates (z up), read
// from the world's meshes with assimp. Walkable nodes (the floor) are left
// out: the physics has its own ground plane and the map wants obstacles only.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "sim/world/world_spec.hpp"

namespace plansim::sim {

struct TriangleSoup {
    std::vector<std::array<double, 3>> vertices;
    std::vector<std::array<std::uint32_t, 3>> triangles;
};

// Throws WorldFileError naming the mesh file when assimp cannot read it.
TriangleSoup load_static_geometry(const WorldSpec& world);

}  // namespace plansim::sim
