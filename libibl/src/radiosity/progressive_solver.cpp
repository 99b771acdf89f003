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
#include <cmath>

#include "core/parallel_for.hpp"
#include "form_factors.hpp"
#include "ibl/color.hpp"
#include "radiosity_solve.hpp"

namespace ibl {

using glm::dvec3;

namespace {

/// Largest relative departure of the factor from linear over a node (at its centroid) for which it
/// is interpolated from the corners rather than refined.
constexpr double linear_tolerance = 0.005;

/// One shooting step's work on one receiving shooting patch.
class ReceiverWalk {
public:
    ReceiverWalk(const detail::FormFactorScene& scene, const detail::ShooterTriangle& shooter,
                 std::vector<detail::CornerIrradiance>& deposits)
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
        const detail::Facing facing = detail::facing(node, shooter_);
        if (facing == detail::Facing::Away) return 0.0;
        if (!shaft_clear) shaft_clear = !occupied(node);
        if (shaft_clear && facing == detail::Facing::Ahead) {
            const detail::CornerFactors f = detail::corner_form_factors(node, shooter_);
            if (f.departure() <= linear_tolerance) {
                for (int k = 0; k < 3; ++k) deposits_[index][k] += f.at_corner[k] * shot;
                return f.mean() * node.area;
            }
        }
        double integral = 0.0;
        for (std::uint32_t c = 0; c < 4; ++c) integral += visit(node.first_child + c, shaft_clear, shot);
        return integral;
    }

private:
    bool occupied(const detail::PatchTreeNode& node) const { return detail::shaft_occupied(scene_, node, shooter_); }

    const detail::FormFactorScene& scene_;
    const detail::ShooterTriangle& shooter_;
    std::vector<detail::CornerIrradiance>& deposits_;
};

}  // namespace

detail::SolvedPatches detail::solve_progressive(const RadiosityModelData& data, const RadiositySolveOptions& options) {
    const detail::PatchMesh& mesh = data.mesh;
    const std::vector<RadiosityPatch>& patches = mesh.patches;
    const std::size_t n = patches.size();
    const std::uint32_t mask = detail::group_mask(options.exclude);
    const detail::FormFactorScene scene{mesh, data.bvh, detail::visibility_mask(mask), data.margin};

    detail::SolvedPatches solution;
    std::vector<dvec3>& b = solution.radiosity;
    std::vector<dvec3>& e = solution.irradiance;
    b.assign(n, dvec3(0.0));
    e.assign(n, dvec3(0.0));

    // Per shooting patch (its patches share one surface triangle, so one albedo and one E1): the
    // mean unshot radiosity ΔB, its luminance power ΔB A (which picks the shooter; the hemisphere's
    // triangles are kept apart, below) and the mean irradiance received so far.
    const std::size_t shooter_count = mesh.shooters.size();
    std::vector<dvec3> unshot(shooter_count, dvec3(0.0)), received(shooter_count, dvec3(0.0));
    std::vector<double> unshot_power(shooter_count, 0.0);
    std::vector<std::uint32_t> receivers, hemisphere;
    RadiosityReport& report = solution.report;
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

    std::vector<detail::CornerIrradiance> deposits(mesh.nodes.size(), detail::CornerIrradiance{dvec3(0.0), dvec3(0.0), dvec3(0.0)});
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
    detail::SolveProgress progress(options);
    auto power = [&](std::uint32_t s) { return luminance(unshot[s]) * root(s).area; };
    std::sort(hemisphere.begin(), hemisphere.end(), [&](std::uint32_t x, std::uint32_t y) { return power(x) > power(y); });
    std::size_t hemisphere_shot = 0;
    for (; hemisphere_shot < hemisphere.size() && report.steps < options.max_steps; ++hemisphere_shot) {
        shoot(hemisphere[hemisphere_shot]);
        progress.update(report.steps, 0.5 * double(hemisphere_shot + 1) / double(hemisphere.size()));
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
            progress.update(report.steps, (hemisphere.empty() ? 0.0 : 0.5) + (hemisphere.empty() ? 1.0 : 0.5) * progress.log_advance(remaining / reference));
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
    if (area > 0.0) solution.ambient = unshot_sum / area / (dvec3(1.0) - albedo_sum / area);

    // Patch values: the deposits pushed down the trees; B = E1 + ρE.
    const detail::CornerIrradiance none{dvec3(0.0), dvec3(0.0), dvec3(0.0)};
    detail::parallel_for(
        std::int64_t(receivers.size()),
        [&](std::int64_t begin, std::int64_t end) {
            for (std::int64_t k = begin; k < end; ++k) detail::push_down(mesh, mesh.shooters[receivers[k]], none, deposits, e);
        },
        16);
    for (std::uint32_t s : receivers) {
        const detail::PatchTreeNode& node = root(s);
        for (std::uint32_t i = node.first_patch; i < node.first_patch + node.patch_count; ++i)
            b[i] = patches[i].emission + patches[i].albedo * e[i];
    }

    return solution;
}

}  // namespace ibl
