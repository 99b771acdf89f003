#pragma once
// A probe made in code for the radiosity and compositing benchmarks.
#include <cmath>
#include <numbers>
#include <utility>

#include <ibl/probe.hpp>

namespace ibl::bench {

/// A lat-long sky that brightens towards the zenith (radiance 0.5 at the horizon to 2 overhead,
/// slightly blue) over a dim ground (0.05).
inline Probe gradient_sky() {
    Image image(256, 128, 3);
    for (int y = 0; y < image.height(); ++y)
        for (int x = 0; x < image.width(); ++x) {
            const double cos_theta = std::cos(std::numbers::pi * (y + 0.5) / image.height());
            const double l = cos_theta > 0.0 ? 0.5 + 1.5 * cos_theta : 0.05;
            float* p = image.pixel(x, y);
            p[0] = float(0.8 * l), p[1] = float(0.9 * l), p[2] = float(1.0 * l);
        }
    return Probe(std::move(image), ProbeLayout::LatLong);
}

}  // namespace ibl::bench
