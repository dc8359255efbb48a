#pragma once
// Whether the static scene (walls, furniture) stands between the camera and a
// point: a label is drawn only where the thing it names can be seen, so that
// names do not show through walls when the camera is low or inside the campus.

#include <vector>

#include <glm/vec3.hpp>

#include "render/triangle_batch.hpp"

namespace plansim::render {

class LineOfSight {
public:
    // Keeps the triangles of `scene` that rise above `min_height` (the floor
    // and floor markings never hide a label drawn just above them).
    explicit LineOfSight(const std::vector<Vertex>& scene, float min_height = 0.2f);

    // True when no kept triangle crosses the segment from `eye` to `point`,
    // its last `slack` metres left out (the thing the label names may touch a wall).
    bool clear(glm::vec3 eye, glm::vec3 point, float slack = 0.15f) const;

    std::size_t triangles() const { return triangles_.size(); }

private:
    struct Triangle {
        glm::vec3 a, edge1, edge2;
        glm::vec3 lo, hi;  // its bounding box, to skip most tests at once
    };
    std::vector<Triangle> triangles_;
};

}  // namespace plansim::render
