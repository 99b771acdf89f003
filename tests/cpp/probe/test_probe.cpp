// Probe loading, checks on bad input, orientation and resampling, on real probes where we have them.
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <functional>
#include <iostream>
#include <numbers>

#include <glm/geometric.hpp>
#include <gtest/gtest.h>

#include "ibl/error.hpp"
#include "ibl/image_io.hpp"
#include "ibl/color.hpp"
#include "ibl/log.hpp"
#include "ibl/probe.hpp"
#include "test_data.hpp"
#include "test_support.hpp"

using ibl::test::error_of;
using ibl::test::CapturedWarnings;
using ibl::test::filled_image;

using glm::dvec3;
using ibl::Image;
using ibl::Probe;
using ibl::ProbeLayout;
using std::numbers::pi;

namespace {

double degrees_between(const dvec3& a, const dvec3& b) {
    return std::atan2(glm::length(glm::cross(a, b)), glm::dot(a, b)) * 180.0 / pi;
}

std::vector<dvec3> fibonacci_directions(int count) {
    std::vector<dvec3> v;
    const double golden = pi * (3.0 - std::sqrt(5.0));
    for (int i = 0; i < count; ++i) {
        const double y = 1.0 - 2.0 * (i + 0.5) / count, r = std::sqrt(1 - y * y);
        v.push_back({std::cos(golden * i) * r, y, std::sin(golden * i) * r});
    }
    return v;
}

// Mean over directions of the relative luminance difference between two probes.
double mean_relative_difference(const Probe& a, const Probe& b, int samples = 4000) {
    double num = 0.0, den = 0.0;
    for (const dvec3& d : fibonacci_directions(samples)) {
        const double x = ibl::luminance(a.radiance_at(d)), y = ibl::luminance(b.radiance_at(d));
        num += std::abs(x - y);
        den += x;
    }
    return num / den;
}

// Correlation over directions of two probes' log luminance: 1 when they show the same scene the
// same way round, whatever their exposure.
double log_luminance_correlation(const Probe& a, const Probe& b, int samples = 6000) {
    std::vector<double> x, y;
    for (const dvec3& d : fibonacci_directions(samples)) {
        x.push_back(std::log(1e-4 + ibl::luminance(a.radiance_at(d))));
        y.push_back(std::log(1e-4 + ibl::luminance(b.radiance_at(d))));
    }
    double mx = 0, my = 0;
    for (int i = 0; i < samples; ++i) mx += x[i] / samples, my += y[i] / samples;
    double sxy = 0, sxx = 0, syy = 0;
    for (int i = 0; i < samples; ++i) {
        sxy += (x[i] - mx) * (y[i] - my);
        sxx += (x[i] - mx) * (x[i] - mx);
        syy += (y[i] - my) * (y[i] - my);
    }
    return sxy / std::sqrt(sxx * syy);
}

}  // namespace

TEST(Probe, UniformProbeTotalPowerIsFourPiL) {
    for (ProbeLayout layout : ibl::all_layouts()) {
        const auto a = ibl::layout_aspect(layout);
        const Probe probe(filled_image(a.width * 60, a.height * 60, 2.0f, 1.0f, 0.5f), layout);
        const dvec3 power = probe.total_power();
        EXPECT_NEAR(power.r / (4 * pi * 2.0), 1.0, 1e-3) << ibl::layout_name(layout);
        EXPECT_NEAR(power.b / (4 * pi * 0.5), 1.0, 1e-3) << ibl::layout_name(layout);
    }
}

TEST(Probe, RotationTurnsCounterClockwiseSeenFromAbove) {
    Image img(64, 32, 3);
    img.pixel(48, 16)[0] = 1.0f;  // three quarters across on the horizon: +X
    const Probe unrotated(img, ProbeLayout::LatLong, 0.0);
    const Probe turned(img, ProbeLayout::LatLong, 90.0);
    EXPECT_LT(degrees_between(*unrotated.pixel_direction(48, 16), dvec3(1, 0, 0)), 4.0);
    // +X turned 90° counter-clockwise seen from above (+Y toward the viewer) is -Z.
    EXPECT_LT(degrees_between(*turned.pixel_direction(48, 16), dvec3(0, 0, -1)), 4.0);
    const dvec3 d = *turned.pixel_direction(10, 5);
    const auto p = turned.pixel_position(d);
    EXPECT_NEAR(p.x, 10.5, 1e-9);
    EXPECT_NEAR(p.y, 5.5, 1e-9);
}

