#version 430 core
// One 1-D pass of Reinhard 2002's centre Gaussian (tonemap_local.cpp, reinhard_centre_blur), along
// rows or along columns: the CPU's taps, its edge rule (the edge pixel repeated) and its order of
// additions, each rounded on its own (`precise`), so the blurred planes are the CPU's to the bit
// and the scale search below compares the same numbers with epsilon.
layout(local_size_x = 16, local_size_y = 16) in;

uniform ivec2 size;
uniform ivec2 direction;     // (1, 0) along rows, (0, 1) along columns
uniform int radius;          // taps 0 .. radius
uniform float source_scale;  // rows: a / Y_avg, turning luminance into L as it is read; columns: 1

layout(std430, binding = 0) readonly buffer Source { float source[]; };
layout(std430, binding = 1) writeonly buffer Destination { float destination[]; };
layout(std430, binding = 2) readonly buffer Taps { float taps[]; };

float value_at(ivec2 p) {
    p = clamp(p, ivec2(0), size - 1);
    precise float v = source_scale * source[p.y * size.x + p.x];
    return v;
}

void main() {
    ivec2 p = ivec2(gl_GlobalInvocationID.xy);
    if (any(greaterThanEqual(p, size))) return;
    precise float sum = taps[0] * value_at(p);
    for (int k = 1; k <= radius; ++k) sum += taps[k] * (value_at(p - k * direction) + value_at(p + k * direction));
    destination[p.y * size.x + p.x] = sum;
}
