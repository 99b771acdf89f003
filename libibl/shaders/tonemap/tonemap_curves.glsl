// Each tone mapping operator's per-pixel curve, line for line as libibl/src/tonemap/tone_curves.hpp has it
// for the CPU (the citations are there too), so the two passes agree to the rounding of their
// arithmetic. Included by the tone mapping shaders; image-wide figures come in as arguments.
// `precise` keeps the compiler from fusing multiplies and adds where the CPU rounds each one:
// the local operator compares these values with a threshold, and a fused rounding could tip a
// pixel to another scale.

// Rec.709 luminance (DESIGN.md), summed left to right as the CPU does.
float luminance709(vec3 c) {
    precise float y = 0.2126 * c.r + 0.7152 * c.g + 0.0722 * c.b;
    return y;
}

// The sRGB transfer function (IEC 61966-2-1) on a value clamped to [0, 1].
float srgb_encode(float v) {
    v = clamp(v, 0.0, 1.0);
    return v <= 0.0031308 ? 12.92 * v : 1.055 * pow(v, 1.0 / 2.4) - 0.055;
}

vec3 srgb_encode(vec3 c) { return vec3(srgb_encode(c.r), srgb_encode(c.g), srgb_encode(c.b)); }

// The first paper's display encoding: clamp to [0, 1], then v^(1/gamma).
float gamma_encode(float v, float gamma) { return pow(clamp(v, 0.0, 1.0), 1.0 / gamma); }

// Reinhard et al. 2002, eq. 4: L_d = L (1 + L / L_white^2) / (1 + L). The caller passes
// 1 / L_white^2, so an infinite L_white arrives as 0 rather than as an infinity, which GLSL
// does not promise to carry.
float reinhard_global(float L, float inverse_white_squared) {
    return L * (1.0 + L * inverse_white_squared) / (1.0 + L);
}

// Reinhard et al. 2002, eq. 9: L_d = L / (1 + V1(x, y, s_max)).
float reinhard_local(float L, float adaptation) { return L / (1.0 + adaptation); }

// Reinhard et al. 2002, eq. 7: V = (V1 - V2) / (2^phi a / s^2 + V1).
float reinhard_activity(float centre, float surround, float sharpening_over_s2) {
    precise float v = (centre - surround) / (sharpening_over_s2 + centre);
    return v;
}

// Drago et al. 2003, eq. 4 with L_dmax = 100 cd/m^2:
// L_d = ln(L_w + 1) / (log10(L_wmax + 1) ln(2 + 8 (L_w / L_wmax)^(ln b / ln 0.5))).
// GLSL has no log10: log10(x) = ln x / ln 10.
float drago(float Lw, float Lw_max, float bias_exponent) {
    float base = 2.0 + 8.0 * pow(Lw / Lw_max, bias_exponent);
    return log(Lw + 1.0) / (log(Lw_max + 1.0) / log(10.0) * log(base));
}

// Narkowicz 2015: f(x) = x (2.51 x + 0.03) / (x (2.43 x + 0.59) + 0.14), per channel, clamped.
vec3 aces_narkowicz(vec3 x) {
    return clamp(x * (2.51 * x + 0.03) / (x * (2.43 * x + 0.59) + 0.14), 0.0, 1.0);
}

// Khronos PBR Neutral tone mapper (KhronosGroup/ToneMapping, 2024): a toe offset, then the peak
// above 0.76 compressed towards 1 and the colour mixed towards white.
vec3 pbr_neutral(vec3 c) {
    const float start_compression = 0.8 - 0.04;
    const float desaturation = 0.15;
    float x = min(c.r, min(c.g, c.b));
    float offset = x < 0.08 ? x - 6.25 * x * x : 0.04;
    c -= offset;
    float peak = max(c.r, max(c.g, c.b));
    if (peak < start_compression) return c;
    const float d = 1.0 - start_compression;
    float new_peak = 1.0 - d * d / (peak + d - start_compression);
    c *= new_peak / peak;
    float g = 1.0 - 1.0 / (desaturation * (peak - new_peak) + 1.0);
    return mix(c, vec3(new_peak), g);
}

// Colour from a luminance mapping (Schlick 1994; Mantiuk et al. 2009, eq. 2):
// C_out = L_out (C_in / L_in)^s. GLSL leaves pow(0, 0) undefined where the CPU's gives 1, so
// s = 0 (grey) is its own case.
vec3 apply_luminance(vec3 c, float L_in, float L_out, float saturation) {
    if (L_in <= 0.0) return vec3(0.0);
    vec3 ratio = c / L_in;
    if (saturation == 1.0) return L_out * ratio;
    if (saturation == 0.0) return vec3(L_out);
    return L_out * pow(ratio, vec3(saturation));
}
