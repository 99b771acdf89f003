// The viewer's turntable camera: it starts where the camera was, circles counter-clockwise seen
// from above for positive yaw (the probes' rotation sense), never passes over the pole, pans in
// the view plane by view heights, and zooms by factors.
#include <cmath>
#include <numbers>

#include <glm/geometric.hpp>
#include <gtest/gtest.h>

#include "ibl/error.hpp"
#include "ibl/orbit_camera.hpp"

namespace {

ibl::Camera camera_at(const glm::dvec3& position, const glm::dvec3& target = glm::dvec3(0.0)) {
    ibl::Camera c;
    c.position = position;
    c.target = target;
    c.vertical_fov_degrees = 90.0;
    return c;
}

void expect_near(const glm::dvec3& a, const glm::dvec3& b, double tolerance = 1e-9) {
    EXPECT_NEAR(a.x, b.x, tolerance);
    EXPECT_NEAR(a.y, b.y, tolerance);
    EXPECT_NEAR(a.z, b.z, tolerance);
}

TEST(OrbitCamera, StartsWhereTheCameraWasAndKeepsItsLens) {
    ibl::Camera start = camera_at({3.0, 2.0, -4.0}, {1.0, 0.5, 0.0});
    start.near_plane = 0.1;
    start.far_plane = 50.0;
    const ibl::Camera c = ibl::OrbitCamera(start).camera();
    expect_near(c.position, start.position);
    expect_near(c.target, start.target);
    EXPECT_EQ(c.vertical_fov_degrees, 90.0);
    EXPECT_EQ(c.near_plane, 0.1);
    EXPECT_EQ(c.far_plane, 50.0);
}

TEST(OrbitCamera, PositiveYawTurnsCounterClockwiseSeenFromAbove) {
    ibl::OrbitCamera orbit(camera_at({0.0, 0.0, 5.0}));
    orbit.orbit(90.0, 0.0);
    expect_near(orbit.camera().position, {5.0, 0.0, 0.0});  // +Z to +X, as R_y(90°) turns it
    orbit.orbit(270.0, 0.0);
    expect_near(orbit.camera().position, {0.0, 0.0, 5.0});
}

TEST(OrbitCamera, PitchRaisesTheCameraAndStopsShortOfThePole) {
    ibl::OrbitCamera orbit(camera_at({0.0, 0.0, 2.0}));
    orbit.orbit(0.0, 30.0);
    expect_near(orbit.camera().position, {0.0, 1.0, std::sqrt(3.0)});
    orbit.orbit(0.0, 500.0);
    const ibl::Camera top = orbit.camera();
    EXPECT_NEAR(top.position.y, 2.0 * std::sin(89.0 * std::numbers::pi / 180.0), 1e-9);
    EXPECT_GT(top.position.z, 0.0);  // still on the near side: the view did not flip over
    EXPECT_NEAR(glm::length(top.position - top.target), 2.0, 1e-9);
}

TEST(OrbitCamera, PanMovesCameraAndTargetAcrossTheView) {
    ibl::OrbitCamera orbit(camera_at({0.0, 0.0, 4.0}));
    // At 4 m with a 90° field of view the view is 8 m high: a quarter of it is 2 m.
    orbit.pan(0.25, -0.5);
    const ibl::Camera c = orbit.camera();
    expect_near(c.target, {2.0, -4.0, 0.0});
    expect_near(c.position, {2.0, -4.0, 4.0});
}

TEST(OrbitCamera, ZoomScalesTheDistance) {
    ibl::OrbitCamera orbit(camera_at({0.0, 3.0, 4.0}));
    orbit.zoom(0.5);
    EXPECT_NEAR(orbit.distance(), 2.5, 1e-12);
    expect_near(orbit.camera().position, {0.0, 1.5, 2.0});
    EXPECT_THROW(orbit.zoom(0.0), ibl::Error);
}

TEST(OrbitCamera, RefusesACameraOnItsTarget) {
    EXPECT_THROW(ibl::OrbitCamera(camera_at({1.0, 1.0, 1.0}, {1.0, 1.0, 1.0})), ibl::Error);
}

}  // namespace
