#version 430 core
// Material pass, every sample (first paper): material and texture first, the rig's ambient once,
// then the light groups' diffuse and specular, which the lighting pass computed once a pixel.
// Output is linear radiance into a float framebuffer; tone mapping happens later, elsewhere.

#include "render/material.glsl"
#include "render/ambient.glsl"
#include "render/latlong.glsl"

out vec4 colour;

uniform sampler2D scene_depth;     // the G-buffer's depth, one sample a pixel
uniform sampler2D diffuse_light;   // lighting.frag's outputs
uniform sampler2D specular_light;

// Glossy reflections (RenderOptions::reflections): the highlight is the probe seen along the
// reflected ray, prefiltered by the lobe (src/render/glossy_environment.hpp), instead of the
// lights' highlights, which sample the same probe: one or the other, never both.
uniform bool reflections;
uniform vec3 camera_position;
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

// The pixel whose lighting belongs to this fragment: its own, or at a silhouette, where the
// G-buffer saw another surface through the pixel's centre, the neighbour whose depth is nearest.
ivec2 lighting_pixel(float tolerance) {
    ivec2 centre = ivec2(gl_FragCoord.xy);
    float z = gl_FragCoord.z;
    if (abs(texelFetch(scene_depth, centre, 0).r - z) <= tolerance) return centre;
    ivec2 size = textureSize(scene_depth, 0), best = centre;
    float nearest = 1e30;
    for (int y = -1; y <= 1; ++y)
        for (int x = -1; x <= 1; ++x) {
            ivec2 q = clamp(centre + ivec2(x, y), ivec2(0), size - 1);
            float gap = abs(texelFetch(scene_depth, q, 0).r - z);
            if (gap < nearest) nearest = gap, best = q;
        }
    return best;
}

void main() {
    vec3 albedo = diffuse_colour;
    if (has_diffuse_map) albedo *= texture(diffuse_map, vertex.uv).rgb;
    vec3 ks = specular_colour;
    if (has_specular_map) ks *= texture(specular_map, vertex.uv).rgb;
    vec3 n, ng;
    surface_normals(n, ng);
    // The depth a neighbouring sample of the same surface may differ by: its slope over a pixel.
    ivec2 pixel = lighting_pixel(2.0 * fwidth(gl_FragCoord.z) + 1e-7);
    vec4 diffuse = texelFetch(diffuse_light, pixel, 0);
    // With reflections, the probe's light along r, as shadowed as the pixel's diffuse light is.
    vec3 specular;
    if (reflections) {
        vec3 v = normalize(camera_position - vertex.position);
        specular = glossy_reflection(reflect(-v, n), shininess) * (lobe_albedo(max(dot(n, v), 0.0), shininess) * diffuse.a);
    } else {
        specular = texelFetch(specular_light, pixel, 0).rgb;
    }
    colour = vec4(emission + albedo / pi * (ambient_irradiance(n) + diffuse.rgb) + ks * specular, 1.0);
}
