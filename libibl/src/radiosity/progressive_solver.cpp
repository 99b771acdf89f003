// Progressive refinement radiosity (Cohen, Chen, Wallace & Greenberg 1988, "A Progressive
// Refinement Approach to Fast Radiosity Image Generation", SIGGRAPH '88). The steady state of
//     B_i = E1_i + ρ_i Σ_j F_ij B_j
// is reached by shooting: each step takes the shooter j with the most unshot power ΔB_j A_j and
// sends it to every receiver i,
//     ΔE_i = ΔB_j F_ij,   B_i += ρ_i ΔE_i,   ΔB_i += ρ_i ΔE_i,   ΔB_j = 0,
// where F_ij, the factor from i to j, is what a receiver's point sees of the shooter (reciprocity,
// A_j F_ji = A_i F_ij, turns j's flux ΔB_j A_j F_ji into i's irradiance ΔB_j F_ij).
//
// Substructuring (Cohen, Greenberg, Immel & Brock 1986, "An Efficient Radiosity Approach for
// Realistic Image Synthesis", IEEE CG&A 6(3)): receivers are the fine patches, shooters the coarse
// shooting patches that group up to 8×8 of them, with their area-weighted mean unshot radiosity. The
// number of steps to convergence follows the shooters, the detail the patches.
//
// A step does not visit every patch: it descends each receiving shooting patch's tree of quarters
// (patch_mesh.hpp) and stops where one answer serves the whole node. Where the shaft between node
// and shooter is empty (Haines & Wallace 1991) no visibility ray is needed below it; where, besides,
// the exact factor at the node's centroid is the mean of those at its corners to within
// `linear_tolerance`, the factor is taken as linear over the node, which neighbouring nodes share at
// their common corners, so no seam appears. Only patches in a partly blocked shaft get rays
// (form_factors.hpp). Receiving shooting patches are independent within a step, so they are spread
// over threads.
#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>

#include "core/barycentric.hpp"
#include "form_factors.hpp"
#include "ibl/color.hpp"
#include "ibl/error.hpp"
#include "core/parallel_for.hpp"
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

/// Irradiance deposited at a node's three corners, linear over it; a patch's own deposits are uniform.
using CornerIrradiance = std::array<dvec3, 3>;

/// Largest relative departure of the factor from linear over a node (at its centroid) for which it
/// is interpolated from the corners rather than refined.
constexpr double linear_tolerance = 0.005;

/// One shooting step's work on one receiving shooting patch.
class ReceiverWalk {
public:
    ReceiverWalk(const detail::FormFactorScene& scene, const detail::ShooterTriangle& shooter,
                 std::vector<CornerIrradiance>& deposits)
        : scene_(scene), shooter_(shooter), deposits_(deposits) {}

    /// Deposits the shooter's light (per unit of its radiosity) on the node's subtree; returns the
    /// irradiance integrated over the subtree's area (m² × irradiance per unit radiosity).
    double visit(std::uint32_t index, bool shaft_clear, const dvec3& shot) {
        const detail::PatchTreeNode& node = scene_.mesh.nodes[index];
        if (node.leaf()) {
            const RadiosityPatch& patch = scene_.mesh.patches[node.first_patch];
            double f = detail::unoccluded_form_factor(patch.centroid, patch.normal, shooter_);
            if (f <= 0.0) return 0.0;
            if (!shaft_clear) {
                // A shaft test costs a few rays: worth it where more rays than that would follow
                // (most patches in a parent's occupied shaft are in the clear).
                const int split = detail::visibility_split(patch.centroid, shooter_);
                if (split < 2 || occupied(node)) f *= detail::visible_share(scene_, node.first_patch, shooter_, split);
            }
            if (f > 0.0)
                for (dvec3& corner : deposits_[index]) corner += f * shot;
            return f * node.area;
        }
        // Nothing where the node is wholly behind the shooter's plane or the shooter behind its.
        bool node_ahead = true, node_behind = true, shooter_ahead = true, shooter_behind = true;
        for (int k = 0; k < 3; ++k) {
            const double d = glm::dot(shooter_.normal, node.corners[k] - shooter_.centroid);
            const double e = glm::dot(node.normal, shooter_.corners[k] - node.corners[0]);
            node_ahead &= d > 0.0, node_behind &= d <= 0.0;
            shooter_ahead &= e > 0.0, shooter_behind &= e <= 0.0;
        }
        if (node_behind || shooter_behind) return 0.0;
        if (!shaft_clear) shaft_clear = !occupied(node);
        if (shaft_clear && node_ahead && shooter_ahead) {
            double f[3];
            for (int k = 0; k < 3; ++k) f[k] = detail::point_polygon_form_factor(node.corners[k], node.normal, shooter_.corners, 3);
            const dvec3 centroid = (node.corners[0] + node.corners[1] + node.corners[2]) / 3.0;
            const double at_centroid = detail::point_polygon_form_factor(centroid, node.normal, shooter_.corners, 3);
            const double mean = (f[0] + f[1] + f[2]) / 3.0;
            if (std::abs(at_centroid - mean) <= linear_tolerance * at_centroid) {
                for (int k = 0; k < 3; ++k) deposits_[index][k] += f[k] * shot;
                return mean * node.area;
            }
        }
        double integral = 0.0;
        for (std::uint32_t c = 0; c < 4; ++c) integral += visit(node.first_child + c, shaft_clear, shot);
        return integral;
    }

private:
    /// Could something block a visibility ray from the node's patches? Rays run from patch
    /// centroids to sample points inside the shooter (form_factor), so the shaft joins the
    /// triangles that hold just those: the node shrunk about its centroid until its corners are its
    /// corner patches' centroids, and the shooter until they are its corner samples' at the finest
    /// split. The surfaces that meet either along an edge (the floor around a patch, the wall on
    /// it) then lie outside the shaft instead of touching it.
    bool occupied(const detail::PatchTreeNode& node) const {
        const double along = std::sqrt(double(node.patch_count));
        dvec3 receiver[3], shooter[3];
        shrink(node.corners, 1.0 / along, receiver);
        shrink(shooter_.corners, 1.0 / detail::max_visibility_split, shooter);
        return scene_.bvh.shaft_occupied(receiver, node.normal, shooter, shooter_.normal,
                                         {node.first_patch, node.first_patch + node.patch_count}, shooter_.patches,
                                         scene_.excluded_groups, scene_.margin);
    }

