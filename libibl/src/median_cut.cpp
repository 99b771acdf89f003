// Debevec, "A Median Cut Algorithm for Light Probe Sampling", SIGGRAPH 2005 poster: split a
// lat-long probe into 2^k regions of equal energy; each becomes a light at its energy centroid.
#include <algorithm>
#include <bit>
#include <cmath>
#include <cstddef>
#include <memory>
#include <numbers>
#include <optional>
#include <string>
#include <utility>

#include <glm/geometric.hpp>

#include "ibl/color.hpp"
#include "latlong_grid.hpp"
#include "light_methods.hpp"
#include "parallel_for.hpp"

namespace ibl::detail {

namespace {

using glm::dvec3;
constexpr double pi = std::numbers::pi;

/// Summed-area table of luminance × solid angle: sum(x0, y0, x1, y1) is the energy of pixels
/// [x0, x1) x [y0, y1) in four lookups. Built in strips of columns, each strip's table summed
/// on its own (so strips build in parallel) and joined by a per-row offset at lookup instead of
/// a second pass over the table. The strip width is fixed, so the sums do not depend on the
/// thread count.
class EnergyTable {
public:
    EnergyTable(const Image& radiance, const LatLongGrid& grid)
        : width_(radiance.width()), height_(radiance.height()), stride_(std::size_t(width_) + 1),
          strips_((width_ + strip_width - 1) / strip_width),
          table_(new double[stride_ * (std::size_t(height_) + 1)]),
          strip_offset_(std::size_t(strips_) * (height_ + 1), 0.0) {
        parallel_for(
            strips_,
            [&](std::int64_t s0, std::int64_t s1) {
                for (std::int64_t s = s0; s < s1; ++s) build_strip(radiance, grid, int(s));
            },
            1);
        for (int s = 1; s < strips_; ++s) {
            const std::size_t last = std::size_t(s) * strip_width;  // last column of strip s-1
            for (int y = 0; y <= height_; ++y)
                offset(s, y) = offset(s - 1, y) + table_[std::size_t(y) * stride_ + last];
        }
    }

    double sum(int x0, int y0, int x1, int y1) const noexcept {
        return at(x1, y1) - at(x0, y1) - at(x1, y0) + at(x0, y0);
    }

private:
    static constexpr int strip_width = 1024;

    void build_strip(const Image& radiance, const LatLongGrid& grid, int s) {
        const int c0 = s * strip_width, c1 = std::min(width_, c0 + strip_width);
        std::fill(table_.get() + c0 + 1, table_.get() + c1 + 1, 0.0);
        for (int y = 0; y < height_; ++y) {
            const float* p = radiance.pixel(0, y);
            const double dw = grid.solid_angle(y);
            const double* above = table_.get() + std::size_t(y) * stride_;
            double* row = table_.get() + std::size_t(y + 1) * stride_;
            double run = 0.0;
            for (int x = c0; x < c1; ++x) {
                run += luminance(p[3 * x], p[3 * x + 1], p[3 * x + 2]) * dw;
                row[x + 1] = above[x + 1] + run;
            }
        }
    }

    double& offset(int s, int y) noexcept { return strip_offset_[std::size_t(s) * (height_ + 1) + y]; }

    double at(int x, int y) const noexcept {
        if (x == 0) return 0.0;
        const int s = (x - 1) / strip_width;
        return table_[std::size_t(y) * stride_ + x] + strip_offset_[std::size_t(s) * (height_ + 1) + y];
    }

