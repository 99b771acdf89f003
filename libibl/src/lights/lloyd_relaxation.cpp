// Kollig & Keller, "Efficient Illumination by High Dynamic Range Images", EGSR 2003: place
// sites by importance, then relax them by Lloyd's algorithm on the sphere, each site moving to
// the energy centroid of its Voronoi cell; each cell becomes a light.
#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>
#include <string>
#include <vector>

#include <glm/geometric.hpp>

#include "ibl/color.hpp"
#include "ibl/log.hpp"
#include "latlong_grid.hpp"
#include "light_methods.hpp"
#include "nearest_site.hpp"
#include "core/parallel_for.hpp"
#include "core/sampling.hpp"

namespace ibl::detail {

namespace {

using glm::dvec3;
constexpr double pi = std::numbers::pi;

/// The probe's pixels gathered into the cells of a coarse lat-long grid (layout frame). Each cell
/// keeps the exact sums of its pixels, so relaxing on cells instead of millions of pixels loses
/// no energy and no centroid accuracy, only the resolution of the cell boundaries.
struct EnergyBins {
    int width = 0, height = 0;
    std::vector<double> energy;       // Σ Y dω
    std::vector<dvec3> moment;        // Σ Y d dω
    std::vector<dvec3> power;         // Σ L dω
    std::vector<double> solid_angle;  // Σ dω

    EnergyBins(int w, int h)
        : width(w), height(h), energy(std::size_t(w) * h), moment(energy.size()), power(energy.size()),
          solid_angle(energy.size()) {}

    void add(std::size_t bin, const dvec3& d, const float* l, double dw) noexcept {
        const double y = luminance(l[0], l[1], l[2]) * dw;
        energy[bin] += y;
        moment[bin] += y * d;
        power[bin] += dw * dvec3(l[0], l[1], l[2]);
        solid_angle[bin] += dw;
    }

