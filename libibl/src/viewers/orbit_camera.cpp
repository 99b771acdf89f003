#include "ibl/orbit_camera.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include <glm/geometric.hpp>

#include "ibl/error.hpp"

namespace ibl {
namespace {

constexpr double degrees = std::numbers::pi / 180.0;
constexpr double max_pitch = 89.0 * degrees;

}  // namespace

OrbitCamera::OrbitCamera(const Camera& start) : lens_(start), target_(start.target) {
    const glm::dvec3 offset = start.position - start.target;
    distance_ = glm::length(offset);
    if (!(distance_ > 0.0)) throw Error("camera '" + start.name + "': position and target coincide");
    yaw_ = std::atan2(offset.x, offset.z);
    pitch_ = std::clamp(std::asin(std::clamp(offset.y / distance_, -1.0, 1.0)), -max_pitch, max_pitch);
}

void OrbitCamera::orbit(double yaw_degrees, double pitch_degrees) {
    yaw_ = std::remainder(yaw_ + yaw_degrees * degrees, 2.0 * std::numbers::pi);
    pitch_ = std::clamp(pitch_ + pitch_degrees * degrees, -max_pitch, max_pitch);
}

void OrbitCamera::pan(double right, double up) {
    const Camera c = camera();
    const glm::dvec3 forward = glm::normalize(c.target - c.position);
    const glm::dvec3 right_axis = glm::normalize(glm::cross(forward, c.up));
    const glm::dvec3 up_axis = glm::cross(right_axis, forward);
    const double view_height = 2.0 * distance_ * std::tan(lens_.vertical_fov_degrees * degrees * 0.5);
    target_ += (right_axis * right + up_axis * up) * view_height;
}

void OrbitCamera::zoom(double factor) {
    if (!(factor > 0.0)) throw Error("OrbitCamera::zoom: the factor must be positive");
    distance_ *= factor;
}

Camera OrbitCamera::camera() const {
    Camera c = lens_;
    c.target = target_;
    c.up = {0.0, 1.0, 0.0};
    c.position = target_ + distance_ * glm::dvec3(std::cos(pitch_) * std::sin(yaw_), std::sin(pitch_),
                                                  std::cos(pitch_) * std::cos(yaw_));
    return c;
}

}  // namespace ibl