TEST(Probe, NaNInfiniteAndBlackProbesAreRefusedNegativesClamped) {
    Image nan_image = filled_image(64, 32, 1, 1, 1);
    nan_image.pixel(3, 7)[1] = std::numeric_limits<float>::quiet_NaN();
    const std::string nan_error = error_of([&] { Probe(nan_image, ProbeLayout::LatLong, 0.0, "nan.exr"); });
    EXPECT_NE(nan_error.find("nan.exr"), std::string::npos) << nan_error;
    EXPECT_NE(nan_error.find("NaN"), std::string::npos) << nan_error;
    EXPECT_NE(nan_error.find("x=3, y=7"), std::string::npos) << nan_error;

    Image inf_image = filled_image(64, 32, 1, 1, 1);
    inf_image.pixel(0, 0)[0] = std::numeric_limits<float>::infinity();
    EXPECT_NE(error_of([&] { Probe(inf_image, ProbeLayout::LatLong); }).find("infinite"), std::string::npos);

    EXPECT_NE(error_of([&] { Probe(Image(64, 32, 3), ProbeLayout::LatLong, 0.0, "black.hdr"); }).find("black"),
              std::string::npos);

    Image negative = filled_image(64, 32, 1, 1, 1);
    negative.pixel(5, 5)[2] = -0.25f;
    CapturedWarnings warnings;
    const Probe probe(negative, ProbeLayout::LatLong);
    EXPECT_EQ(probe.radiance().pixel(5, 5)[2], 0.0f);
    ASSERT_EQ(warnings.messages.size(), 1u);
    EXPECT_NE(warnings.messages[0].find("1 negative"), std::string::npos);

    EXPECT_NE(error_of([&] { Probe(filled_image(64, 64, 1, 1, 1), ProbeLayout::LatLong, 0.0, "square.hdr"); }).find("2:1"),
              std::string::npos);
}

TEST(Probe, EmptyImagesAreRefused) {
    EXPECT_NE(error_of([] { Probe(Image(), ProbeLayout::LatLong, 0.0, "empty.exr"); }).find("empty.exr"),
              std::string::npos);
    EXPECT_THROW(Image(0, 10, 3), ibl::Error);
    EXPECT_THROW(Image(10, 10, 5), ibl::Error);
}

TEST(Probe, BadFilesGiveErrorsNamingTheFile) {
    const auto dir = ibl::test::scratch_dir("bad_probe_files");
    EXPECT_NE(error_of([&] { Probe::load(dir / "missing.hdr"); }).find("missing.hdr: no such file"), std::string::npos);

    IBL_REQUIRE_FILE(real, ibl::test::data_file("probes/small_latlong_256x128/uffizi.hdr"));
    std::ifstream in(real, std::ios::binary);
    std::string bytes((std::istreambuf_iterator<char>(in)), {});
    const auto truncated = dir / "truncated.hdr";
    std::ofstream(truncated, std::ios::binary).write(bytes.data(), std::streamsize(bytes.size() / 3));
    const std::string e = error_of([&] { Probe::load(truncated); });
    EXPECT_NE(e.find("truncated.hdr"), std::string::npos) << e;

    const auto garbage = dir / "garbage.exr";
    std::ofstream(garbage) << "this is not an image";
    EXPECT_NE(error_of([&] { Probe::load(garbage); }).find("garbage.exr"), std::string::npos);
}

TEST(Probe, LdrImagesAreLinearisedWithAWarning) {
    const auto dir = ibl::test::scratch_dir("ldr_probe");
    Image img = filled_image(64, 32, 0.5f, 0.5f, 0.5f);
    ibl::write_image(img, dir / "sky.png", ibl::ImageEncoding::Encoded);  // 8-bit 128, tagged sRGB
    CapturedWarnings warnings;
    const Probe probe = Probe::load(dir / "sky.png");
    ASSERT_FALSE(warnings.messages.empty());
    EXPECT_NE(warnings.messages[0].find("sRGB"), std::string::npos);
    EXPECT_NEAR(probe.radiance().pixel(3, 3)[0], ibl::srgb_to_linear(128.0 / 255.0), 1e-6);
}