    int width_, height_;
    std::size_t stride_;
    int strips_;
    std::unique_ptr<double[]> table_;  // uninitialised: every entry read is written first
    std::vector<double> strip_offset_;
};

struct Region {
    int x0, y0, x1, y1;  // pixels [x0, x1) x [y0, y1)
};

/// The boundary b in (lo, hi) whose prefix energy is nearest half of the whole; energy(b) must be
/// non-decreasing. Binary search for the first boundary reaching half, then the nearer of it and
/// its predecessor.
template <class Energy>
int halving_boundary(int lo, int hi, double half, Energy energy) {
    int first = lo + 1, last = hi - 1;
    while (first < last) {
        const int mid = first + (last - first) / 2;
        if (energy(mid) >= half) last = mid;
        else first = mid + 1;
    }
    if (first > lo + 1 && half - energy(first - 1) < energy(first) - half) return first - 1;
    return first;
}

/// Splits a region in two along its longer side measured on the sphere (its width shrinks with
/// sin θ towards the poles), at the pixel boundary that best halves its energy; regions without
/// energy are halved geometrically. Empty when the region is a single pixel.
std::optional<std::pair<Region, Region>> split(const Region& r, const EnergyTable& energy, int width, int height) {
    const int w = r.x1 - r.x0, h = r.y1 - r.y0;
    if (w < 2 && h < 2) return std::nullopt;
    const double theta = pi * (r.y0 + r.y1) / (2.0 * height);
    const double arc_width = w * (2.0 * pi / width) * std::sin(theta);
    const double arc_height = h * (pi / height);
    const bool across = h < 2 || (w >= 2 && arc_width > arc_height);

    const double total = energy.sum(r.x0, r.y0, r.x1, r.y1);
    int cut;
    if (across) {
        cut = total > 0.0 ? halving_boundary(r.x0, r.x1, 0.5 * total,
                                             [&](int b) { return energy.sum(r.x0, r.y0, b, r.y1); })
                          : r.x0 + w / 2;
        return std::pair{Region{r.x0, r.y0, cut, r.y1}, Region{cut, r.y0, r.x1, r.y1}};
    }
    cut = total > 0.0 ? halving_boundary(r.y0, r.y1, 0.5 * total,
                                         [&](int b) { return energy.sum(r.x0, r.y0, r.x1, b); })
                      : r.y0 + h / 2;
    return std::pair{Region{r.x0, r.y0, r.x1, cut}, Region{r.x0, cut, r.x1, r.y1}};
}

/// Radiance moments of every region, in one pass over the image by bands of rows. Each band
/// keeps its own sums, merged in band order, so the result does not depend on the thread count.
std::vector<RadianceMoments> region_moments(const Image& radiance, const LatLongGrid& grid,
                                            const std::vector<Region>& regions) {
    constexpr int band_rows = 32;
    const int bands = (grid.height() + band_rows - 1) / band_rows;
    std::vector<std::vector<std::pair<int, RadianceMoments>>> band_sums(bands);
    parallel_for(
        bands,
        [&](std::int64_t b0, std::int64_t b1) {
            for (std::int64_t b = b0; b < b1; ++b) {
                const int y0 = int(b) * band_rows, y1 = std::min(grid.height(), y0 + band_rows);
                auto& sums = band_sums[b];
                for (int r = 0; r < int(regions.size()); ++r) {
                    const Region& g = regions[r];
                    if (g.y1 <= y0 || g.y0 >= y1) continue;
                    RadianceMoments m;
                    for (int y = std::max(y0, g.y0); y < std::min(y1, g.y1); ++y)
                        grid.add_row_moments(radiance.pixel(0, y), y, g.x0, g.x1, m);
                    sums.emplace_back(r, m);
                }
            }
        },
        1);
    std::vector<RadianceMoments> moments(regions.size());
    for (const auto& sums : band_sums)
        for (const auto& [r, m] : sums) moments[r] += m;
    return moments;
}

/// A region's rectangle in world u (the probe's turn about +Y shifts u); one that crosses the
/// u = 0 seam becomes two.
std::vector<LatLongRect> world_rects(const Region& r, const LatLongGrid& grid) {
    double u0 = double(r.x0) / grid.width() + grid.u_shift();
    double u1 = double(r.x1) / grid.width() + grid.u_shift();
    const double turns = std::floor(u0);
    u0 -= turns, u1 -= turns;
    const double v0 = double(r.y0) / grid.height(), v1 = double(r.y1) / grid.height();
    constexpr double seam_tolerance = 1e-12;
    if (u1 <= 1.0 + seam_tolerance) return {LatLongRect{u0, v0, std::min(u1, 1.0), v1}};
    return {LatLongRect{u0, v0, 1.0, v1}, LatLongRect{0.0, v0, u1 - 1.0, v1}};
}

}  // namespace

MethodLights median_cut_lights(const Probe& probe, int count, int working_width) {
    // The cut works on a lat-long image; other layouts, and probes wider than asked, are
    // resampled to one (the probe's turn about +Y carries over and is applied to the results).
    const bool native = probe.layout() == ProbeLayout::LatLong && (working_width == 0 || probe.width() <= working_width);
    std::optional<Probe> resampled;
    if (!native) {
        const int w = working_latlong_width(probe, working_width, 256);
        resampled.emplace(probe.resampled(ProbeLayout::LatLong, w, w / 2, 2));
    }
    const Probe& work = native ? probe : *resampled;
    const LatLongGrid grid(work);
    const long long pixels = (long long)work.width() * work.height();
    count = clamp_light_count(count, (long long)std::bit_floor((unsigned long long)pixels), "median-cut", probe);

    const EnergyTable energy(work.radiance(), grid);
    std::vector<Region> regions{{0, 0, work.width(), work.height()}};
    for (int level = std::countr_zero(unsigned(count)); level > 0; --level) {
        std::vector<Region> next;
        next.reserve(2 * regions.size());
        for (const Region& r : regions) {
            if (auto halves = split(r, energy, work.width(), work.height())) {
                next.push_back(halves->first);
                next.push_back(halves->second);
            } else {
                next.push_back(r);  // a single pixel (a sun can shrink to one): it stays whole
            }
        }
        regions = std::move(next);
    }
    // Regions that could not split leave the count short; the most energetic regions that can
    // split again make it up, so the set still has 2^k lights.
    while (int(regions.size()) < count) {
        std::size_t best = 0;
        double best_energy = -1.0;
        for (std::size_t k = 0; k < regions.size(); ++k) {
            const Region& r = regions[k];
            const double e = energy.sum(r.x0, r.y0, r.x1, r.y1);
            if (e <= best_energy || (r.x1 - r.x0 < 2 && r.y1 - r.y0 < 2)) continue;
            best = k, best_energy = e;
        }
        if (best_energy < 0.0) break;  // every region is one pixel: count was clamped to the pixels
        const auto [first, second] = *split(regions[best], energy, work.width(), work.height());
        regions[best] = first;
        regions.insert(regions.begin() + std::ptrdiff_t(best) + 1, second);
    }

    const std::vector<RadianceMoments> moments = region_moments(work.radiance(), grid, regions);
    MethodLights result;
    RadianceMoments whole;
    for (std::size_t k = 0; k < regions.size(); ++k) {
        const Region& r = regions[k];
        const RadianceMoments& m = moments[k];
        whole += m;
        Light light;
        light.irradiance = m.m0;
        const dvec3 centroid = m.luminance_moment();
        // A region without light has no energy centroid; its geometric centre stands in.
        const dvec3 d = glm::length(centroid) > 0.0
                            ? centroid
                            : *work.mapping().direction({0.5 * (r.x0 + r.x1), 0.5 * (r.y0 + r.y1)});
        light.direction = glm::normalize(grid.to_world() * d);
        for (int y = r.y0; y < r.y1; ++y) light.solid_angle += grid.solid_angle(y) * (r.x1 - r.x0);
        light.region = world_rects(r, grid);
        result.lights.push_back(std::move(light));
    }
    if (native) result.probe_projection = whole.projection(grid.to_world());
    return result;
}

}  // namespace ibl::detail
