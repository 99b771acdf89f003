#version 430 core
// The shadow cache's first frame (src/render/visibility_cache.hpp), at half the resolution: the
// visibility of every soft shadowed group (groups sharp_count to shadowed_count - 1) at the
// surface point of one pixel in four (the even ones of the G-buffer), kept with that point like
// the lighting pass keeps them. The reprojection pass then hands them to the pixels around each
// point that see the same surface within its reach, as it hands a last frame's on, and looks the
// sharp groups (left 0 here) up at every pixel; only the other pixels look their shadows up: a
// first frame reads the soft groups' maps about a quarter as often.

#define IBL_KEEP_VISIBILITY
#include "render/blinn_phong_lights.glsl"

layout(location = 0) out uvec4 visibility_low;
layout(location = 1) out uvec4 visibility_high;
layout(location = 2) out vec4 lit_surface;  // the point, its mesh id (0: none)
layout(location = 3) out vec4 lit_normal;   // its geometric normal n, as n / 2 + 1/2

uniform int sharp_count;
uniform mat4 clip_to_world;
uniform sampler2D scene_depth;       // the G-buffer's
uniform sampler2D geometric_normal;  // the G-buffer's
uniform sampler2D emitted;           // the G-buffer's: mesh id in alpha

void main() {
    ivec2 size = textureSize(scene_depth, 0);
    ivec2 pixel = min(ivec2(gl_FragCoord.xy) * 2, size - 1);
    float depth = texelFetch(scene_depth, pixel, 0).r;
    // Not covered: the clear's mesh id 0, which no pixel takes; the draw's sample count is then
    // the points looked up.
    if (depth >= 1.0) discard;
    visibility_words[0] = visibility_words[1] = uvec4(0u);
    vec2 ndc = (vec2(pixel) + 0.5) / vec2(size) * 2.0 - 1.0;
    vec4 world = clip_to_world * vec4(ndc, depth * 2.0 - 1.0, 1.0);
    vec3 p = world.xyz / world.w;
    vec3 ng = normalize(texelFetch(geometric_normal, pixel, 0).xyz);
    keep_visibilities(sharp_count, shadowed_count, p, ng);
    visibility_low = visibility_words[0];
    visibility_high = visibility_words[1];
    lit_surface = vec4(p, texelFetch(emitted, pixel, 0).a);
    lit_normal = vec4(ng * 0.5 + 0.5, 0.0);
}
