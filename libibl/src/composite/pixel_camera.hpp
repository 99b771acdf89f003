#pragma once
// The one pinhole camera of the local image (docs/compositing.md): square pixels, the principal
// point at the image centre, the vertical field of view over the image's rows, roll from
// Camera::up; continuous pixel coordinates with row 0 at the top, so pixel (i, j) covers
// [i, i+1) x [j, j+1). The compositor's rays, the calibration's reprojection errors and the
// calibration viewer's overlay all go through it: what lines up in one lines up in the others.
#include <optional>

#include <glm/geometric.hpp>
#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

#include "ibl/camera.hpp"

namespace ibl::detail {

/// The focal length, in pixels, of a pinhole that sees `rows` rows under the vertical field of
/// view: the half height over tan(fov / 2).
double focal_length_px(double vertical_fov_degrees, double rows);

/// The vertical field of view of a pinhole of focal length `focal_px` pixels over `rows` rows: it
/// sees half the height under atan(rows / 2f).
double vertical_fov_for_focal_length(double focal_px, double rows);

class PixelCamera {
public:
    PixelCamera(const Camera& camera, glm::ivec2 size);

    const glm::dvec3& origin() const noexcept { return origin_; }
    /// Unit axes: along the view, the image's right, and its up (camera.up made orthogonal).
    const glm::dvec3& forward() const noexcept { return forward_; }
    const glm::dvec3& right() const noexcept { return right_; }
    const glm::dvec3& up() const noexcept { return up_; }

    /// The height the image spans at `depth` along the view.
    double view_height(double depth) const noexcept { return 2.0 * depth * tan_y_; }

    /// Unit direction through the continuous pixel position (x, y).
    glm::dvec3 ray(double x, double y) const noexcept {
        const double sx = (2.0 * x / size_.x - 1.0) * tan_x_, sy = (1.0 - 2.0 * y / size_.y) * tan_y_;
        return glm::normalize(forward_ + sx * right_ + sy * up_);
    }

    /// The continuous pixel position of a point; empty unless it is in front of the camera.
    std::optional<glm::dvec2> project(const glm::dvec3& p) const noexcept {
        const glm::dvec3 d = p - origin_;
        const double depth = glm::dot(d, forward_);
        if (!(depth > 0.0)) return std::nullopt;
        const double sx = glm::dot(d, right_) / (depth * tan_x_), sy = glm::dot(d, up_) / (depth * tan_y_);
        return glm::dvec2((sx + 1.0) * 0.5 * size_.x, (1.0 - sy) * 0.5 * size_.y);
    }

private:
    glm::dvec3 origin_, forward_, right_, up_;
    double tan_x_, tan_y_;  ///< Half the field of view's tangent across and down.
    glm::ivec2 size_;
};

}  // namespace ibl::detail
