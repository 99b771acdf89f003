#version 430 core
// One digit of the radix select that finds the 1st and 99th percentiles of Y > 0 for Reinhard's
// auto key. The CPU takes them as exact order statistics (nth_element); positive floats order as
// their bit patterns do, so the k-th smallest is found eight bits at a time, most significant
// first: this pass counts, for each percentile, the pixels whose bits above `shift + 8` equal the
// digits found so far, by their next eight bits, and the host picks the bin that holds the k-th.
layout(local_size_x = 256) in;

uniform uint pixel_count;
uniform uint shift;    // 24, 16, 8, 0
uniform uvec2 prefix;  // the digits found so far, low and high percentile

layout(std430, binding = 0) readonly buffer Luminance { float luminance[]; };
layout(std430, binding = 3) buffer Histogram { uint histogram[512]; };  // low's 256 bins, then high's

shared uint group_histogram[512];

void main() {
    uint t = gl_LocalInvocationIndex;
    group_histogram[t] = 0u;
    group_histogram[t + 256u] = 0u;
    barrier();
    for (uint i = gl_GlobalInvocationID.x; i < pixel_count; i += gl_NumWorkGroups.x * 256u) {
        float y = luminance[i];
        if (!(y > 0.0)) continue;
        uint bits = floatBitsToUint(y);
        // A shift by 32 is undefined in GLSL: the first digit has no digits above it.
        uint above = shift == 24u ? 0u : bits >> (shift + 8u);
        uint digit = (bits >> shift) & 255u;
        if (above == prefix.x) atomicAdd(group_histogram[digit], 1u);
        if (above == prefix.y) atomicAdd(group_histogram[256u + digit], 1u);
    }
    barrier();
    if (group_histogram[t] != 0u) atomicAdd(histogram[t], group_histogram[t]);
    if (group_histogram[t + 256u] != 0u) atomicAdd(histogram[t + 256u], group_histogram[t + 256u]);
}
