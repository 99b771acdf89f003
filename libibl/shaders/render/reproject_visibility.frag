#version 430 core
// Shadows across a camera move (src/render/visibility_cache.hpp): each pixel's surface point,
// projected into the last frame, takes the group visibilities kept there when the last frame saw
// the same mesh, facing the same way (not the other face of an edge), within `reach` pixels of
// the point (measured along the surface, where a pixel
// spans 1 / cos θ times its size across the view), with the point they were computed at. Pixels
// that take them are marked in the stencil (the draw's stencil op), so the lighting pass reads
// them instead of the shadow maps; the others are discarded and look their shadows up.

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
    ivec2 there = ivec2(uv * vec2(textureSize(previous_surface, 0)));
    vec4 kept = texelFetch(previous_surface, there, 0);
    if (kept.w != texelFetch(emitted, pixel, 0).a) discard;
    vec3 ng = normalize(texelFetch(geometric_normal, pixel, 0).xyz);
    vec4 kept_normal = texelFetch(previous_normal, there, 0);
    if (dot(kept_normal.xyz * 2.0 - 1.0, ng) < 0.95) discard;
    vec3 to_camera = viewer.xyz - p * viewer.w;
    float slant = max(abs(dot(ng, normalize(to_camera))), 0.25);
    // A pixel's width at p: its angle times the distance, or in an orthographic view its size.
    float footprint = viewer.w > 0.5 ? pixel_angle * length(to_camera) : pixel_angle;
    if (distance(kept.xyz, p) > reach * footprint / slant) discard;
    visibility_low = texelFetch(previous_low, there, 0);
    visibility_high = texelFetch(previous_high, there, 0);
    lit_surface = kept;
    lit_normal = kept_normal;
}
