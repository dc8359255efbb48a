// Meshes for a world folder, as the world file contract wants them: vertices
// in world coordinates (metres, z up), one node per part, each node's
// transform the identity, written as glTF 2.0 binary with assimp. Shared by
// the campus generator and the map importer.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include <assimp/types.h>

namespace plansim::assets {

// A box resting on the floor, turned by `yaw` about its centre.
struct Box {
    double cx, cy, sx, sy, height;
    double yaw = 0;
};

// An axis-aligned rectangle of floor.
struct FloorRect {
    double x0, y0, x1, y1;
};

// Triangle soup for one material: boxes (walls, furniture) or floor quads.
struct MeshBuilder {
    std::vector<aiVector3D> vertices, normals;
    void quad(aiVector3D a, aiVector3D b, aiVector3D c, aiVector3D d, aiVector3D n);
    void box(const Box& bx);
    // A floor quad at height z; `yaw` turns it about (pivot_x, pivot_y).
    void floor(const FloorRect& r, double z = 0, double yaw = 0, double pivot_x = 0, double pivot_y = 0);
};

struct Part {
    std::string name;  // node and mesh name; the world file's "meshes" role says what collides
    aiColor3D colour;
    MeshBuilder mesh;
};

// Writes the parts as one glTF 2.0 binary; throws std::runtime_error with
// assimp's reason when it cannot.
void write_glb(const std::vector<Part>& parts, const std::string& root_name,
               const std::filesystem::path& file);

}  // namespace plansim::assets
