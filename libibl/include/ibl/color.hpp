#pragma once
#include <cmath>

#include <glm/vec3.hpp>

namespace ibl {

/// Luminance of linear Rec.709 RGB: the Y row of the Rec.709 RGB->XYZ matrix (ITU-R BT.709).
constexpr double luminance(double r, double g, double b) noexcept {
    return 0.2126 * r + 0.7152 * g + 0.0722 * b;
}
inline double luminance(const glm::dvec3& rgb) noexcept { return luminance(rgb.r, rgb.g, rgb.b); }

/// The sRGB transfer function (IEC 61966-2-1) and its inverse, on values in [0,1].
inline double srgb_to_linear(double v) noexcept {
    return v <= 0.04045 ? v / 12.92 : std::pow((v + 0.055) / 1.055, 2.4);
}
inline double linear_to_srgb(double v) noexcept {
    return v <= 0.0031308 ? 12.92 * v : 1.055 * std::pow(v, 1.0 / 2.4) - 0.055;
}

}  // namespace ibl
