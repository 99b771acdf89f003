#version 430 core
// Shadows across a camera move (src/render/visibility_cache.hpp): each pixel's surface point,
// projected into the last frame, takes the group visibilities kept nearest to it among the four
// texels around it where the last frame saw the same mesh, facing the same way (not the other
// face of an edge), within `reach` pixels of the point (measured along the surface, where a
// pixel spans 1 / cos θ times its size across the view), with the point they were computed at.
// Pixels that take them are marked in the stencil (the draw's stencil op), so the lighting pass
// reads them instead of the shadow maps; the others are discarded and look their shadows up.
//
// In a first frame (`coarse`) the same camera's coarse points (coarse_visibility.frag, one at
// each even pixel) take the last frame's place: a pixel takes the bilinear mean of the up to four
// around it that pass the same tests (its own alone at an even pixel) for the soft groups, looks
// the sharp ones (0 to sharp_count - 1) up itself, and keeps its own point with them, so that the
// next frame reaches the pixels that took them as far as those that looked theirs up. A last
// frame's kept point travels with its values instead, so errors never add up over frames.

#define IBL_KEEP_VISIBILITY
#include "render/blinn_phong_lights.glsl"

in vec2 ndc;
layout(location = 0) out uvec4 visibility_low;
layout(location = 1) out uvec4 visibility_high;
layout(location = 2) out vec4 lit_surface;  // where they were computed, mesh id
layout(location = 3) out vec4 lit_normal;   // the geometric normal there, as n / 2 + 1/2

uniform mat4 clip_to_world;            // this frame
uniform mat4 previous_world_to_clip;   // the last one
uniform vec4 viewer;  // the camera's position (w 1), or its direction from the scene (w 0: orthographic)
uniform float pixel_angle;             // a pixel's size at unit distance, 2 tan(fov / 2) / height; orthographic: its size
uniform float reach;                   // in pixels
uniform bool coarse;                   // the previous_* textures hold this frame's coarse points
uniform int sharp_count;               // groups to look up here (0 without coarse points)
uniform sampler2D scene_depth;         // the G-buffer's
uniform sampler2D emitted;             // the G-buffer's: mesh id in alpha
uniform sampler2D geometric_normal;    // the G-buffer's
uniform usampler2D previous_low;
uniform usampler2D previous_high;
uniform sampler2D previous_surface;
uniform sampler2D previous_normal;

void main() {
    ivec2 pixel = ivec2(gl_FragCoord.xy);
    float depth = texelFetch(scene_depth, pixel, 0).r;
    if (depth >= 1.0) discard;
    vec4 world = clip_to_world * vec4(ndc, depth * 2.0 - 1.0, 1.0);
    vec3 p = world.xyz / world.w;
    vec4 clip = previous_world_to_clip * vec4(p, 1.0);
    if (clip.w <= 0.0) discard;
    vec2 uv = clip.xy / clip.w * 0.5 + 0.5;
    if (any(lessThan(uv, vec2(0.0))) || any(greaterThanEqual(uv, vec2(1.0)))) discard;
    float id = texelFetch(emitted, pixel, 0).a;
    vec3 ng = normalize(texelFetch(geometric_normal, pixel, 0).xyz);
    vec3 to_camera = viewer.xyz - p * viewer.w;
    float slant = max(abs(dot(ng, normalize(to_camera))), 0.25);
    // A pixel's width at p: its angle times the distance, or in an orthographic view its size.
    float footprint = viewer.w > 0.5 ? pixel_angle * length(to_camera) : pixel_angle;
    float within = reach * footprint / slant;

    // The four texels around the point, of which the one whose kept point is nearest; or the
    // coarse points around the pixel (coarse point (i, j) was computed at pixel (2i, 2j)) with
    // their bilinear weights. Four rather than the one the point falls in: kept points drift
    // within their texels frame after frame, and the nearest of four stays in reach longer.
    ivec2 size = textureSize(previous_surface, 0);
    vec2 t = coarse ? vec2(pixel) * 0.5 : uv * vec2(size) - 0.5;
    ivec2 base = ivec2(floor(t));
    vec2 f = t - floor(t);
    float nearest = within;
    // The coarse mean's weighted sums, a word's four bytes a column; loops of `words` (0 without
    // coarse points), not branches, so that a CPU driver skips them (lighting.frag).
    int words = coarse ? 4 : 0;
    mat4 lows = mat4(0.0), highs = mat4(0.0);
    float total = 0.0;
    vec4 kept, kept_normal;
    uvec4 kept_low, kept_high;
    for (int k = 0; k < 4; ++k) {
        ivec2 offset = ivec2(k & 1, k >> 1);
        float weight = coarse ? mix(1.0 - f.x, f.x, float(offset.x)) * mix(1.0 - f.y, f.y, float(offset.y)) : 1.0;
        ivec2 there = clamp(base + offset, ivec2(0), size - 1);
        vec4 surface = texelFetch(previous_surface, there, 0);
        vec4 normal = texelFetch(previous_normal, there, 0);
        float gap = distance(surface.xyz, p);
        if (weight <= 0.0 || surface.w != id || dot(normal.xyz * 2.0 - 1.0, ng) < 0.95 || gap > within ||
            (!coarse && gap >= nearest))
            continue;
        nearest = gap;
        kept = surface, kept_normal = normal;
        kept_low = texelFetch(previous_low, there, 0), kept_high = texelFetch(previous_high, there, 0);
        for (int w = 0; w < words; ++w) {
            lows[w] += weight * unpackUnorm4x8(kept_low[w]);
            highs[w] += weight * unpackUnorm4x8(kept_high[w]);
        }
        total = coarse ? total + weight : 1.0;
    }
    if (total <= 0.0) discard;
    for (int w = 0; w < words; ++w) {
        kept_low[w] = packUnorm4x8(lows[w] / total);
        kept_high[w] = packUnorm4x8(highs[w] / total);
    }
    visibility_words[0] = kept_low;
    visibility_words[1] = kept_high;
    keep_visibilities(0, sharp_count, p, ng);
    visibility_low = visibility_words[0];
    visibility_high = visibility_words[1];
    lit_surface = coarse ? vec4(p, id) : kept;
    lit_normal = coarse ? vec4(ng * 0.5 + 0.5, 0.0) : kept_normal;
}
