#pragma once
#include <array>

#include <glm/vec3.hpp>

#include "ibl/export.hpp"

namespace ibl {

/// Nine real spherical-harmonic coefficients (bands l = 0, 1, 2) of an RGB function on the sphere,
/// in the order (0,0), (1,-1), (1,0), (1,1), (2,-2), (2,-1), (2,0), (2,1), (2,2) and the basis of
/// Ramamoorthi & Hanrahan, "An Efficient Representation for Irradiance Environment Maps",
/// SIGGRAPH 2001, eq. 3.
struct IBL_API SphericalHarmonics9 {
    std::array<glm::dvec3, 9> coefficients{};

    /// The nine basis functions at unit direction n.
    static std::array<double, 9> basis(const glm::dvec3& n) noexcept;

    /// Adds radiance L arriving from unit direction d over solid angle dω to the projection.
    void add(const glm::dvec3& d, const glm::dvec3& radiance_times_solid_angle) noexcept;

    /// Irradiance at a surface with unit normal n from the radiance these coefficients project:
    /// E(n) = Σ Â_l L_lm Y_lm(n), Â_0 = π, Â_1 = 2π/3, Â_2 = π/4 (ibid., eq. 8-9).
    glm::dvec3 irradiance(const glm::dvec3& n) const noexcept;

    SphericalHarmonics9& operator+=(const SphericalHarmonics9& o) noexcept;
    SphericalHarmonics9& operator-=(const SphericalHarmonics9& o) noexcept;
};

}  // namespace ibl
