// Debevec, "A Median Cut Algorithm for Light Probe Sampling", SIGGRAPH 2005 poster: split a
// lat-long probe into 2^k regions of equal energy; each becomes a light at its energy centroid.
#include <algorithm>
#include <bit>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <numbers>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <glm/geometric.hpp>

#include "ibl/color.hpp"
#include "latlong_grid.hpp"
#include "light_methods.hpp"
#include "radiance_moments.hpp"
#include "core/parallel_for.hpp"

namespace ibl::detail {

namespace {

using glm::dvec3;
constexpr double pi = std::numbers::pi;

struct Region {
    int x0, y0, x1, y1;  // pixels [x0, x1) x [y0, y1)
};

/// How a run of pixels [lo, hi) of one side of the image meets the grid of `tile` pixels: the
/// grid lines k0..k1 that fall inside it (whole cells between them) and the ragged ends outside
/// them, [lo, line(k0)) and [line(k1), hi); when no line falls inside, the whole run is one end.
struct Span {
    static constexpr int tile = 32;
    int k0, k1;
    int ends[2][2];

    Span(int lo, int hi, int n) noexcept {
        const int lines = (n + tile - 1) / tile;
        k0 = (lo + tile - 1) / tile, k1 = hi == n ? lines : hi / tile;
        if (k0 <= k1) ends[0][0] = lo, ends[0][1] = line(k0, n), ends[1][0] = line(k1, n), ends[1][1] = hi;
        else k0 = k1 = 0, ends[0][0] = lo, ends[0][1] = hi, ends[1][0] = ends[1][1] = hi;
    }
    /// Grid line k along a side of n pixels (the last cell may be short).
    static int line(int k, int n) noexcept { return std::min(k * tile, n); }
};

/// Energies (Σ Y dω) of a region's columns and rows: all a split asks. Debevec's summed-area
/// table would give any rectangle in four lookups, but at 8 bytes a pixel its first writing cost
/// more than the rest of the cut on large probes. Here one pass over the image fills two small
/// tables on a grid of Span::tile pixels: each column's energy over all bands (of `tile` rows)
/// above each band line, and each row's energy over all tiles (of `tile` columns) left of each
/// tile line. A region's column then sums its whole bands from the first table and reads only
/// its ragged ends (rows off the band lines) from the image; a whole tile of columns takes those
/// ends from the second table. Rows likewise, the other way round. Sums are in double in an
/// order fixed by the region, so cuts do not depend on the thread count.
///
/// The same pass sums the radiance moments of every cell of `moment_tile` columns by one band,
/// so that the lights' moments need read again only the cells a region boundary crosses, not
/// the whole image (which costs as much to read as everything else together).
class EnergyIndex {
public:
    EnergyIndex(const Image& radiance, const LatLongGrid& grid)
        : radiance_(radiance), grid_(grid), width_(radiance.width()), height_(radiance.height()),
          bands_((height_ + Span::tile - 1) / Span::tile), tiles_((width_ + Span::tile - 1) / Span::tile),
          moment_tiles_((width_ + moment_tile - 1) / moment_tile), band_prefix_(std::size_t(bands_ + 1) * width_, 0.0),
          tile_prefix_(std::size_t(height_) * (tiles_ + 1), 0.0), moments_(std::size_t(bands_) * moment_tiles_) {
        parallel_for(
            bands_,
            [&](std::int64_t b0, std::int64_t b1) {
                std::vector<double> energy(width_);
                for (std::int64_t b = b0; b < b1; ++b) fill_band(int(b), energy.data());
            },
            1);
        // Each band left its own column sums in the row after it; accumulate them down.
        for (int b = 1; b < bands_; ++b) {
            const double* above = band_prefix_.data() + std::size_t(b) * width_;
            double* row = band_prefix_.data() + std::size_t(b + 1) * width_;
            for (int x = 0; x < width_; ++x) row[x] += above[x];
        }
    }

    static constexpr int moment_tile = 256;

