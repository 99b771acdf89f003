// Progressive refinement radiosity (Cohen, Chen, Wallace & Greenberg 1988, "A Progressive
// Refinement Approach to Fast Radiosity Image Generation", SIGGRAPH '88). The steady state of
//     B_i = E1_i + ρ_i Σ_j F_ij B_j
// is reached by shooting: each step takes the patch j with the most unshot power ΔB_j A_j and
// sends it to every receiver i,
//     ΔE_i = ΔB_j F_ij,   B_i += ρ_i ΔE_i,   ΔB_i += ρ_i ΔE_i,   ΔB_j = 0,
// where F_ij, the factor from i to j, is what a receiver's point sees of the shooter (reciprocity,
// A_j F_ji = A_i F_ij, turns j's flux ΔB_j A_j F_ji into i's irradiance ΔB_j F_ij). Receivers are
// independent within a step, so they are spread over threads.
#include <algorithm>
#include <chrono>
#include <cmath>

#include "form_factors.hpp"
#include "ibl/color.hpp"
#include "ibl/error.hpp"
#include "parallel_for.hpp"
#include "radiosity_model.hpp"

namespace ibl {

using glm::dvec3;

namespace {

/// Reports the larger of two measures that each reach 1 when the solve stops: the share of steps
/// taken, and the solve's own advance: the first half for the hemisphere's shots (when there is a
/// hemisphere; they are most of the work), the rest for how far log(unshot share) has come
/// towards log(threshold). Forwarded when it has grown by half a percent, and never backwards.
class Progress {
public:
    explicit Progress(const RadiositySolveOptions& options, std::size_t hemisphere_shots)
        : options_(options), hemisphere_(double(hemisphere_shots)) {}
    void hemisphere_shot(int steps, std::size_t shot) {
        update(steps, 0.5 * double(shot) / hemisphere_);
    }
    void scene_shot(int steps, double unshot_share) {
        double f = unshot_share < 1.0 ? std::log(std::max(unshot_share, 1e-300)) / std::log(options_.threshold) : 0.0;
        f = std::clamp(f, 0.0, 1.0);
        update(steps, hemisphere_ > 0.0 ? 0.5 + 0.5 * f : f);
    }
    void finish() {
        if (options_.progress) options_.progress(1.0);
    }

private:
    void update(int steps, double advance) {
        if (!options_.progress) return;
        const double f = std::clamp(std::max(advance, double(steps) / options_.max_steps), 0.0, 1.0);
        if (f >= last_ + 0.005) options_.progress(last_ = f);
    }

