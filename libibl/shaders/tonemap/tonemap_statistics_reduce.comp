#version 430 core
// Statistics pass 2: one work group folds the records of pass 1 into one, which the host reads
// back (32 bytes) to raise the CPU's errors and derive the operators' constants.
layout(local_size_x = 256) in;

#include "tonemap/tonemap_statistics.glsl"

uniform uint record_count;

layout(std430, binding = 1) readonly buffer Records { Statistics records[]; };
layout(std430, binding = 2) writeonly buffer Total { Statistics total; };

void main() {
    Statistics s = no_pixels();
    for (uint i = gl_LocalInvocationIndex; i < record_count; i += group_size) s = combine(s, records[i]);
    reduce_group(s);
    if (gl_LocalInvocationIndex == 0u) total = group_records[0];
}
