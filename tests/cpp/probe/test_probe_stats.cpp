// Probe statistics: known answers on probes made in memory, and the brightest region of real
// probes checked against where their sun or brightest lamp is seen to be.
#include <cmath>
#include <numbers>

#include <glm/geometric.hpp>
#include <gtest/gtest.h>

#include "ibl/color.hpp"
#include "ibl/probe.hpp"
#include "ibl/probe_stats.hpp"
#include "test_data.hpp"
#include "test_support.hpp"

using ibl::test::uniform_image;

namespace {

using glm::dvec3;
using std::numbers::pi;

void set_pixel(ibl::Image& image, int x, int y, float value) {
    for (int c = 0; c < 3; ++c) image.pixel(x, y)[c] = value;
}

double degrees_between(const dvec3& a, const dvec3& b) {
    return std::atan2(glm::length(glm::cross(a, b)), glm::dot(a, b)) * 180.0 / pi;
}

double pixel_solid_angle(const ibl::Probe& probe, int x, int y) {
    return probe.solid_angles()[std::size_t(y) * probe.width() + x];
}

TEST(ProbeStats, UniformProbe) {
    const double L = 0.5;
    const ibl::Probe probe(uniform_image(64, 32, float(L)), ibl::ProbeLayout::LatLong);
    const ibl::ProbeStatistics s = ibl::compute_statistics(probe);
    EXPECT_EQ(s.width, 64);
    EXPECT_EQ(s.height, 32);
    EXPECT_EQ(s.layout, ibl::ProbeLayout::LatLong);
    EXPECT_EQ(s.valid_pixels, 64 * 32);
    EXPECT_DOUBLE_EQ(s.min_luminance, L);
    EXPECT_DOUBLE_EQ(s.max_luminance, L);
    EXPECT_NEAR(s.mean_luminance, L, 1e-12);
    EXPECT_NEAR(s.total_luminous_power, 4.0 * pi * L, 1e-9);
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(s.total_power[c], 4.0 * pi * L, 1e-9);
    EXPECT_NEAR(s.dynamic_range_stops, 0.0, 1e-12);
    EXPECT_NEAR(s.robust_dynamic_range_stops, 0.0, 1e-12);
    // Everything is as bright as the peak: the brightest region is the whole sphere.
    EXPECT_NEAR(s.brightest_share, 1.0, 1e-9);
    EXPECT_NEAR(s.brightest_solid_angle, 4.0 * pi, 1e-9);
    EXPECT_NEAR(glm::length(s.brightest_direction), 1.0, 1e-12);
}

TEST(ProbeStats, MeanIsWeightedBySolidAngle) {
    // The top row is bright; its pixels cover little of the sphere, so the mean barely moves.
    ibl::Image image = uniform_image(64, 32, 1.0f);
    for (int x = 0; x < 64; ++x) set_pixel(image, x, 0, 101.0f);
    const ibl::Probe probe(std::move(image), ibl::ProbeLayout::LatLong);
    double top_row = 0.0;
    for (int x = 0; x < 64; ++x) top_row += pixel_solid_angle(probe, x, 0);
    const ibl::ProbeStatistics s = ibl::compute_statistics(probe);
    EXPECT_NEAR(s.mean_luminance, 1.0 + 100.0 * top_row / (4.0 * pi), 1e-12);
    EXPECT_LT(s.mean_luminance, 1.3) << "an unweighted mean would be 1 + 100/32";
}

TEST(ProbeStats, OneBrightPixel) {
    ibl::Image image = uniform_image(64, 32, 0.01f);
    set_pixel(image, 40, 10, 1000.0f);
    const ibl::Probe probe(std::move(image), ibl::ProbeLayout::LatLong);
    const ibl::ProbeStatistics s = ibl::compute_statistics(probe);

    const dvec3 expected = probe.pixel_direction(40, 10).value();
    EXPECT_NEAR(s.brightest_direction.x, expected.x, 1e-12);
    EXPECT_NEAR(s.brightest_direction.y, expected.y, 1e-12);
    EXPECT_NEAR(s.brightest_direction.z, expected.z, 1e-12);
    const double d_omega = pixel_solid_angle(probe, 40, 10);
    const double pixel_energy = 1000.0 * d_omega;
    EXPECT_NEAR(s.brightest_share, pixel_energy / s.total_luminous_power, 1e-12);
    EXPECT_NEAR(s.brightest_solid_angle, d_omega, 1e-15);
    EXPECT_NEAR(s.total_luminous_power, double(0.01f) * (4.0 * pi - d_omega) + pixel_energy, 1e-9);
    EXPECT_DOUBLE_EQ(s.max_luminance, 1000.0);
    EXPECT_NEAR(s.min_positive_luminance, 0.01, 1e-8);
    EXPECT_NEAR(s.dynamic_range_stops, std::log2(1000.0 / 0.01f), 1e-9);
}

TEST(ProbeStats, BrightestDirectionHonoursRotation) {
    ibl::Image image = uniform_image(64, 32, 0.01f);
    set_pixel(image, 40, 10, 1000.0f);
    const ibl::Probe plain(image, ibl::ProbeLayout::LatLong);
    const ibl::Probe turned(std::move(image), ibl::ProbeLayout::LatLong, 90.0);
    const dvec3 d = ibl::compute_statistics(plain).brightest_direction;
    // A quarter turn counter-clockwise seen from above takes +X to -Z and +Z to +X.
    const dvec3 expected(d.z, d.y, -d.x);
    const dvec3 got = ibl::compute_statistics(turned).brightest_direction;
    EXPECT_LT(degrees_between(got, expected), 1e-9);
}

TEST(ProbeStats, RegionWrapsAroundTheSeam) {
    // A light split by the left/right border (+Z): its two halves are one region, centred on +Z.
    ibl::Image image = uniform_image(64, 32, 0.01f);
    for (int y = 15; y <= 16; ++y) {
        set_pixel(image, 0, y, 500.0f);
        set_pixel(image, 63, y, 500.0f);
    }
    const ibl::Probe probe(std::move(image), ibl::ProbeLayout::LatLong);
    const ibl::ProbeStatistics s = ibl::compute_statistics(probe);
    EXPECT_LT(degrees_between(s.brightest_direction, dvec3(0, 0, 1)), 1e-9);
    double d_omega = 0.0;
    for (int y = 15; y <= 16; ++y) d_omega += pixel_solid_angle(probe, 0, y) + pixel_solid_angle(probe, 63, y);
    EXPECT_NEAR(s.brightest_solid_angle, d_omega, 1e-15);
    EXPECT_NEAR(s.brightest_share, 500.0 * d_omega / s.total_luminous_power, 1e-12);
}

TEST(ProbeStats, RegionCrossesThePole) {
    // Bright pixels on opposite meridians of the top row touch across the zenith: one region, +Y.
    ibl::Image image = uniform_image(64, 32, 0.01f);
    set_pixel(image, 5, 0, 500.0f);
    set_pixel(image, 37, 0, 500.0f);
    const ibl::Probe probe(std::move(image), ibl::ProbeLayout::LatLong);
    const ibl::ProbeStatistics s = ibl::compute_statistics(probe);
    EXPECT_LT(degrees_between(s.brightest_direction, dvec3(0, 1, 0)), 1e-9);
    EXPECT_NEAR(s.brightest_solid_angle, 2.0 * pixel_solid_angle(probe, 5, 0), 1e-15);
}

TEST(ProbeStats, BlurPrefersASourceOverALoneHotPixel) {
    // A 3x3 lamp of 100 outshines, once lightly blurred, a single pixel of 400 elsewhere.
    ibl::Image image = uniform_image(256, 128, 0.01f);
    set_pixel(image, 200, 100, 400.0f);
    for (int y = 30; y < 33; ++y)
        for (int x = 60; x < 63; ++x) set_pixel(image, x, y, 100.0f);
    const ibl::Probe probe(std::move(image), ibl::ProbeLayout::LatLong);
    const ibl::ProbeStatistics s = ibl::compute_statistics(probe);
    EXPECT_LT(degrees_between(s.brightest_direction, probe.pixel_direction(61, 31).value()), 0.5);
    EXPECT_DOUBLE_EQ(s.max_luminance, 400.0);
}

TEST(ProbeStats, RobustDynamicRangeIgnoresOutliers) {
    // 2046 pixels of 1 or 4, one of 1/1024 and one of 1024: 20 stops in full, 2 robust.
    ibl::Image image = uniform_image(64, 32, 1.0f);
    for (int y = 16; y < 32; ++y)
        for (int x = 0; x < 64; ++x) set_pixel(image, x, y, 4.0f);
    set_pixel(image, 3, 3, 1.0f / 1024.0f);
    set_pixel(image, 9, 20, 1024.0f);
    const ibl::ProbeStatistics s = ibl::compute_statistics(ibl::Probe(std::move(image), ibl::ProbeLayout::LatLong));
    EXPECT_NEAR(s.dynamic_range_stops, 20.0, 1e-9);
    EXPECT_NEAR(s.robust_dynamic_range_stops, 2.0, 1e-9);
    EXPECT_NEAR(s.min_luminance, 1.0 / 1024.0, 1e-9);
}

TEST(ProbeStats, OtherLayoutsFindTheSameRegion) {
    ibl::Image image = uniform_image(512, 256, 0.05f);
    for (int y = 80; y < 84; ++y)
        for (int x = 340; x < 344; ++x) set_pixel(image, x, y, 300.0f);
    const ibl::Probe latlong(std::move(image), ibl::ProbeLayout::LatLong);
    const ibl::ProbeStatistics reference = ibl::compute_statistics(latlong);
    for (ibl::ProbeLayout layout : {ibl::ProbeLayout::VerticalCross, ibl::ProbeLayout::Angular, ibl::ProbeLayout::CubeStrip}) {
        const ibl::AspectRatio aspect = ibl::layout_aspect(layout);
        // Cube faces of 128 pixels, an angular map of 512: about the source's resolution.
        const int cell = aspect.width == aspect.height ? 512 : 128;
        const ibl::Probe other = latlong.resampled(layout, aspect.width * cell, aspect.height * cell, 4);
        const ibl::ProbeStatistics s = ibl::compute_statistics(other);
        SCOPED_TRACE(std::string(ibl::layout_name(layout)));
        EXPECT_EQ(s.layout, layout);
        // Within a source pixel (0.7 degrees); the share within 15%, as resampling spreads the
        // source's edge across the threshold.
        EXPECT_LT(degrees_between(s.brightest_direction, reference.brightest_direction), 0.7);
        EXPECT_NEAR(s.brightest_share, reference.brightest_share, 0.15 * reference.brightest_share);
        EXPECT_NEAR(s.total_luminous_power, reference.total_luminous_power, 0.01 * reference.total_luminous_power);
    }
}

// Where each blender-data probe's brightest source is, read off crops of the images (as
// lat-long rectangles u0, v0, u1, v1): the sun of the outdoor probes (all but night stand it at
// u = 0.6), the brightest lamp of the others, and for courtyard, whose sun is out of view, its
// sunlit wall. The sun and lamp boxes are about 2 degrees either way.
struct KnownSource {
    const char* name;
    double u0, v0, u1, v1;
};

TEST(ProbeStats, BlenderProbesBrightestRegionIsOnTheSource) {
    for (const KnownSource& known : {
             KnownSource{"city", 0.594, 0.223, 0.606, 0.245},       // sun beside a crane
             KnownSource{"courtyard", 0.30, 0.41, 0.39, 0.53},      // sunlit yellow wall
             KnownSource{"forest", 0.594, 0.381, 0.606, 0.403},     // sun behind a tree
             KnownSource{"interior", 0.249, 0.173, 0.261, 0.195},   // ceiling spot lamp
             KnownSource{"night", 0.276, 0.453, 0.288, 0.475},      // street lamp
             KnownSource{"studio", 0.684, 0.462, 0.696, 0.484},     // round softbox, right
             KnownSource{"sunrise", 0.594, 0.444, 0.606, 0.466},    // sun in haze
             KnownSource{"sunset", 0.594, 0.470, 0.606, 0.492},     // sun on the horizon
         }) {
        SCOPED_TRACE(known.name);
        IBL_REQUIRE_FILE(path, ibl::test::blender_probe(known.name));
        const ibl::Probe probe = ibl::Probe::load(path);
        const ibl::ProbeStatistics s = ibl::compute_statistics(probe);
        const dvec3& d = s.brightest_direction;
        const double u = 0.5 + std::atan2(d.x, -d.z) / (2.0 * pi), v = std::acos(d.y) / pi;
        EXPECT_TRUE(u >= known.u0 && u <= known.u1 && v >= known.v0 && v <= known.v1) << "u " << u << ", v " << v;
        EXPECT_GT(s.brightest_share, 0.01);
        EXPECT_LE(s.brightest_share, 1.0);
        EXPECT_LT(s.brightest_solid_angle, 0.1);
    }
}

TEST(ProbeStats, KernerMatchesPublishedFigures) {
    // SOURCES.md's figures for OpenEXR's Kerner probe: Lmax 1678, 18.6 stops full, 7.7 robust.
    IBL_REQUIRE_FILE(path, ibl::test::data_file("probes/KernerEnvLatLong.exr"));
    const ibl::ProbeStatistics s = ibl::compute_statistics(ibl::Probe::load(path));
    EXPECT_NEAR(s.max_luminance, 1678.0, 1.0);
    EXPECT_NEAR(s.dynamic_range_stops, 18.6, 0.05);
    EXPECT_NEAR(s.robust_dynamic_range_stops, 7.7, 0.05);
}

}  // namespace
