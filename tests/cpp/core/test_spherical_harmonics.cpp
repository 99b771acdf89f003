// Spherical harmonics and direct irradiance: the R&H 2001 basis is orthonormal, its irradiance
// formula is exact for radiance of degree ≤ 2, and a uniform probe of radiance L gives πL.
#include <cmath>
#include <numbers>

#include <glm/geometric.hpp>
#include <gtest/gtest.h>

#include "ibl/color.hpp"
#include "ibl/error.hpp"
#include "ibl/irradiance.hpp"
#include "ibl/probe.hpp"
#include "ibl/spherical_harmonics.hpp"
#include "test_support.hpp"

using ibl::test::uniform_image;

namespace {

using glm::dvec3;
using std::numbers::pi;

/// Midpoint quadrature over the sphere in (θ, φ): calls f(d, dω).
template <class F>
void integrate_sphere(int n_theta, F&& f) {
    const int n_phi = 2 * n_theta;
    for (int j = 0; j < n_theta; ++j) {
        const double t0 = pi * j / n_theta, t1 = pi * (j + 1) / n_theta, t = 0.5 * (t0 + t1);
        const double dw = 2.0 * pi / n_phi * (std::cos(t0) - std::cos(t1));
        for (int i = 0; i < n_phi; ++i) {
            const double p = 2.0 * pi * (i + 0.5) / n_phi;
            f(dvec3(std::sin(t) * std::cos(p), std::cos(t), std::sin(t) * std::sin(p)), dw);
        }
    }
}

TEST(SphericalHarmonics, BasisIsOrthonormal) {
    double gram[9][9] = {};
    integrate_sphere(400, [&](const dvec3& d, double dw) {
        const auto y = ibl::SphericalHarmonics9::basis(d);
        for (int a = 0; a < 9; ++a)
            for (int b = 0; b < 9; ++b) gram[a][b] += y[a] * y[b] * dw;
    });
    // The paper's constants carry six digits, hence 1e-5 rather than quadrature accuracy.
    for (int a = 0; a < 9; ++a)
        for (int b = 0; b < 9; ++b) EXPECT_NEAR(gram[a][b], a == b ? 1.0 : 0.0, 2e-5) << a << "," << b;
}

TEST(SphericalHarmonics, IrradianceIsExactForQuadraticRadiance) {
    // L(d) = 0.3 + 0.2 d·(1,2,-1)/√6 + 0.5 d_y² (per channel scaled): bands 0-2 only, so the
    // 9-term irradiance must equal direct integration of L max(0, n·d).
    const dvec3 b = glm::normalize(dvec3(1.0, 2.0, -1.0));
    auto radiance = [&](const dvec3& d) { return (0.3 + 0.2 * glm::dot(b, d) + 0.5 * d.y * d.y) * dvec3(1.0, 0.5, 2.0); };
    ibl::SphericalHarmonics9 sh;
    integrate_sphere(300, [&](const dvec3& d, double dw) { sh.add(d, radiance(d) * dw); });
    for (const dvec3& n : ibl::sphere_normals(20)) {
        dvec3 direct(0.0);
        integrate_sphere(300, [&](const dvec3& d, double dw) { direct += radiance(d) * std::max(0.0, glm::dot(n, d)) * dw; });
        const dvec3 e = sh.irradiance(n);
        for (int c = 0; c < 3; ++c) EXPECT_NEAR(e[c], direct[c], 1e-4 * direct[c]) << "n=" << n.x << "," << n.y << "," << n.z;
        // And in closed form: E = π·0.3 + (2π/3)·0.2 b·n + 0.5 (π/3 + (π/4)(n_y² - 1/3)).
        const double closed = pi * 0.3 + 2.0 * pi / 3.0 * 0.2 * glm::dot(b, n) +
                              0.5 * (pi / 3.0 + pi / 4.0 * (n.y * n.y - 1.0 / 3.0));
        EXPECT_NEAR(e[0], closed, 1e-4 * closed);
    }
}

TEST(SphericalHarmonics, AddSubtractAndIrradianceOfConstant) {
    ibl::SphericalHarmonics9 a, b;
    a.add(dvec3(0, 1, 0), dvec3(1.0));
    b.add(dvec3(0, 1, 0), dvec3(1.0));
    a -= b;
    for (const auto& c : a.coefficients) EXPECT_EQ(c, dvec3(0.0));
    a += b;
    for (int k = 0; k < 9; ++k) EXPECT_EQ(a.coefficients[k], b.coefficients[k]);
}

TEST(Irradiance, UniformProbeGivesPiL) {
    const double L = 0.7;
    const ibl::Probe probe(uniform_image(128, 64, float(L)), ibl::ProbeLayout::LatLong);
    const ibl::SphericalHarmonics9 sh = ibl::project_probe(probe);
    for (const dvec3& n : {dvec3(0, 1, 0), dvec3(0, -1, 0), dvec3(1, 0, 0), glm::normalize(dvec3(1, 2, 3))}) {
        const dvec3 direct = ibl::probe_irradiance(probe, n);
        const dvec3 from_sh = sh.irradiance(n);
        for (int c = 0; c < 3; ++c) {
            EXPECT_NEAR(direct[c], pi * L, 1e-3 * pi * L);
            EXPECT_NEAR(from_sh[c], pi * L, 1e-3 * pi * L);
        }
    }
}

TEST(Irradiance, ProjectionAgreesWithPerPixelSumInEveryLayoutAndRotation) {
    // project_probe sums moments in the layout frame and turns them once; the definition is
    // Σ L Y_lm(d) dω over world directions. A lopsided probe makes every coefficient non-zero.
    ibl::Image image(96, 48, 3);
    for (int y = 0; y < 48; ++y)
        for (int x = 0; x < 96; ++x)
            for (int c = 0; c < 3; ++c) image.pixel(x, y)[c] = float(1.0 + 0.5 * c + std::sin(0.2 * x + c) * std::cos(0.13 * y));
    const ibl::Probe latlong(image, ibl::ProbeLayout::LatLong, 37.0);
    for (const ibl::Probe& probe : {latlong, latlong.resampled(ibl::ProbeLayout::Angular, 64, 64),
                                    latlong.resampled(ibl::ProbeLayout::VerticalCross, 48, 64)}) {
        ibl::SphericalHarmonics9 reference;
        for (int y = 0; y < probe.height(); ++y)
            for (int x = 0; x < probe.width(); ++x)
                if (auto d = probe.pixel_direction(x, y)) {
                    const float* l = probe.radiance().pixel(x, y);
                    reference.add(*d, probe.solid_angles()[std::size_t(y) * probe.width() + x] * dvec3(l[0], l[1], l[2]));
                }
        const ibl::SphericalHarmonics9 sh = ibl::project_probe(probe);
        for (int k = 0; k < 9; ++k)
            for (int c = 0; c < 3; ++c)
                // Lat-long rows sum in float lanes (latlong_grid.hpp): 1e-6 of the total.
                EXPECT_NEAR(sh.coefficients[k][c], reference.coefficients[k][c], 1e-6 * reference.coefficients[0][c])
                    << ibl::layout_name(probe.layout()) << " coefficient " << k;
    }
}

TEST(Irradiance, SphereNormalsAreUnitAndEven) {
    const auto normals = ibl::sphere_normals(64);
    ASSERT_EQ(normals.size(), 64u);
    dvec3 mean(0.0);
    for (const dvec3& n : normals) {
        EXPECT_NEAR(glm::length(n), 1.0, 1e-12);
        mean += n / 64.0;
    }
    EXPECT_LT(glm::length(mean), 0.02);
    EXPECT_THROW(ibl::sphere_normals(0), ibl::Error);
}

TEST(Irradiance, ErrorOfAnExactSetIsZeroAndOfAnEmptySetIsOne) {
    const ibl::Probe probe(uniform_image(64, 32, 2.0f), ibl::ProbeLayout::LatLong);
    ibl::LightSet exact;
    exact.residual = ibl::project_probe(probe);
    const auto normals = ibl::sphere_normals(32);
    const ibl::IrradianceError e = ibl::irradiance_error(probe, exact, normals);
    EXPECT_EQ(e.normals, 32);
    EXPECT_LT(e.max_relative, 1e-3);
    const ibl::IrradianceError none = ibl::irradiance_error(probe, ibl::LightSet{}, normals);
    EXPECT_NEAR(none.mean_relative, 1.0, 1e-12);
    EXPECT_NEAR(none.rms_relative, 1.0, 1e-12);
    EXPECT_THROW(ibl::irradiance_error(probe, exact, {}), ibl::Error);
}

}  // namespace
