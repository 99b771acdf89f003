// Probe statistics. The brightest region is found on a lat-long view of the probe (the probe
// itself when it is lat-long, a resampled copy otherwise), where neighbours are simple to name
// whatever the layout: left and right wrap around, and the top and bottom rows meet across
// the poles.
#include "ibl/probe_stats.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>
#include <vector>

#include <glm/geometric.hpp>

#include "ibl/color.hpp"

namespace ibl {

namespace {

// Lat-long probes wider than this are analysed on a resampled copy: the brightest region only
// needs to be found, not measured to the last arc-minute.
constexpr int max_working_width = 2048;

double pixel_luminance(const Image& image, int x, int y) noexcept {
    const float* p = image.pixel(x, y);
    return luminance(p[0], p[1], p[2]);
}

// Lat-long maps of workable size are analysed as they are; anything else through a lat-long copy
// with about as many pixels as the probe has valid ones.
std::optional<Probe> latlong_copy_if_needed(const Probe& probe, long long valid_pixels) {
    if (probe.layout() == ProbeLayout::LatLong && probe.width() <= max_working_width) return std::nullopt;
    int width = int(std::lround(std::sqrt(2.0 * double(valid_pixels))));
    width = std::clamp(width + (width & 1), 256, max_working_width);
    return probe.resampled(ProbeLayout::LatLong, width, width / 2, 2);
}

// Separable box blur of a lat-long luminance image: wraps across the left/right seam, clamps
// at the top and bottom rows.
std::vector<double> box_blur(const std::vector<double>& values, int width, int height, int radius) {
    const double weight = 1.0 / double(2 * radius + 1);
    std::vector<double> across(values.size());
    for (int y = 0; y < height; ++y) {
        const double* row = values.data() + std::size_t(y) * width;
        for (int x = 0; x < width; ++x) {
            double sum = 0.0;
            for (int k = -radius; k <= radius; ++k) sum += row[((x + k) % width + width) % width];
            across[std::size_t(y) * width + x] = sum * weight;
        }
    }
    std::vector<double> blurred(values.size());
    for (int y = 0; y < height; ++y)
        for (int x = 0; x < width; ++x) {
            double sum = 0.0;
            for (int k = -radius; k <= radius; ++k)
                sum += across[std::size_t(std::clamp(y + k, 0, height - 1)) * width + x];
            blurred[std::size_t(y) * width + x] = sum * weight;
        }
    return blurred;
}

// Value at quantile q (0..1) of `values`, nearest rank; reorders them.
double quantile(std::vector<float>& values, double q) {
    const auto rank = std::size_t(std::llround(q * double(values.size() - 1)));
    std::nth_element(values.begin(), values.begin() + std::ptrdiff_t(rank), values.end());
    return values[rank];
}

struct BrightestRegion {
    glm::dvec3 direction{0.0, 1.0, 0.0};
    double luminous_power = 0.0;
    double solid_angle = 0.0;
};

// The pixels 8-connected to the peak of a lightly blurred luminance whose own luminance is at
// least a quarter of that peak. Blurring first makes a compact bright area (the sun's disc and
// its halo) win over a lone hot pixel; measuring the unblurred pixels keeps the energy exact.
BrightestRegion find_brightest_region(const Probe& latlong) {
    const int width = latlong.width();
    const int height = latlong.height();
    const std::vector<double>& solid_angles = latlong.solid_angles();
    std::vector<double> lum(std::size_t(width) * height);
    for (int y = 0; y < height; ++y)
        for (int x = 0; x < width; ++x) lum[std::size_t(y) * width + x] = pixel_luminance(latlong.radiance(), x, y);

    // A box about two degrees wide, three pixels at the least.
    const int radius = std::max(1, width / 512);
    const std::vector<double> blurred = box_blur(lum, width, height, radius);
    const auto peak_index = std::size_t(std::max_element(blurred.begin(), blurred.end()) - blurred.begin());
    const double threshold = blurred[peak_index] / 4.0;

    // Seed on the brightest real pixel under the blur window of the peak: the blurred peak may sit
    // beside a small source, on a pixel that is itself dark.
    const int peak_x = int(peak_index % std::size_t(width));
    const int peak_y = int(peak_index / std::size_t(width));
    std::size_t seed = peak_index;
    for (int dy = -radius; dy <= radius; ++dy)
        for (int dx = -radius; dx <= radius; ++dx) {
            const int y = std::clamp(peak_y + dy, 0, height - 1);
            const int x = ((peak_x + dx) % width + width) % width;
            const std::size_t i = std::size_t(y) * width + x;
            if (lum[i] > lum[seed]) seed = i;
        }

    std::vector<std::uint8_t> in_region(lum.size(), 0);
    std::vector<std::size_t> frontier{seed};
    in_region[seed] = 1;
    BrightestRegion region;
    glm::dvec3 weighted_direction(0.0);
    const glm::dvec3 seed_direction =
        latlong.pixel_direction(int(seed % std::size_t(width)), int(seed / std::size_t(width))).value_or(glm::dvec3(0, 1, 0));

    auto visit = [&](int x, int y) {
        if (y < 0 || y >= height) {
            // Across a pole: the row continues on the opposite meridian.
            y = y < 0 ? 0 : height - 1;
            x += width / 2;
        }
        x = ((x % width) + width) % width;
        const std::size_t i = std::size_t(y) * width + x;
        if (in_region[i] || lum[i] < threshold) return;
        in_region[i] = 1;
        frontier.push_back(i);
    };
    while (!frontier.empty()) {
        const std::size_t i = frontier.back();
        frontier.pop_back();
        const int x = int(i % std::size_t(width));
        const int y = int(i / std::size_t(width));
        const double energy = lum[i] * solid_angles[i];
        region.luminous_power += energy;
        region.solid_angle += solid_angles[i];
        weighted_direction += energy * latlong.pixel_direction(x, y).value_or(glm::dvec3(0.0));
        for (int dy = -1; dy <= 1; ++dy)
            for (int dx = -1; dx <= 1; ++dx)
                if (dx != 0 || dy != 0) visit(x + dx, y + dy);
    }

    // A region that wraps the whole sphere evenly (a uniform probe) has no centroid; its seed
    // stands for it.
    const double length = glm::length(weighted_direction);
    region.direction = length > 1e-9 * region.luminous_power ? weighted_direction / length : seed_direction;
    return region;
}

}  // namespace

ProbeStatistics compute_statistics(const Probe& probe) {
    ProbeStatistics stats;
    stats.width = probe.width();
    stats.height = probe.height();
    stats.layout = probe.layout();

    const Image& radiance = probe.radiance();
    const std::vector<double>& solid_angles = probe.solid_angles();
    std::vector<float> positive;
    positive.reserve(radiance.pixel_count());
    double covered_solid_angle = 0.0;
    constexpr double infinity = std::numeric_limits<double>::infinity();
    double min_luminance = infinity, min_positive = infinity, max_luminance = 0.0;
    for (int y = 0; y < probe.height(); ++y)
        for (int x = 0; x < probe.width(); ++x) {
            const double d_omega = solid_angles[std::size_t(y) * probe.width() + x];
            if (d_omega <= 0.0) continue;
            const float* p = radiance.pixel(x, y);
            const double lum = luminance(p[0], p[1], p[2]);
            ++stats.valid_pixels;
            covered_solid_angle += d_omega;
            stats.total_power += glm::dvec3(p[0], p[1], p[2]) * d_omega;
            stats.total_luminous_power += lum * d_omega;
            min_luminance = std::min(min_luminance, lum);
            max_luminance = std::max(max_luminance, lum);
            if (lum > 0.0) {
                min_positive = std::min(min_positive, lum);
                positive.push_back(float(lum));
            }
        }
    if (stats.valid_pixels == 0) return stats;

    stats.min_luminance = min_luminance;
    stats.max_luminance = max_luminance;
    stats.mean_luminance = stats.total_luminous_power / covered_solid_angle;
    if (!positive.empty()) {
        stats.min_positive_luminance = min_positive;
        stats.dynamic_range_stops = std::log2(max_luminance / min_positive);
        const double low = quantile(positive, 0.001);
        const double high = quantile(positive, 0.999);
        stats.robust_dynamic_range_stops = std::log2(high / low);
    }

    if (stats.total_luminous_power > 0.0) {
        const std::optional<Probe> copy = latlong_copy_if_needed(probe, stats.valid_pixels);
        const BrightestRegion region = find_brightest_region(copy ? *copy : probe);
        // Measured against the copy's own total, so resampling error cancels out of the share.
        const double view_power = copy ? luminance(copy->total_power()) : stats.total_luminous_power;
        stats.brightest_direction = region.direction;
        stats.brightest_share = std::clamp(region.luminous_power / view_power, 0.0, 1.0);
        stats.brightest_solid_angle = region.solid_angle;
    }
    return stats;
}

}  // namespace ibl