    /// The corners moved `fraction` of the way to the triangle's centroid.
    static void shrink(const dvec3 (&corners)[3], double fraction, dvec3 (&out)[3]) {
        const dvec3 centroid = (corners[0] + corners[1] + corners[2]) / 3.0;
        for (int k = 0; k < 3; ++k) out[k] = corners[k] + (centroid - corners[k]) * fraction;
    }

    const detail::FormFactorScene& scene_;
    const detail::ShooterTriangle& shooter_;
    std::vector<CornerIrradiance>& deposits_;
};

/// Adds each node's deposits to its quarters' corners, down to the patches: a patch's irradiance
/// is the mean of its corners' (the value at its centroid).
void push_down(const detail::PatchMesh& mesh, std::uint32_t index, const CornerIrradiance& inherited,
               std::vector<CornerIrradiance>& deposits, std::vector<dvec3>& irradiance) {
    const detail::PatchTreeNode& node = mesh.nodes[index];
    CornerIrradiance total = deposits[index];
    for (int k = 0; k < 3; ++k) total[k] += inherited[k];
    if (node.leaf()) {
        irradiance[node.first_patch] = (total[0] + total[1] + total[2]) / 3.0;
        return;
    }
    for (std::uint32_t c = 0; c < 4; ++c) {
        const detail::PatchTreeNode& child = mesh.nodes[node.first_child + c];
        CornerIrradiance at_child;
        for (int k = 0; k < 3; ++k) {
            const dvec3 w = detail::barycentric(child.corners[k], node.corners[0], node.corners[1], node.corners[2]);
            at_child[k] = w.x * total[0] + w.y * total[1] + w.z * total[2];
        }
        push_down(mesh, node.first_child + c, at_child, deposits, irradiance);
    }
}

}  // namespace