    /// The direction the cell stands for: its energy centroid, or its centre when it is dark.
    dvec3 direction(std::size_t bin) const noexcept {
        if (glm::length(moment[bin]) > 0.0) return glm::normalize(moment[bin]);
        const double phi = 2.0 * pi * ((double(bin % width) + 0.5) / width - 0.5);
        const double theta = pi * (double(bin / width) + 0.5) / height;
        return {std::sin(theta) * std::sin(phi), std::cos(theta), -std::sin(theta) * std::cos(phi)};
    }
};

/// Bins of a lat-long probe: the grid's rows and columns are runs of the probe's, so each bin row
/// gathers its own pixel rows and bin rows fill in parallel.
EnergyBins bin_latlong(const Probe& probe, int w, int h) {
    EnergyBins bins(w, h);
    const LatLongGrid grid(probe);
    const int pw = probe.width(), ph = probe.height();
    std::vector<int> column_bin(pw);
    for (int i = 0; i < pw; ++i) column_bin[i] = std::min(w - 1, int((i + 0.5) * w / pw));
    std::vector<int> first_row(h + 1, ph);
    for (int j = ph - 1; j >= 0; --j) first_row[std::min(h - 1, int((j + 0.5) * h / ph))] = j;
    for (int r = h - 1; r >= 0; --r) first_row[r] = std::min(first_row[r], first_row[r + 1]);
    parallel_for(
        h,
        [&](std::int64_t r0, std::int64_t r1) {
            for (std::int64_t r = r0; r < r1; ++r)
                for (int j = first_row[r]; j < first_row[r + 1]; ++j) {
                    const float* row = probe.radiance().pixel(0, j);
                    for (int i = 0; i < pw; ++i)
                        bins.add(std::size_t(r) * w + column_bin[i], grid.direction(i, j), row + 3 * i,
                                 grid.solid_angle(j));
                }
        },
        1);
    return bins;
}

/// Bins of any layout: each valid pixel's bin from its direction, then the pixels sorted by bin
/// row (a counting sort) so that bin rows again fill in parallel without sharing a bin.
EnergyBins bin_any_layout(const Probe& probe, int w, int h) {
    EnergyBins bins(w, h);
    const ProbeMapping& mapping = probe.mapping();
    const std::vector<double>& omega = probe.solid_angles();
    const int pw = probe.width();
    constexpr std::uint32_t none = std::numeric_limits<std::uint32_t>::max();
    std::vector<std::uint32_t> bin_of(omega.size(), none);
    parallel_for(
        std::int64_t(omega.size()),
        [&](std::int64_t p0, std::int64_t p1) {
            for (std::int64_t p = p0; p < p1; ++p) {
                if (omega[p] <= 0.0) continue;
                const auto d = mapping.direction({double(p % pw) + 0.5, double(p / pw) + 0.5});
                if (!d) continue;
                // DESIGN.md's lat-long parameterisation of the layout frame.
                double u = 0.5 + std::atan2(d->x, -d->z) / (2.0 * pi);
                u -= std::floor(u);
                const double v = std::acos(std::clamp(d->y, -1.0, 1.0)) / pi;
                const int c = std::min(w - 1, int(u * w)), r = std::min(h - 1, int(v * h));
                bin_of[p] = std::uint32_t(r) * w + c;
            }
        },
        4096);
    std::vector<std::size_t> row_start(h + 1, 0);
    for (std::uint32_t b : bin_of)
        if (b != none) ++row_start[b / w + 1];
    for (int r = 0; r < h; ++r) row_start[r + 1] += row_start[r];
    std::vector<std::uint32_t> by_row(row_start[h]);
    std::vector<std::size_t> fill(row_start.begin(), row_start.end() - 1);
    for (std::size_t p = 0; p < bin_of.size(); ++p)
        if (bin_of[p] != none) by_row[fill[bin_of[p] / w]++] = std::uint32_t(p);
    parallel_for(
        h,
        [&](std::int64_t r0, std::int64_t r1) {
            for (std::size_t k = row_start[r0]; k < row_start[r1]; ++k) {
                const std::uint32_t p = by_row[k];
                const dvec3 d = *mapping.direction({double(p % pw) + 0.5, double(p / pw) + 0.5});
                bins.add(bin_of[p], d, probe.radiance().data() + 3 * std::size_t(p), omega[p]);
            }
        },
        1);
    return bins;
}

/// Sites by stratified importance sampling of the bins' energy: a Hammersley set ((k + ½)/N,
/// radical inverse of k) through the rows' marginal and each row's conditional distribution.
/// Samples that fall into a bin already holding a site are merged; the caller adds sites back.
std::vector<std::size_t> importance_sites(const EnergyBins& bins, int count) {
    std::vector<double> row_cdf(bins.height + 1, 0.0);
    std::vector<double> cdf(bins.energy.size() + bins.height, 0.0);  // per row: width + 1 entries
    for (int r = 0; r < bins.height; ++r) {
        double* c = cdf.data() + std::size_t(r) * (bins.width + 1);
        for (int i = 0; i < bins.width; ++i) c[i + 1] = c[i] + bins.energy[std::size_t(r) * bins.width + i];
        row_cdf[r + 1] = row_cdf[r] + c[bins.width];
    }
    std::vector<char> taken(bins.energy.size(), 0);
    std::vector<std::size_t> sites;
    for (int k = 0; k < count; ++k) {
        const double t = (k + 0.5) / count * row_cdf[bins.height];
        const int r = int(std::upper_bound(row_cdf.begin() + 1, row_cdf.end(), t) - (row_cdf.begin() + 1));
        const double* c = cdf.data() + std::size_t(std::min(r, bins.height - 1)) * (bins.width + 1);
        const double s = radical_inverse_2(std::uint32_t(k)) * c[bins.width];
        const int i = int(std::upper_bound(c + 1, c + bins.width + 1, s) - (c + 1));
        const std::size_t bin = std::size_t(std::min(r, bins.height - 1)) * bins.width + std::min(i, bins.width - 1);
        if (bins.energy[bin] > 0.0 && !taken[bin]) {
            taken[bin] = 1;
            sites.push_back(bin);
        }
    }
    return sites;
}

/// Adds sites until there are `count`, each at the energetic bin worst represented by the sites
/// so far (largest energy × (1 - cos of the angle to its nearest site)): the term of the Lloyd
/// energy it would remove. Stops early when every energetic bin already holds a site.
void add_sites(std::vector<dvec3>& sites, int count, const std::vector<std::size_t>& points,
               const std::vector<dvec3>& point_dirs, const EnergyBins& bins) {
    if (int(sites.size()) >= count) return;
    std::vector<double> closest(points.size(), -2.0);
    if (!sites.empty()) {
        const NearestSite nearest(sites);
        int previous = 0;
        for (std::size_t k = 0; k < points.size(); ++k) {
            previous = nearest(point_dirs[k], previous);
            closest[k] = glm::dot(point_dirs[k], sites[previous]);
        }
    }
    const auto score = [&](std::size_t k) { return bins.energy[points[k]] * (1.0 - closest[k]); };
    std::size_t best = 0;
    double best_score = 0.0;
    for (std::size_t k = 0; k < points.size(); ++k)
        if (score(k) > best_score) best_score = score(k), best = k;
    while (int(sites.size()) < count && best_score > 0.0) {
        sites.push_back(point_dirs[best]);
        // One pass both brings each bin's nearest site up to date and finds the next worst bin.
        best_score = 0.0;
        for (std::size_t k = 0; k < points.size(); ++k) {
            closest[k] = std::max(closest[k], glm::dot(point_dirs[k], sites.back()));
            if (score(k) > best_score) best_score = score(k), best = k;
        }
    }
}

}  // namespace

MethodLights lloyd_lights(const Probe& probe, int count, int iterations, int working_width) {
    // Relaxation costs cells × sites a step, so large probes are gathered into a grid at most
    // 512 wide unless asked otherwise.
    constexpr int default_width = 512;
    const int w = working_width > 0 ? working_width
                                    : std::min(default_width, working_latlong_width(probe, 0, 16));
    const int h = w / 2;
    const EnergyBins bins = probe.layout() == ProbeLayout::LatLong ? bin_latlong(probe, w, h)
                                                                  : bin_any_layout(probe, w, h);
    const long long valid_bins = std::count_if(bins.solid_angle.begin(), bins.solid_angle.end(),
                                               [](double s) { return s > 0.0; });
    count = clamp_light_count(count, valid_bins, "lloyd", probe);

    // Only bins that hold light move sites; dark ones join a cell only at the end.
    std::vector<std::size_t> points;
    for (std::size_t b = 0; b < bins.energy.size(); ++b)
        if (bins.energy[b] > 0.0) points.push_back(b);
    std::vector<dvec3> point_dirs(points.size());
    for (std::size_t k = 0; k < points.size(); ++k) point_dirs[k] = bins.direction(points[k]);

    std::vector<dvec3> sites;
    for (std::size_t b : importance_sites(bins, count)) sites.push_back(bins.direction(b));
    add_sites(sites, count, points, point_dirs, bins);

    // Each step's search starts from the cell's site of the previous step, or on the first step
    // from the previous cell's (the grid's neighbour): both are near, which keeps the exact search
    // short.
    std::vector<int> cell(points.size(), -1);
    for (int it = 0; it < iterations; ++it) {
        const NearestSite nearest(sites);
        std::atomic<bool> changed = false;
        parallel_for(
            std::int64_t(points.size()),
            [&](std::int64_t k0, std::int64_t k1) {
                bool local_change = false;
                int previous = 0;
                for (std::int64_t k = k0; k < k1; ++k) {
                    const int guess = cell[k] >= 0 && cell[k] < int(sites.size()) ? cell[k] : previous;
                    const int s = nearest(point_dirs[k], guess);
                    local_change |= s != cell[k];
                    cell[k] = previous = s;
                }
                if (local_change) changed = true;
            },
            2048);
        if (!changed) break;
        // Neighbouring cells mostly share a site: the running sum stays in a register along such a
        // run, the same additions in the same order, without a store and reload for every cell.
        std::vector<dvec3> centroid(sites.size(), dvec3(0.0));
        for (std::size_t k = 0; k < points.size();) {
            const int s = cell[k];
            dvec3 sum = centroid[s];
            for (; k < points.size() && cell[k] == s; ++k) sum += bins.moment[points[k]];
            centroid[s] = sum;
        }
        std::vector<dvec3> moved;
        for (const dvec3& c : centroid)
            if (glm::length(c) > 0.0) moved.push_back(glm::normalize(c));
        // Empty cells are reseeded where the energy is worst represented.
        sites = std::move(moved);
        add_sites(sites, count, points, point_dirs, bins);
    }

    // Every bin, dark ones too, joins its nearest site's cell; the cells' sums are the lights.
    std::vector<Light> cells(sites.size());
    std::vector<dvec3> moment(sites.size(), dvec3(0.0));
    const NearestSite nearest(sites);
    int previous = 0;
    for (std::size_t b = 0; b < bins.energy.size(); ++b) {
        if (bins.solid_angle[b] <= 0.0) continue;
        const int s = previous = nearest(bins.direction(b), previous);
        cells[s].irradiance += bins.power[b];
        cells[s].solid_angle += bins.solid_angle[b];
        moment[s] += bins.moment[b];
    }
    MethodLights result;
    const glm::dmat3 to_world = probe.to_world();
    for (std::size_t s = 0; s < sites.size(); ++s) {
        if (cells[s].solid_angle <= 0.0) continue;
        cells[s].direction = glm::normalize(to_world * (glm::length(moment[s]) > 0.0 ? moment[s] : sites[s]));
        result.lights.push_back(std::move(cells[s]));
    }
    if (int(result.lights.size()) < count)
        warn("lloyd: made only " + std::to_string(result.lights.size()) + " of " + std::to_string(count) +
             " lights: probe '" + probe.name() + "' has light in too few places");
    return result;
}

}  // namespace ibl::detail
