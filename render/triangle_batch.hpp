#pragma once
// Triangles built on the CPU: the shapes the scene is drawn from (boxes,
// cylinders, ribbons along a polyline), already placed in world coordinates
// and coloured, so that one draw call shows a whole batch.

#include <vector>

#include <glm/mat4x4.hpp>
#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

namespace plansim::render {

struct Vertex {
    glm::vec3 position;
    glm::vec3 normal;
    glm::vec3 color;
};

class TriangleBatch {
public:
    void clear() { vertices_.clear(); }
    const std::vector<Vertex>& vertices() const { return vertices_; }

    void add_triangle(const Vertex& a, const Vertex& b, const Vertex& c);
    // The unit cube [-0.5, 0.5]^3 placed by `model`.
    void add_box(const glm::mat4& model, glm::vec3 color);
    // The unit cylinder (radius 1, z from 0 to 1) placed by `model`, capped.
    void add_cylinder(const glm::mat4& model, glm::vec3 color, int segments = 24);
    // A flat band `width` wide at height z along the polyline, with round joints.
    void add_ribbon(const std::vector<glm::vec2>& points, float width, float z, glm::vec3 color);
    // A flat ring (annulus) at height z.
    void add_ring(glm::vec2 center, float inner, float outer, float z, glm::vec3 color, int segments = 32);

private:
    void add_quad(glm::vec3 a, glm::vec3 b, glm::vec3 c, glm::vec3 d, glm::vec3 normal, glm::vec3 color);
    void add_disk(glm::vec2 center, float radius, float z, glm::vec3 color, int segments);

    std::vector<Vertex> vertices_;
};

// A batch uploaded to the GPU; draw() needs the scene shader bound.
class GpuMesh {
public:
    GpuMesh();
    ~GpuMesh();
    GpuMesh(const GpuMesh&) = delete;
    GpuMesh& operator=(const GpuMesh&) = delete;

    void upload(const std::vector<Vertex>& vertices);
    void draw() const;

private:
    unsigned vao_ = 0;
    unsigned vbo_ = 0;
    int count_ = 0;
    std::size_t capacity_ = 0;
};

}  // namespace plansim::render
