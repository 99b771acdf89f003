// The built-in demo: the sun's position against published answers, the Preetham sky probe's
// physical figures, and the cloister scene's geometry.
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <iostream>
#include <numbers>
#include <set>
#include <string>

#include <glm/geometric.hpp>
#include <gtest/gtest.h>

#include "ibl/color.hpp"
#include "ibl/demo_scene.hpp"
#include "ibl/error.hpp"
#include "ibl/image_io.hpp"
#include "ibl/light_extraction.hpp"
#include "ibl/probe_stats.hpp"
#include "ibl/sky.hpp"

namespace {

using glm::dvec3;
using std::numbers::pi;

double degrees_between(const dvec3& a, const dvec3& b) {
    return std::atan2(glm::length(glm::cross(a, b)), glm::dot(a, b)) * 180.0 / pi;
}

double elevation_degrees(const dvec3& d) { return std::asin(d.y) * 180.0 / pi; }

// Compass azimuth, clockwise from north (-Z) through east (+X).
double azimuth_degrees(const dvec3& d) {
    const double a = std::atan2(d.x, -d.z) * 180.0 / pi;
    return a < 0.0 ? a + 360.0 : a;
}

ibl::SkyOptions place(double latitude, double longitude, int year, int month, int day, double hour_utc) {
    ibl::SkyOptions o;
    o.latitude_degrees = latitude;
    o.longitude_degrees = longitude;
    o.year = year;
    o.month = month;
    o.day = day;
    o.hour_utc = hour_utc;
    return o;
}

// Sum of luminance · dω over the rows above (or below) the horizon.
double hemisphere_luminous_power(const ibl::Probe& probe, bool upper) {
    double sum = 0.0;
    const int h = probe.height();
    for (int y = upper ? 0 : h / 2; y < (upper ? h / 2 : h); ++y)
        for (int x = 0; x < probe.width(); ++x) {
            const float* p = probe.radiance().pixel(x, y);
            sum += ibl::luminance(p[0], p[1], p[2]) * probe.solid_angles()[std::size_t(y) * probe.width() + x];
        }
    return sum;
}

// Luminance · cos θ · dω over the pixels within `degrees` of the sun (its disc) and over the rest
// of the sky: the horizontal illuminance (klx) from each.
struct HorizontalIlluminance {
    double sun = 0.0, sky = 0.0;
};
HorizontalIlluminance horizontal_illuminance(const ibl::Probe& probe, const dvec3& sun, double degrees) {
    HorizontalIlluminance e;
    for (int y = 0; y < probe.height() / 2; ++y)
        for (int x = 0; x < probe.width(); ++x) {
            const dvec3 d = *probe.pixel_direction(x, y);
            const float* p = probe.radiance().pixel(x, y);
            const double v = ibl::luminance(p[0], p[1], p[2]) * d.y * probe.solid_angles()[std::size_t(y) * probe.width() + x];
            (degrees_between(d, sun) <= degrees ? e.sun : e.sky) += v;
        }
    return e;
}

// --- Solar position ----------------------------------------------------------------------------

TEST(SolarPosition, EquinoxNoonAtTheEquatorIsNearTheZenith) {
    // 2026-03-20, Greenwich meridian; solar noon there is 12:07 UTC (equation of time −7.5 min).
    const dvec3 sun = ibl::sun_direction(place(0.0, 0.0, 2026, 3, 20, 12.0 + 7.5 / 60.0));
    EXPECT_GT(elevation_degrees(sun), 89.0);
}

TEST(SolarPosition, SummerSolsticeNoonAtSplit) {
    // Split, Croatia (43.5 N, 16.44 E), 2026-06-21. Solar noon is at 12:00 − 4 min/° · 16.44° +
    // 1.8 min (equation of time) = 10:56 UTC; elevation 90 − 43.5 + 23.44 = 69.94°, due south.
    const dvec3 sun = ibl::sun_direction(place(43.5, 16.44, 2026, 6, 21, 10.0 + 56.0 / 60.0));
    EXPECT_NEAR(elevation_degrees(sun), 69.94, 0.15);
    EXPECT_NEAR(azimuth_degrees(sun), 180.0, 1.0);
    // North is −Z: the northern noon sun stands toward +Z.
    EXPECT_GT(sun.z / std::hypot(sun.x, sun.z), 0.999);
}

TEST(SolarPosition, EquationOfTimeShiftsNoon) {
    // The equation of time peaks near 3 November at +16.4 minutes: on the Greenwich meridian the
    // sun culminates at 11:43.6 UTC, and in mid-February (−14.2 min) at 12:14.2.
    auto culmination = [](int month, int day) {
        double best_hour = 0.0, best = -2.0;
        for (double h = 11.0; h <= 13.0; h += 1.0 / 600.0) {
            const double y = ibl::sun_direction(place(30.0, 0.0, 2026, month, day, h)).y;
            if (y > best) best = y, best_hour = h;
        }
        return best_hour;
    };
    EXPECT_NEAR(culmination(11, 3), 11.0 + 43.6 / 60.0, 1.0 / 60.0);
    EXPECT_NEAR(culmination(2, 11), 12.0 + 14.2 / 60.0, 1.0 / 60.0);
}

TEST(SolarPosition, SunriseAtTheEquinoxIsOnTheHorizonDueEast) {
    // At the equinox the sun rises due east at 6:00 local solar time everywhere (geometric sun,
    // no refraction): at longitude 0 that is 06:07 UTC.
    const dvec3 sun = ibl::sun_direction(place(45.0, 0.0, 2026, 3, 20, 6.0 + 7.5 / 60.0));
    EXPECT_NEAR(elevation_degrees(sun), 0.0, 0.6);
    EXPECT_NEAR(azimuth_degrees(sun), 90.0, 1.0);
    EXPECT_GT(sun.x, 0.99);  // East is +X.
}

TEST(SolarPosition, AfternoonSunIsInTheWest) {
    const dvec3 sun = ibl::sun_direction(place(43.5, 16.4, 2026, 6, 21, 15.0));
    EXPECT_LT(sun.x, -0.3);
    EXPECT_GT(sun.y, 0.3);
    EXPECT_NEAR(glm::length(sun), 1.0, 1e-12);
}

TEST(SolarPosition, RejectsImpossibleDatesAndPlaces) {
    EXPECT_THROW(ibl::sun_direction(place(91.0, 0.0, 2026, 6, 21, 12.0)), ibl::Error);
    EXPECT_THROW(ibl::sun_direction(place(0.0, 0.0, 2026, 2, 29, 12.0)), ibl::Error);
    EXPECT_NO_THROW(ibl::sun_direction(place(0.0, 0.0, 2028, 2, 29, 12.0)));
    EXPECT_THROW(ibl::sun_direction(place(0.0, 0.0, 2026, 13, 1, 12.0)), ibl::Error);
    EXPECT_THROW(ibl::sun_direction(place(0.0, 0.0, 2026, 6, 21, 25.0)), ibl::Error);
}

// --- Sky probe ---------------------------------------------------------------------------------

TEST(SkyProbe, ShapeAndValues) {
    ibl::SkyOptions o;
    o.width = 512;
    const ibl::Probe probe = ibl::make_sky_probe(o);
    EXPECT_EQ(probe.width(), 512);
    EXPECT_EQ(probe.height(), 256);
    EXPECT_EQ(probe.layout(), ibl::ProbeLayout::LatLong);
    for (std::size_t i = 0; i < probe.radiance().pixel_count() * 3; ++i) {
        const float v = probe.radiance().data()[i];
        ASSERT_TRUE(std::isfinite(v) && v >= 0.0f) << "value " << v << " at " << i;
    }
    // The ground below the horizon is uniform: albedo · E / π.
    const float* a = probe.radiance().pixel(0, 200);
    const float* b = probe.radiance().pixel(300, 255);
    for (int c = 0; c < 3; ++c) EXPECT_EQ(a[c], b[c]);
}

TEST(SkyProbe, BrightestPixelIsTheSun) {
    const ibl::SkyOptions o;  // 1024 wide.
    const ibl::Probe probe = ibl::make_sky_probe(o);
    const dvec3 sun = ibl::sun_direction(o);
    int bx = 0, by = 0;
    double best = -1.0;
    for (int y = 0; y < probe.height(); ++y)
        for (int x = 0; x < probe.width(); ++x) {
            const float* p = probe.radiance().pixel(x, y);
            const double Y = ibl::luminance(p[0], p[1], p[2]);
            if (Y > best) best = Y, bx = x, by = y;
        }
    const double pixel_degrees = 180.0 / probe.height();
    EXPECT_LE(degrees_between(*probe.pixel_direction(bx, by), sun), pixel_degrees);
}

TEST(SkyProbe, PerezShapeAndColour) {
    const ibl::SkyOptions o;
    const ibl::Probe probe = ibl::make_sky_probe(o);
    const dvec3 sun = ibl::sun_direction(o);
    // The same elevation, 10° from the sun and opposite it: the aureole is far brighter.
    const dvec3 up(0.0, 1.0, 0.0);
    const dvec3 towards = glm::normalize(sun + 0.2 * glm::normalize(glm::cross(sun, glm::cross(up, sun))));
    const dvec3 opposite = glm::normalize(dvec3(-sun.x, sun.y, -sun.z));
    const double near_sun = ibl::luminance(probe.radiance_at(glm::normalize(sun + 0.18 * (towards - sun))));
    const double anti_solar = ibl::luminance(probe.radiance_at(opposite));
    EXPECT_GT(near_sun, 3.0 * anti_solar);
    // A clear sky is blue overhead, and brighter toward the horizon than 30° above it, away from the sun.
    const dvec3 zenith = probe.radiance_at(up);
    EXPECT_GT(zenith.b, zenith.r);
    const dvec3 away = glm::normalize(dvec3(-sun.x, 0.0, -sun.z));
    const double low = ibl::luminance(probe.radiance_at(glm::normalize(away + dvec3(0, 0.02, 0))));
    const double mid = ibl::luminance(probe.radiance_at(glm::normalize(away + dvec3(0, std::tan(pi / 6), 0))));
    EXPECT_GT(low, mid);
    // Zenith luminance of a clear summer sky: a few kcd/m².
    EXPECT_GT(ibl::luminance(zenith), 1.0);
    EXPECT_LT(ibl::luminance(zenith), 20.0);
}

TEST(SkyProbe, SunDominatesAClearDay) {
    ibl::SkyOptions o;
    o.turbidity = 2.5;
    const ibl::Probe probe = ibl::make_sky_probe(o);
    const dvec3 sun = ibl::sun_direction(o);
    const ibl::ProbeStatistics s = ibl::compute_statistics(probe);
    EXPECT_LT(degrees_between(s.brightest_direction, sun), 0.5);
    const HorizontalIlluminance e = horizontal_illuminance(probe, sun, 0.5);
    std::cout << "[ sky T=2.5 ] sun elevation " << elevation_degrees(sun) << "°, sun share of Σ L dω "
              << s.brightest_share << ", horizontal illuminance: sun "
              << e.sun << " klx, sky " << e.sky << " klx (sun/sky " << e.sun / e.sky << "), ground luminance "
              << ibl::luminance(probe.radiance_at(dvec3(0, -1, 0))) << " kcd/m²\n";
    // The sun gives most of the light a horizontal surface gets on a clear day. Measured clear-sky
    // diffuse fractions are 10-20%; Preetham's sky is known to be about twice too bright
    // (Zotti, Wilkie & Purgathofer, "A Critical Review of the Preetham Skylight Model", WSCG 2007),
    // which puts its diffuse fraction near 30% here. Direct normal illuminance at 37° elevation
    // is about 80-95 klx on a clear day.
    EXPECT_GT(e.sun / (e.sun + e.sky), 0.6);
    EXPECT_GT(e.sun / sun.y, 75.0);
    EXPECT_LT(e.sun / sun.y, 100.0);
    // Of all the light in the sky (the ground excluded), the sun's disc carries the majority.
    EXPECT_GT(s.brightest_share * s.total_luminous_power / hemisphere_luminous_power(probe, true), 0.5);
    // Without a reflecting ground the sun's disc holds most of the probe's energy.
    o.ground_albedo = 0.0;
    const ibl::ProbeStatistics dark = ibl::compute_statistics(ibl::make_sky_probe(o));
    EXPECT_GT(dark.brightest_share, 0.5);
}

TEST(SkyProbe, TurbidityRaisesTheSkysShare) {
    ibl::SkyOptions o;
    o.width = 512;
    double previous = 0.0;
    for (double T : {2.0, 3.0, 5.0, 8.0}) {
        o.turbidity = T;
        const ibl::Probe probe = ibl::make_sky_probe(o);
        const HorizontalIlluminance e = horizontal_illuminance(probe, ibl::sun_direction(o), 1.0);
        const double share = e.sky / (e.sun + e.sky);
        std::cout << "[ sky T=" << T << " ] sky share of horizontal illuminance " << share << "\n";
        EXPECT_GT(share, previous);
        previous = share;
    }
}

TEST(SkyProbe, GroundReflectsTheSkysIrradiance) {
    ibl::SkyOptions o;
    o.width = 256;
    o.ground_albedo = 0.5;
    const ibl::Probe probe = ibl::make_sky_probe(o);
    const HorizontalIlluminance e = horizontal_illuminance(probe, ibl::sun_direction(o), 180.0);
    EXPECT_NEAR(ibl::luminance(probe.radiance_at(dvec3(0.3, -0.9, 0.1))), 0.5 * e.sun / pi, 1e-3 * e.sun);
}

TEST(SkyProbe, SunDiscCarriesTheSunsEnergyAtAnyResolution) {
    // A light extracted from the disc must carry the same irradiance whether the disc covers a
    // few pixels or a fraction of one.
    ibl::SkyOptions o;
    double reference = 0.0;
    for (int width : {64, 256, 2048}) {
        o.width = width;
        const ibl::Probe probe = ibl::make_sky_probe(o);
        const dvec3 sun = ibl::sun_direction(o);
        const double e = horizontal_illuminance(probe, sun, 0.3 + 360.0 / width).sun / sun.y;
        if (reference == 0.0) reference = e;
        EXPECT_NEAR(e, reference, 0.03 * reference) << "width " << width;
    }
}

TEST(SkyProbe, ExtractedLightSitsOnTheSun) {
    const ibl::SkyOptions o;
    const ibl::Probe probe = ibl::make_sky_probe(o);
    const dvec3 sun = ibl::sun_direction(o);
    for (ibl::LightMethod method : {ibl::LightMethod::MedianCut, ibl::LightMethod::Brightest}) {
        ibl::ExtractionOptions options;
        options.method = method;
        const ibl::LightSet set = ibl::extract_lights(probe, options);
        const auto strongest = std::max_element(set.lights.begin(), set.lights.end(), [](const auto& a, const auto& b) {
            return ibl::luminance(a.irradiance) < ibl::luminance(b.irradiance);
        });
        ASSERT_NE(strongest, set.lights.end());
        EXPECT_LT(degrees_between(strongest->direction, sun), 2.0) << ibl::method_name(method);
    }
}

TEST(SkyProbe, LowSunIsRedderAndNightIsRefused) {
    const ibl::SkyOptions high;
    ibl::SkyOptions low = high;
    low.hour_utc = 18.2;  // Half an hour before sunset at Split in June.
    const dvec3 a = ibl::make_sky_probe(high).radiance_at(ibl::sun_direction(high));
    const dvec3 b = ibl::make_sky_probe(low).radiance_at(ibl::sun_direction(low));
    EXPECT_GT(b.r / b.b, 1.5 * a.r / a.b);
    ibl::SkyOptions night = high;
    night.hour_utc = 23.0;
    EXPECT_THROW(ibl::make_sky_probe(night), ibl::Error);
    ibl::SkyOptions hazy = high;
    hazy.turbidity = 40.0;
    EXPECT_THROW(ibl::make_sky_probe(hazy), ibl::Error);
}

}  // namespace

