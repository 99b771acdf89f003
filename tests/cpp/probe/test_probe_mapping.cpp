// Exact pixel<->direction maps and per-pixel solid angles of every probe layout.
#include <cmath>
#include <numbers>
#include <random>

#include <glm/geometric.hpp>
#include <gtest/gtest.h>

#include "ibl/error.hpp"
#include "ibl/probe_mapping.hpp"

using glm::dvec2;
using glm::dvec3;
using ibl::ProbeLayout;
using ibl::ProbeMapping;
using std::numbers::pi;

namespace {

ProbeMapping mapping_for(ProbeLayout layout, int unit) {
    const auto a = ibl::layout_aspect(layout);
    return ProbeMapping(layout, a.width * unit, a.height * unit);
}

class EveryLayout : public ::testing::TestWithParam<ProbeLayout> {};

double angle_between(const dvec3& a, const dvec3& b) {
    return std::atan2(glm::length(glm::cross(a, b)), glm::dot(a, b));
}

}  // namespace

TEST_P(EveryLayout, DirectionToPixelToDirectionRoundTripsTo1e5Radians) {
    const ProbeMapping m = mapping_for(GetParam(), 128);
    std::mt19937 rng(7);
    std::normal_distribution<double> g;
    double worst = 0.0;
    for (int i = 0; i < 20000; ++i) {
        const dvec3 d = glm::normalize(dvec3(g(rng), g(rng), g(rng)));
        const auto back = m.direction(m.position(d));
        ASSERT_TRUE(back.has_value()) << "direction " << d.x << "," << d.y << "," << d.z;
        worst = std::max(worst, angle_between(d, *back));
    }
    EXPECT_LT(worst, 1e-5);
}

TEST_P(EveryLayout, PixelToDirectionToPixelRoundTrips) {
    const ProbeMapping m = mapping_for(GetParam(), 64);
    int checked = 0;
    for (int y = 0; y < m.height(); y += 3)
        for (int x = 0; x < m.width(); x += 3) {
            const dvec2 p(x + 0.5, y + 0.5);
            const auto d = m.direction(p);
            if (!d) continue;
            const dvec3 again = *m.direction(m.position(*d));
            EXPECT_LT(angle_between(*d, again), 1e-9) << "pixel " << x << "," << y;
            ++checked;
        }
    EXPECT_GT(checked, 100);
}

TEST_P(EveryLayout, SolidAnglesSumToFourPi) {
    const ProbeMapping m = mapping_for(GetParam(), 100);
    double sum = 0.0;
    for (double w : m.solid_angles()) {
        ASSERT_GE(w, 0.0);
        sum += w;
    }
    EXPECT_NEAR(sum, 4.0 * pi, 4.0 * pi * 1e-3);
}

TEST_P(EveryLayout, SolidAngleMatchesDirectionDensity) {
    // A pixel's solid angle equals the area of the sphere its four corners span (small pixels),
    // measured independently through the direction map.
    const ProbeMapping m = mapping_for(GetParam(), 64);
    const auto omega = m.solid_angles();
    int checked = 0;
    for (int y = 0; y < m.height(); y += 7)
        for (int x = 0; x < m.width(); x += 7) {
            const double eps = 0.25;
            auto c = m.direction({x + 0.5, y + 0.5});
            auto a = m.direction({x + 0.5 - eps, y + 0.5});
            auto b = m.direction({x + 0.5 + eps, y + 0.5});
            auto u = m.direction({x + 0.5, y + 0.5 - eps});
            auto v = m.direction({x + 0.5, y + 0.5 + eps});
            if (!c || !a || !b || !u || !v) continue;
            if (std::abs(c->y) > 0.99) continue;  // lat-long poles: the corners degenerate
            // Disc rims: the map's derivative grows without bound there, beyond finite differences.
            if ((GetParam() == ProbeLayout::Angular || GetParam() == ProbeLayout::MirrorBall) &&
                std::hypot(2.0 * (x + 0.5) / m.width() - 1.0, 2.0 * (y + 0.5) / m.height() - 1.0) > 0.85)
                continue;
            const double area = glm::length(glm::cross(*b - *a, *v - *u)) / (4 * eps * eps);
            const double w = omega[std::size_t(y) * m.width() + x];
            if (w < 1e-9) continue;
            EXPECT_NEAR(w / area, 1.0, 0.02) << ibl::layout_name(GetParam()) << " pixel " << x << "," << y;
            ++checked;
        }
    EXPECT_GT(checked, 20);
}

