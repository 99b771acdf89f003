// The luminance figures of a set of pixels, kept as the CPU's scan_pixels and statistics_of keep
// them (tone_mapping.cpp), and their reduction over a work group. Included by
// tonemap_statistics.comp (pixels to one record per work group) and
// tonemap_statistics_reduce.comp (those records to one). The log sum is a double, as on the
// CPU, so that millions of terms add without losing the log average's last float digit.
// Matches GpuToneMapper's Statistics record (std430: 32 bytes).
struct Statistics {
    double log_sum;  // sum of ln Y over the pixels with Y > 0
    float lo;        // smallest Y > 0 (the largest float when there is none)
    float hi;        // largest Y
    uint positive;   // pixels with Y > 0
    uint nonfinite;  // pixels with a NaN or infinite colour value
    uint negative;   // finite pixels with a negative colour value (read as zero)
    uint first_bad;  // smallest index of a non-finite pixel (0xffffffff when none)
};

const uint group_size = 256u;

Statistics no_pixels() { return Statistics(0.0lf, 3.40282347e38, 0.0, 0u, 0u, 0u, 0xffffffffu); }

Statistics combine(Statistics a, Statistics b) {
    return Statistics(a.log_sum + b.log_sum, min(a.lo, b.lo), max(a.hi, b.hi), a.positive + b.positive,
                      a.nonfinite + b.nonfinite, a.negative + b.negative, min(a.first_bad, b.first_bad));
}

shared Statistics group_records[group_size];

// Every invocation of the work group calls it with its own record; the group's lands in
// group_records[0].
void reduce_group(Statistics mine) {
    uint i = gl_LocalInvocationIndex;
    group_records[i] = mine;
    barrier();
    for (uint stride = group_size / 2u; stride > 0u; stride /= 2u) {
        if (i < stride) group_records[i] = combine(group_records[i], group_records[i + stride]);
        barrier();
    }
}
