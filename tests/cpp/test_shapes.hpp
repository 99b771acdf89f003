#pragma once
// Meshes built in code for the tests and benchmarks.
#include <cmath>
#include <cstdint>
#include <numbers>
#include <utility>

#include <glm/geometric.hpp>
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

/// Adds the two triangles of the quad with corners c ± u ± v, front facing `normal`.
inline void add_quad(ibl::Mesh& mesh, glm::dvec3 c, glm::dvec3 u, glm::dvec3 v, glm::dvec3 normal) {
    if (glm::dot(glm::cross(u, v), normal) < 0.0) std::swap(u, v);
    const auto base = std::uint32_t(mesh.positions.size());
    for (const glm::dvec3& p : {c - u - v, c + u - v, c + u + v, c - u + v}) {
        mesh.positions.push_back(glm::vec3(p));
        mesh.normals.push_back(glm::vec3(normal));
    }
    mesh.indices.insert(mesh.indices.end(), {base, base + 1, base + 2, base, base + 2, base + 3});
}

/// A box of half-size h standing on y = 0 at the origin, albedo 0.2 (little light reflected on
/// the floor, so the floor away from the shadow keeps its value).
inline ibl::Scene box_model(double h) {
    ibl::Scene scene;
    scene.materials.push_back({});
    scene.materials[0].name = "grey";
    scene.materials[0].diffuse = glm::vec3(0.2f);
    ibl::Mesh mesh;
    mesh.name = "box";
    for (int axis = 0; axis < 3; ++axis)
        for (double sign : {-1.0, 1.0}) {
            glm::dvec3 n(0.0), u(0.0), v(0.0);
            n[axis] = sign;
            u[(axis + 1) % 3] = h;
            v[(axis + 2) % 3] = h;
            add_quad(mesh, glm::dvec3(0.0, h, 0.0) + n * h, u, v, n);
        }
    scene.meshes.push_back(std::move(mesh));
    return scene;
}

/// A lamp: a 0.2 m "bulb" facing down at height 1.5, under a "shade" facing up.
inline ibl::Scene lamp_model() {
    ibl::Scene scene;
    scene.materials.resize(2);
    scene.materials[0].name = "bulb";
    scene.materials[1].name = "shade";
    ibl::Mesh bulb, shade;
    bulb.name = "bulb";
    add_quad(bulb, glm::dvec3(0.0, 1.5, 0.0), glm::dvec3(0.1, 0, 0), glm::dvec3(0, 0, 0.1), glm::dvec3(0, -1, 0));
    shade.name = "shade";
    shade.material = 1;
    add_quad(shade, glm::dvec3(0.0, 1.55, 0.0), glm::dvec3(0.15, 0, 0), glm::dvec3(0, 0, 0.15), glm::dvec3(0, 1, 0));
    scene.meshes = {bulb, shade};
    return scene;
}

}  // namespace ibl::test
