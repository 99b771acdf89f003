// What the radiosity solvers share: pushing corner deposits down the patch trees, progress, and
// RadiosityModel::solve, which checks the options, runs the chosen solver and derives the vertex
// values every solution carries.
#include "radiosity_solve.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <string>

#include "core/barycentric.hpp"
#include "element_refinement.hpp"
#include "ibl/error.hpp"

namespace ibl {

using glm::dvec3;

namespace detail {

void push_down(const PatchMesh& mesh, std::uint32_t index, const CornerIrradiance& inherited,
               const std::vector<CornerIrradiance>& deposits, std::vector<dvec3>& irradiance) {
    const PatchTreeNode& node = mesh.nodes[index];
    CornerIrradiance total = deposits[index];
    for (int k = 0; k < 3; ++k) total[k] += inherited[k];
    if (node.leaf()) {
        irradiance[node.first_patch] = (total[0] + total[1] + total[2]) / 3.0;
        return;
    }
    for (std::uint32_t c = 0; c < 4; ++c) {
        const PatchTreeNode& child = mesh.nodes[node.first_child + c];
        CornerIrradiance at_child;
        for (int k = 0; k < 3; ++k) {
            const dvec3 w = barycentric(child.corners[k], node.corners[0], node.corners[1], node.corners[2]);
            at_child[k] = w.x * total[0] + w.y * total[1] + w.z * total[2];
        }
        push_down(mesh, node.first_child + c, at_child, deposits, irradiance);
    }
}

void vertex_means(const PatchMesh& mesh, std::uint32_t excluded, const std::vector<dvec3>& radiosity,
                  const std::vector<dvec3>& irradiance, const std::vector<char>* which, std::vector<dvec3>& vertex_radiosity,
                  std::vector<dvec3>& vertex_irradiance) {
    const std::size_t n = mesh.vertices.size();
    auto counts = [which](std::uint32_t v) { return !which || (*which)[v]; };
    if (!which) vertex_radiosity.assign(n, dvec3(0.0)), vertex_irradiance.assign(n, dvec3(0.0));
    std::vector<dvec3> sum_b(n, dvec3(0.0)), sum_e(n, dvec3(0.0));
    std::vector<double> weight(n, 0.0);
    for (std::size_t i = 0; i < mesh.patches.size(); ++i) {
        const RadiosityPatch& p = mesh.patches[i];
        if (excluded & (1u << unsigned(p.group))) continue;
        for (std::uint32_t v : p.vertices)
            if (counts(v)) sum_b[v] += radiosity[i] * p.area, sum_e[v] += irradiance[i] * p.area, weight[v] += p.area;
    }
    for (std::uint32_t v = 0; v < n; ++v)
        if (counts(v) && weight[v] > 0.0) vertex_radiosity[v] = sum_b[v] / weight[v], vertex_irradiance[v] = sum_e[v] / weight[v];
}

void SolveProgress::update(int steps, double advance) {
    if (!options_.progress) return;
    const double f = std::clamp(std::max(advance, double(steps) / options_.max_steps), 0.0, 1.0);
    if (f >= last_ + 0.005) options_.progress(last_ = f);
}

double SolveProgress::log_advance(double share) const {
    if (!(share < 1.0)) return 0.0;
    return std::clamp(std::log(std::max(share, 1e-300)) / std::log(options_.threshold), 0.0, 1.0);
}

}  // namespace detail

RadiositySolution RadiosityModel::solve(const RadiositySolveOptions& options) const {
    if (!(options.threshold > 0.0 && options.threshold < 1.0))
        throw Error("radiosity: threshold must lie in (0, 1), got " + std::to_string(options.threshold));
    if (options.max_steps < 1) throw Error("radiosity: max_steps must be ≥ 1, got " + std::to_string(options.max_steps));
    if (!(options.tolerance > 0.0 && options.tolerance < 1.0))
        throw Error("radiosity: tolerance must lie in (0, 1), got " + std::to_string(options.tolerance));
    if (!(options.refine_levels >= 0 && options.refine_levels <= 6))
        throw Error("radiosity: refine_levels must lie in 0..6, got " + std::to_string(options.refine_levels));
    if (!(options.refine_tolerance > 0.0 && options.refine_tolerance < 1.0))
        throw Error("radiosity: refine_tolerance must lie in (0, 1), got " + std::to_string(options.refine_tolerance));
    const auto start = std::chrono::steady_clock::now();
    // The refinement's gathering takes about a tenth of a solve's time (bench_compositor).
    constexpr double solver_share = 0.9;
    RadiositySolveOptions solver_options = options;
    std::function<void(double)> refinement_progress;
    if (options.progress && options.refine_levels > 0) {
        solver_options.progress = [&options](double fraction) { options.progress(solver_share * fraction); };
        refinement_progress = [&options](double fraction) {
            options.progress(solver_share + (1.0 - solver_share) * fraction);
        };
    }
    detail::SolvedPatches solved = options.method == RadiosityMethod::Hierarchical
                                       ? detail::solve_hierarchical(*data_, solver_options)
                                       : detail::solve_progressive(*data_, solver_options);

    RadiositySolution solution(*this);
    solution.exclude_ = options.exclude;
    solution.radiosity_ = std::move(solved.radiosity);
    solution.irradiance_ = std::move(solved.irradiance);
    solution.ambient_ = solved.ambient;
    solution.report_ = solved.report;

    detail::vertex_means(data_->mesh, detail::group_mask(options.exclude), solution.radiosity_, solution.irradiance_,
                         nullptr, solution.vertex_radiosity_, solution.vertex_irradiance_);

    detail::RefinedElements refined =
        detail::refine_elements(*data_, options, solution.radiosity_, solution.irradiance_, solution.vertex_irradiance_,
                                solution.vertex_radiosity_, refinement_progress);
    solution.report_.refined_patches = refined.refined_patches;
    solution.report_.elements = refined.elements.size();
    if (!refined.empty()) solution.refined_ = std::make_shared<const detail::RefinedElements>(std::move(refined));

    solution.report_.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (options.progress) options.progress(1.0);
    return solution;
}

namespace {

dvec3 interpolate(const std::vector<dvec3>& values, const RadiosityPatch& patch, const dvec3& w) {
    return w.x * values[patch.vertices[0]] + w.y * values[patch.vertices[1]] + w.z * values[patch.vertices[2]];
}

}  // namespace

glm::dvec3 RadiositySolution::radiosity_at(const PatchHit& hit) const {
    const RadiosityPatch& patch = model_.patches().at(hit.patch);
    if (refined_ && refined_->patch_element[hit.patch] != detail::RefinedElements::none)
        return patch.emission + patch.albedo * irradiance_at(hit);
    return interpolate(vertex_radiosity_, patch, hit.barycentric);
}

glm::dvec3 RadiositySolution::irradiance_at(const PatchHit& hit) const {
    const RadiosityPatch& patch = model_.patches().at(hit.patch);
    if (refined_ && refined_->patch_element[hit.patch] != detail::RefinedElements::none)
        return refined_->irradiance_at(std::uint32_t(hit.patch), hit.barycentric, vertex_irradiance_);
    return interpolate(vertex_irradiance_, patch, hit.barycentric);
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
