#include "glossy_environment.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

#include <glm/geometric.hpp>

#include "core/parallel_for.hpp"
#include "ibl/probe_mapping.hpp"

namespace ibl::detail {
namespace {

using std::numbers::pi;

constexpr int base_width = 1024, smallest_width = 8;

/// Half the size: each texel the mean of the 2x2 above it.
Image halved(const Image& image) {
    Image out(image.width() / 2, image.height() / 2, 3);
    for (int y = 0; y < out.height(); ++y)
        for (int x = 0; x < out.width(); ++x)
            for (int c = 0; c < 3; ++c)
                out.pixel(x, y)[c] = 0.25f * (image.pixel(2 * x, 2 * y)[c] + image.pixel(2 * x + 1, 2 * y)[c] +
                                              image.pixel(2 * x, 2 * y + 1)[c] + image.pixel(2 * x + 1, 2 * y + 1)[c]);
    return out;
}

/// `source` averaged around each of its texels' directions r under the lobe exp(-e (1 - r·l)),
/// e = 1/σ² (the von Mises-Fisher distribution; ≈ exp(-θ²/2σ²), the Phong lobe (r·l)^e near its
/// peak), each texel weighted by its solid angle. Only texels within 3σ of r contribute (the lobe
/// is below 1.2% there): the rows within 3σ in θ (a lat-long image's rows are equal steps of θ),
/// and in each row the columns within 3σ / sin θ in φ.
Image filter_level(const Image& source, double sigma) {
    const int width = source.width(), height = source.height();
    const ProbeMapping mapping(ProbeLayout::LatLong, width, height);
    std::vector<glm::dvec3> directions;
    directions.reserve(std::size_t(width) * std::size_t(height));
    for (int y = 0; y < height; ++y)
        for (int x = 0; x < width; ++x) directions.push_back(*mapping.direction({x + 0.5, y + 0.5}));
    const std::vector<double> solid_angles = mapping.solid_angles();
    const double exponent = 1.0 / (sigma * sigma), reach = 3.0 * sigma;
    const int row_reach = int(std::ceil(reach / pi * height));
    Image out(width, height, 3);
    parallel_for(height, [&](std::int64_t begin, std::int64_t end) {
        for (int y = int(begin); y < int(end); ++y) {
            const int row_lo = std::max(0, y - row_reach), row_hi = std::min(height - 1, y + row_reach);
            for (int x = 0; x < width; ++x) {
                const glm::dvec3& r = directions[std::size_t(y) * std::size_t(width) + std::size_t(x)];
                double sum[3] = {0, 0, 0}, weights = 0;
                for (int sy = row_lo; sy <= row_hi; ++sy) {
                    const std::size_t row = std::size_t(sy) * std::size_t(width);
                    const double sin_theta = std::sqrt(std::max(0.0, 1.0 - directions[row].y * directions[row].y));
                    // Columns within reach of r's φ; the whole row near the poles.
                    const double span = sin_theta > reach / pi ? reach / sin_theta / (2.0 * pi) * width : width;
                    const int half = std::min(width / 2, int(std::ceil(span)));
                    for (int k = -half; k < (half == width / 2 ? half : half + 1); ++k) {
                        const std::size_t i = row + std::size_t(((x + k) % width + width) % width);
                        const double w = std::exp(exponent * (glm::dot(r, directions[i]) - 1.0)) * solid_angles[i];
                        const float* p = source.data() + i * 3;
                        for (int ch = 0; ch < 3; ++ch) sum[ch] += w * p[ch];
                        weights += w;
                    }
                }
                float* q = out.pixel(x, y);
                for (int ch = 0; ch < 3; ++ch) q[ch] = weights > 0.0 ? float(sum[ch] / weights) : 0.0f;
            }
        }
    }, 1);
    return out;
}

}  // namespace

std::vector<Image> glossy_levels(const Probe& probe) {
    std::vector<Image> levels;
    levels.push_back(probe.resampled(ProbeLayout::LatLong, base_width, base_width / 2).radiance());  // RGB, as every probe
    double previous = 0.0;  // level 0 is unfiltered
    for (int width = base_width / 2; width >= smallest_width; width /= 2) {
        const double sigma = 4.0 * pi / width;
        levels.push_back(filter_level(halved(levels.back()), std::sqrt(sigma * sigma - previous * previous)));
        previous = sigma;
    }
    return levels;
}

}  // namespace ibl::detail
