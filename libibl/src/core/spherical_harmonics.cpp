#include "ibl/spherical_harmonics.hpp"

#include <numbers>

namespace ibl {

// Ramamoorthi & Hanrahan, "An Efficient Representation for Irradiance Environment Maps",
// SIGGRAPH 2001. The basis is written in the world's own (x, y, z): the formulas hold in any
// right-handed frame, and the band-limited irradiance they give is the same whichever axis one
// calls "up", so no axis swap is needed for our +Y-up world.
std::array<double, 9> SphericalHarmonics9::basis(const glm::dvec3& n) noexcept {
    const double x = n.x, y = n.y, z = n.z;
    // Eq. 3: Y00; Y1-1, Y10, Y11; Y2-2, Y2-1, Y21; Y20; Y22.
    return {
        0.282095,
        0.488603 * y,
        0.488603 * z,
        0.488603 * x,
        1.092548 * x * y,
        1.092548 * y * z,
        0.315392 * (3.0 * z * z - 1.0),
        1.092548 * x * z,
        0.546274 * (x * x - y * y),
    };
}

void SphericalHarmonics9::add(const glm::dvec3& d, const glm::dvec3& radiance_times_solid_angle) noexcept {
    // L_lm = ∫ L(ω) Y_lm(ω) dω (eq. 2 of ibid.), one term of the sum.
    const std::array<double, 9> y = basis(d);
    for (int k = 0; k < 9; ++k) coefficients[k] += y[k] * radiance_times_solid_angle;
}

glm::dvec3 SphericalHarmonics9::irradiance(const glm::dvec3& n) const noexcept {
    // E(n) = Σ_lm Â_l L_lm Y_lm(n) (eq. 8), with the clamped-cosine kernel's coefficients
    // Â_0 = π, Â_1 = 2π/3, Â_2 = π/4 (eq. 9).
    constexpr double pi = std::numbers::pi;
    constexpr std::array<double, 9> a_hat = {pi,           2.0 * pi / 3.0, 2.0 * pi / 3.0,
                                             2.0 * pi / 3.0, pi / 4.0,     pi / 4.0,
                                             pi / 4.0,     pi / 4.0,       pi / 4.0};
    const std::array<double, 9> y = basis(n);
    glm::dvec3 e(0.0);
    for (int k = 0; k < 9; ++k) e += a_hat[k] * y[k] * coefficients[k];
    return e;
}

SphericalHarmonics9& SphericalHarmonics9::operator+=(const SphericalHarmonics9& o) noexcept {
    for (int k = 0; k < 9; ++k) coefficients[k] += o.coefficients[k];
    return *this;
}

SphericalHarmonics9& SphericalHarmonics9::operator-=(const SphericalHarmonics9& o) noexcept {
    for (int k = 0; k < 9; ++k) coefficients[k] -= o.coefficients[k];
    return *this;
}

}  // namespace ibl
