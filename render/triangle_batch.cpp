#include "render/triangle_batch.hpp"

#include <cmath>
#include <cstddef>

#include <glm/geometric.hpp>
#include <glm/mat3x3.hpp>
#include <glm/matrix.hpp>

#include "render/gl.hpp"

namespace plansim::render {
namespace {

constexpr glm::vec3 kUp(0, 0, 1);

glm::vec3 place(const glm::mat4& model, glm::vec3 p) { return glm::vec3(model * glm::vec4(p, 1)); }

}  // namespace

void TriangleBatch::add_triangle(const Vertex& a, const Vertex& b, const Vertex& c) {
    vertices_.push_back(a);
    vertices_.push_back(b);
    vertices_.push_back(c);
}

void TriangleBatch::add_quad(glm::vec3 a, glm::vec3 b, glm::vec3 c, glm::vec3 d, glm::vec3 normal,
                             glm::vec3 color) {
    add_triangle({a, normal, color}, {b, normal, color}, {c, normal, color});
    add_triangle({a, normal, color}, {c, normal, color}, {d, normal, color});
}

void TriangleBatch::add_box(const glm::mat4& model, glm::vec3 color) {
    const glm::mat3 normal_matrix = glm::transpose(glm::inverse(glm::mat3(model)));
    // One face per axis and sign: its normal n and two in-plane axes u, v with u × v = n.
    const glm::vec3 axes[3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
    for (int axis = 0; axis < 3; ++axis) {
        for (float sign : {-1.0f, 1.0f}) {
            const glm::vec3 n = axes[axis] * sign;
            const glm::vec3 u = axes[(axis + 1) % 3] * sign;
            const glm::vec3 v = axes[(axis + 2) % 3];
            const glm::vec3 c = n * 0.5f;
            add_quad(place(model, c - 0.5f * u - 0.5f * v), place(model, c + 0.5f * u - 0.5f * v),
                     place(model, c + 0.5f * u + 0.5f * v), place(model, c - 0.5f * u + 0.5f * v),
                     glm::normalize(normal_matrix * n), color);
        }
    }
}

void TriangleBatch::add_cylinder(const glm::mat4& model, glm::vec3 color, int segments) {
    const glm::mat3 normal_matrix = glm::transpose(glm::inverse(glm::mat3(model)));
    const glm::vec3 top_n = glm::normalize(normal_matrix * kUp), bottom_n = -top_n;
    const glm::vec3 top_c = place(model, {0, 0, 1}), bottom_c = place(model, {0, 0, 0});
    for (int i = 0; i < segments; ++i) {
        const float a0 = 2 * float(M_PI) * i / segments, a1 = 2 * float(M_PI) * (i + 1) / segments;
        const glm::vec3 r0(std::cos(a0), std::sin(a0), 0), r1(std::cos(a1), std::sin(a1), 0);
        const glm::vec3 b0 = place(model, r0), b1 = place(model, r1);
        const glm::vec3 t0 = place(model, r0 + kUp), t1 = place(model, r1 + kUp);
        const glm::vec3 n0 = glm::normalize(normal_matrix * r0), n1 = glm::normalize(normal_matrix * r1);
        add_triangle({b0, n0, color}, {b1, n1, color}, {t1, n1, color});
        add_triangle({b0, n0, color}, {t1, n1, color}, {t0, n0, color});
        add_triangle({top_c, top_n, color}, {t0, top_n, color}, {t1, top_n, color});
        add_triangle({bottom_c, bottom_n, color}, {b1, bottom_n, color}, {b0, bottom_n, color});
    }
}

void TriangleBatch::add_disk(glm::vec2 center, float radius, float z, glm::vec3 color, int segments) {
    const glm::vec3 c(center, z);
    for (int i = 0; i < segments; ++i) {
        const float a0 = 2 * float(M_PI) * i / segments, a1 = 2 * float(M_PI) * (i + 1) / segments;
        add_triangle({c, kUp, color}, {c + radius * glm::vec3(std::cos(a0), std::sin(a0), 0), kUp, color},
                     {c + radius * glm::vec3(std::cos(a1), std::sin(a1), 0), kUp, color});
    }
}

void TriangleBatch::add_ring(glm::vec2 center, float inner, float outer, float z, glm::vec3 color,
                             int segments) {
    const glm::vec3 c(center, z);
    for (int i = 0; i < segments; ++i) {
        const float a0 = 2 * float(M_PI) * i / segments, a1 = 2 * float(M_PI) * (i + 1) / segments;
        const glm::vec3 d0(std::cos(a0), std::sin(a0), 0), d1(std::cos(a1), std::sin(a1), 0);
        add_quad(c + inner * d0, c + outer * d0, c + outer * d1, c + inner * d1, kUp, color);
    }
}

void TriangleBatch::add_ribbon(const std::vector<glm::vec2>& points, float width, float z, glm::vec3 color) {
    const float half = width / 2;
    for (std::size_t i = 0; i + 1 < points.size(); ++i) {
        const glm::vec2 a = points[i], b = points[i + 1];
        const glm::vec2 d = b - a;
        const float length = glm::length(d);
        if (length < 1e-6f) continue;
        const glm::vec2 side = glm::vec2(-d.y, d.x) / length * half;
        add_quad({a - side, z}, {b - side, z}, {b + side, z}, {a + side, z}, kUp, color);
    }
    // Round joints only where the line turns: a trail is thousands of points
    // 0.1 m apart, mostly straight, and a disk is four times a segment's triangles.
    for (std::size_t i = 1; i + 1 < points.size(); ++i) {
        const glm::vec2 in = points[i] - points[i - 1], out = points[i + 1] - points[i];
        const float lengths = glm::length(in) * glm::length(out);
        if (lengths < 1e-12f || glm::dot(in, out) < 0.995f * lengths) add_disk(points[i], half, z, color, 8);
    }
    if (!points.empty()) add_disk(points.front(), half, z, color, 8);
    if (points.size() > 1) add_disk(points.back(), half, z, color, 8);
}

GpuMesh::GpuMesh() {
    glGenVertexArrays(1, &vao_);
    glGenBuffers(1, &vbo_);
    glBindVertexArray(vao_);
    glBindBuffer(GL_ARRAY_BUFFER, vbo_);
    const auto stride = GLsizei(sizeof(Vertex));
    glEnableVertexAttribArray(0);
    glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, stride,
                          reinterpret_cast<void*>(offsetof(Vertex, position)));
    glEnableVertexAttribArray(1);
    glVertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, stride,
                          reinterpret_cast<void*>(offsetof(Vertex, normal)));
    glEnableVertexAttribArray(2);
    glVertexAttribPointer(2, 3, GL_FLOAT, GL_FALSE, stride, reinterpret_cast<void*>(offsetof(Vertex, color)));
    glBindVertexArray(0);
}

GpuMesh::~GpuMesh() {
    glDeleteBuffers(1, &vbo_);
    glDeleteVertexArrays(1, &vao_);
}

void GpuMesh::upload(const std::vector<Vertex>& vertices) {
    glBindBuffer(GL_ARRAY_BUFFER, vbo_);
    const std::size_t bytes = vertices.size() * sizeof(Vertex);
    // Reallocate only when the batch outgrows the buffer: per-frame batches
    // change size a little every frame.
    if (bytes > capacity_) {
        capacity_ = bytes * 2;
        glBufferData(GL_ARRAY_BUFFER, GLsizeiptr(capacity_), nullptr, GL_DYNAMIC_DRAW);
    }
    if (bytes > 0) glBufferSubData(GL_ARRAY_BUFFER, 0, GLsizeiptr(bytes), vertices.data());
    count_ = int(vertices.size());
}

void GpuMesh::draw() const {
    if (count_ == 0) return;
    glBindVertexArray(vao_);
    glDrawArrays(GL_TRIANGLES, 0, count_);
    glBindVertexArray(0);
}

}  // namespace plansim::render
