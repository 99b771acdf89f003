#pragma once
// Meshes built in code for the renderer's tests and benchmark.
#include <cmath>
#include <cstdint>
#include <numbers>

#include <glm/vec3.hpp>

#include "ibl/scene.hpp"

namespace ibl::test {

/// A latitude-longitude sphere with exact normals at its vertices.
inline ibl::Mesh sphere(const glm::vec3& centre, float radius, int segments, int rings, int material = 0) {
    ibl::Mesh m;
    m.name = "sphere";
    for (int j = 0; j <= rings; ++j)
        for (int i = 0; i <= segments; ++i) {
            const double theta = std::numbers::pi * j / rings, phi = 2 * std::numbers::pi * i / segments;
            const glm::vec3 n(std::sin(theta) * std::cos(phi), std::cos(theta), -std::sin(theta) * std::sin(phi));
            m.positions.push_back(centre + radius * n);
            m.normals.push_back(n);
            m.uvs.emplace_back(float(i) / segments, 1.0f - float(j) / rings);
        }
    for (int j = 0; j < rings; ++j)
        for (int i = 0; i < segments; ++i) {
            const std::uint32_t a = std::uint32_t(j * (segments + 1) + i), b = a + std::uint32_t(segments + 1);
            m.indices.insert(m.indices.end(), {a, b, a + 1, a + 1, b, b + 1});
        }
    m.material = material;
    return m;
}

}  // namespace ibl::test