INSTANTIATE_TEST_SUITE_P(Layouts, EveryLayout, ::testing::ValuesIn(ibl::all_layouts()),
                         [](const auto& info) {
                             std::string n(ibl::layout_name(info.param));
                             for (char& c : n) if (c == '-') c = '_';
                             return n;
                         });

TEST(LatLongMapping, FollowsDesignConvention) {
    const ProbeMapping m(ProbeLayout::LatLong, 400, 200);
    auto at = [&](double u, double v) { return *m.direction({u * 400, v * 200}); };
    EXPECT_NEAR(glm::distance(at(0.5, 0.5), dvec3(0, 0, -1)), 0, 1e-12);   // centre looks down -Z
    EXPECT_NEAR(glm::distance(at(0.75, 0.5), dvec3(1, 0, 0)), 0, 1e-12);   // three quarters: +X
    EXPECT_NEAR(glm::distance(at(0.25, 0.5), dvec3(-1, 0, 0)), 0, 1e-12);
    EXPECT_NEAR(glm::distance(at(0.0, 0.5), dvec3(0, 0, 1)), 0, 1e-12);    // borders: +Z
    EXPECT_NEAR(glm::distance(at(0.3, 0.0), dvec3(0, 1, 0)), 0, 1e-12);    // row 0: up
    // u = 0.5 + atan2(d.x, -d.z) / 2π, v = acos(d.y) / π
    const dvec3 d = glm::normalize(dvec3(0.3, 0.5, -0.8));
    const dvec2 p = m.position(d);
    EXPECT_NEAR(p.x / 400, 0.5 + std::atan2(d.x, -d.z) / (2 * pi), 1e-12);
    EXPECT_NEAR(p.y / 200, std::acos(d.y) / pi, 1e-12);
}

TEST(DiscMappings, CentreRimAndAxes) {
    for (ProbeLayout l : {ProbeLayout::Angular, ProbeLayout::MirrorBall}) {
        const ProbeMapping m(l, 200, 200);
        EXPECT_NEAR(glm::distance(*m.direction({100, 100}), dvec3(0, 0, -1)), 0, 1e-12);
        EXPECT_FALSE(m.direction({2, 2}).has_value()) << "corner lies outside the disc";
        // Right is +X, up is +Y, the rim is +Z.
        EXPECT_GT(m.direction({150, 100})->x, 0.5);
        EXPECT_GT(m.direction({100, 50})->y, 0.5);
        EXPECT_GT(m.direction({199.999, 100})->z, 0.999);
    }
    // Angular: half way out is 90° from -Z; mirror ball: sin(45°) of the radius is.
    EXPECT_NEAR(ProbeMapping(ProbeLayout::Angular, 200, 200).direction({150, 100})->z, 0.0, 1e-12);
    EXPECT_NEAR(ProbeMapping(ProbeLayout::MirrorBall, 200, 200).direction({100 + 100 * std::sqrt(0.5), 100})->z, 0.0, 1e-12);
}