    int width() const noexcept { return width_; }
    int height() const noexcept { return height_; }
    int bands() const noexcept { return bands_; }
    /// Radiance moments of the pixels of band b and columns [t·moment_tile, (t+1)·moment_tile).
    const RadianceMoments& moments(int b, int t) const noexcept { return moments_[std::size_t(b) * moment_tiles_ + t]; }

    /// Energy of column x of region r.
    double column(const Region& r, int x) const noexcept {
        const Span rows(r.y0, r.y1, height_);
        double e = bands(x, rows.k0, rows.k1);
        for (const auto& end : rows.ends)
            for (int y = end[0]; y < end[1]; ++y) e += pixel(x, y);
        return e;
    }
    /// Energy of the columns of tile t (wholly inside region r's columns) of region r.
    double column_tile(const Region& r, int t) const noexcept {
        const Span rows(r.y0, r.y1, height_);
        double e = 0.0;
        for (int x = t * Span::tile; x < Span::line(t + 1, width_); ++x) e += bands(x, rows.k0, rows.k1);
        for (const auto& end : rows.ends)
            for (int y = end[0]; y < end[1]; ++y) e += tiles(y, t, t + 1);
        return e;
    }
    /// Energy of row y of region r.
    double row(const Region& r, int y) const noexcept {
        const Span columns(r.x0, r.x1, width_);
        double e = tiles(y, columns.k0, columns.k1);
        for (const auto& end : columns.ends)
            for (int x = end[0]; x < end[1]; ++x) e += pixel(x, y);
        return e;
    }
    /// Energy of the rows of band b (wholly inside region r's rows) of region r.
    double row_band(const Region& r, int b) const noexcept {
        const Span columns(r.x0, r.x1, width_);
        double e = 0.0;
        for (int y = b * Span::tile; y < Span::line(b + 1, height_); ++y) e += tiles(y, columns.k0, columns.k1);
        for (const auto& end : columns.ends)
            for (int x = end[0]; x < end[1]; ++x) e += bands(x, b, b + 1);
        return e;
    }

private:
    double pixel(int x, int y) const noexcept { return energy(radiance_.pixel(x, y), grid_.solid_angle(y)); }
    static double energy(const float* rgb, double solid_angle) noexcept {
        return luminance(rgb[0], rgb[1], rgb[2]) * solid_angle;
    }
    /// Column x's energy between band lines k0 and k1.
    double bands(int x, int k0, int k1) const noexcept {
        return band_prefix_[std::size_t(k1) * width_ + x] - band_prefix_[std::size_t(k0) * width_ + x];
    }
    /// Row y's energy between tile lines k0 and k1.
    double tiles(int y, int k0, int k1) const noexcept {
        const double* prefix = tile_prefix_.data() + std::size_t(y) * (tiles_ + 1);
        return prefix[k1] - prefix[k0];
    }

    /// Band b's column sums into band_prefix_'s row b + 1, its rows' tile prefixes and its
    /// cells' moments.
    IBL_VECTOR_CLONES void fill_band(int b, double* energy_row) {
        double* columns = band_prefix_.data() + std::size_t(b + 1) * width_;
        for (int y = b * Span::tile; y < Span::line(b + 1, height_); ++y) {
            const float* p = radiance_.pixel(0, y);
            const double dw = grid_.solid_angle(y);
            for (int x = 0; x < width_; ++x) energy_row[x] = energy(p + 3 * x, dw);
            for (int x = 0; x < width_; ++x) columns[x] += energy_row[x];
            // Each tile's sum in four lanes: a single running sum would be a serial chain.
            double* prefix = tile_prefix_.data() + std::size_t(y) * (tiles_ + 1);
            for (int t = 0; t < tiles_; ++t) {
                const int x1 = Span::line(t + 1, width_);
                double lane[4] = {};
                int x = t * Span::tile;
                for (; x + 4 <= x1; x += 4)
                    for (int l = 0; l < 4; ++l) lane[l] += energy_row[x + l];
                for (; x < x1; ++x) lane[0] += energy_row[x];
                prefix[t + 1] = prefix[t] + ((lane[0] + lane[1]) + (lane[2] + lane[3]));
            }
            // The row is still in cache.
            for (int t = 0; t < moment_tiles_; ++t)
                grid_.add_row_moments(p, y, t * moment_tile, std::min(width_, (t + 1) * moment_tile),
                                      moments_[std::size_t(b) * moment_tiles_ + t]);
        }
    }