// --- Demo scene --------------------------------------------------------------------------------

namespace {

const ibl::Scene& demo_scene() {
    static const ibl::Scene scene = ibl::make_demo_scene();
    return scene;
}

const ibl::Mesh* find_mesh(const ibl::Scene& scene, const std::string& name) {
    for (const ibl::Mesh& m : scene.meshes)
        if (m.name == name) return &m;
    return nullptr;
}

// Nearest texel of a texture at texture coordinates (u, v), repeating; v = 1 is row 0.
const float* texel(const ibl::Image& image, glm::vec2 uv) {
    const auto wrap = [](float t) { return t - std::floor(t); };
    const int x = std::min(image.width() - 1, int(wrap(uv.x) * float(image.width())));
    const int y = std::min(image.height() - 1, int((1.0f - wrap(uv.y)) * float(image.height())));
    return image.pixel(x, y);
}

}  // namespace

TEST(DemoScene, SizeLikeThePapersTestScene) {
    const ibl::Scene& scene = demo_scene();
    std::cout << "[ demo ] " << scene.triangle_count() << " triangles, " << scene.vertex_count() << " vertices, "
              << scene.meshes.size() << " meshes, " << scene.materials.size() << " materials, "
              << scene.textures.size() << " textures, " << scene.nodes.size() << " nodes\n";
    EXPECT_GE(scene.triangle_count(), 25000u);
    EXPECT_LE(scene.triangle_count(), 40000u);
    EXPECT_GE(scene.meshes.size(), 30u);
    EXPECT_EQ(scene.cameras.size(), 2u);
}

