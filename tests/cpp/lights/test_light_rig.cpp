// Light mapping: where each placement puts a light, with what intensity, and what hemisphere
// placement does with the lights it drops.
#include <cmath>
#include <limits>
#include <numbers>

#include <glm/geometric.hpp>
#include <gtest/gtest.h>

#include "ibl/error.hpp"
#include "ibl/light_rig.hpp"

namespace {

using glm::dvec3;
using std::numbers::pi;

ibl::Light light_towards(const dvec3& direction, const dvec3& irradiance) {
    ibl::Light light;
    light.direction = glm::normalize(direction);
    light.irradiance = irradiance;
    light.solid_angle = 0.01;
    return light;
}

void expect_near(const dvec3& got, const dvec3& expected, double tolerance) {
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(got[k], expected[k], tolerance) << "component " << k;
}

// Irradiance the rig gives a surface at its centre with normal n.
dvec3 rig_irradiance(const ibl::LightRig& rig, const dvec3& n) {
    dvec3 e = rig.ambient.irradiance(n);
    for (const ibl::PlacedLight& light : rig.lights) {
        const dvec3 to_light = light.directional ? light.direction : light.position - rig.center;
        const double distance2 = light.directional ? 1.0 : glm::dot(to_light, to_light);
        e += std::max(0.0, glm::dot(n, glm::normalize(to_light))) * light.intensity / distance2;
    }
    return e;
}

// Same sum for the light set itself, written out so the test does not lean on LightSet's own.
dvec3 set_irradiance(const ibl::LightSet& set, const dvec3& n) {
    dvec3 e = set.residual.irradiance(n);
    for (const ibl::Light& light : set.lights) e += std::max(0.0, glm::dot(n, light.direction)) * light.irradiance;
    return e;
}

ibl::LightSet two_lights() {
    ibl::LightSet set;
    set.lights = {light_towards({0.3, 1.0, 0.2}, {2.0, 1.5, 1.0}), light_towards({0.2, -1.0, -0.4}, {0.5, 0.7, 0.9})};
    set.residual.add(glm::normalize(dvec3(0.0, 1.0, 1.0)), dvec3(0.1, 0.2, 0.3));
    return set;
}

const ibl::Bounds unit_box{dvec3(-1.0), dvec3(1.0)};

TEST(LightRig, PlacementNamesRoundTrip) {
    for (auto placement : {ibl::LightPlacement::Directional, ibl::LightPlacement::Sphere, ibl::LightPlacement::Hemisphere,
                           ibl::LightPlacement::Box})
        EXPECT_EQ(ibl::parse_placement(ibl::placement_name(placement)), placement);
    try {
        ibl::parse_placement("dome");
        FAIL() << "expected ibl::Error";
    } catch (const ibl::Error& e) {
        const std::string message = e.what();
        EXPECT_NE(message.find("dome"), std::string::npos) << message;
        EXPECT_NE(message.find("hemisphere"), std::string::npos) << message;
    }
}

TEST(LightRig, DirectionalKeepsTheLights) {
    const ibl::LightSet set = two_lights();
    const ibl::LightRig rig = ibl::place_lights(set, unit_box);
    EXPECT_EQ(rig.placement, ibl::LightPlacement::Directional);
    ASSERT_EQ(rig.lights.size(), 2u);
    for (std::size_t i = 0; i < 2; ++i) {
        EXPECT_TRUE(rig.lights[i].directional);
        expect_near(rig.lights[i].direction, set.lights[i].direction, 1e-15);
        EXPECT_EQ(rig.lights[i].intensity, set.lights[i].irradiance);
    }
    EXPECT_EQ(rig.ambient.coefficients, set.residual.coefficients);
}

TEST(LightRig, SphereLightStraightUp) {
    ibl::LightSet set;
    const dvec3 E(1.0, 2.0, 3.0);
    set.lights = {light_towards({0.0, 1.0, 0.0}, E)};
    const dvec3 centre(1.0, 2.0, 3.0);
    const ibl::Bounds box{centre - 1.0, centre + 1.0};
    const ibl::LightRig rig = ibl::place_lights(set, box, {ibl::LightPlacement::Sphere, 2.0});
    ASSERT_EQ(rig.lights.size(), 1u);
    EXPECT_FALSE(rig.lights[0].directional);
    // Half-diagonal of a 2x2x2 box is sqrt(3); twice that is the radius.
    EXPECT_NEAR(rig.radius, 2.0 * std::sqrt(3.0), 1e-12);
    expect_near(rig.center, centre, 0.0);
    expect_near(rig.lights[0].position, centre + dvec3(0.0, 2.0 * std::sqrt(3.0), 0.0), 1e-12);
    expect_near(rig.lights[0].intensity, E * 12.0, 1e-12);
}

TEST(LightRig, PointLightsReproduceIrradianceAtTheCentre) {
    const ibl::LightSet set = two_lights();
    for (auto placement : {ibl::LightPlacement::Sphere, ibl::LightPlacement::Box}) {
        SCOPED_TRACE(std::string(ibl::placement_name(placement)));
        const ibl::LightRig rig = ibl::place_lights(set, {dvec3(-3, 0, -1), dvec3(1, 2, 5)}, {placement, 1.5});
        ASSERT_EQ(rig.lights.size(), 2u);
        for (const dvec3& n : {dvec3(0, 1, 0), dvec3(0, -1, 0), glm::normalize(dvec3(1, 1, -1))})
            expect_near(rig_irradiance(rig, n), set_irradiance(set, n), 1e-12);
    }
}

TEST(LightRig, BoxLightsSitOnTheScaledBox) {
    ibl::LightSet set;
    const dvec3 E(1.0);
    set.lights = {light_towards({1.0, 0.0, 0.0}, E), light_towards({1.0, 1.0, 0.0}, E)};
    // Box of half-extents (2, 1, 1) around (0, 1, 0); scaled by 2: (4, 2, 2).
    const ibl::Bounds bounds{dvec3(-2.0, 0.0, -1.0), dvec3(2.0, 2.0, 1.0)};
    const ibl::LightRig rig = ibl::place_lights(set, bounds, {ibl::LightPlacement::Box, 2.0});
    ASSERT_EQ(rig.lights.size(), 2u);
    expect_near(rig.lights[0].position, dvec3(4.0, 1.0, 0.0), 1e-12);
    expect_near(rig.lights[0].intensity, E * 16.0, 1e-12);
    // The diagonal leaves through the top face, y = 1 + 2, at x = 2.
    expect_near(rig.lights[1].position, dvec3(2.0, 3.0, 0.0), 1e-12);
    expect_near(rig.lights[1].intensity, E * 8.0, 1e-12);
}

TEST(LightRig, HemisphereFoldsDownwardLightsIntoAmbient) {
    const ibl::LightSet set = two_lights();
    const ibl::LightRig rig = ibl::place_lights(set, unit_box, {ibl::LightPlacement::Hemisphere, 2.0});
    ASSERT_EQ(rig.lights.size(), 1u) << "the light below the horizon is dropped";
    EXPECT_GT(rig.lights[0].position.y, 0.0);
    expect_near(rig.lights[0].direction, set.lights[0].direction, 0.0);

    // The dropped light lives on in the ambient as its SH projection.
    ibl::SphericalHarmonics9 expected = set.residual;
    expected.add(set.lights[1].direction, set.lights[1].irradiance);
    for (int k = 0; k < 9; ++k) expect_near(rig.ambient.coefficients[k], expected.coefficients[k], 1e-15);

    // Total irradiance is kept: averaged over all normals (the SH's constant term carries a delta
    // light's full power E/4 of mean irradiance) ...
    const int count = 20000;
    dvec3 rig_sum(0.0), set_sum(0.0);
    for (int i = 0; i < count; ++i) {
        const double y = 1.0 - 2.0 * (i + 0.5) / count, r = std::sqrt(1.0 - y * y), a = pi * (3.0 - std::sqrt(5.0)) * i;
        const dvec3 n(r * std::cos(a), y, r * std::sin(a));
        rig_sum += rig_irradiance(rig, n);
        set_sum += set_irradiance(set, n);
    }
    expect_near(rig_sum / double(count), set_sum / double(count), 1e-3);
    // ... and at an upward normal, which the dropped light never reached, the ambient adds back
    // only the ringing of a nine-term clamped cosine at its back (1/16 of E for a light straight
    // down, less here).
    const dvec3 up(0.0, 1.0, 0.0);
    const dvec3 difference = rig_irradiance(rig, up) - set_irradiance(set, up);
    for (int k = 0; k < 3; ++k) {
        EXPECT_GE(difference[k], 0.0);
        EXPECT_LE(difference[k], set.lights[1].irradiance[k] / 16.0 + 1e-12);
    }
}

TEST(LightRig, HemisphereKeepsHorizonLights) {
    ibl::LightSet set;
    set.lights = {light_towards({1.0, 0.0, 0.0}, dvec3(1.0))};
    EXPECT_EQ(ibl::place_lights(set, unit_box, {ibl::LightPlacement::Hemisphere, 2.0}).lights.size(), 1u);
}

TEST(LightRig, BadOptionsAndBoundsAreErrors) {
    const ibl::LightSet set = two_lights();
    const double nan = std::numeric_limits<double>::quiet_NaN();
    EXPECT_THROW(ibl::place_lights(set, unit_box, {ibl::LightPlacement::Sphere, 0.5}), ibl::Error);
    EXPECT_THROW(ibl::place_lights(set, unit_box, {ibl::LightPlacement::Sphere, nan}), ibl::Error);
    EXPECT_THROW(ibl::place_lights(set, {dvec3(1.0), dvec3(-1.0)}, {ibl::LightPlacement::Sphere, 2.0}), ibl::Error);
    EXPECT_THROW(ibl::place_lights(set, {dvec3(-1.0, nan, -1.0), dvec3(1.0)}, {}), ibl::Error);
    EXPECT_THROW(ibl::place_lights(set, {dvec3(0.0), dvec3(0.0)}, {ibl::LightPlacement::Sphere, 2.0}), ibl::Error);
    // A flat scene (a floor plan) has no box to put lights on, but a sphere works.
    const ibl::Bounds flat{dvec3(-1.0, 0.0, -1.0), dvec3(1.0, 0.0, 1.0)};
    EXPECT_THROW(ibl::place_lights(set, flat, {ibl::LightPlacement::Box, 2.0}), ibl::Error);
    EXPECT_NO_THROW(ibl::place_lights(set, flat, {ibl::LightPlacement::Sphere, 2.0}));
    try {
        ibl::place_lights(set, unit_box, {ibl::LightPlacement::Sphere, 0.5});
    } catch (const ibl::Error& e) {
        EXPECT_NE(std::string(e.what()).find("radius factor"), std::string::npos) << e.what();
    }
}

}  // namespace
