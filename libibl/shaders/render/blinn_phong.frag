#version 430 core
// Material pass, every sample (first paper): material and texture first, the rig's ambient once,
// then the light groups' diffuse and specular, which the lighting pass computed once a pixel.
// Output is linear radiance into a float framebuffer; tone mapping happens later, elsewhere.

#include "render/material.glsl"
#include "render/ambient.glsl"

out vec4 colour;

uniform sampler2D scene_depth;     // the G-buffer's depth, one sample a pixel
uniform sampler2D diffuse_light;   // lighting.frag's outputs
uniform sampler2D specular_light;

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
    vec3 diffuse = texelFetch(diffuse_light, pixel, 0).rgb, specular = texelFetch(specular_light, pixel, 0).rgb;
    colour = vec4(emission + albedo / pi * (ambient_irradiance(n) + diffuse) + ks * specular, 1.0);
}