TEST(DemoScene, MeshesAreWellFormed) {
    const ibl::Scene& scene = demo_scene();
    for (const ibl::Mesh& m : scene.meshes) {
        SCOPED_TRACE(m.name);
        ASSERT_FALSE(m.positions.empty());
        ASSERT_EQ(m.normals.size(), m.positions.size());
        ASSERT_EQ(m.indices.size() % 3, 0u);
        ASSERT_GE(m.material, 0);
        ASSERT_LT(std::size_t(m.material), scene.materials.size());
        ASSERT_GE(m.node, 0);
        ASSERT_LT(std::size_t(m.node), scene.nodes.size());
        for (std::uint32_t i : m.indices) ASSERT_LT(i, m.positions.size());
        for (const glm::vec3& n : m.normals) ASSERT_NEAR(glm::length(n), 1.0f, 1e-4f);
        const ibl::Material& material = scene.materials[std::size_t(m.material)];
        if (material.diffuse_texture >= 0 || material.bump_texture >= 0) {
            ASSERT_EQ(m.uvs.size(), m.positions.size());
            ASSERT_EQ(m.tangents.size(), m.positions.size());
            for (std::size_t i = 0; i < m.tangents.size(); ++i) {
                const glm::vec3 t(m.tangents[i]);
                ASSERT_NEAR(glm::length(t), 1.0f, 1e-4f);
                ASSERT_NEAR(glm::dot(t, m.normals[i]), 0.0f, 1e-4f);
                ASSERT_EQ(std::abs(m.tangents[i].w), 1.0f);
            }
        }
        // Every triangle winds counter-clockwise seen from the side its normals face.
        int backwards = 0;
        for (std::size_t t = 0; t < m.indices.size(); t += 3) {
            const glm::vec3 &a = m.positions[m.indices[t]], &b = m.positions[m.indices[t + 1]], &c = m.positions[m.indices[t + 2]];
            const glm::vec3 n = m.normals[m.indices[t]] + m.normals[m.indices[t + 1]] + m.normals[m.indices[t + 2]];
            if (glm::dot(glm::cross(b - a, c - a), n) <= 0.0f) ++backwards;
        }
        EXPECT_EQ(backwards, 0);
        // Texture coordinates are metres: neighbouring vertices' uv distance is at most their distance.
        for (std::size_t t = 0; t < m.indices.size() && !m.uvs.empty(); t += 3) {
            const std::uint32_t i = m.indices[t], j = m.indices[t + 1];
            ASSERT_LE(glm::length(m.uvs[i] - m.uvs[j]), glm::length(m.positions[i] - m.positions[j]) * 1.6f + 1e-3f);
        }
    }
}