TEST(CubeMappings, FaceCentresFollowTheirLayouts) {
    struct Case { ProbeLayout layout; int column, row; dvec3 centre; };
    const Case cases[] = {
        {ProbeLayout::VerticalCross, 1, 1, {0, 0, -1}}, {ProbeLayout::VerticalCross, 0, 1, {-1, 0, 0}},
        {ProbeLayout::VerticalCross, 2, 1, {1, 0, 0}},  {ProbeLayout::VerticalCross, 1, 0, {0, 1, 0}},
        {ProbeLayout::VerticalCross, 1, 2, {0, -1, 0}}, {ProbeLayout::VerticalCross, 1, 3, {0, 0, 1}},
        {ProbeLayout::HorizontalCross, 3, 1, {0, 0, 1}}, {ProbeLayout::HorizontalCross, 1, 1, {0, 0, -1}},
        {ProbeLayout::CubeStrip, 0, 0, {1, 0, 0}},  {ProbeLayout::CubeStrip, 0, 1, {-1, 0, 0}},
        {ProbeLayout::CubeStrip, 0, 2, {0, 1, 0}},  {ProbeLayout::CubeStrip, 0, 3, {0, -1, 0}},
        {ProbeLayout::CubeStrip, 0, 4, {0, 0, 1}},  {ProbeLayout::CubeStrip, 0, 5, {0, 0, -1}},
    };
    for (const Case& c : cases) {
        const ProbeMapping m = mapping_for(c.layout, 32);
        const int f = 32;
        const auto d = m.direction({(c.column + 0.5) * f, (c.row + 0.5) * f});
        ASSERT_TRUE(d.has_value());
        EXPECT_NEAR(glm::distance(*d, c.centre), 0, 1e-12) << ibl::layout_name(c.layout) << " cell " << c.column << "," << c.row;
    }
    // The vertical cross's back face is stored rotated 180°: its top row borders the bottom face.
    const ProbeMapping vc = mapping_for(ProbeLayout::VerticalCross, 32);
    EXPECT_LT(vc.direction({48, 3 * 32 + 0.01})->y, -0.7);
    // OpenEXR's -Z face: image right is +X and image down is -Y (ImfEnvmap.h).
    const ProbeMapping strip = mapping_for(ProbeLayout::CubeStrip, 32);
    EXPECT_GT(strip.direction({31, 5 * 32 + 16})->x, 0.5);
    EXPECT_LT(strip.direction({16, 5 * 32 + 31})->y, -0.5);
    // Empty cross cells hold no direction.
    EXPECT_FALSE(vc.direction({5, 5}).has_value());
}

TEST(ProbeLayouts, NamesRoundTripAndBadSizesAreRefused) {
    for (ProbeLayout l : ibl::all_layouts()) EXPECT_EQ(ibl::parse_layout(ibl::layout_name(l)), l);
    EXPECT_THROW(ibl::parse_layout("spherical"), ibl::Error);
    try {
        ibl::check_layout_size(ProbeLayout::LatLong, 300, 300, "sky.hdr");
        FAIL() << "a square lat-long was accepted";
    } catch (const ibl::Error& e) {
        EXPECT_NE(std::string(e.what()).find("sky.hdr"), std::string::npos);
        EXPECT_NE(std::string(e.what()).find("2:1"), std::string::npos);
    }
    EXPECT_EQ(ibl::detect_layout(1024, 512, "", "x"), ProbeLayout::LatLong);
    EXPECT_EQ(ibl::detect_layout(900, 900, "", "x"), ProbeLayout::Angular);
    EXPECT_EQ(ibl::detect_layout(768, 1024, "", "x"), ProbeLayout::VerticalCross);
    EXPECT_EQ(ibl::detect_layout(1024, 768, "", "x"), ProbeLayout::HorizontalCross);
    EXPECT_EQ(ibl::detect_layout(256, 1536, "", "x"), ProbeLayout::CubeStrip);
    EXPECT_EQ(ibl::detect_layout(256, 1536, "CubeFace Environment", "x"), ProbeLayout::CubeStrip);
    EXPECT_THROW(ibl::detect_layout(1000, 300, "", "x"), ibl::Error);
}