TEST(Probe, OpenExrLatLongOrientationLandsEachAxisLabel) {
    // OrientationLatLong.exr (OpenEXR's sample images) prints axis names where OpenEXR's lat-long
    // convention puts them. The dark label text beside each named axis, located by hand in the
    // image, must lie within 12° of that axis once loaded.
    IBL_REQUIRE_FILE(path, ibl::test::data_file("probes/OrientationLatLong.exr"));
    const Probe probe = Probe::load(path);
    EXPECT_EQ(probe.layout(), ProbeLayout::LatLong);
    EXPECT_EQ(probe.convention_degrees(), 180.0);
    struct Label { const char* name; int x0, y0, x1, y1; dvec3 axis; };
    const Label labels[] = {
        {"+X", 222, 268, 258, 292, {1, 0, 0}},   {"+Z", 510, 268, 546, 292, {0, 0, 1}},
        {"-X", 764, 268, 802, 292, {-1, 0, 0}},  {"-Z", 988, 268, 1024, 292, {0, 0, -1}},
    };
    for (const Label& l : labels) {
        dvec3 sum(0.0);
        int dark = 0;
        for (int y = l.y0; y < l.y1; ++y)
            for (int x = l.x0; x < l.x1; ++x) {
                const float* p = probe.radiance().pixel(x, y);
                if (p[0] + p[1] + p[2] < 0.15f) sum += *probe.pixel_direction(x, y), ++dark;
            }
        ASSERT_GT(dark, 20) << "no label text found for " << l.name;
        EXPECT_LT(degrees_between(glm::normalize(sum), l.axis), 12.0) << l.name;
    }
}

TEST(Probe, OpenExrCubeAndLatLongOrientationImagesAgree) {
    IBL_REQUIRE_FILE(ll_path, ibl::test::data_file("probes/OrientationLatLong.exr"));
    IBL_REQUIRE_FILE(cube_path, ibl::test::data_file("probes/OrientationCube.exr"));
    const Probe latlong = Probe::load(ll_path);
    const Probe cube = Probe::load(cube_path);
    EXPECT_EQ(cube.layout(), ProbeLayout::CubeStrip);
    EXPECT_EQ(cube.width(), 512);
    EXPECT_EQ(cube.height(), 3072);
    EXPECT_GT(log_luminance_correlation(latlong, cube), 0.8);
    // The same comparison with the cube turned 90° must disagree: the test can tell orientations apart.
    Probe turned = cube;
    turned.set_rotation_degrees(90.0);
    EXPECT_LT(log_luminance_correlation(latlong, turned), 0.5);
}

TEST(Probe, ResamplingBetweenLayoutsKeepsTheEnvironment) {
    IBL_REQUIRE_FILE(path, ibl::test::data_file("probes/small_latlong_256x128/uffizi.hdr"));
    const Probe source = Probe::load(path);
    for (ProbeLayout layout : ibl::all_layouts()) {
        const auto a = ibl::layout_aspect(layout);
        const int unit = layout == ProbeLayout::LatLong ? 128 : (a.width == 1 && a.height == 1 ? 256 : 96);
        const Probe other = source.resampled(layout, a.width * unit, a.height * unit, 3);
        EXPECT_LT(mean_relative_difference(source, other), 0.08) << ibl::layout_name(layout);
        EXPECT_NEAR(other.total_power().g / source.total_power().g, 1.0, 0.02) << ibl::layout_name(layout);
        // And back again.
        const Probe back = other.resampled(ProbeLayout::LatLong, 256, 128, 3);
        EXPECT_LT(mean_relative_difference(source, back), 0.12) << ibl::layout_name(layout);
    }
}

TEST(Probe, DebevecAngularMapAndCrossShowTheSameScene) {
    // Debevec published the RNL probe both as an angular map and as a vertical cross: with our
    // conventions for both, every direction must show the same radiance.
    IBL_REQUIRE_FILE(angular_path, ibl::test::data_file("probes/rnl_probe.hdr"));
    IBL_REQUIRE_FILE(cross_path, ibl::test::data_file("probes/rnl_cross.hdr"));
    const Probe angular = Probe::load(angular_path);
    const Probe cross = Probe::load(cross_path);
    EXPECT_EQ(angular.layout(), ProbeLayout::Angular);
    EXPECT_EQ(cross.layout(), ProbeLayout::VerticalCross);
    EXPECT_LT(mean_relative_difference(cross, angular), 0.06);
    EXPECT_GT(log_luminance_correlation(cross, angular), 0.98);
}

TEST(Probe, FlippedLatLongFileMatchesItsCrossOnceFlipped) {
    // pbrt-v2's grace_latlong.exr stores its bottom row first; flip_vertical reads it right.
    IBL_REQUIRE_FILE(ll_path, ibl::test::data_file("probes/grace_latlong.exr"));
    IBL_REQUIRE_FILE(cross_path, ibl::test::data_file("probes/grace_cross.hdr"));
    const Probe cross = Probe::load(cross_path);
    ibl::ProbeLoadOptions flipped;
    flipped.flip_vertical = true;
    EXPECT_GT(log_luminance_correlation(cross, Probe::load(ll_path, flipped)), 0.98);
    EXPECT_LT(log_luminance_correlation(cross, Probe::load(ll_path)), 0.5);
}

