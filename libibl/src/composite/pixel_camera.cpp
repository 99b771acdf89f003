#include "pixel_camera.hpp"

#include <cmath>

#include <glm/trigonometric.hpp>

namespace ibl::detail {

double focal_length_px(double vertical_fov_degrees, double rows) {
    return 0.5 * rows / std::tan(glm::radians(vertical_fov_degrees) * 0.5);
}

double vertical_fov_for_focal_length(double focal_px, double rows) {
    return 2.0 * glm::degrees(std::atan(0.5 * rows / focal_px));
}

PixelCamera::PixelCamera(const Camera& camera, glm::ivec2 size) : origin_(camera.position), size_(size) {
    forward_ = glm::normalize(camera.target - camera.position);
    right_ = glm::normalize(glm::cross(forward_, camera.up));
    up_ = glm::cross(right_, forward_);
    tan_y_ = std::tan(glm::radians(camera.vertical_fov_degrees) * 0.5);
    tan_x_ = tan_y_ * double(size.x) / double(size.y);
}

}  // namespace ibl::detail
