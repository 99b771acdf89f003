#pragma once
// The GL renderer's specular lobe (libibl/shaders/render/blinn_phong_lights.glsl) on the CPU, for the
// compositor's highlights: Blinn-Phong (Blinn 1977, "Models of Light Reflection for Computer
// Synthesized Pictures"), energy-normalised, f_s = k_s (s + 8) / (8π) (n·h)^s (Akenine-Möller,
// Haines & Hoffman, "Real-Time Rendering", 3rd ed., eq. 7.49), so that a shinier highlight is
// smaller, not brighter. tests/cpp/render/test_renderer.cpp holds the two equal.
#include <algorithm>
#include <cmath>
#include <numbers>

#include <glm/geometric.hpp>
#include <glm/vec3.hpp>

namespace ibl::detail {

/// f_s / k_s for the unit normal n, the unit directions l towards the light and v towards the
/// viewer, and the shininess s >= 0.
inline double blinn_phong_lobe(const glm::dvec3& n, const glm::dvec3& l, const glm::dvec3& v, double shininess) {
    const double norm = (shininess + 8.0) / (8.0 * std::numbers::pi);
    const double n_dot_h = std::max(0.0, glm::dot(n, glm::normalize(l + v)));
    return norm * std::pow(n_dot_h, shininess);
}

}  // namespace ibl::detail
