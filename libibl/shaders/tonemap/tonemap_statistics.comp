#version 430 core
// Statistics pass 1: checks every pixel (NaN, infinite, negative), writes its luminance to the
// plane the percentile and local passes read, and leaves one Statistics record per work group.
// Each invocation takes `per_invocation` pixels a work group apart, so neighbouring invocations
// read neighbouring pixels.
layout(local_size_x = 256) in;

#include "tonemap/tonemap_curves.glsl"
#include "tonemap/tonemap_statistics.glsl"

uniform sampler2D hdr;
uniform ivec2 size;
uniform uint per_invocation;

layout(std430, binding = 0) writeonly buffer Luminance { float luminance[]; };
layout(std430, binding = 1) writeonly buffer Records { Statistics records[]; };

// By the bits, not isnan/isinf, which a driver compiling for speed may fold to false.
bool is_finite(float v) { return (floatBitsToUint(v) & 0x7f800000u) != 0x7f800000u; }

void main() {
    uint pixel_count = uint(size.x) * uint(size.y);
    uint first = gl_WorkGroupID.x * group_size * per_invocation + gl_LocalInvocationIndex;
    Statistics s = no_pixels();
    for (uint j = 0u; j < per_invocation; ++j) {
        uint i = first + j * group_size;
        if (i >= pixel_count) break;
        vec3 c = texelFetch(hdr, ivec2(int(i % uint(size.x)), int(i / uint(size.x))), 0).rgb;
        if (!(is_finite(c.r) && is_finite(c.g) && is_finite(c.b))) {
            s.nonfinite += 1u;
            s.first_bad = min(s.first_bad, i);
            luminance[i] = 0.0;
            continue;
        }
        if (any(lessThan(c, vec3(0.0)))) s.negative += 1u;
        float y = luminance709(max(c, vec3(0.0)));
        luminance[i] = y;
        if (y > 0.0) {
            s.log_sum += double(log(y));
            s.lo = min(s.lo, y);
            s.hi = max(s.hi, y);
            s.positive += 1u;
        }
    }
    reduce_group(s);
    if (gl_LocalInvocationIndex == 0u) records[gl_WorkGroupID.x] = group_records[0];
}
