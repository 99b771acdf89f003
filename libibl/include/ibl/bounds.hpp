#pragma once
#include <glm/vec3.hpp>

namespace ibl {

/// Axis-aligned bounds of a scene, in world units (metres).
struct Bounds {
    glm::dvec3 min{-1.0};
    glm::dvec3 max{1.0};
    glm::dvec3 center() const noexcept { return (min + max) * 0.5; }
};

}  // namespace ibl
