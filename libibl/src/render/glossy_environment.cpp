#include "glossy_environment.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

#include <glm/geometric.hpp>

#include "core/parallel_for.hpp"

namespace ibl::detail {
namespace {

using std::numbers::pi;

constexpr int base_width = 1024, smallest_width = 8;

/// The direction at the centre of texel (x, y) of a width x width/2 lat-long image.
glm::dvec3 texel_direction(int x, int y, int width) {
    const double theta = pi * (y + 0.5) / (width / 2), phi = 2.0 * pi * ((x + 0.5) / width - 0.5);
    return {std::sin(theta) * std::sin(phi), std::cos(theta), -std::sin(theta) * std::cos(phi)};
}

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

/// `source` (of the same size, its texels half the spread) averaged under the lobe exp(-e (1 - r·l)) of spread σ, e = 1/σ²
/// (the von Mises-Fisher distribution; ≈ exp(-θ²/2σ²), the Phong lobe (r·l)^e near its peak),
/// around each texel of a level `width` wide. Only texels within 3σ of r contribute (the lobe is
/// below 1.2% there): rows within 3σ in θ, and in each row the columns within 3σ / sin θ in φ.
Image filter_level(const Image& source, int width, double sigma) {
    const int height = width / 2, source_width = source.width(), source_height = source.height();
    const double exponent = 1.0 / (sigma * sigma), reach = 3.0 * sigma;
    // The source's texel directions, d = (sin θ sin φ, cos θ, -sin θ cos φ), by row and column.
    const auto rows = std::size_t(source_height), columns = std::size_t(source_width);
    std::vector<double> sin_theta(rows), cos_theta(rows), sin_phi(columns), cos_phi(columns);
    for (int y = 0; y < source_height; ++y) {
        sin_theta[std::size_t(y)] = std::sin(pi * (y + 0.5) / source_height);
        cos_theta[std::size_t(y)] = std::cos(pi * (y + 0.5) / source_height);
    }
    for (int x = 0; x < source_width; ++x) {
        sin_phi[std::size_t(x)] = std::sin(2.0 * pi * ((x + 0.5) / source_width - 0.5));
        cos_phi[std::size_t(x)] = std::cos(2.0 * pi * ((x + 0.5) / source_width - 0.5));
    }
    Image out(width, height, 3);
    parallel_for(height, [&](std::int64_t begin, std::int64_t end) {
        for (int y = int(begin); y < int(end); ++y) {
            const double theta = pi * (y + 0.5) / height;
            const int row_lo = std::max(0, int(std::floor((theta - reach) / pi * source_height))),
                      row_hi = std::min(source_height - 1, int(std::ceil((theta + reach) / pi * source_height)));
            for (int x = 0; x < width; ++x) {
                const glm::dvec3 r = texel_direction(x, y, width);
                const int centre = int((x + 0.5) / width * source_width);
                double sum[3] = {0, 0, 0}, weights = 0;
                for (int sy = row_lo; sy <= row_hi; ++sy) {
                    const double st = sin_theta[std::size_t(sy)], ct = cos_theta[std::size_t(sy)];
                    // Columns within reach of r's φ; the whole row near the poles.
                    const double span = st > reach / pi ? reach / st / (2.0 * pi) * source_width : source_width;
                    const int half = std::min(source_width / 2, int(std::ceil(span)));
                    for (int k = -half; k < (half == source_width / 2 ? half : half + 1); ++k) {
                        const int sx = ((centre + k) % source_width + source_width) % source_width;
                        const double c = r.x * st * sin_phi[std::size_t(sx)] + r.y * ct - r.z * st * cos_phi[std::size_t(sx)];
                        const double w = std::exp(exponent * (c - 1.0)) * st;  // lobe times solid angle
                        const float* p = source.pixel(sx, sy);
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
        levels.push_back(filter_level(halved(levels.back()), width, std::sqrt(sigma * sigma - previous * previous)));
        previous = sigma;
    }
    return levels;
}

}  // namespace ibl::detail
