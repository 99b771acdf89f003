#include "ibl/camera.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include <glm/geometric.hpp>
#include <glm/gtc/matrix_transform.hpp>

#include "ibl/error.hpp"

namespace ibl {

glm::dmat4 Camera::view_matrix() const {
    if (glm::length(target - position) <= 0.0) throw Error("camera '" + name + "': position and target coincide");
    return glm::lookAt(position, target, up);
}

glm::dmat4 Camera::projection_matrix(double aspect, double near_z, double far_z) const {
    if (orthographic_height > 0.0) {
        if (!(aspect > 0.0) || !(far_z > near_z)) throw Error("camera '" + name + "': needs aspect > 0 and near < far");
        const double half_height = orthographic_height / 2.0, half_width = half_height * aspect;
        return glm::ortho(-half_width, half_width, -half_height, half_height, near_z, far_z);
    }
    if (!(vertical_fov_degrees > 0.0 && vertical_fov_degrees < 180.0))
        throw Error("camera '" + name + "': vertical field of view must be between 0 and 180 degrees");
    if (!(aspect > 0.0) || !(near_z > 0.0) || !(far_z > near_z))
        throw Error("camera '" + name + "': needs aspect > 0 and 0 < near < far");
    return glm::perspective(vertical_fov_degrees * std::numbers::pi / 180.0, aspect, near_z, far_z);
}

Camera Camera::framing(const Bounds& bounds, double vertical_fov_degrees) {
    const glm::dvec3 centre = bounds.center();
    const double radius = std::max(glm::length(bounds.max - bounds.min) * 0.5, 1e-6);
    // Front-right and above: azimuth 35° from +Z toward +X, elevation 25°.
    const double azimuth = 35.0 * std::numbers::pi / 180.0, elevation = 25.0 * std::numbers::pi / 180.0;
    const glm::dvec3 from(std::sin(azimuth) * std::cos(elevation), std::sin(elevation),
                          std::cos(azimuth) * std::cos(elevation));
    const double half_fov = vertical_fov_degrees * std::numbers::pi / 360.0;
    Camera camera;
    camera.name = "three-quarter view";
    camera.vertical_fov_degrees = vertical_fov_degrees;
    camera.target = centre;
    camera.position = centre + from * (radius / std::sin(half_fov));
    return camera;
}

}  // namespace ibl
