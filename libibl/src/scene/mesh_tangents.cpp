#include "mesh_tangents.hpp"

#include <cmath>

#include <glm/geometric.hpp>

namespace ibl::detail {

std::vector<glm::vec4> compute_tangents(const Mesh& mesh, const glm::mat3& uv_transform) {
    const std::size_t n = mesh.positions.size();
    std::vector<glm::vec3> du(n, glm::vec3(0.0f)), dv(n, glm::vec3(0.0f));
    const auto uv = [&](std::uint32_t i) { return glm::vec2(uv_transform * glm::vec3(mesh.uvs[i], 1.0f)); };
    for (std::size_t k = 0; k + 2 < mesh.indices.size(); k += 3) {
        const std::uint32_t i0 = mesh.indices[k], i1 = mesh.indices[k + 1], i2 = mesh.indices[k + 2];
        const glm::vec3 e1 = mesh.positions[i1] - mesh.positions[i0], e2 = mesh.positions[i2] - mesh.positions[i0];
        const glm::vec2 t1 = uv(i1) - uv(i0), t2 = uv(i2) - uv(i0);
        const float det = t1.x * t2.y - t2.x * t1.y;
        if (std::abs(det) < 1e-20f) continue;  // no uv area: says nothing about the directions
        // Solve e1 = t1.x ∂p/∂u + t1.y ∂p/∂v, e2 = t2.x ∂p/∂u + t2.y ∂p/∂v. Left unnormalised, so
        // larger triangles weigh more.
        const glm::vec3 pu = (e1 * t2.y - e2 * t1.y) / det, pv = (e2 * t1.x - e1 * t2.x) / det;
        for (std::uint32_t i : {i0, i1, i2}) {
            du[i] += pu;
            dv[i] += pv;
        }
    }
    std::vector<glm::vec4> tangents(n);
    for (std::size_t i = 0; i < n; ++i) {
        const glm::vec3 normal = mesh.normals[i];
        glm::vec3 t = du[i] - normal * glm::dot(normal, du[i]);
        if (glm::dot(t, t) < 1e-20f) {
            // No usable uv gradient here: any tangent orthogonal to the normal keeps the frame valid.
            const glm::vec3 axis = std::abs(normal.x) < 0.9f ? glm::vec3(1, 0, 0) : glm::vec3(0, 1, 0);
            t = glm::cross(axis, normal);
        }
        t = glm::normalize(t);
        const float w = glm::dot(glm::cross(normal, t), dv[i]) < 0.0f ? -1.0f : 1.0f;
        tangents[i] = glm::vec4(t, w);
    }
    return tangents;
}

}  // namespace ibl::detail
