#include "object_shading.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include <glm/geometric.hpp>

#include "blinn_phong.hpp"
#include "core/barycentric.hpp"
#include "core/parallel_for.hpp"
#include "ibl/color.hpp"
#include "ibl/light_extraction.hpp"

namespace ibl::detail {

using glm::dvec3;

namespace {

/// Bilinear look-up with repeat wrapping, in the OpenGL convention the meshes use (v = 0 is the
/// image's bottom row), as the GL renderer samples diffuse textures.
dvec3 sample_rgb(const Image& image, const glm::dvec2& uv) {
    const int w = image.width(), h = image.height();
    const double x = uv.x * w - 0.5, y = (1.0 - uv.y) * h - 0.5;
    const double fx = std::floor(x), fy = std::floor(y);
    auto texel = [&](double tx, double ty) {
        const int i = int(((long long)tx % w + w) % w), j = int(((long long)ty % h + h) % h);
        const float* p = image.pixel(i, j);
        return image.channels() >= 3 ? dvec3(p[0], p[1], p[2]) : dvec3(p[0]);
    };
    const double ax = x - fx, ay = y - fy;
    return (1 - ay) * ((1 - ax) * texel(fx, fy) + ax * texel(fx + 1, fy)) +
           ay * ((1 - ax) * texel(fx, fy + 1) + ax * texel(fx + 1, fy + 1));
}

/// Points spread over each light part (a surface of group LampLight) by area, about `count` a
/// part: a triangle of area A among parts of area A_total is split into m² equal sub-triangles,
/// m = round(sqrt(count A / A_total)) (at least 1), by the lines through its edges' m-ths, and
/// each sub-triangle is sampled at its centroid: stratified and deterministic.
std::vector<EmitterSample> lamp_samples(const RadiosityModel& model, int count) {
    std::vector<EmitterSample> samples;
    if (count <= 0) return samples;
    for (const RadiositySurface& s : model.surfaces()) {
        if (s.group != SurfaceGroup::LampLight || !(luminance(s.emission) > 0.0)) continue;
        double total = 0.0;
        for (std::size_t t = 0; t + 2 < s.indices.size(); t += 3)
            total += 0.5 * glm::length(glm::cross(s.positions[s.indices[t + 1]] - s.positions[s.indices[t]],
                                                  s.positions[s.indices[t + 2]] - s.positions[s.indices[t]]));
        if (!(total > 0.0)) continue;
        const dvec3 radiance = s.emission / std::numbers::pi;  // A Lambertian emitter of exitance E1.
        for (std::size_t t = 0; t + 2 < s.indices.size(); t += 3) {
            const dvec3 a = s.positions[s.indices[t]], ab = s.positions[s.indices[t + 1]] - a,
                        ac = s.positions[s.indices[t + 2]] - a;
            const dvec3 cross = glm::cross(ab, ac);
            const double area = 0.5 * glm::length(cross);
            if (!(area > 0.0)) continue;
            const int m = std::max(1, int(std::lround(std::sqrt(count * area / total))));
            const dvec3 normal = cross / (2.0 * area), piece = radiance * (area / (m * m));
            auto add = [&](double u, double v) { samples.push_back({a + (u / m) * ab + (v / m) * ac, normal, piece}); };
            for (int i = 0; i < m; ++i)
                for (int j = 0; i + j < m; ++j) {
                    add(i + 1.0 / 3.0, j + 1.0 / 3.0);                    // The sub-triangle pointing like the triangle,
                    if (i + j + 1 < m) add(i + 2.0 / 3.0, j + 2.0 / 3.0);  // and the one turned the other way.
                }
        }
    }
    return samples;
}

/// For each surface of a composite's model, its index among the object meshes (assemble() puts
/// the object surfaces into the model in scene.objects' order); -1 for the others.
std::vector<int> object_surface_meshes(const RadiosityModel& model) {
    std::vector<int> mesh(model.surfaces().size(), -1);
    for (std::size_t i = 0, k = 0; i < model.surfaces().size(); ++i)
        if (model.surfaces()[i].group == SurfaceGroup::Object) mesh[i] = int(k++);
    return mesh;
}

}  // namespace

ObjectDiffuse::ObjectDiffuse(const PreparedScene& scene, const RadiositySolution& solution)
    : solution_(solution), meshes_(scene.object_meshes), surface_mesh_(object_surface_meshes(solution.model())) {}

dvec3 ObjectDiffuse::radiance(const PatchHit& hit) const {
    const RadiosityModel& model = solution_.model();
    const RadiosityPatch& patch = model.patches()[hit.patch];
    const int m = surface_mesh_[patch.surface];
    const ObjectMesh* mesh = m >= 0 ? &meshes_[std::size_t(m)] : nullptr;
    if (!mesh || !mesh->texture) return solution_.radiosity_at(hit) / std::numbers::pi;
    // The hit, and its weights in the mesh triangle the patch was cut from.
    const RadiositySurface& surface = model.surfaces()[patch.surface];
    const std::uint32_t* corner = &surface.indices[3 * std::size_t(patch.triangle)];
    dvec3 p(0.0);
    for (int k = 0; k < 3; ++k) p += hit.barycentric[k] * model.vertices()[patch.vertices[k]];
    const dvec3 w = barycentric(p, surface.positions[corner[0]], surface.positions[corner[1]], surface.positions[corner[2]]);
    const glm::dvec2 uv = w.x * mesh->uvs[corner[0]] + w.y * mesh->uvs[corner[1]] + w.z * mesh->uvs[corner[2]];
    return dvec3(mesh->material.diffuse) * sample_rgb(mesh->texture->image, uv) * solution_.irradiance_at(hit) /
           std::numbers::pi;
}

ObjectSpecular::ObjectSpecular(const CompositeJob& job, const PreparedScene& scene, const RadiosityModel& model, double distant_weight)
    : model_(model), meshes_(scene.object_meshes) {
    surface_mesh_ = object_surface_meshes(model);
    lamps_ = lamp_samples(model, job.specular_lamp_samples);
    if (job.distant && job.specular_probe_lights > 0) {
        ExtractionOptions options;
        options.method = LightMethod::MedianCut;
        options.count = job.specular_probe_lights;
        // The floor hides what lies below its horizon, as the hemisphere leaves it out. The
        // lights' directions carry the probe's rotation, as the hemisphere's triangles do.
        for (const Light& light : extract_lights(*job.distant, options).lights)
            if (light.direction.y > 0.0 && luminance(light.irradiance) > 0.0)
                sky_.push_back({light.direction, distant_weight * light.irradiance});
    }
    shading_normals();
}

dvec3 ObjectSpecular::radiance(const PatchHit& hit, const dvec3& direction, std::vector<Candidate>& candidates) const {
    const RadiosityPatch& patch = model_.patches()[hit.patch];
    const Material& material = meshes_[std::size_t(surface_mesh_[patch.surface])].material;
    const dvec3 ks(material.specular);
    if (!(ks.x > 0.0 || ks.y > 0.0 || ks.z > 0.0)) return dvec3(0.0);
    const double shininess = std::max(0.0, double(material.shininess));

    const auto& vertices = model_.vertices();
    const auto& corners = corner_normals_[hit.patch];
    dvec3 p(0.0), n(0.0);
    for (int k = 0; k < 3; ++k) {
        p += hit.barycentric[k] * vertices[patch.vertices[k]];
        n += hit.barycentric[k] * corners[k];
    }
    n = glm::length(n) > 0.0 ? glm::normalize(n) : patch.normal;
    dvec3 ng = patch.normal;
    const dvec3 v = -direction;
    // Lit on the side the camera sees, as the GL renderer lights both faces.
    if (glm::dot(ng, v) < 0.0) ng = -ng, n = -n;
    // Off the surface by more than the single-precision BVH's rounding, so it does not shadow itself.
    const dvec3 origin = p + ng * (1e-4 * (1.0 + glm::length(p)));

    candidates.clear();
    auto consider = [&](const dvec3& l, const dvec3& irradiance, double distance) {
        const double n_dot_l = glm::dot(n, l);
        if (n_dot_l <= 0.0 || glm::dot(ng, l) <= 0.0) return;
        const dvec3 value = ks * (blinn_phong_lobe(n, l, v, shininess) * n_dot_l) * irradiance;
        const double weight = luminance(value);
        if (weight > 0.0) candidates.push_back({value, weight, l, distance});
    };
    // A piece of area A and radiance L at distance r gives E = L A cos θ_emitter / r² (at
    // normal incidence; the receiver's cosine is in the lobe's n·l).
    for (const EmitterSample& s : lamps_) {
        const dvec3 d = s.position - origin;
        const double r2 = glm::dot(d, d), r = std::sqrt(r2);
        const dvec3 l = d / r;
        const double cos_emitter = -glm::dot(s.normal, l);  // One-sided: it emits from its front.
        if (cos_emitter > 0.0) consider(l, s.radiance_area * (cos_emitter / r2), r);
    }
    for (const SkyLight& light : sky_) consider(light.direction, light.irradiance, std::numeric_limits<double>::infinity());

    // Shadow rays for the strongest lights first, until what is left untested is below a
    // thousandth of the whole: a tight lobe sees few of the lights, and the rest would cost
    // rays for nothing. The untested are left out (the highlight at most a thousandth dark).
    std::sort(candidates.begin(), candidates.end(), [](const Candidate& a, const Candidate& b) { return a.weight > b.weight; });
    double remaining = 0.0;
    for (const Candidate& c : candidates) remaining += c.weight;
    const double negligible = 1e-3 * remaining;
    static const std::vector<SurfaceGroup> no_sky{SurfaceGroup::Hemisphere};
    dvec3 sum(0.0);
    for (const Candidate& c : candidates) {
        if (remaining <= negligible) break;
        remaining -= c.weight;
        const auto blocker = model_.trace(origin, c.direction, no_sky);
        // A lamp sample's ray ends on the sample (met to the BVH's rounding); a probe light's
        // must meet nothing.
        if (!blocker || (std::isfinite(c.distance) && blocker->distance >= c.distance * (1.0 - 1e-4))) sum += c.value;
    }
    return sum;
}

void ObjectSpecular::shading_normals() {
    const auto& patches = model_.patches();
    const auto& vertices = model_.vertices();
    corner_normals_.resize(patches.size());
    parallel_for(std::int64_t(patches.size()), [&](std::int64_t begin, std::int64_t end) {
        for (std::int64_t i = begin; i < end; ++i) {
            const RadiosityPatch& patch = patches[std::size_t(i)];
            auto& corners = corner_normals_[std::size_t(i)];
            corners = {patch.normal, patch.normal, patch.normal};
            if (surface_mesh_[patch.surface] < 0) continue;
            const std::vector<dvec3>& normals = meshes_[std::size_t(surface_mesh_[patch.surface])].normals;
            if (normals.empty()) continue;
            const RadiositySurface& surface = model_.surfaces()[patch.surface];
            const std::uint32_t* triangle = &surface.indices[3 * std::size_t(patch.triangle)];
            for (int k = 0; k < 3; ++k) {
                const dvec3 w = glm::max(barycentric(vertices[patch.vertices[k]], surface.positions[triangle[0]],
                                                     surface.positions[triangle[1]], surface.positions[triangle[2]]),
                                         dvec3(0.0));
                dvec3 n(0.0);
                for (int c = 0; c < 3; ++c) n += w[c] * normals[triangle[c]];
                if (!(glm::length(n) > 0.0)) continue;
                n = glm::normalize(n);
                corners[k] = glm::dot(n, patch.normal) < 0.0 ? -n : n;
            }
        }
    }, 256);
}

}  // namespace ibl::detail
