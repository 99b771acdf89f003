#include "ibl/irradiance.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <optional>
#include <string>

#include <glm/geometric.hpp>

#include "ibl/color.hpp"
#include "ibl/error.hpp"
#include "latlong_grid.hpp"
#include "core/parallel_for.hpp"
#include "radiance_moments.hpp"

namespace ibl {

using glm::dvec3;

namespace {

/// Calls visit(d, L, dω) for every valid pixel of row j, d the world direction. Lat-long rows
/// take their directions from the separable tables instead of per-pixel trigonometry.
template <class Visit>
void for_each_pixel_in_row(const Probe& probe, const detail::LatLongGrid* grid, int j, Visit&& visit) {
    const float* row = probe.radiance().pixel(0, j);
    const double* omega = probe.solid_angles().data() + std::size_t(j) * probe.width();
    const glm::dmat3 to_world = probe.to_world();
    for (int i = 0; i < probe.width(); ++i) {
        if (omega[i] <= 0.0) continue;
        const float* l = row + 3 * i;
        const dvec3 d = grid ? to_world * grid->direction(i, j) : *probe.pixel_direction(i, j);
        visit(d, dvec3(l[0], l[1], l[2]), omega[i]);
    }
}

/// E(n) = Σ L max(0, n·d) dω for many normals in one pass. Rows keep their own sums, added in
/// row order, so the result does not depend on the thread count.
std::vector<dvec3> direct_irradiance(const Probe& probe, const std::vector<dvec3>& normals) {
    std::optional<detail::LatLongGrid> grid;
    if (probe.layout() == ProbeLayout::LatLong) grid.emplace(probe);
    const std::size_t n = normals.size();
    std::vector<dvec3> rows(std::size_t(probe.height()) * n, dvec3(0.0));
    detail::parallel_for(
        probe.height(),
        [&](std::int64_t j0, std::int64_t j1) {
            for (std::int64_t j = j0; j < j1; ++j) {
                dvec3* e = rows.data() + std::size_t(j) * n;
                for_each_pixel_in_row(probe, grid ? &*grid : nullptr, int(j), [&](const dvec3& d, const dvec3& l, double dw) {
                    for (std::size_t k = 0; k < n; ++k) e[k] += std::max(0.0, glm::dot(normals[k], d)) * dw * l;
                });
            }
        },
        1);
    std::vector<dvec3> e(n, dvec3(0.0));
    for (int j = 0; j < probe.height(); ++j)
        for (std::size_t k = 0; k < n; ++k) e[k] += rows[std::size_t(j) * n + k];
    return e;
}

}  // namespace

dvec3 probe_irradiance(const Probe& probe, const dvec3& n) { return direct_irradiance(probe, {n})[0]; }

SphericalHarmonics9 project_probe(const Probe& probe) {
    // Moments per row in the layout frame, rotated to the world once (radiance_moments.hpp).
    std::optional<detail::LatLongGrid> grid;
    if (probe.layout() == ProbeLayout::LatLong) grid.emplace(probe);
    std::vector<detail::RadianceMoments> rows(probe.height());
    detail::parallel_for(
        probe.height(),
        [&](std::int64_t j0, std::int64_t j1) {
            for (std::int64_t j = j0; j < j1; ++j) {
                if (grid) {
                    grid->add_row_moments(probe.radiance().pixel(0, int(j)), int(j), 0, probe.width(), rows[j]);
                    continue;
                }
                const double* omega = probe.solid_angles().data() + std::size_t(j) * probe.width();
                for (int i = 0; i < probe.width(); ++i) {
                    if (omega[i] <= 0.0) continue;
                    const auto d = probe.mapping().direction({i + 0.5, j + 0.5});
                    if (!d) continue;
                    const float* l = probe.radiance().pixel(i, int(j));
                    rows[j].add(*d, omega[i] * dvec3(l[0], l[1], l[2]));
                }
            }
        },
        1);
    detail::RadianceMoments sum;
    for (const auto& r : rows) sum += r;
    return sum.projection(probe.to_world());
}

std::vector<dvec3> sphere_normals(int count) {
    if (count < 1) throw Error("sphere_normals: count must be at least 1, got " + std::to_string(count));
    // Fibonacci lattice: equal-area bands in y (Archimedes), azimuth stepped by the golden angle.
    const double golden_angle = std::numbers::pi * (3.0 - std::sqrt(5.0));
    std::vector<dvec3> normals(count);
    for (int k = 0; k < count; ++k) {
        const double y = 1.0 - (2.0 * k + 1.0) / count;
        const double r = std::sqrt(std::max(0.0, 1.0 - y * y));
        const double phi = golden_angle * k;
        normals[k] = dvec3(r * std::cos(phi), y, r * std::sin(phi));
    }
    return normals;
}

IrradianceError irradiance_error(const Probe& probe, const LightSet& lights, const std::vector<dvec3>& normals) {
    if (normals.empty()) throw Error("irradiance_error: no normals to compare at");
    const std::vector<dvec3> reference = direct_irradiance(probe, normals);
    double largest = 0.0;
    for (const dvec3& e : reference) largest = std::max(largest, luminance(e));
    // A floor of 1% of the largest irradiance keeps normals facing near-black regions from
    // turning tiny absolute errors into huge relative ones.
    const double floor = 0.01 * largest;
    IrradianceError err;
    err.normals = int(normals.size());
    double sum = 0.0, sum_sq = 0.0;
    for (std::size_t k = 0; k < normals.size(); ++k) {
        const double want = luminance(reference[k]);
        const double got = luminance(lights.irradiance(normals[k]));
        const double rel = std::abs(got - want) / std::max(want, floor);
        sum += rel;
        sum_sq += rel * rel;
        err.max_relative = std::max(err.max_relative, rel);
    }
    err.mean_relative = sum / normals.size();
    err.rms_relative = std::sqrt(sum_sq / normals.size());
    return err;
}

}  // namespace ibl
