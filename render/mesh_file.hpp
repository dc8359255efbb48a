#pragma once
// Static campus geometry from a mesh file (glTF 2.0 binary, OBJ+MTL, anything
// assimp reads), with each material's base colour baked into the vertices.

#include <filesystem>

#include "render/triangle_batch.hpp"

namespace plansim::render {

// Appends every mesh of the file in world coordinates (x east, y north, z up,
// as the world file contract fixes). Throws std::runtime_error naming the
// file and assimp's reason when it cannot be read.
void append_mesh_file(const std::filesystem::path& file, TriangleBatch& batch);

}  // namespace plansim::render
