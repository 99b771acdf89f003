// The light preview: size, tone mapping, marks at the lights' lat-long positions, outlines.
#include <cmath>
#include <numbers>

#include <glm/geometric.hpp>
#include <gtest/gtest.h>

#include "ibl/color.hpp"
#include "ibl/error.hpp"
#include "ibl/image_io.hpp"
#include "ibl/light_extraction.hpp"
#include "ibl/light_preview.hpp"
#include "ibl/probe.hpp"
#include "test_data.hpp"

namespace {

using glm::dvec3;
using std::numbers::pi;

ibl::Probe uniform_probe(float value) {
    ibl::Image image(64, 32, 3);
    for (std::size_t i = 0; i < image.pixel_count() * 3; ++i) image.data()[i] = value;
    return ibl::Probe(std::move(image), ibl::ProbeLayout::LatLong);
}

// The direction at lat-long position (u, v), DESIGN.md's convention.
dvec3 latlong_direction(double u, double v) {
    const double phi = (u - 0.5) * 2.0 * pi, theta = v * pi;
    return {std::sin(theta) * std::sin(phi), std::cos(theta), -std::sin(theta) * std::cos(phi)};
}

ibl::Light light_at(double u, double v, double irradiance) {
    ibl::Light light;
    light.direction = latlong_direction(u, v);
    light.irradiance = dvec3(irradiance);
    return light;
}

bool is_colour(const ibl::Image& image, int x, int y, float r, float g, float b) {
    const float* p = image.pixel(x, y);
    return std::abs(p[0] - r) < 1e-6 && std::abs(p[1] - g) < 1e-6 && std::abs(p[2] - b) < 1e-6;
}
bool is_mark(const ibl::Image& image, int x, int y) { return is_colour(image, x, y, 1, 1, 0); }
bool is_outline(const ibl::Image& image, int x, int y) { return is_colour(image, x, y, 1, 0, 1); }

int mark_pixels_near(const ibl::Image& image, int cx, int cy, int radius) {
    int count = 0;
    for (int y = std::max(0, cy - radius); y <= std::min(image.height() - 1, cy + radius); ++y)
        for (int x = cx - radius; x <= cx + radius; ++x) count += is_mark(image, (x + image.width()) % image.width(), y);
    return count;
}

TEST(LightPreview, SizeToneMappingAndMark) {
    ibl::LightSet set;
    set.lights = {light_at(0.75, 0.25, 1.0)};  // +X, 45 degrees up
    const ibl::Image preview = ibl::draw_light_preview(uniform_probe(0.5f), set, 256);
    EXPECT_EQ(preview.width(), 256);
    EXPECT_EQ(preview.height(), 128);
    EXPECT_EQ(preview.channels(), 3);
    EXPECT_TRUE(is_mark(preview, 192, 32));
    // Away from the mark: the median luminance exposed to middle grey, sRGB encoded.
    const float grey = float(ibl::linear_to_srgb(0.18));
    EXPECT_TRUE(is_colour(preview, 60, 100, grey, grey, grey));
}

TEST(LightPreview, MarkWrapsAroundTheSeam) {
    ibl::LightSet set;
    set.lights = {light_at(0.0, 0.5, 1.0)};  // +Z, on the left/right border
    const ibl::Image preview = ibl::draw_light_preview(uniform_probe(1.0f), set, 256);
    EXPECT_TRUE(is_mark(preview, 0, 64));
    EXPECT_TRUE(is_mark(preview, 255, 64)) << "the cross's left arm continues on the right border";
}

TEST(LightPreview, MarksGrowWithEnergyShare) {
    ibl::LightSet set;
    set.lights = {light_at(0.25, 0.5, 9.0), light_at(0.75, 0.5, 1.0)};
    const ibl::Image preview = ibl::draw_light_preview(uniform_probe(1.0f), set, 512);
    EXPECT_TRUE(is_mark(preview, 128, 128));
    EXPECT_TRUE(is_mark(preview, 384, 128));
    EXPECT_GT(mark_pixels_near(preview, 128, 128, 100), 2 * mark_pixels_near(preview, 384, 128, 100));
}

TEST(LightPreview, RegionsAreOutlined) {
    ibl::LightSet set;
    ibl::Light light = light_at(0.375, 0.375, 1.0);
    light.region = {{0.25, 0.25, 0.5, 0.5}};
    set.lights = {light};
    const ibl::Image preview = ibl::draw_light_preview(uniform_probe(1.0f), set, 256);
    // The rectangle spans x 64..128, y 32..64.
    EXPECT_TRUE(is_outline(preview, 64, 40));
    EXPECT_TRUE(is_outline(preview, 128, 60));
    EXPECT_TRUE(is_outline(preview, 70, 32));
    EXPECT_TRUE(is_outline(preview, 120, 64));
    EXPECT_FALSE(is_outline(preview, 80, 40)) << "inside";
    EXPECT_FALSE(is_outline(preview, 30, 100)) << "outside";
}

TEST(LightPreview, LightsWithoutRegionsOutlineVoronoiCells) {
    ibl::LightSet set;
    set.lights = {light_at(0.75, 0.5, 1.0), light_at(0.25, 0.5, 1.0)};  // +X and -X
    const ibl::Image preview = ibl::draw_light_preview(uniform_probe(1.0f), set, 256);
    // The cells meet on the great circle x = 0: the centre column (-Z) and the border (+Z).
    int on_boundary = 0;
    for (int y = 10; y < 118; ++y) on_boundary += is_outline(preview, 127, y) || is_outline(preview, 128, y);
    EXPECT_EQ(on_boundary, 108);
    EXPECT_FALSE(is_outline(preview, 160, 100));
    EXPECT_FALSE(is_outline(preview, 100, 20));
}

TEST(LightPreview, PreviewIsInWorldOrientation) {
    // A bright pixel in a probe turned 90 degrees shows up a quarter turn away in the preview.
    ibl::Image image(64, 32, 3);
    for (std::size_t i = 0; i < image.pixel_count() * 3; ++i) image.data()[i] = 0.1f;
    for (int y = 14; y < 18; ++y)
        for (int x = 30; x < 34; ++x)
            for (int c = 0; c < 3; ++c) image.pixel(x, y)[c] = 100.0f;  // around -Z
    const ibl::Probe probe(std::move(image), ibl::ProbeLayout::LatLong, 90.0);
    const ibl::Image preview = ibl::draw_light_preview(probe, {}, 256);
    // R_y(90) takes -Z to -X, a quarter across.
    EXPECT_TRUE(is_colour(preview, 64, 64, 1, 1, 1));
    EXPECT_FALSE(is_colour(preview, 128, 64, 1, 1, 1));
}

TEST(LightPreview, BadWidthIsAnError) {
    EXPECT_THROW(ibl::draw_light_preview(uniform_probe(1.0f), {}, 0), ibl::Error);
    EXPECT_THROW(ibl::draw_light_preview(uniform_probe(1.0f), {}, 101), ibl::Error);
}

TEST(LightPreview, WritesAPngOfARealProbe) {
    IBL_REQUIRE_FILE(path, ibl::test::blender_probe("sunset"));
    const ibl::Probe probe = ibl::Probe::load(path);
    ibl::ExtractionOptions options;
    options.method = ibl::LightMethod::MedianCut;
    options.count = 16;
    const ibl::LightSet set = ibl::extract_lights(probe, options);
    const auto png = ibl::test::scratch_dir("light_preview_real") / "sunset-median-cut.png";
    ibl::write_light_preview(probe, set, png, 512);
    const ibl::ImageFile file = ibl::read_image(png);
    EXPECT_EQ(file.image.width(), 512);
    EXPECT_EQ(file.image.height(), 256);
    // Each light's mark is where its direction says, after the PNG round trip.
    for (const ibl::Light& light : set.lights) {
        const dvec3& d = light.direction;
        double u = 0.5 + std::atan2(d.x, -d.z) / (2.0 * pi);
        u -= std::floor(u);
        const int x = std::min(511, int(u * 512)), y = std::min(255, int(std::acos(d.y) / pi * 256));
        const float* p = file.image.pixel(x, y);
        EXPECT_NEAR(p[0], 1.0, 1e-3);
        EXPECT_NEAR(p[1], 1.0, 1e-3);
        EXPECT_NEAR(p[2], 0.0, 1e-3);
    }
}

}  // namespace
