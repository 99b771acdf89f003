#pragma once
// Internal: the probe's one rotation, about +Y.
#include <cmath>
#include <numbers>

#include <glm/mat3x3.hpp>

namespace ibl::detail {

/// Rotation about +Y by `degrees`, counter-clockwise seen from above (the right-hand rule about
/// +Y), as DESIGN.md defines a probe's rotation.
inline glm::dmat3 rotation_y(double degrees) {
    const double a = degrees * std::numbers::pi / 180.0;
    const double c = std::cos(a), s = std::sin(a);
    // glm is column-major: the columns are the images of +X, +Y, +Z.
    return glm::dmat3(glm::dvec3(c, 0.0, -s), glm::dvec3(0.0, 1.0, 0.0), glm::dvec3(s, 0.0, c));
}

}  // namespace ibl::detail
