#include "render/line_of_sight.hpp"

#include <algorithm>
#include <cmath>

#include <glm/common.hpp>
#include <glm/geometric.hpp>

namespace plansim::render {

LineOfSight::LineOfSight(const std::vector<Vertex>& scene, float min_height) {
    for (std::size_t i = 0; i + 2 < scene.size(); i += 3) {
        const glm::vec3 a = scene[i].position, b = scene[i + 1].position, c = scene[i + 2].position;
        if (std::max({a.z, b.z, c.z}) < min_height) continue;
        triangles_.push_back({a, b - a, c - a, glm::min(a, glm::min(b, c)), glm::max(a, glm::max(b, c))});
    }
}

// Möller–Trumbore over the segment's parameter range (0, 1).
bool LineOfSight::clear(glm::vec3 eye, glm::vec3 point, float slack) const {
    const glm::vec3 full = point - eye;
    const float length = glm::length(full);
    if (length <= slack) return true;
    const glm::vec3 d = full * ((length - slack) / length);
    const glm::vec3 lo = glm::min(eye, eye + d), hi = glm::max(eye, eye + d);
    for (const Triangle& t : triangles_) {
        if (glm::any(glm::lessThan(t.hi, lo)) || glm::any(glm::greaterThan(t.lo, hi))) continue;
        const glm::vec3 p = glm::cross(d, t.edge2);
        const float det = glm::dot(t.edge1, p);
        if (std::abs(det) < 1e-9f) continue;  // parallel to the triangle
        const float inv = 1.0f / det;
        const glm::vec3 s = eye - t.a;
        const float u = glm::dot(s, p) * inv;
        if (u < 0 || u > 1) continue;
        const glm::vec3 q = glm::cross(s, t.edge1);
        const float v = glm::dot(d, q) * inv;
        if (v < 0 || u + v > 1) continue;
        const float along = glm::dot(t.edge2, q) * inv;
        if (along > 0 && along < 1) return false;
    }
    return true;
}

}  // namespace plansim::render
