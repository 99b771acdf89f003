#include "floor_fit.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "core/parallel_for.hpp"
#include "ibl/color.hpp"
#include "ibl/log.hpp"
#include "job_error.hpp"

namespace ibl::detail {

using glm::dvec3;

std::vector<FloorPixel> floor_pixels(const CompositeJob& job, const PixelCamera& camera, const RadiosityModel& model) {
    const std::vector<SurfaceGroup> no_objects{SurfaceGroup::Object};
    std::vector<std::vector<FloorPixel>> rows(std::size_t(job.local.height()));
    parallel_for(job.local.height(), [&](std::int64_t begin, std::int64_t end) {
        for (std::int64_t y = begin; y < end; ++y)
            for (int x = 0; x < job.local.width(); ++x) {
                const auto hit = model.trace(camera.origin(), camera.ray(x + 0.5, y + 0.5), no_objects);
                if (hit && model.patches()[hit->patch].group == SurfaceGroup::Floor)
                    rows[std::size_t(y)].push_back({x, int(y), *hit});
            }
    }, 8);
    std::vector<FloorPixel> all;
    for (auto& row : rows) all.insert(all.end(), row.begin(), row.end());
    if (all.empty()) {
        std::ostringstream problem;
        problem << "no pixel of the local image sees the floor (floor.height = " << job.floor.height << ", centre ["
                << job.floor.center.x << ", " << job.floor.center.y << "], size [" << job.floor.size.x << ", "
                << job.floor.size.y << "])";
        fail(job, "camera", problem.str());
    }
    return all;
}

FloorFit fit_floor(const CompositeJob& job, const PixelCamera& camera, const PreparedScene& scene, StageProgress& progress) {
    const dvec3 provisional = job.floor.albedo.value_or(dvec3(0.5));
    const RadiosityModel model(assemble(job, scene, provisional, 1.0, 1.0, false), job.patch_size);
    const std::vector<FloorPixel> pixels = floor_pixels(job, camera, model);
    const RadiositySolution both = solve(job, model, {}, "calibration", progress);
    const bool has_near = !scene.lamp_lights.empty(), has_distant = scene.hemisphere.has_value();
    std::optional<RadiositySolution> near_only;
    if (has_near && has_distant)
        near_only = solve(job, model, {SurfaceGroup::Hemisphere}, "calibration (near light)", progress);

    struct Sample {
        dvec3 pi_l, e_near, e_distant;
    };
    std::vector<Sample> samples;
    for (const FloorPixel& p : pixels) {
        const dvec3 e = both.irradiance_at(p.hit);
        const dvec3 e_near = near_only ? near_only->irradiance_at(p.hit) : (has_near ? e : dvec3(0.0));
        samples.push_back({std::numbers::pi * pixel_rgb(job.local, p.x, p.y), e_near, e - e_near});
    }

    // Least squares of π L_Y ≈ a E_near,Y + b E_distant,Y for the coefficients left free.
    auto fit = [&](bool free_a, bool free_b, double a, double b) {
        double nn = 0, nd = 0, dd = 0, ln = 0, ld = 0;
        for (const Sample& s : samples) {
            const double l = luminance(s.pi_l), n = luminance(s.e_near), d = luminance(s.e_distant);
            const double r = l - (free_a ? 0.0 : a * n) - (free_b ? 0.0 : b * d);
            nn += n * n, nd += n * d, dd += d * d, ln += r * n, ld += r * d;
        }
        if (free_a && free_b) {
            const double det = nn * dd - nd * nd;
            if (!(std::abs(det) > 1e-12 * nn * dd))
                fail(job, "weights", "\"auto\" cannot tell near from distant light on this floor: give one of the weights");
            return glm::dvec2((ln * dd - ld * nd) / det, (ld * nn - ln * nd) / det);
        }
        if (free_a) return glm::dvec2(nn > 0 ? ln / nn : 0.0, b);
        return glm::dvec2(a, dd > 0 ? ld / dd : 0.0);
    };

    const bool auto_near = has_near && !job.near_weight, auto_distant = has_distant && !job.distant_weight;
    FloorFit result{job.near_weight.value_or(1.0), job.distant_weight.value_or(1.0), provisional};
    if (job.floor.albedo) {
        const double rho = luminance(provisional);
        const glm::dvec2 ab = fit(auto_near, auto_distant, rho * result.near_weight, rho * result.distant_weight);
        result.near_weight = ab.x / rho;
        result.distant_weight = ab.y / rho;
    } else {
        if (auto_near || auto_distant) {
            // The fixed weight of the other light anchors the scale: fit both products with the
            // albedo, divide by the fixed one.
            if ((auto_near && auto_distant) || !(has_near && has_distant))
                fail(job, "floor.albedo", "needed here: with a weight \"auto\" and no fixed light beside it, only the "
                                          "weight's product with the albedo can be found");
            const glm::dvec2 ab = fit(true, true, 0.0, 0.0);
            const double rho = auto_near ? ab.y / result.distant_weight : ab.x / result.near_weight;
            if (!(rho > 0.0) || !std::isfinite(rho))
                fail(job, "floor.albedo", "could not be estimated: the floor pixels do not match the computed light");
            if (auto_near) result.near_weight = ab.x / rho;
            if (auto_distant) result.distant_weight = ab.y / rho;
        }
        // Per channel: ρ_c minimising Σ (π L_c − ρ_c M_c)², M the weighted irradiance.
        dvec3 lm(0.0), mm(0.0);
        for (const Sample& s : samples) {
            const dvec3 m = result.near_weight * s.e_near + result.distant_weight * s.e_distant;
            lm += s.pi_l * m, mm += m * m;
        }
        for (int c = 0; c < 3; ++c) result.albedo[c] = std::clamp(mm[c] > 0.0 ? lm[c] / mm[c] : 0.0, 0.0, 0.95);
    }
    if (auto_near && !(result.near_weight >= 0.0)) fail(job, "weights.near", "\"auto\" found no non-negative weight");
    if (auto_distant && !(result.distant_weight >= 0.0)) fail(job, "weights.distant", "\"auto\" found no non-negative weight");

    // What "auto" is worth: the floor's own texture, light the job does not model (a window, a
    // lamp left out) or a floor or camera placed wrong all show as a large residual.
    double rr = 0.0, ll = 0.0;
    for (const Sample& s : samples) {
        const double l = luminance(s.pi_l);
        const double r = l - luminance(result.albedo * (result.near_weight * s.e_near + result.distant_weight * s.e_distant));
        rr += r * r, ll += l * l;
    }
    result.residual = ll > 0.0 ? std::sqrt(rr / ll) : 0.0;
    std::vector<std::string> fitted;
    if (auto_near) fitted.push_back("weights.near");
    if (auto_distant) fitted.push_back("weights.distant");
    if (!job.floor.albedo) fitted.push_back("floor.albedo");
    std::string what;
    for (const auto& f : fitted) what += (what.empty() ? "" : ", ") + f;
    if (result.residual > 0.5) {
        std::ostringstream message;
        message << job.name << ": the \"auto\" fit (" << what << ") leaves " << std::lround(100.0 * result.residual)
                << " % of the floor's light unexplained: a textured floor, light the job does not model, or the floor "
                   "or camera placed wrong; check the fitted values or give them";
        warn(message.str());
    }
    if (!job.floor.albedo)
        for (int c = 0; c < 3; ++c)
            if (result.albedo[c] < 0.02 || result.albedo[c] >= 0.95) {
                std::ostringstream message;
                message << job.name << ": floor.albedo estimated as (" << result.albedo.r << ", " << result.albedo.g << ", "
                        << result.albedo.b << "), outside what floors reflect (0.02 to 0.95): the weights or the "
                           "photograph's exposure are probably off; give the albedo";
                warn(message.str());
                break;
            }
    return result;
}

}  // namespace ibl::detail
