#include "assets/generator/scene_export.hpp"

#include <cmath>
#include <memory>
#include <stdexcept>

#include <assimp/Exporter.hpp>
#include <assimp/scene.h>

namespace plansim::assets {
namespace {

aiVector3D turned(double x, double y, double z, double yaw, double px, double py) {
    if (yaw == 0) return {float(x), float(y), float(z)};  // exactly as given
    const double c = std::cos(yaw), s = std::sin(yaw);
    const double dx = x - px, dy = y - py;
    return {float(px + c * dx - s * dy), float(py + s * dx + c * dy), float(z)};
}

aiMesh* to_ai_mesh(const Part& part, unsigned material) {
    auto* m = new aiMesh;
    m->mName = part.name;
    m->mPrimitiveTypes = aiPrimitiveType_TRIANGLE;
    m->mMaterialIndex = material;
    m->mNumVertices = unsigned(part.mesh.vertices.size());
    m->mVertices = new aiVector3D[m->mNumVertices];
    m->mNormals = new aiVector3D[m->mNumVertices];
    std::copy(part.mesh.vertices.begin(), part.mesh.vertices.end(), m->mVertices);
    std::copy(part.mesh.normals.begin(), part.mesh.normals.end(), m->mNormals);
    m->mNumFaces = m->mNumVertices / 3;
    m->mFaces = new aiFace[m->mNumFaces];
    for (unsigned f = 0; f < m->mNumFaces; ++f) {
        m->mFaces[f].mNumIndices = 3;
        m->mFaces[f].mIndices = new unsigned[3]{3 * f, 3 * f + 1, 3 * f + 2};
    }
    return m;
}

// glTF's own convention is y up: the vertices stay z up, as the world file
// contract says (a generic viewer shows the building lying on its back), and
// every node transform is the identity, so a loader may read them as they are.
aiScene* to_scene(const std::vector<Part>& parts, const std::string& root_name) {
    auto* scene = new aiScene;
    scene->mRootNode = new aiNode(root_name);
    const unsigned n = unsigned(parts.size());
    scene->mNumMeshes = scene->mNumMaterials = n;
    scene->mMeshes = new aiMesh*[n];
    scene->mMaterials = new aiMaterial*[n];
    scene->mRootNode->mNumChildren = n;
    scene->mRootNode->mChildren = new aiNode*[n];
    for (unsigned i = 0; i < n; ++i) {
        scene->mMeshes[i] = to_ai_mesh(parts[i], i);
        auto* material = new aiMaterial;
        aiString name(parts[i].name);
        material->AddProperty(&name, AI_MATKEY_NAME);
        aiColor4D colour(parts[i].colour.r, parts[i].colour.g, parts[i].colour.b, 1.0f);
        material->AddProperty(&colour, 1, AI_MATKEY_COLOR_DIFFUSE);
        material->AddProperty(&colour, 1, AI_MATKEY_BASE_COLOR);
        scene->mMaterials[i] = material;
        auto* node = new aiNode(parts[i].name);
        node->mParent = scene->mRootNode;
        node->mNumMeshes = 1;
        node->mMeshes = new unsigned[1]{i};
        scene->mRootNode->mChildren[i] = node;
    }
    return scene;
}

}  // namespace

void MeshBuilder::quad(aiVector3D a, aiVector3D b, aiVector3D c, aiVector3D d, aiVector3D n) {
    for (const auto& v : {a, b, c, a, c, d}) {
        vertices.push_back(v);
        normals.push_back(n);
    }
}

void MeshBuilder::box(const Box& bx) {
    const double x0 = bx.cx - bx.sx / 2, x1 = bx.cx + bx.sx / 2;
    const double y0 = bx.cy - bx.sy / 2, y1 = bx.cy + bx.sy / 2;
    const double z0 = 0, z1 = bx.height;
    auto v = [&](double x, double y, double z) { return turned(x, y, z, bx.yaw, bx.cx, bx.cy); };
    auto n = [&](double x, double y, double z) { return turned(x, y, z, bx.yaw, 0, 0); };
    quad(v(x0, y0, z1), v(x1, y0, z1), v(x1, y1, z1), v(x0, y1, z1), n(0, 0, 1));
    quad(v(x0, y0, z0), v(x0, y1, z0), v(x1, y1, z0), v(x1, y0, z0), n(0, 0, -1));
    quad(v(x0, y0, z0), v(x1, y0, z0), v(x1, y0, z1), v(x0, y0, z1), n(0, -1, 0));
    quad(v(x1, y1, z0), v(x0, y1, z0), v(x0, y1, z1), v(x1, y1, z1), n(0, 1, 0));
    quad(v(x0, y1, z0), v(x0, y0, z0), v(x0, y0, z1), v(x0, y1, z1), n(-1, 0, 0));
    quad(v(x1, y0, z0), v(x1, y1, z0), v(x1, y1, z1), v(x1, y0, z1), n(1, 0, 0));
}

void MeshBuilder::floor(const FloorRect& r, double z, double yaw, double px, double py) {
    auto v = [&](double x, double y) { return turned(x, y, z, yaw, px, py); };
    quad(v(r.x0, r.y0), v(r.x1, r.y0), v(r.x1, r.y1), v(r.x0, r.y1), aiVector3D(0, 0, 1));
}

void write_glb(const std::vector<Part>& parts, const std::string& root_name,
               const std::filesystem::path& file) {
    const auto scene = std::unique_ptr<aiScene>(to_scene(parts, root_name));
    Assimp::Exporter exporter;
    if (exporter.Export(scene.get(), "glb2", file.string()) != aiReturn_SUCCESS)
        throw std::runtime_error("cannot write " + file.string() + ": " + exporter.GetErrorString());
}

}  // namespace plansim::assets
