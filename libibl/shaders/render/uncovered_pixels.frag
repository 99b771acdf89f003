#version 430 core
// Passes where the scene covers no pixel (the G-buffer's depth is 1) and discards the rest: the
// shadow cache marks those pixels in the stencil (visibility_cache.hpp), so that the lighting
// passes skip them without a branch or a discard of their own, which would keep a CPU driver
// from testing the stencil before it shades.

uniform sampler2D scene_depth;

void main() {
    if (texelFetch(scene_depth, ivec2(gl_FragCoord.xy), 0).r < 1.0) discard;
}
