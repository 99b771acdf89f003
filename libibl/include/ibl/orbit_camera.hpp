#pragma once
#include "ibl/camera.hpp"
#include "ibl/export.hpp"

namespace ibl {

/// Turntable control of a camera for interactive viewers: the camera circles a target point at a
/// distance, with world +Y up (DESIGN.md), so it never rolls and the horizon stays level.
class IBL_API OrbitCamera {
public:
    /// Starts from a camera: its target, its distance to it, its direction; the field of view and
    /// clip planes are kept. Throws ibl::Error when position and target coincide.
    explicit OrbitCamera(const Camera& start);

    /// Circles the target: yaw about +Y (positive counter-clockwise seen from above), pitch up
    /// over the target (positive raises the camera). Pitch stops 1° short of straight up or down,
    /// where "up" would be undefined.
    void orbit(double yaw_degrees, double pitch_degrees);
    /// Moves camera and target together across the view: by `right` and `up` times the height of
    /// the view at the target's distance, so a drag moves the model with the pointer.
    void pan(double right, double up);
    /// Multiplies the distance to the target (below 1 comes closer); the factor must be positive.
    void zoom(double factor);

    Camera camera() const;
    double distance() const noexcept { return distance_; }

private:
    Camera lens_;  // name, field of view and clip planes of the start camera
    glm::dvec3 target_;
    double distance_, yaw_, pitch_;  // yaw from +Z towards +X, pitch from the horizon, radians
};

}  // namespace ibl
