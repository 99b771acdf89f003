#version 430 core
// One scale of Reinhard 2002's search for s_max (eq. 8), as reinhard_local_adaptation in
// tonemap_local.cpp does it: a pixel still searching takes V1 at this scale while |V| < epsilon
// and stops at the first scale that breaks it, keeping the one before. The first scale also
// starts every pixel at V1(s_0). Counts the pixels still searching, so the host stops when none
// is, as the CPU does.
layout(local_size_x = 16, local_size_y = 16) in;

#include "tonemap/tonemap_curves.glsl"

uniform ivec2 size;
uniform float sharpening_over_s2;  // 2^phi a / s^2
uniform float epsilon;
uniform bool first_scale;

layout(std430, binding = 0) readonly buffer Centre { float centre[]; };      // V1(s)
layout(std430, binding = 1) readonly buffer Surround { float surround[]; };  // V1(1.6 s)
layout(std430, binding = 2) buffer Adaptation { float adaptation[]; };
layout(std430, binding = 3) buffer Settled { uint settled[]; };
layout(std430, binding = 4) buffer Searching { uint still_searching; };

shared uint group_searching;

void main() {
    if (gl_LocalInvocationIndex == 0u) group_searching = 0u;
    barrier();
    ivec2 p = ivec2(gl_GlobalInvocationID.xy);
    int i = p.y * size.x + p.x;
    if (all(lessThan(p, size)) && (first_scale || settled[i] == 0u)) {
        bool below = abs(reinhard_activity(centre[i], surround[i], sharpening_over_s2)) < epsilon;
        if (first_scale || below) adaptation[i] = centre[i];
        settled[i] = below ? 0u : 1u;
        if (below) atomicAdd(group_searching, 1u);
    }
    barrier();
    if (gl_LocalInvocationIndex == 0u && group_searching != 0u) atomicAdd(still_searching, group_searching);
}