    const Image& radiance_;
    const LatLongGrid& grid_;
    int width_, height_, bands_, tiles_, moment_tiles_;
    std::vector<double> band_prefix_;  // (bands + 1) rows of width: column energy above each band line
    std::vector<double> tile_prefix_;  // height rows of tiles + 1: row energy left of each tile line
    std::vector<RadianceMoments> moments_;  // bands rows of moment_tiles
};

/// The energy profile of a region along one side, [lo, hi) of a side of n pixels: the energy
/// of each position (a column or a row of the region) and, faster, of each whole grid cell.
/// Cells first locate the half; positions then resolve it inside one cell.
class Profile {
public:
    using Energy = std::function<double(int)>;

    Profile(int lo, int hi, int n, Energy position, const Energy& cell) : position_(std::move(position)) {
        const Span span(lo, hi, n);
        auto add_positions = [&](int a, int b) {
            double e = 0.0;
            for (int i = a; i < b; ++i) e += position_(i);
            push(b, e);
        };
        start_.push_back(lo), prefix_.push_back(0.0);
        add_positions(lo, span.ends[0][1]);
        for (int k = span.k0; k < span.k1; ++k) push(Span::line(k + 1, n), cell(k));
        add_positions(span.ends[1][0], hi);
    }

    double total() const noexcept { return prefix_.back(); }

    /// The boundary b in (lo, hi) whose prefix energy is nearest half the total: the first
    /// reaching half, or the one before it when that is nearer. total() must be positive.
    int halving_boundary() {
        const double half = 0.5 * total();
        const int lo = start_.front(), hi = start_.back();
        const std::size_t k = std::size_t(std::lower_bound(prefix_.begin() + 1, prefix_.end(), half) - prefix_.begin()) - 1;
        resolve(k);
        int first = start_[k + 1];
        for (int b = start_[k] + 1; b < start_[k + 1]; ++b)
            if (fine_[b - start_[k]] >= half) {
                first = b;
                break;
            }
        first = std::clamp(first, lo + 1, hi - 1);
        if (first > lo + 1 && half - at(first - 1) < at(first) - half) return first - 1;
        return first;
    }

private:
    void push(int end, double e) {
        if (end == start_.back()) return;  // an empty end
        start_.push_back(end), prefix_.push_back(prefix_.back() + e);
    }

    /// Prefix energies at every boundary of segment k, position by position.
    void resolve(std::size_t k) {
        fine_k_ = k;
        fine_.assign(1, prefix_[k]);
        for (int i = start_[k]; i < start_[k + 1]; ++i) fine_.push_back(fine_.back() + position_(i));
    }

    /// Prefix energy at boundary b.
    double at(int b) {
        std::size_t k = std::size_t(std::upper_bound(start_.begin(), start_.end(), b) - start_.begin()) - 1;
        if (k + 1 == start_.size()) --k;  // b == hi: the end of the last segment
        if (k != fine_k_) resolve(k);
        return fine_[b - start_[k]];
    }

