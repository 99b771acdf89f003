#include "ibl/scene.hpp"

#include <limits>

#include <glm/common.hpp>

#include "ibl/error.hpp"

namespace ibl {

Bounds Scene::bounds() const {
    Bounds b{glm::dvec3(std::numeric_limits<double>::infinity()),
             glm::dvec3(-std::numeric_limits<double>::infinity())};
    for (const Mesh& mesh : meshes)
        for (const glm::vec3& p : mesh.positions) {
            b.min = glm::min(b.min, glm::dvec3(p));
            b.max = glm::max(b.max, glm::dvec3(p));
        }
    if (!(b.min.x <= b.max.x)) throw Error("scene '" + name + "' has no vertices, so no bounds");
    return b;
}

std::size_t Scene::triangle_count() const noexcept {
    std::size_t n = 0;
    for (const Mesh& mesh : meshes) n += mesh.indices.size() / 3;
    return n;
}

std::size_t Scene::vertex_count() const noexcept {
    std::size_t n = 0;
    for (const Mesh& mesh : meshes) n += mesh.positions.size();
    return n;
}

Camera default_camera(const Scene& scene) {
    return scene.cameras.empty() ? Camera::framing(scene.bounds()) : scene.cameras.front();
}

}  // namespace ibl
