// Reinhard et al. 2002, "Photographic Tone Reproduction for Digital Images", section 3.2:
// automatic dodging and burning. Every scale is a true Gaussian convolution (separable, two 1-D
// passes of pixel-integrated taps), not the FFT of the paper nor the pyramid pfstmo_reinhard02
// approximates it with (docs/tone-mapping.md compares the two).
#include "tonemap_local.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdint>
#include <numbers>

#include "core/parallel_for.hpp"
#include "tone_curves.hpp"

namespace ibl::detail {

namespace {

/// Standard deviation of the centre Gaussian at scale s: exp(-r^2 / (alpha_1 s)^2) has
/// sigma = alpha_1 s / sqrt(2), alpha_1 = 1 / (2 sqrt(2)), so sigma = s / 4.
double centre_sigma(double s) { return s / 4.0; }

/// Half a symmetric 1-D kernel, taps 0..r: the Gaussian integrated over each pixel, cut at
/// 3 sigma (at least one neighbour) and renormalised to sum 1 over -r..r.
std::vector<float> gaussian_taps(double sigma) {
    const int radius = std::max(1, int(std::ceil(3.0 * sigma)));
    const double scale = 1.0 / (sigma * std::numbers::sqrt2);
    std::vector<double> taps(std::size_t(radius) + 1);
    double sum = 0.0;
    for (int k = 0; k <= radius; ++k) {
        taps[std::size_t(k)] = 0.5 * (std::erf((k + 0.5) * scale) - std::erf((k - 0.5) * scale));
        sum += k == 0 ? taps[0] : 2.0 * taps[std::size_t(k)];
    }
    std::vector<float> out(taps.size());
    for (std::size_t k = 0; k < taps.size(); ++k) out[k] = float(taps[k] / sum);
    return out;
}

constexpr std::int64_t kRowGrain = 16;

}  // namespace

std::vector<float> reinhard_centre_taps(double s) { return gaussian_taps(centre_sigma(s)); }

std::vector<float> reinhard_centre_blur(const std::vector<float>& L, int width, int height, double s) {
    const std::vector<float> taps = reinhard_centre_taps(s);
    const int radius = int(taps.size()) - 1;
    const std::size_t w = std::size_t(width);
    std::vector<float> horizontal(L.size());
    std::vector<float> out(L.size());

    // Rows: pad with the edge pixel, then accumulate tap by tap over the whole row (the inner
    // loop runs along x, which the compiler vectorises).
    parallel_for(height, [&](std::int64_t y0, std::int64_t y1) {
        std::vector<float> padded(w + 2 * std::size_t(radius));
        for (std::int64_t y = y0; y < y1; ++y) {
            const float* row = L.data() + std::size_t(y) * w;
            std::fill_n(padded.begin(), radius, row[0]);
            std::copy(row, row + w, padded.begin() + radius);
            std::fill_n(padded.begin() + radius + std::ptrdiff_t(w), radius, row[w - 1]);
            float* dst = horizontal.data() + std::size_t(y) * w;
            const float* centre = padded.data() + radius;
            for (std::size_t x = 0; x < w; ++x) dst[x] = taps[0] * centre[x];
            for (int k = 1; k <= radius; ++k) {
                const float t = taps[std::size_t(k)];
                const float* left = centre - k;
                const float* right = centre + k;
                for (std::size_t x = 0; x < w; ++x) dst[x] += t * (left[x] + right[x]);
            }
        }
    }, kRowGrain);

    // Columns: each output row is a weighted sum of whole input rows, edge rows repeated.
    parallel_for(height, [&](std::int64_t y0, std::int64_t y1) {
        for (std::int64_t y = y0; y < y1; ++y) {
            float* dst = out.data() + std::size_t(y) * w;
            const float* centre = horizontal.data() + std::size_t(y) * w;
            for (std::size_t x = 0; x < w; ++x) dst[x] = taps[0] * centre[x];
            for (int k = 1; k <= radius; ++k) {
                const float t = taps[std::size_t(k)];
                const float* up = horizontal.data() + std::size_t(std::max<std::int64_t>(y - k, 0)) * w;
                const float* down = horizontal.data() + std::size_t(std::min<std::int64_t>(y + k, height - 1)) * w;
                for (std::size_t x = 0; x < w; ++x) dst[x] += t * (up[x] + down[x]);
            }
        }
    }, kRowGrain);
    return out;
}

std::vector<float> reinhard_local_adaptation(const std::vector<float>& L, int width, int height, float key,
                                             float phi, float epsilon, int scales) {
    const std::size_t n = L.size();
    // V1 at the chosen scale; a pixel whose smallest scale already shows contrast keeps s_0.
    std::vector<float> centre = reinhard_centre_blur(L, width, height, 1.0);
    std::vector<float> adaptation = centre;
    std::vector<std::uint8_t> settled(n, 0);
    const float sharpening = std::pow(2.0f, phi) * key;

    double s = 1.0;
    for (int i = 0; i < scales; ++i, s *= kReinhardScaleRatio) {
        std::vector<float> surround = reinhard_centre_blur(L, width, height, s * kReinhardScaleRatio);
        const float sharpening_over_s2 = sharpening / float(s * s);
        std::atomic<std::int64_t> open{0};
        parallel_for(std::int64_t(n), [&](std::int64_t b, std::int64_t e) {
            std::int64_t still_open = 0;
            for (std::int64_t p = b; p < e; ++p) {
                if (settled[std::size_t(p)]) continue;
                const float v = reinhard_activity(centre[std::size_t(p)], surround[std::size_t(p)], sharpening_over_s2);
                // Reinhard 2002: s_max is the largest scale with |V| < epsilon; the first scale
                // that breaks it ends the search, keeping the scale before.
                if (std::abs(v) < epsilon) {
                    adaptation[std::size_t(p)] = centre[std::size_t(p)];
                    ++still_open;
                } else {
                    settled[std::size_t(p)] = 1;
                }
            }
            open += still_open;
        }, 1 << 15);
        if (open == 0) break;
        centre = std::move(surround);
    }
    return adaptation;
}

}  // namespace ibl::detail