    Energy position_;
    std::vector<int> start_;       // segment boundaries, lo first, hi last
    std::vector<double> prefix_;   // energy before each boundary
    std::size_t fine_k_ = 0;       // the segment fine_ resolves
    std::vector<double> fine_;     // prefix energy at each boundary of that segment
};

/// The profile of region r across its columns (across = true) or down its rows.
Profile profile(const Region& r, const EnergyIndex& energy, bool across) {
    const EnergyIndex* e = &energy;
    if (across)
        return Profile(r.x0, r.x1, e->width(), [e, r](int x) { return e->column(r, x); },
                       [e, r](int t) { return e->column_tile(r, t); });
    return Profile(r.y0, r.y1, e->height(), [e, r](int y) { return e->row(r, y); },
                   [e, r](int b) { return e->row_band(r, b); });
}

/// Splits a region in two along its longer side measured on the sphere (its width shrinks with
/// sin θ towards the poles), at the pixel boundary that best halves its energy; regions without
/// energy are halved geometrically. Empty when the region is a single pixel.
std::optional<std::pair<Region, Region>> split(const Region& r, const EnergyIndex& energy) {
    const int w = r.x1 - r.x0, h = r.y1 - r.y0;
    if (w < 2 && h < 2) return std::nullopt;
    const double theta = pi * (r.y0 + r.y1) / (2.0 * energy.height());
    const double arc_width = w * (2.0 * pi / energy.width()) * std::sin(theta);
    const double arc_height = h * (pi / energy.height());
    const bool across = h < 2 || (w >= 2 && arc_width > arc_height);

    auto side = profile(r, energy, across);
    const int cut = side.total() > 0.0 ? side.halving_boundary() : across ? r.x0 + w / 2 : r.y0 + h / 2;
    if (across) return std::pair{Region{r.x0, r.y0, cut, r.y1}, Region{cut, r.y0, r.x1, r.y1}};
    return std::pair{Region{r.x0, r.y0, r.x1, cut}, Region{r.x0, cut, r.x1, r.y1}};
}

/// Radiance moments of every region: the sums of the index's cells that lie wholly inside it,
/// and row by row the cells a boundary crosses. Each band keeps its own sums, merged in band
/// order, so the result does not depend on the thread count.
std::vector<RadianceMoments> region_moments(const Image& radiance, const LatLongGrid& grid, const EnergyIndex& index,
                                            const std::vector<Region>& regions) {
    std::vector<std::vector<std::pair<int, RadianceMoments>>> band_sums(index.bands());
    parallel_for(
        index.bands(),
        [&](std::int64_t b0, std::int64_t b1) {
            for (std::int64_t b = b0; b < b1; ++b) {
                const int y0 = int(b) * Span::tile, y1 = Span::line(int(b) + 1, grid.height());
                auto& sums = band_sums[b];
                for (int r = 0; r < int(regions.size()); ++r) {
                    const Region& g = regions[r];
                    if (g.y1 <= y0 || g.y0 >= y1) continue;
                    const bool whole_rows = g.y0 <= y0 && g.y1 >= y1;
                    RadianceMoments m;
                    for (int t = g.x0 / EnergyIndex::moment_tile; t * EnergyIndex::moment_tile < g.x1; ++t) {
                        const int x0 = t * EnergyIndex::moment_tile, x1 = std::min(grid.width(), x0 + EnergyIndex::moment_tile);
                        if (whole_rows && g.x0 <= x0 && g.x1 >= x1) {
                            m += index.moments(int(b), t);
                            continue;
                        }
                        for (int y = std::max(y0, g.y0); y < std::min(y1, g.y1); ++y)
                            grid.add_row_moments(radiance.pixel(0, y), y, std::max(x0, g.x0), std::min(x1, g.x1), m);
                    }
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

    const EnergyIndex energy(work.radiance(), grid);
    std::vector<Region> regions{{0, 0, work.width(), work.height()}};
    for (int level = std::countr_zero(unsigned(count)); level > 0; --level) {
        std::vector<Region> next;
        next.reserve(2 * regions.size());
        for (const Region& r : regions) {
            if (auto halves = split(r, energy)) {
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
            if (r.x1 - r.x0 < 2 && r.y1 - r.y0 < 2) continue;
            const double e = profile(r, energy, true).total();
            if (e <= best_energy) continue;
            best = k, best_energy = e;
        }
        if (best_energy < 0.0) break;  // every region is one pixel: count was clamped to the pixels
        const auto [first, second] = *split(regions[best], energy);
        regions[best] = first;
        regions.insert(regions.begin() + std::ptrdiff_t(best) + 1, second);
    }

    const std::vector<RadianceMoments> moments = region_moments(work.radiance(), grid, energy, regions);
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
