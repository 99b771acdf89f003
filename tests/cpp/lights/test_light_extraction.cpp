// Light extraction: known answers on probes made in memory (one bright pixel, a uniform sky),
// invariance under layout and rotation, energy conservation, and real probes.
#include <algorithm>
#include <cmath>
#include <iostream>
#include <numbers>
#include <string>
#include <vector>

#include <glm/geometric.hpp>
#include <gtest/gtest.h>

#include "ibl/color.hpp"
#include "ibl/error.hpp"
#include "ibl/irradiance.hpp"
#include "ibl/light_extraction.hpp"
#include "ibl/log.hpp"
#include "ibl/probe.hpp"
#include "ibl/probe_stats.hpp"
#include "test_data.hpp"
// Internal and header-only: the exact search Lloyd relaxation runs, checked against a linear scan.
#include "../../../libibl/src/lights/nearest_site.hpp"
#include "test_support.hpp"

using ibl::test::uniform_image;

namespace {

using glm::dvec3;
using std::numbers::pi;

const ibl::LightMethod all_methods[] = {ibl::LightMethod::Brightest, ibl::LightMethod::MedianCut,
                                        ibl::LightMethod::Lloyd};

double degrees_between(const dvec3& a, const dvec3& b) {
    return std::atan2(glm::length(glm::cross(a, b)), glm::dot(a, b)) * 180.0 / pi;
}

ibl::LightSet extract(const ibl::Probe& probe, ibl::LightMethod method, int count = 0) {
    ibl::ExtractionOptions options;
    options.method = method;
    options.count = count;
    return ibl::extract_lights(probe, options);
}

const ibl::Light& strongest(const ibl::LightSet& set) {
    return *std::max_element(set.lights.begin(), set.lights.end(), [](const ibl::Light& a, const ibl::Light& b) {
        return ibl::luminance(a.irradiance) < ibl::luminance(b.irradiance);
    });
}

double nearest_light_degrees(const ibl::LightSet& set, const dvec3& d) {
    double best = 180.0;
    for (const ibl::Light& l : set.lights) best = std::min(best, degrees_between(l.direction, d));
    return best;
}

/// Collects warnings for the life of the object.
struct WarningCapture {
    std::vector<std::string> messages;
    ibl::WarningHandler previous;
    WarningCapture() { previous = ibl::set_warning_handler([this](const std::string& m) { messages.push_back(m); }); }
    ~WarningCapture() { ibl::set_warning_handler(previous); }
};

// --- One bright pixel -------------------------------------------------------------------------

struct BrightPixel {
    int x = 41, y = 11;
    float value = 1000.0f;
    ibl::Probe probe{make(), ibl::ProbeLayout::LatLong, 0.0, "bright pixel"};
    ibl::Image make() const {
        ibl::Image image(64, 32, 3);
        for (int c = 0; c < 3; ++c) image.pixel(x, y)[c] = value;
        return image;
    }
    dvec3 direction() const { return *probe.pixel_direction(x, y); }
    double solid_angle() const { return probe.solid_angles()[std::size_t(y) * 64 + x]; }
    // The largest angle across a pixel at this row: its diagonal.
    double pixel_degrees() const {
        const double theta = pi * (y + 0.5) / 32;
        return std::hypot(360.0 / 64 * std::sin(theta), 180.0 / 32);
    }
};

TEST(LightExtraction, BrightPixelGivesOneExactBrightestLight) {
    const BrightPixel bp;
    const ibl::LightSet set = extract(bp.probe, ibl::LightMethod::Brightest, 1);
    ASSERT_EQ(set.lights.size(), 1u);
    const ibl::Light& l = set.lights[0];
    EXPECT_LT(glm::length(l.direction - bp.direction()), 1e-9);
    EXPECT_NEAR(l.solid_angle, bp.solid_angle(), 1e-15);
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(l.irradiance[c], bp.value * bp.solid_angle(), 1e-12);
    // Everything the probe holds is in that light: nothing is left for the residual (but the
    // rounding of project_probe's float lanes, latlong_grid.hpp).
    for (const dvec3& c : set.residual.coefficients) EXPECT_LT(glm::length(c), 1e-6 * bp.value * bp.solid_angle());
}

TEST(LightExtraction, BrightPixelIsTheStrongestMedianCutAndLloydLight) {
    const BrightPixel bp;
    for (ibl::LightMethod m : {ibl::LightMethod::MedianCut, ibl::LightMethod::Lloyd}) {
        WarningCapture quiet;  // Lloyd finds light in one place only and says so
        const ibl::LightSet set = extract(bp.probe, m, 16);
        const ibl::Light& l = strongest(set);
        EXPECT_LT(degrees_between(l.direction, bp.direction()), bp.pixel_degrees()) << ibl::method_name(m);
        // The centroid of a region holding one lit pixel is that pixel's centre.
        EXPECT_LT(glm::length(l.direction - bp.direction()), 1e-6) << ibl::method_name(m);
        EXPECT_NEAR(l.irradiance.g, bp.value * bp.solid_angle(), 1e-9) << ibl::method_name(m);
    }
}

// --- A uniform sky ----------------------------------------------------------------------------

TEST(LightExtraction, UniformProbeLightsPlusResidualGivePiL) {
    const double L = 0.25;
    const ibl::Probe probe(uniform_image(128, 64, float(L)), ibl::ProbeLayout::LatLong);
    for (ibl::LightMethod m : all_methods) {
        const ibl::LightSet set = extract(probe, m);
        for (const dvec3& n : ibl::sphere_normals(64)) {
            const dvec3 e = set.irradiance(n);
            // 2%: the SH residual subtracts the lights' band-limited projection, not their
            // exact clamped cosine; with lights spread evenly the difference is small.
            for (int c = 0; c < 3; ++c) EXPECT_NEAR(e[c], pi * L, 0.02 * pi * L) << ibl::method_name(m);
        }
    }
}

// --- Energy, rotation, regions ----------------------------------------------------------------

TEST(LightExtraction, MedianCutConservesEnergy) {
    IBL_REQUIRE_FILE(path, ibl::test::blender_probe("sunset"));
    const ibl::Probe probe = ibl::Probe::load(path);
    const dvec3 total = probe.total_power();
    for (int count : {1, 8, 64, 256}) {
        const ibl::LightSet set = extract(probe, ibl::LightMethod::MedianCut, count);
        ASSERT_EQ(int(set.lights.size()), count);
        const dvec3 power = set.light_power();
        for (int c = 0; c < 3; ++c) EXPECT_NEAR(power[c], total[c], 1e-4 * total[c]) << count;
        double solid_angle = 0.0;
        for (const ibl::Light& l : set.lights) solid_angle += l.solid_angle;
        EXPECT_NEAR(solid_angle, 4.0 * pi, 1e-9);
    }
}

TEST(LightExtraction, LloydConservesEnergyOfNativePixels) {
    IBL_REQUIRE_FILE(path, ibl::test::blender_probe("courtyard"));
    const ibl::Probe probe = ibl::Probe::load(path);
    const ibl::LightSet set = extract(probe, ibl::LightMethod::Lloyd, 64);
    const dvec3 total = probe.total_power(), power = set.light_power();
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(power[c], total[c], 1e-9 * total[c]);
}

TEST(LightExtraction, LloydNearestSiteSearchIsExact) {
    IBL_REQUIRE_FILE(path, ibl::test::blender_probe("sunrise"));
    // Real sites, huddled round the sun and sparse elsewhere; every cell of a Lloyd-sized working
    // grid, from a neighbour's site (as Lloyd starts) and from an arbitrary one (the long way).
    std::vector<dvec3> sites;
    for (const ibl::Light& l : extract(ibl::Probe::load(path), ibl::LightMethod::Lloyd, 64).lights)
        sites.push_back(l.direction);
    const ibl::detail::NearestSite nearest(sites);
    const int w = 512, h = 256;
    int previous = 0, mismatches = 0;
    for (int k = 0; k < w * h; ++k) {
        const double phi = 2.0 * pi * ((k % w + 0.5) / w - 0.5), theta = pi * (k / w + 0.5) / h;
        const dvec3 d(std::sin(theta) * std::sin(phi), std::cos(theta), -std::sin(theta) * std::cos(phi));
        const int expected = ibl::detail::nearest_site_linear(d, sites);
        mismatches += nearest(d, previous) != expected;
        mismatches += nearest(d, int((k * 7919L) % long(sites.size()))) != expected;
        previous = expected;
    }
    EXPECT_EQ(mismatches, 0);

    // Exact ties (directions equidistant from two, three or four octahedron corners, one corner
    // given twice) go to the lowest index, as the linear scan has them, from every guess.
    const std::vector<dvec3> corners = {{1, 0, 0}, {0, 1, 0}, {-1, 0, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}, {0, 1, 0}};
    const ibl::detail::NearestSite corner_search(corners);
    for (int x = -1; x <= 1; ++x)
        for (int y = -1; y <= 1; ++y)
            for (int z = -1; z <= 1; ++z) {
                if (x == 0 && y == 0 && z == 0) continue;
                const dvec3 d = glm::normalize(dvec3(x, y, z));
                for (int guess = 0; guess < int(corners.size()); ++guess)
                    EXPECT_EQ(corner_search(d, guess), ibl::detail::nearest_site_linear(d, corners))
                        << x << " " << y << " " << z << " from " << guess;
            }
}

TEST(LightExtraction, RotatingTheProbeRotatesTheLightsAndRegions) {
    IBL_REQUIRE_FILE(path, ibl::test::blender_probe("sunrise"));
    const ibl::Probe probe = ibl::Probe::load(path);
    ibl::ProbeLoadOptions turned;
    turned.rotation_degrees = 100.0;
    const ibl::Probe rotated = ibl::Probe::load(path, turned);
    const glm::dmat3 turn = rotated.to_world() * probe.from_world();
    for (ibl::LightMethod m : all_methods) {
        const ibl::LightSet a = extract(probe, m), b = extract(rotated, m);
        ASSERT_EQ(a.lights.size(), b.lights.size());
        for (std::size_t k = 0; k < a.lights.size(); ++k)
            EXPECT_LT(degrees_between(turn * a.lights[k].direction, b.lights[k].direction), 1e-6) << ibl::method_name(m);
        EXPECT_DOUBLE_EQ(b.probe_rotation_degrees, 100.0);
    }
    // Each median-cut light lies inside its region, in world u and v.
    for (const ibl::LightSet& set : {extract(probe, ibl::LightMethod::MedianCut), extract(rotated, ibl::LightMethod::MedianCut)})
        for (const ibl::Light& l : set.lights) {
            const double u = 0.5 + std::atan2(l.direction.x, -l.direction.z) / (2.0 * pi);
            const double uw = u - std::floor(u), v = std::acos(l.direction.y) / pi;
            ASSERT_FALSE(l.region.empty());
            const bool inside = std::any_of(l.region.begin(), l.region.end(), [&](const ibl::LatLongRect& r) {
                return uw >= r.u0 - 1e-9 && uw <= r.u1 + 1e-9 && v >= r.v0 - 1e-9 && v <= r.v1 + 1e-9;
            });
            EXPECT_TRUE(inside) << "u=" << uw << " v=" << v;
        }
}

// --- Layouts ----------------------------------------------------------------------------------

TEST(LightExtraction, EveryLayoutGivesTheSameBrightestLight) {
    IBL_REQUIRE_FILE(path, ibl::test::blender_probe("sunset"));
    const ibl::Probe latlong = ibl::Probe::load(path);
    const dvec3 reference = extract(latlong, ibl::LightMethod::Brightest, 1).lights[0].direction;
    const struct { ibl::ProbeLayout layout; int w, h; } layouts[] = {
        {ibl::ProbeLayout::Angular, 1024, 1024},       {ibl::ProbeLayout::MirrorBall, 1024, 1024},
        {ibl::ProbeLayout::VerticalCross, 768, 1024},  {ibl::ProbeLayout::HorizontalCross, 1024, 768},
        {ibl::ProbeLayout::CubeStrip, 256, 1536},
    };
    // The lat-long pixel is 0.35° wide; the resampled layouts' pixels are 0.35° (cube faces of
    // 256) up to 0.7° (the mirror ball's rim), and resampling blurs the peak by about a pixel:
    // 1° is two lat-long pixels.
    for (const auto& l : layouts) {
        const ibl::Probe other = latlong.resampled(l.layout, l.w, l.h, 2);
        const ibl::LightSet set = extract(other, ibl::LightMethod::Brightest, 1);
        EXPECT_LT(degrees_between(set.lights[0].direction, reference), 1.0) << ibl::layout_name(l.layout);
        // Median cut and Lloyd see the layout through their lat-long working grid: whatever
        // the layout, the lights carry the probe's energy.
        const dvec3 total = other.total_power();
        for (ibl::LightMethod m : {ibl::LightMethod::MedianCut, ibl::LightMethod::Lloyd}) {
            const dvec3 power = extract(other, m).light_power();
            for (int c = 0; c < 3; ++c)
                EXPECT_NEAR(power[c], total[c], 0.01 * total[c]) << ibl::layout_name(l.layout) << " " << ibl::method_name(m);
        }
    }
}

/// The strongest lights of two probes of one scene agree: each of a's `count` strongest
/// brightest-with-separation lights has one of b's within `degrees`.
void expect_same_strongest_lights(const ibl::Probe& a, const ibl::Probe& b, double degrees) {
    ibl::ExtractionOptions o;
    o.method = ibl::LightMethod::Brightest;
    o.count = 4;
    o.separation_degrees = 15.0;
    const ibl::LightSet la = ibl::extract_lights(a, o), lb = ibl::extract_lights(b, o);
    for (const ibl::Light& l : la.lights)
        EXPECT_LT(nearest_light_degrees(lb, l.direction), degrees) << a.name() << " vs " << b.name();
    for (const ibl::LightSet* s : {&la, &lb})
        for (const ibl::Light& l : s->lights) EXPECT_GT(l.solid_angle, 0.0);  // never a watermark pixel
    // Median-cut lights all carry the same energy, so "strongest" means densest: the light of
    // highest radiance, the sun's region. Both probes are cut on the same lat-long grid, since
    // region boundaries follow the working resolution.
    o.method = ibl::LightMethod::MedianCut;
    o.count = 64;
    o.separation_degrees = 0.0;
    o.working_width = 1024;
    auto densest = [](const ibl::LightSet& s) {
        return std::max_element(s.lights.begin(), s.lights.end(), [](const ibl::Light& x, const ibl::Light& y) {
                   return ibl::luminance(x.irradiance) / x.solid_angle < ibl::luminance(y.irradiance) / y.solid_angle;
               })->direction;
    };
    EXPECT_LT(degrees_between(densest(ibl::extract_lights(a, o)), densest(ibl::extract_lights(b, o))), degrees)
        << a.name() << " vs " << b.name() << " median-cut";
}

TEST(LightExtraction, GraceCathedralCrossAndLatLongAgree) {
    IBL_REQUIRE_FILE(cross, ibl::test::data_file("probes/grace_cross.hdr"));
    IBL_REQUIRE_FILE(latlong, ibl::test::data_file("probes/grace_latlong.exr"));
    // pbrt-v2's file stores its bottom row first (test_probe.cpp shows it).
    ibl::ProbeLoadOptions flipped;
    flipped.flip_vertical = true;
    expect_same_strongest_lights(ibl::Probe::load(cross), ibl::Probe::load(latlong, flipped), 1.0);
}

TEST(LightExtraction, RnlAngularMapAndCrossAgree) {
    IBL_REQUIRE_FILE(angular, ibl::test::data_file("probes/rnl_probe.hdr"));
    IBL_REQUIRE_FILE(cross, ibl::test::data_file("probes/rnl_cross.hdr"));
    expect_same_strongest_lights(ibl::Probe::load(angular), ibl::Probe::load(cross), 1.0);
}

// --- Real probes ------------------------------------------------------------------------------

class BlenderProbe : public ::testing::TestWithParam<const char*> {};

TEST_P(BlenderProbe, EveryMethodPutsALightOnTheBrightestRegion) {
    IBL_REQUIRE_FILE(path, ibl::test::blender_probe(GetParam()));
    const ibl::Probe probe = ibl::Probe::load(path);
    const ibl::ProbeStatistics stats = ibl::compute_statistics(probe);
    // 2° for a compact sun. courtyard has none: its brightest region is a 0.065 sr glow (8°
    // in radius) whose peak pixels lie 4.7° from its energy centroid, and its brightest pixel
    // is elsewhere; pixel lights cannot sit on such a centroid, so there the bound is the
    // region's own angular radius.
    const double radius_degrees = std::sqrt(stats.brightest_solid_angle / pi) * 180.0 / pi;
    const double bound = std::max(2.0, radius_degrees);
    for (ibl::LightMethod m : all_methods) {
        const ibl::LightSet set = extract(probe, m);
        EXPECT_LT(nearest_light_degrees(set, stats.brightest_direction), bound) << GetParam() << " " << ibl::method_name(m);
    }
}

INSTANTIATE_TEST_SUITE_P(LightExtraction, BlenderProbe,
                         ::testing::Values("city", "courtyard", "forest", "interior", "night", "studio", "sunrise",
                                           "sunset"));

TEST(LightExtraction, IrradianceErrorOnARealProbe) {
    IBL_REQUIRE_FILE(path, ibl::test::data_file("probes/grace_latlong.exr"));
    ibl::ProbeLoadOptions flipped;
    flipped.flip_vertical = true;
    const ibl::Probe probe = ibl::Probe::load(path, flipped);
    const auto normals = ibl::sphere_normals(256);
    struct { ibl::LightMethod method; int count; double bound; } cases[] = {
        {ibl::LightMethod::Brightest, 49, 0.10},
        {ibl::LightMethod::MedianCut, 64, 0.05},
        {ibl::LightMethod::Lloyd, 64, 0.05},
    };
    for (const auto& c : cases) {
        const ibl::IrradianceError e = ibl::irradiance_error(probe, extract(probe, c.method, c.count), normals);
        const std::string name = std::string(ibl::method_name(c.method)) + "_" + std::to_string(c.count);
        std::cout << "irradiance error, grace_latlong, " << name << ": mean " << e.mean_relative << ", rms "
                  << e.rms_relative << ", max " << e.max_relative << " over " << e.normals << " normals\n";
        ::testing::Test::RecordProperty(name + "_mean_relative", std::to_string(e.mean_relative));
        ::testing::Test::RecordProperty(name + "_max_relative", std::to_string(e.max_relative));
        EXPECT_LT(e.mean_relative, c.bound) << name;
    }
}

TEST(LightExtraction, ProvenanceAndParametersAreRecorded) {
    IBL_REQUIRE_FILE(path, ibl::test::blender_probe("forest"));
    const ibl::Probe probe = ibl::Probe::load(path);
    ibl::ExtractionOptions o;
    o.method = ibl::LightMethod::Lloyd;
    o.iterations = 7;
    const ibl::LightSet set = ibl::extract_lights(probe, o);
    EXPECT_EQ(set.method, "lloyd");
    EXPECT_EQ(set.parameters.at("count"), 64.0);
    EXPECT_EQ(set.parameters.at("iterations"), 7.0);
    EXPECT_EQ(set.probe_file, path.string());
    EXPECT_EQ(set.probe_sha256.size(), 64u);
    EXPECT_EQ(set.probe_width, 1024);
    EXPECT_EQ(set.probe_height, 512);
    EXPECT_EQ(set.probe_layout, ibl::ProbeLayout::LatLong);
    const ibl::Probe in_memory(uniform_image(64, 32, 1.0f), ibl::ProbeLayout::LatLong);
    EXPECT_TRUE(ibl::extract_lights(in_memory).probe_sha256.empty());
}

// --- Bad input --------------------------------------------------------------------------------

TEST(LightExtraction, MethodNamesRoundTrip) {
    for (ibl::LightMethod m : all_methods) EXPECT_EQ(ibl::parse_method(ibl::method_name(m)), m);
    try {
        ibl::parse_method("k-means");
        FAIL() << "no error";
    } catch (const ibl::Error& e) {
        EXPECT_NE(std::string(e.what()).find("median-cut"), std::string::npos) << e.what();
    }
    EXPECT_EQ(ibl::default_light_count(ibl::LightMethod::Brightest), 49);
    EXPECT_EQ(ibl::default_light_count(ibl::LightMethod::MedianCut), 256);
}

TEST(LightExtraction, BadOptionsAreRefused) {
    const ibl::Probe probe(uniform_image(64, 32, 1.0f), ibl::ProbeLayout::LatLong);
    ibl::ExtractionOptions o;
    for (ibl::LightMethod m : all_methods) {
        o.method = m;
        o.count = -3;
        EXPECT_THROW(ibl::extract_lights(probe, o), ibl::Error) << ibl::method_name(m);
        // 0 asks for the method's default, as the header documents.
        o.count = 0;
        EXPECT_EQ(int(ibl::extract_lights(probe, o).lights.size()), ibl::default_light_count(m));
    }
    o.method = ibl::LightMethod::MedianCut;
    o.count = 49;
    try {
        ibl::extract_lights(probe, o);
        FAIL() << "no error";
    } catch (const ibl::Error& e) {
        EXPECT_EQ(std::string(e.what()), "median-cut makes 2^k lights; 49 is not a power of two (try 32 or 64)");
    }
    o = {};
    o.method = ibl::LightMethod::Brightest;
    o.separation_degrees = -1.0;
    EXPECT_THROW(ibl::extract_lights(probe, o), ibl::Error);
    o = {};
    o.working_width = 7;
    EXPECT_THROW(ibl::extract_lights(probe, o), ibl::Error);
    o = {};
    o.method = ibl::LightMethod::Lloyd;
    o.iterations = -1;
    EXPECT_THROW(ibl::extract_lights(probe, o), ibl::Error);
}

TEST(LightExtraction, CountAbovePixelCountIsClampedWithAWarning) {
    const ibl::Probe probe(uniform_image(16, 8, 1.0f), ibl::ProbeLayout::LatLong, 0.0, "tiny");
    struct { ibl::LightMethod method; int count, expected; } cases[] = {
        {ibl::LightMethod::Brightest, 500, 128},
        {ibl::LightMethod::MedianCut, 1024, 128},
        {ibl::LightMethod::Lloyd, 500, 128},
    };
    for (const auto& c : cases) {
        WarningCapture warnings;
        ibl::ExtractionOptions o;
        o.method = c.method;
        o.count = c.count;
        o.working_width = c.method == ibl::LightMethod::Lloyd ? 16 : 0;
        const ibl::LightSet set = ibl::extract_lights(probe, o);
        EXPECT_EQ(int(set.lights.size()), c.expected) << ibl::method_name(c.method);
        ASSERT_FALSE(warnings.messages.empty()) << ibl::method_name(c.method);
        EXPECT_EQ(warnings.messages[0], std::string(ibl::method_name(c.method)) + ": count " + std::to_string(c.count) +
                                            " exceeds the 128 lights probe 'tiny' can hold; using 128");
    }
}

TEST(LightExtraction, BrightestSeparationKeepsLightsApart) {
    IBL_REQUIRE_FILE(path, ibl::test::blender_probe("sunrise"));
    const ibl::Probe probe = ibl::Probe::load(path);
    ibl::ExtractionOptions o;
    o.method = ibl::LightMethod::Brightest;
    o.separation_degrees = 10.0;
    const ibl::LightSet set = ibl::extract_lights(probe, o);
    ASSERT_EQ(set.lights.size(), 49u);
    for (std::size_t a = 0; a < set.lights.size(); ++a)
        for (std::size_t b = a + 1; b < set.lights.size(); ++b)
            EXPECT_GE(degrees_between(set.lights[a].direction, set.lights[b].direction), 10.0 - 1e-9);
    // Without separation the first light is the same pixel; the others huddle around it.
    o.separation_degrees = 0.0;
    const ibl::LightSet raw = ibl::extract_lights(probe, o);
    EXPECT_LT(degrees_between(raw.lights[0].direction, set.lights[0].direction), 1e-12);
    for (std::size_t k = 1; k < raw.lights.size(); ++k)
        EXPECT_GE(ibl::luminance(raw.lights[k - 1].irradiance / raw.lights[k - 1].solid_angle) + 1e-6,
                  ibl::luminance(raw.lights[k].irradiance / raw.lights[k].solid_angle));
}

}  // namespace
