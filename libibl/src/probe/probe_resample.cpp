#include <glm/geometric.hpp>

#include "ibl/error.hpp"
#include "ibl/probe.hpp"
#include "core/parallel_for.hpp"
#include "rotation.hpp"

namespace ibl {

Probe Probe::resampled(ProbeLayout layout, int width, int height, int oversampling) const {
    if (oversampling < 1 || oversampling > 16)
        throw Error(name_ + ": oversampling must be 1 to 16, got " + std::to_string(oversampling));
    check_layout_size(layout, width, height, name_ + " resampled");
    const ProbeMapping target(layout, width, height);
    // The target keeps this probe's world orientation under its user rotation alone; the file's
    // convention turn is baked into the pixels.
    const glm::dmat3 target_to_world = detail::rotation_y(rotation_degrees_);
    Image out(width, height, 3);
    const int k = oversampling;
    detail::parallel_for(height, [&](std::int64_t j0, std::int64_t j1) {
        for (std::int64_t j = j0; j < j1; ++j)
            for (int i = 0; i < width; ++i) {
                glm::dvec3 sum(0.0);
                int samples = 0;
                for (int b = 0; b < k; ++b)
                    for (int a = 0; a < k; ++a) {
                        const auto d = target.direction({i + (a + 0.5) / k, double(j) + (b + 0.5) / k});
                        if (!d) continue;
                        sum += radiance_at(target_to_world * *d);
                        ++samples;
                    }
                if (samples == 0) continue;
                float* px = out.pixel(i, int(j));
                for (int c = 0; c < 3; ++c) px[c] = float(sum[c] / samples);
            }
    }, 4);
    return Probe(std::move(out), layout, rotation_degrees_, 0.0, name_, path_);
}

}  // namespace ibl
