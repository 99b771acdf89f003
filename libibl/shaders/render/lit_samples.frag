#version 430 core
// Every MSAA sample of the opaque surfaces: the radiance the lighting pass computed for the pixel
// whose centre saw the sample's surface (the same mesh at the same depth: its own pixel, or a
// neighbour at a silhouette or where two meshes meet), so a pixel is lit and shaded once however
// many samples it takes. A surface no pixel centre around the sample saw (thinner than a pixel,
// between the centres) is not in the G-buffer: it takes its material's own colours (without
// maps) and the light of the pixel nearest to it in depth.

#include "render/material.glsl"
#include "render/ambient.glsl"

out vec4 colour;

uniform sampler2D scene_depth;     // the G-buffer's depth
uniform sampler2D emitted;         // the G-buffer's, for its mesh ids (alpha)
uniform sampler2D radiance;        // lighting.frag's outputs
uniform sampler2D diffuse_light;
uniform sampler2D specular_light;

// How far the surface pixel q saw is from this fragment's: their depth difference, or more than
// any tolerance when it is another mesh's.
float gap(ivec2 q, float z, float id) {
    return abs(texelFetch(scene_depth, q, 0).r - z) + (texelFetch(emitted, q, 0).a == id ? 0.0 : 2.0);
}

void main() {
    ivec2 centre = ivec2(gl_FragCoord.xy), size = textureSize(scene_depth, 0), pixel = centre;
    float z = gl_FragCoord.z;
    // The depth a neighbouring sample of the same surface may differ by: its slope over a pixel.
    float tolerance = 2.0 * fwidth(z) + 1e-7;
    float id = float(mesh_id);
    float nearest = gap(centre, z, id);
    // The 3x3 search as a loop with a count, not under a branch: a CPU driver (llvmpipe) runs
    // both sides of a branch for all the fragments it shades together, but ends a loop as soon as
    // none of them needs it.
    int neighbours = nearest <= tolerance ? 0 : 9;
    for (int k = 0; k < neighbours; ++k) {
        ivec2 q = clamp(centre + ivec2(k % 3 - 1, k / 3 - 1), ivec2(0), size - 1);
        float g = gap(q, z, id);
        if (g < nearest) nearest = g, pixel = q;
    }
    if (nearest <= tolerance) {
        colour = vec4(texelFetch(radiance, pixel, 0).rgb, 1.0);
    } else {
        vec3 n = normalize(gl_FrontFacing ? vertex.normal : -vertex.normal);
        vec3 diffuse = texelFetch(diffuse_light, pixel, 0).rgb, specular = texelFetch(specular_light, pixel, 0).rgb;
        colour = vec4(emission + diffuse_colour * vertex.colour / pi * (ambient_irradiance(n) + diffuse + vertex.indirect) + specular_colour * specular, 1.0);
    }
}