TEST(Probe, KernerLatLongAndCubeShowTheSunInTheSameDirection) {
    IBL_REQUIRE_FILE(ll_path, ibl::test::data_file("probes/KernerEnvLatLong.exr"));
    IBL_REQUIRE_FILE(cube_path, ibl::test::data_file("probes/KernerEnvCube.exr"));
    auto brightest = [](const Probe& p) {
        double best = -1;
        dvec3 dir(0);
        for (int y = 0; y < p.height(); ++y)
            for (int x = 0; x < p.width(); ++x) {
                const float* v = p.radiance().pixel(x, y);
                const double l = ibl::luminance(v[0], v[1], v[2]);
                if (l > best && p.pixel_direction(x, y)) best = l, dir = *p.pixel_direction(x, y);
            }
        return dir;
    };
    EXPECT_LT(degrees_between(brightest(Probe::load(ll_path)), brightest(Probe::load(cube_path))), 1.0);
}

TEST(Probe, AgreesWithPfspanoramicOnARealProbe) {
    // pfstools' pfspanoramic is a peer implementation of the same projections: converting the RNL
    // angular map to lat-long with it and with us must give the same image.
    IBL_REQUIRE_FILE(path, ibl::test::data_file("probes/rnl_probe.hdr"));
    if (!ibl::test::require_program("pfspanoramic")) return;
    const auto dir = ibl::test::scratch_dir("pfspanoramic");
    const auto theirs_path = dir / "rnl_pfs_latlong.pfm";
    const std::string cmd = "pfsin '" + path.string() + "' | pfspanoramic angular+polar -w 512 -h 256 -o 3 -i | pfsout '" +
                            theirs_path.string() + "'";
    ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
    const Probe theirs = Probe::load(theirs_path, {ProbeLayout::LatLong, 0.0, false});
    const Probe ours = Probe::load(path).resampled(ProbeLayout::LatLong, 512, 256, 3);
    // The two resamplers filter differently, which shows pixel by pixel on this probe's foliage;
    // the projection is what is compared, on 16x16-pixel blocks (11° squares).
    auto block_difference = [&](int shift_x) {
        double num = 0, den = 0;
        for (int by = 0; by < 16; ++by)
            for (int bx = 0; bx < 32; ++bx) {
                double a = 0, b = 0;
                for (int y = 16 * by; y < 16 * by + 16; ++y)
                    for (int x = 16 * bx; x < 16 * bx + 16; ++x) {
                        const float* t = theirs.radiance().pixel(x, y);
                        const float* o = ours.radiance().pixel((x + shift_x) % 512, y);
                        a += ibl::luminance(t[0], t[1], t[2]);
                        b += ibl::luminance(o[0], o[1], o[2]);
                    }
                num += std::abs(a - b);
                den += b;
            }
        return num / den;
    };
    const double difference = block_difference(0);
    RecordProperty("mean_relative_difference", std::to_string(difference));
    std::cout << "pfspanoramic vs libibl, angular -> lat-long, 16x16 blocks: mean relative luminance difference "
              << difference << "\n";
    EXPECT_LT(difference, 0.04);
    // A quarter turn apart the same measure is large: agreement above is not an accident.
    EXPECT_GT(block_difference(128), 5 * difference);
}

TEST(Probe, MirrorBallAgreesWithPfspanoramic) {
    IBL_REQUIRE_FILE(path, ibl::test::data_file("probes/rnl_probe.hdr"));
    if (!ibl::test::require_program("pfspanoramic")) return;
    const auto dir = ibl::test::scratch_dir("pfspanoramic_ball");
    const auto ball_path = dir / "rnl_ball.pfm";
    const std::string cmd = "pfsin '" + path.string() + "' | pfspanoramic angular+mirrorball -w 600 -o 2 -i | pfsout '" +
                            ball_path.string() + "'";
    ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
    const Probe angular = Probe::load(path);
    const Probe ball = Probe::load(ball_path, {ProbeLayout::MirrorBall, 0.0, false});
    EXPECT_GT(log_luminance_correlation(angular, ball), 0.95);
    EXPECT_LT(mean_relative_difference(angular, ball), 0.15);  // the ball's rim blurs the back
    Probe turned = ball;
    turned.set_rotation_degrees(180.0);
    EXPECT_LT(log_luminance_correlation(angular, turned), 0.6);
}