    const RadiositySolveOptions& options_;
    double hemisphere_;
    double last_ = 0.0;
};

}  // namespace

RadiositySolution RadiosityModel::solve(const RadiositySolveOptions& options) const {
    if (!(options.threshold > 0.0 && options.threshold < 1.0))
        throw Error("radiosity: threshold must lie in (0, 1), got " + std::to_string(options.threshold));
    if (options.max_steps < 1) throw Error("radiosity: max_steps must be ≥ 1, got " + std::to_string(options.max_steps));
    const auto start = std::chrono::steady_clock::now();

    const detail::RadiosityModelData& data = *data_;
    const std::vector<RadiosityPatch>& patches = data.mesh.patches;
    const std::size_t n = patches.size();
    const std::uint32_t mask = detail::group_mask(options.exclude);
    const detail::FormFactorScene scene{data.mesh, data.bvh, mask, data.margin};

    RadiositySolution solution(*this);
    solution.exclude_ = options.exclude;
    std::vector<dvec3>& b = solution.radiosity_;
    std::vector<dvec3>& e = solution.irradiance_;
    b.assign(n, dvec3(0.0));
    e.assign(n, dvec3(0.0));
    std::vector<dvec3> unshot(n, dvec3(0.0));
    // Luminance of ΔB_i A_i, which picks the shooter, for the scene's own patches; the
    // hemisphere's triangles are kept apart (below).
    std::vector<double> unshot_power(n, 0.0);
    std::vector<std::uint32_t> receivers, hemisphere;
    RadiosityReport& report = solution.report_;
    for (std::size_t i = 0; i < n; ++i) {
        const RadiosityPatch& p = patches[i];
        if (mask & (1u << unsigned(p.group))) continue;
        receivers.push_back(std::uint32_t(i));
        b[i] = unshot[i] = p.emission;
        report.emitted_power += p.emission * p.area;
        if (p.group == SurfaceGroup::Hemisphere) {
            if (luminance(p.emission) > 0.0) hemisphere.push_back(std::uint32_t(i));
        } else {
            unshot_power[i] = luminance(p.emission) * p.area;
        }
    }
    report.patches = receivers.size();

    auto shoot = [&](std::uint32_t shooter) {
        const dvec3 shot = unshot[shooter];
        unshot[shooter] = dvec3(0.0);
        unshot_power[shooter] = 0.0;
        detail::parallel_for(
            std::int64_t(receivers.size()),
            [&](std::int64_t begin, std::int64_t end) {
                for (std::int64_t k = begin; k < end; ++k) {
                    const std::uint32_t i = receivers[k];
                    const double f = detail::patch_form_factor(scene, i, shooter);
                    if (f <= 0.0) continue;
                    const dvec3 de = shot * f;
                    const dvec3 db = patches[i].albedo * de;
                    e[i] += de;
                    b[i] += db;
                    unshot[i] += db;
                    if (patches[i].group != SurfaceGroup::Hemisphere)
                        unshot_power[i] = luminance(unshot[i]) * patches[i].area;
                }
            },
            256);
        ++report.steps;
    };

    // The distant hemisphere shoots first, each triangle once: with albedo 0 nothing returns to
    // it. Most of its power crosses to its own far side and is absorbed there, so the unshot share
    // is measured against what the scene's surfaces emit plus the distant light that reaches
    // them; against the hemisphere's whole output, a lamp would look negligible and never shoot.
    Progress progress(options, hemisphere.size());
    auto power = [&](std::uint32_t i) { return luminance(unshot[i]) * patches[i].area; };
    std::sort(hemisphere.begin(), hemisphere.end(), [&](std::uint32_t x, std::uint32_t y) { return power(x) > power(y); });
    std::size_t hemisphere_shot = 0;
    for (; hemisphere_shot < hemisphere.size() && report.steps < options.max_steps; ++hemisphere_shot) {
        shoot(hemisphere[hemisphere_shot]);
        progress.hemisphere_shot(report.steps, hemisphere_shot + 1);
    }
    double reference = 0.0, remaining = 0.0;
    for (std::uint32_t i : receivers)
        if (patches[i].group != SurfaceGroup::Hemisphere) {
            reference += (luminance(patches[i].emission) + luminance(e[i])) * patches[i].area;
            remaining += unshot_power[i];
        }
    if (hemisphere_shot < hemisphere.size()) {
        // Stopped by max_steps inside the hemisphere: the plain share of everything emitted.
        for (std::size_t k = hemisphere_shot; k < hemisphere.size(); ++k)
            remaining += power(hemisphere[k]);
        report.unshot_share = remaining / luminance(report.emitted_power);
        report.converged = false;
    } else {
        while (reference > 0.0 && remaining > options.threshold * reference && report.steps < options.max_steps) {
            shoot(std::uint32_t(std::max_element(unshot_power.begin(), unshot_power.end()) - unshot_power.begin()));
            // Summed afresh each step rather than updated, so rounding cannot drift it.
            remaining = 0.0;
            for (double p : unshot_power) remaining += p;
            progress.scene_shot(report.steps, remaining / reference);
        }
        report.unshot_share = reference > 0.0 ? remaining / reference : 0.0;
        report.converged = report.unshot_share <= options.threshold;
    }
    report.reference_power = reference;

    // Cohen et al. 1988: ambient = R Σ ΔB_i A_i / Σ A_i with R = 1 / (1 - ρ̄), ρ̄ the
    // area-weighted mean albedo: the unshot exitance spread evenly and interreflected.
    dvec3 unshot_sum(0.0), albedo_sum(0.0);
    double area = 0.0;
    for (std::uint32_t i : receivers) {
        unshot_sum += unshot[i] * patches[i].area;
        albedo_sum += patches[i].albedo * patches[i].area;
        area += patches[i].area;
    }
    if (area > 0.0) solution.ambient_ = unshot_sum / area / (dvec3(1.0) - albedo_sum / area);

    // Vertex values: area-weighted means of the patches that share the corner.
    const std::size_t vertex_count = data.mesh.vertices.size();
    std::vector<double> weight(vertex_count, 0.0);
    solution.vertex_radiosity_.assign(vertex_count, dvec3(0.0));
    solution.vertex_irradiance_.assign(vertex_count, dvec3(0.0));
    for (std::uint32_t i : receivers)
        for (std::uint32_t v : patches[i].vertices) {
            solution.vertex_radiosity_[v] += b[i] * patches[i].area;
            solution.vertex_irradiance_[v] += e[i] * patches[i].area;
            weight[v] += patches[i].area;
        }
    for (std::size_t v = 0; v < vertex_count; ++v)
        if (weight[v] > 0.0) solution.vertex_radiosity_[v] /= weight[v], solution.vertex_irradiance_[v] /= weight[v];

    report.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    progress.finish();
    return solution;
}

namespace {

dvec3 interpolate(const std::vector<dvec3>& values, const RadiosityPatch& patch, const dvec3& w) {
    return w.x * values[patch.vertices[0]] + w.y * values[patch.vertices[1]] + w.z * values[patch.vertices[2]];
}

}  // namespace

glm::dvec3 RadiositySolution::radiosity_at(const PatchHit& hit) const {
    return interpolate(vertex_radiosity_, model_.patches().at(hit.patch), hit.barycentric);
}

glm::dvec3 RadiositySolution::irradiance_at(const PatchHit& hit) const {
    return interpolate(vertex_irradiance_, model_.patches().at(hit.patch), hit.barycentric);
}

std::optional<glm::dvec3> RadiositySolution::radiosity_at(const dvec3& point, const dvec3& normal) const {
    const auto hit = model_.locate(point, normal, exclude_);
    if (!hit) return std::nullopt;
    return radiosity_at(*hit);
}

std::optional<glm::dvec3> RadiositySolution::irradiance_at(const dvec3& point, const dvec3& normal) const {
    const auto hit = model_.locate(point, normal, exclude_);
    if (!hit) return std::nullopt;
    return irradiance_at(*hit);
}

}  // namespace ibl
