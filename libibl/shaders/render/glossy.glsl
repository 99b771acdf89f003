// Glossy reflections (RenderOptions::reflections: the lighting pass's variant IBL_REFLECTIONS,
// src/render/renderer.cpp) for the lighting pass (lighting.frag): the
// highlight is the probe seen along the reflected ray, prefiltered by the lobe
// (src/render/glossy_environment.hpp), instead of the lights' highlights, which sample the same
// probe: one or the other, never both. Include render/latlong.glsl before it.

uniform mat3 world_to_probe;  // Probe::from_world()
uniform sampler2D glossy_environment;

// The probe's radiance around r under the Blinn-Phong lobe of exponent s: the lobe (n·h)^s is the
// reflected ray's (r·l)^(s/4), of spread σ = 2/√s, and level k of the prefiltered probe holds the
// spread 4π / width_k.
vec3 glossy_reflection(vec3 r, float s) {
    vec2 uv = latlong_uv(normalize(world_to_probe * r));
    float sigma = 2.0 / sqrt(max(s, 1e-6));
    float level = log2(sigma * float(textureSize(glossy_environment, 0).x) / (4.0 * pi));
    return textureLod(glossy_environment, uv, max(level, 0.0)).rgb;
}

// What the lights' lobe f = (s + 8)/(8π) (n·h)^s reflects of a uniform probe, ∫ f (n·l) dl, so
// the reflection is as bright as the lights' highlights would be. At normal incidence it is
// (s + 8) [2/(s + 4) - 1/(s + 2) - 2^-(s+2)/2 (1/(s + 4) - 1/(s + 2))] (the integral over the half
// vectors whose reflection is above the horizon, dl = 4 (v·h) dh); away from it, it falls as
// (n·v)^(2s/(s + 6)), an exponent fitted to the integral computed numerically for s = 1 to 512.
float lobe_albedo(float n_dot_v, float s) {
    float a = (s + 8.0) * (2.0 / (s + 4.0) - 1.0 / (s + 2.0) - exp2(-(s + 2.0) / 2.0) * (1.0 / (s + 4.0) - 1.0 / (s + 2.0)));
    return a * pow(n_dot_v, 2.0 * s / (s + 6.0));
}

// The probe's light reflected towards v at a surface of normal n and exponent s, as shadowed as
// the diffuse light there is (the share `visible` of the groups' light reaches it).
vec3 probe_highlight(vec3 n, vec3 v, float s, float visible) {
    return glossy_reflection(reflect(-v, n), s) * (lobe_albedo(max(dot(n, v), 0.0), s) * visible);
}
