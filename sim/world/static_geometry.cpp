#include "sim/world/static_geometry.hpp"

#include <algorithm>

#include <assimp/Importer.hpp>
#include <assimp/postprocess.h>
#include <assimp/scene.h>

namespace plansim::sim {
namespace {

void add_node(const aiScene& scene, const aiNode& node, const aiMatrix4x4& parent,
              const std::vector<std::string>& walkable, TriangleSoup& out) {
    const aiMatrix4x4 transform = parent * node.mTransformation;
    const bool skip = std::find(walkable.begin(), walkable.end(), node.mName.C_Str()) != walkable.end();
    for (unsigned i = 0; i < node.mNumMeshes && !skip; ++i) {
        const aiMesh& mesh = *scene.mMeshes[node.mMeshes[i]];
        const auto base = static_cast<std::uint32_t>(out.vertices.size());
        for (unsigned v = 0; v < mesh.mNumVertices; ++v) {
            const aiVector3D p = transform * mesh.mVertices[v];
            out.vertices.push_back({p.x, p.y, p.z});
        }
        for (unsigned f = 0; f < mesh.mNumFaces; ++f) {
            const aiFace& face = mesh.mFaces[f];
            if (face.mNumIndices != 3) continue;  // points and lines do not collide
            out.triangles.push_back(
                {base + face.mIndices[0], base + face.mIndices[1], base + face.mIndices[2]});
        }
    }
    for (unsigned c = 0; c < node.mNumChildren; ++c)
        add_node(scene, *node.mChildren[c], transform, walkable, out);
}

}  // namespace

TriangleSoup load_static_geometry(const WorldSpec& world) {
    TriangleSoup soup;
    for (const auto& mesh : world.meshes) {
        Assimp::Importer importer;
        const aiScene* scene =
            importer.ReadFile(mesh.file.string(), aiProcess_Triangulate | aiProcess_JoinIdenticalVertices);
        if (!scene || !scene->mRootNode)
            throw WorldFileError(world.file.string() + ": meshes: cannot load " + mesh.file.string() + ": " +
                                 importer.GetErrorString());
        add_node(*scene, *scene->mRootNode, aiMatrix4x4(), mesh.walkable, soup);
    }
    if (soup.triangles.empty()) throw WorldFileError(world.file.string() + ": meshes: no obstacle triangles");
    return soup;
}

}  // namespace plansim::sim
