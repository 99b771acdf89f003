#pragma once
// Internal: each tone mapping operator's per-pixel curve as a small pure function of floats, so
// that a GLSL pass can follow it line for line. Image-wide figures (log average, white point,
// local adaptation) are computed by the callers in tone_mapping.cpp and passed in.
#include <algorithm>
#include <cmath>

#include <glm/common.hpp>
#include <glm/exponential.hpp>
#include <glm/vec3.hpp>

namespace ibl::detail {

/// Rec.709 luminance (ibl/color.hpp), in float.
inline float luminance709(const glm::vec3& c) { return 0.2126f * c.r + 0.7152f * c.g + 0.0722f * c.b; }

/// The sRGB transfer function (IEC 61966-2-1) on a value clamped to [0, 1].
inline float srgb_encode(float v) {
    v = std::clamp(v, 0.0f, 1.0f);
    return v <= 0.0031308f ? 12.92f * v : 1.055f * std::pow(v, 1.0f / 2.4f) - 0.055f;
}

/// The first paper's display encoding: clamp to [0, 1], then v^(1/gamma).
inline float gamma_encode(float v, float gamma) { return std::pow(std::clamp(v, 0.0f, 1.0f), 1.0f / gamma); }

/// Reinhard et al. 2002, eq. 4: L_d = L (1 + L / L_white^2) / (1 + L), L the key-scaled
/// luminance (eq. 2: L = a Y / Y_avg). L_white maps to 1; an infinite L_white gives L / (1 + L).
inline float reinhard_global(float L, float white) {
    return L * (1.0f + L / (white * white)) / (1.0f + L);
}

/// Reinhard et al. 2002, eq. 9: L_d = L / (1 + V1(x, y, s_max)), V1 the centre Gaussian average
/// of L at the scale the search chose (tone_mapping.cpp, reinhard_local_adaptation).
inline float reinhard_local(float L, float adaptation) { return L / (1.0f + adaptation); }

/// Reinhard et al. 2002, eq. 7: the centre-surround activity at scale s,
/// V = (V1 - V2) / (2^phi a / s^2 + V1); the denominator's first term keeps dark regions from
/// reading as strong contrast.
inline float reinhard_activity(float centre, float surround, float sharpening_over_s2) {
    return (centre - surround) / (sharpening_over_s2 + centre);
}

/// Drago et al. 2003, eq. 4 with L_dmax = 100 cd/m^2 (so L_dmax / 100 = 1):
/// L_d = ln(L_w + 1) / (log10(L_wmax + 1) ln(2 + 8 (L_w / L_wmax)^(ln b / ln 0.5))).
/// L_w and L_wmax are world luminances divided by the log average (and times 2^exposure); the
/// base of the logarithm slides from 2 in the shadows to 10 at L_wmax, which maps to 1.
inline float drago(float Lw, float Lw_max, float bias_exponent) {
    const float base = 2.0f + 8.0f * std::pow(Lw / Lw_max, bias_exponent);
    return std::log(Lw + 1.0f) / (std::log10(Lw_max + 1.0f) * std::log(base));
}

/// Exponent of Drago's bias power function: ln b / ln 0.5 (their eq. 3, Perlin & Hoffert's bias).
inline float drago_bias_exponent(float bias) { return std::log(bias) / std::log(0.5f); }

/// Narkowicz, "ACES Filmic Tone Mapping Curve" (2015): f(x) = x (2.51 x + 0.03) /
/// (x (2.43 x + 0.59) + 0.14), per channel, a fit of the ACES reference rendering and sRGB output
/// transforms giving linear display values (f(inf) = 1.03, clamped).
inline glm::vec3 aces_narkowicz(const glm::vec3& x) {
    return glm::clamp(x * (2.51f * x + 0.03f) / (x * (2.43f * x + 0.59f) + 0.14f), 0.0f, 1.0f);
}

/// Khronos PBR Neutral tone mapper (KhronosGroup/ToneMapping, 2024). Below a peak of 0.76 colours
/// pass unchanged except a small toe offset that lifts near-black (x - 6.25 x^2 for a minimum
/// channel x < 0.08, 0.04 above); above it the peak is compressed towards 1 by
/// 1 - d^2 / (peak + d - 0.76), d = 0.24, and the colour is mixed towards white by
/// g = 1 - 1 / (0.15 (peak - new peak) + 1), so very bright colours desaturate as film does.
inline glm::vec3 pbr_neutral(glm::vec3 c) {
    constexpr float start_compression = 0.8f - 0.04f;
    constexpr float desaturation = 0.15f;
    const float x = std::min(c.r, std::min(c.g, c.b));
    const float offset = x < 0.08f ? x - 6.25f * x * x : 0.04f;
    c -= offset;
    const float peak = std::max(c.r, std::max(c.g, c.b));
    if (peak < start_compression) return c;
    constexpr float d = 1.0f - start_compression;
    const float new_peak = 1.0f - d * d / (peak + d - start_compression);
    c *= new_peak / peak;
    const float g = 1.0f - 1.0f / (desaturation * (peak - new_peak) + 1.0f);
    return glm::mix(c, glm::vec3(new_peak), g);
}

/// Colour from a luminance mapping (Schlick 1994; Mantiuk et al. 2009, eq. 2):
/// C_out = L_out (C_in / L_in)^s. s = 1 keeps the chromaticity, s = 0 gives grey.
inline glm::vec3 apply_luminance(const glm::vec3& c, float L_in, float L_out, float saturation) {
    if (L_in <= 0.0f) return glm::vec3(0.0f);
    const glm::vec3 ratio = c / L_in;
    if (saturation == 1.0f) return L_out * ratio;
    return L_out * glm::pow(ratio, glm::vec3(saturation));
}

}  // namespace ibl::detail
