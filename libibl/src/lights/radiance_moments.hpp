#pragma once
// Internal: the zeroth, first and second moments of a probe's radiance over the sphere.
#include <array>

#include <glm/mat3x3.hpp>
#include <glm/vec3.hpp>

#include "ibl/color.hpp"
#include "ibl/spherical_harmonics.hpp"

namespace ibl::detail {

/// Σ L dω, Σ L d dω and Σ L d dᵀ dω (RGB) over a set of pixels. Nine SH coefficients of bands
/// 0-2 span exactly the polynomials of degree ≤ 2 in d, so these moments determine the
/// projection (Ramamoorthi & Hanrahan 2001, eq. 3, rewritten in moments). Summing moments in a
/// probe's layout frame and rotating them once is far cheaper than rotating every pixel, and
/// lat-long rows sum them in separable form (latlong_grid.hpp).
struct RadianceMoments {
    glm::dvec3 m0{0.0};
    std::array<glm::dvec3, 3> m1{};  ///< x, y, z
    std::array<glm::dvec3, 6> m2{};  ///< xx, yy, zz, xy, yz, xz

    void add(const glm::dvec3& d, const glm::dvec3& radiance_times_solid_angle) noexcept {
        const glm::dvec3& l = radiance_times_solid_angle;
        m0 += l;
        m1[0] += d.x * l, m1[1] += d.y * l, m1[2] += d.z * l;
        m2[0] += d.x * d.x * l, m2[1] += d.y * d.y * l, m2[2] += d.z * d.z * l;
        m2[3] += d.x * d.y * l, m2[4] += d.y * d.z * l, m2[5] += d.x * d.z * l;
    }

    RadianceMoments& operator+=(const RadianceMoments& o) noexcept {
        m0 += o.m0;
        for (int k = 0; k < 3; ++k) m1[k] += o.m1[k];
        for (int k = 0; k < 6; ++k) m2[k] += o.m2[k];
        return *this;
    }

    /// Σ Y d dω: the luminance-weighted sum of directions, whose normalisation is the energy
    /// centroid (in the frame the moments were summed in).
    glm::dvec3 luminance_moment() const noexcept {
        return {luminance(m1[0]), luminance(m1[1]), luminance(m1[2])};
    }

    /// The SH projection of the radiance, after turning the frame the moments were summed in by
    /// `to_world` (d_world = to_world * d).
    SphericalHarmonics9 projection(const glm::dmat3& to_world) const noexcept {
        const glm::dmat3& r = to_world;  // column-major: r[c][w] is world axis w of frame axis c
        // Second moments as a full symmetric matrix, per colour channel.
        const int pair[3][3] = {{0, 3, 5}, {3, 1, 4}, {5, 4, 2}};
        std::array<glm::dvec3, 3> w1{};
        glm::dvec3 w2[3][3] = {};
        for (int w = 0; w < 3; ++w)
            for (int a = 0; a < 3; ++a) w1[w] += r[a][w] * m1[a];
        for (int u = 0; u < 3; ++u)
            for (int v = 0; v < 3; ++v)
                for (int a = 0; a < 3; ++a)
                    for (int b = 0; b < 3; ++b) w2[u][v] += r[a][u] * r[b][v] * m2[pair[a][b]];
        // Eq. 3 of Ramamoorthi & Hanrahan, term by term, with each polynomial replaced by its
        // moment: Σ L Y_lm(d) dω.
        SphericalHarmonics9 sh;
        auto& c = sh.coefficients;
        c[0] = 0.282095 * m0;
        c[1] = 0.488603 * w1[1];
        c[2] = 0.488603 * w1[2];
        c[3] = 0.488603 * w1[0];
        c[4] = 1.092548 * w2[0][1];
        c[5] = 1.092548 * w2[1][2];
        c[6] = 0.315392 * (3.0 * w2[2][2] - m0);
        c[7] = 1.092548 * w2[0][2];
        c[8] = 0.546274 * (w2[0][0] - w2[1][1]);
        return sh;
    }
};

}  // namespace ibl::detail
