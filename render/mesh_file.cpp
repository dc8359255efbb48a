#include "render/mesh_file.hpp"

#include <stdexcept>

#include <assimp/Importer.hpp>
#include <assimp/material.h>
#include <assimp/postprocess.h>
#include <assimp/scene.h>

namespace plansim::render {
namespace {

glm::vec3 material_color(const aiMaterial& material) {
    aiColor4D color(0.8f, 0.8f, 0.8f, 1.0f);
    // glTF gives a base colour, OBJ/MTL a diffuse one.
    if (material.Get(AI_MATKEY_BASE_COLOR, color) != AI_SUCCESS) material.Get(AI_MATKEY_COLOR_DIFFUSE, color);
    return {color.r, color.g, color.b};
}

}  // namespace

void append_mesh_file(const std::filesystem::path& file, TriangleBatch& batch) {
    Assimp::Importer importer;
    // Pre-transforming flattens the node tree into world-space meshes; flat
    // normals keep walls and desks crisp.
    const aiScene* scene = importer.ReadFile(
        file.string(), aiProcess_Triangulate | aiProcess_PreTransformVertices | aiProcess_GenNormals |
                           aiProcess_SortByPType | aiProcess_RemoveRedundantMaterials);
    if (!scene || !scene->mRootNode)
        throw std::runtime_error(file.string() + ": cannot read mesh: " + importer.GetErrorString());
    for (unsigned m = 0; m < scene->mNumMeshes; ++m) {
        const aiMesh& mesh = *scene->mMeshes[m];
        if (!(mesh.mPrimitiveTypes & aiPrimitiveType_TRIANGLE) || !mesh.HasNormals()) continue;
        const glm::vec3 color = material_color(*scene->mMaterials[mesh.mMaterialIndex]);
        auto vertex = [&](unsigned i) {
            const aiVector3D& p = mesh.mVertices[i];
            const aiVector3D& n = mesh.mNormals[i];
            glm::vec3 c = color;
            if (mesh.HasVertexColors(0))
                c *= glm::vec3(mesh.mColors[0][i].r, mesh.mColors[0][i].g, mesh.mColors[0][i].b);
            return Vertex{{p.x, p.y, p.z}, {n.x, n.y, n.z}, c};
        };
        for (unsigned f = 0; f < mesh.mNumFaces; ++f) {
            const aiFace& face = mesh.mFaces[f];
            if (face.mNumIndices != 3) continue;
            batch.add_triangle(vertex(face.mIndices[0]), vertex(face.mIndices[1]), vertex(face.mIndices[2]));
        }
    }
}

}  // namespace plansim::render