RadiositySolution RadiosityModel::solve(const RadiositySolveOptions& options) const {
    if (!(options.threshold > 0.0 && options.threshold < 1.0))
        throw Error("radiosity: threshold must lie in (0, 1), got " + std::to_string(options.threshold));
    if (options.max_steps < 1) throw Error("radiosity: max_steps must be ≥ 1, got " + std::to_string(options.max_steps));
    const auto start = std::chrono::steady_clock::now();

    const detail::RadiosityModelData& data = *data_;
    const detail::PatchMesh& mesh = data.mesh;
    const std::vector<RadiosityPatch>& patches = mesh.patches;
    const std::size_t n = patches.size();
    const std::uint32_t mask = detail::group_mask(options.exclude);
    const detail::FormFactorScene scene{mesh, data.bvh, detail::visibility_mask(mask), data.margin};

    RadiositySolution solution(*this);
    solution.exclude_ = options.exclude;
    std::vector<dvec3>& b = solution.radiosity_;
    std::vector<dvec3>& e = solution.irradiance_;
    b.assign(n, dvec3(0.0));
    e.assign(n, dvec3(0.0));

    // Per shooting patch (its patches share one surface triangle, so one albedo and one E1): the
    // mean unshot radiosity ΔB, its luminance power ΔB A (which picks the shooter; the hemisphere's
    // triangles are kept apart, below) and the mean irradiance received so far.
    const std::size_t shooter_count = mesh.shooters.size();
    std::vector<dvec3> unshot(shooter_count, dvec3(0.0)), received(shooter_count, dvec3(0.0));
    std::vector<double> unshot_power(shooter_count, 0.0);
    std::vector<std::uint32_t> receivers, hemisphere;
    RadiosityReport& report = solution.report_;
    auto root = [&](std::uint32_t s) -> const detail::PatchTreeNode& { return mesh.nodes[mesh.shooters[s]]; };
    auto first_patch = [&](std::uint32_t s) -> const RadiosityPatch& { return patches[root(s).first_patch]; };
    for (std::uint32_t s = 0; s < shooter_count; ++s) {
        const RadiosityPatch& p = first_patch(s);
        if (mask & (1u << unsigned(p.group))) continue;
        receivers.push_back(s);
        report.patches += root(s).patch_count;
        unshot[s] = p.emission;
        report.emitted_power += p.emission * root(s).area;
        if (p.group == SurfaceGroup::Hemisphere) {
            if (luminance(p.emission) > 0.0) hemisphere.push_back(s);
        } else {
            unshot_power[s] = luminance(p.emission) * root(s).area;
        }
    }
    report.shooters = receivers.size();

    std::vector<CornerIrradiance> deposits(mesh.nodes.size(), CornerIrradiance{dvec3(0.0), dvec3(0.0), dvec3(0.0)});
    auto shoot = [&](std::uint32_t s) {
        const dvec3 shot = unshot[s];
        unshot[s] = dvec3(0.0);
        unshot_power[s] = 0.0;
        const detail::ShooterTriangle shooter = detail::shooter_of(root(s), luminance(first_patch(s).emission) > 0.0);
        detail::parallel_for(
            std::int64_t(receivers.size()),
            [&](std::int64_t begin, std::int64_t end) {
                for (std::int64_t k = begin; k < end; ++k) {
                    const std::uint32_t r = receivers[k];
                    // A shooting patch is flat: it does not see itself. The distant hemisphere
                    // only gives light: what reaches it leaves the scene (albedo 0).
                    if (r == s || first_patch(r).group == SurfaceGroup::Hemisphere) continue;
                    ReceiverWalk walk(scene, shooter, deposits);
                    const double integral = walk.visit(mesh.shooters[r], false, shot);
                    if (integral <= 0.0) continue;
                    const dvec3 mean = shot * (integral / root(r).area);
                    received[r] += mean;
                    const RadiosityPatch& p = first_patch(r);
                    unshot[r] += p.albedo * mean;
                    if (p.group != SurfaceGroup::Hemisphere) unshot_power[r] = luminance(unshot[r]) * root(r).area;
                }
            },
            4);
        ++report.steps;
    };

    // The distant hemisphere shoots first, each triangle once: with albedo 0 nothing returns to
    // it. Most of its power crosses to its own far side and is absorbed there, so the unshot share
    // is measured against what the scene's surfaces emit plus the distant light that reaches
    // them; against the hemisphere's whole output, a lamp would look negligible and never shoot.
    Progress progress(options, hemisphere.size());
    auto power = [&](std::uint32_t s) { return luminance(unshot[s]) * root(s).area; };
    std::sort(hemisphere.begin(), hemisphere.end(), [&](std::uint32_t x, std::uint32_t y) { return power(x) > power(y); });
    std::size_t hemisphere_shot = 0;
    for (; hemisphere_shot < hemisphere.size() && report.steps < options.max_steps; ++hemisphere_shot) {
        shoot(hemisphere[hemisphere_shot]);
        progress.hemisphere_shot(report.steps, hemisphere_shot + 1);
    }
    double reference = 0.0, remaining = 0.0;
    for (std::uint32_t s : receivers)
        if (first_patch(s).group != SurfaceGroup::Hemisphere) {
            reference += (luminance(first_patch(s).emission) + luminance(received[s])) * root(s).area;
            remaining += unshot_power[s];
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
    for (std::uint32_t s : receivers) {
        unshot_sum += unshot[s] * root(s).area;
        albedo_sum += first_patch(s).albedo * root(s).area;
        area += root(s).area;
    }
    if (area > 0.0) solution.ambient_ = unshot_sum / area / (dvec3(1.0) - albedo_sum / area);

    // Patch values: the deposits pushed down the trees; B = E1 + ρE.
    const CornerIrradiance none{dvec3(0.0), dvec3(0.0), dvec3(0.0)};
    detail::parallel_for(
        std::int64_t(receivers.size()),
        [&](std::int64_t begin, std::int64_t end) {
            for (std::int64_t k = begin; k < end; ++k) push_down(mesh, mesh.shooters[receivers[k]], none, deposits, e);
        },
        16);
    for (std::uint32_t s : receivers) {
        const detail::PatchTreeNode& node = root(s);
        for (std::uint32_t i = node.first_patch; i < node.first_patch + node.patch_count; ++i)
            b[i] = patches[i].emission + patches[i].albedo * e[i];
    }

    // Vertex values: area-weighted means of the patches that share the corner.
    const std::size_t vertex_count = mesh.vertices.size();
    std::vector<double> weight(vertex_count, 0.0);
    solution.vertex_radiosity_.assign(vertex_count, dvec3(0.0));
    solution.vertex_irradiance_.assign(vertex_count, dvec3(0.0));
    for (std::uint32_t s : receivers) {
        const detail::PatchTreeNode& node = root(s);
        for (std::uint32_t i = node.first_patch; i < node.first_patch + node.patch_count; ++i)
            for (std::uint32_t v : patches[i].vertices) {
                solution.vertex_radiosity_[v] += b[i] * patches[i].area;
                solution.vertex_irradiance_[v] += e[i] * patches[i].area;
                weight[v] += patches[i].area;
            }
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