TEST(DemoScene, StandsOnTheGroundAtTheOrigin) {
    const ibl::Bounds b = demo_scene().bounds();
    EXPECT_NEAR(b.min.y, 0.0, 1e-5);
    EXPECT_NEAR(b.max.y, 7.5, 1e-5);  // The outer walls.
    EXPECT_NEAR(b.center().x, 0.0, 1e-4);
    EXPECT_NEAR(b.center().z, 0.0, 1e-4);
    EXPECT_NEAR(b.max.x - b.min.x, 40.0, 1e-3);
    EXPECT_NEAR(b.max.z - b.min.z, 40.0, 1e-3);
}

TEST(DemoScene, NamedPartsAndTexturedMaterials) {
    const ibl::Scene& scene = demo_scene();
    for (const char* name : {"south columns", "east arcade", "north roof", "west outer wall", "south walkway floor",
                             "east ceiling", "courtyard lawn", "courtyard paths", "well curb", "well water", "surroundings"})
        EXPECT_NE(find_mesh(scene, name), nullptr) << name;
    std::set<std::string> materials;
    for (const ibl::Material& m : scene.materials) {
        materials.insert(m.name);
        if (m.name == "water") continue;
        SCOPED_TRACE(m.name);
        ASSERT_GE(m.diffuse_texture, 0);
        ASSERT_GE(m.bump_texture, 0);
        EXPECT_EQ(scene.textures[std::size_t(m.diffuse_texture)].kind, ibl::TextureKind::Color);
        EXPECT_EQ(scene.textures[std::size_t(m.diffuse_texture)].image.channels(), 3);
        EXPECT_EQ(scene.textures[std::size_t(m.bump_texture)].kind, ibl::TextureKind::Height);
        EXPECT_EQ(scene.textures[std::size_t(m.bump_texture)].image.channels(), 1);
        EXPECT_GT(m.bump_scale, 0.0f);
        EXPECT_LT(m.bump_scale, 0.05f);
    }
    for (const char* name : {"stone", "ashlar", "plaster", "roof tiles", "paving", "grass", "timber", "water"})
        EXPECT_TRUE(materials.count(name)) << name;
}

TEST(DemoScene, TexturesAreSeamlessAndInRange) {
    // Across each texture's wrap-around seam the values change no more than between neighbours
    // inside it: the repeats join without a visible edge.
    for (const ibl::Texture& t : demo_scene().textures) {
        const ibl::Image& im = t.image;
        double inside = 0.0, seam = 0.0;
        for (int y = 0; y < im.height(); ++y)
            for (int c = 0; c < im.channels(); ++c) {
                seam += std::abs(im.pixel(0, y)[c] - im.pixel(im.width() - 1, y)[c]);
                inside += std::abs(im.pixel(im.width() / 2, y)[c] - im.pixel(im.width() / 2 - 1, y)[c]);
            }
        EXPECT_LT(seam, 2.0 * inside + 1e-3);
        for (std::size_t i = 0; i < im.pixel_count() * std::size_t(im.channels()); ++i)
            ASSERT_TRUE(im.data()[i] >= 0.0f && im.data()[i] <= 1.0f);
    }
}
