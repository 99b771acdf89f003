// The rig's residual ambient, added once per pixel by the lighting pass (lighting.frag), and by
// the passes that shade a surface themselves (lit_samples.frag for what the G-buffer missed,
// transparent.frag): irradiance from nine spherical-harmonic coefficients.

uniform vec3 ambient_sh[9];  // LightRig::ambient, spherical_harmonics.hpp's order and basis

#ifndef IBL_PI  // ambient.glsl, blinn_phong_lights.glsl and latlong.glsl declare it
#define IBL_PI
const float pi = 3.14159265358979;
#endif

// E(n) = Σ Â_l L_lm Y_lm(n), Â = (π, 2π/3, π/4): Ramamoorthi & Hanrahan, "An Efficient
// Representation for Irradiance Environment Maps", SIGGRAPH 2001, eq. 3, 8, 9.
vec3 ambient_irradiance(vec3 n) {
    const float a0 = pi, a1 = 2.0 * pi / 3.0, a2 = pi / 4.0;
    vec3 e = a0 * 0.282095 * ambient_sh[0];
    e += a1 * 0.488603 * (n.y * ambient_sh[1] + n.z * ambient_sh[2] + n.x * ambient_sh[3]);
    e += a2 * (1.092548 * (n.x * n.y * ambient_sh[4] + n.y * n.z * ambient_sh[5] + n.x * n.z * ambient_sh[7]) +
               0.315392 * (3.0 * n.z * n.z - 1.0) * ambient_sh[6] + 0.546274 * (n.x * n.x - n.y * n.y) * ambient_sh[8]);
    // Nine coefficients can ring below zero opposite a strong residual; light is never negative.
    return max(e, vec3(0.0));
}
