// Near-light compositing: the second paper's step 3 on the radiosity of steps 1 and 2
// (ibl/radiosity.hpp), in the differential form of Debevec 1998 ("Rendering Synthetic Objects
// into Real Scenes", SIGGRAPH 98): the photograph is trusted wherever the object changes nothing,
// and elsewhere multiplied by the ratio of the computed light with and without the object, so
// errors in the modelled light cancel and only the object's effect remains.
#include "ibl/compositor.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numbers>
#include <sstream>

#include <glm/geometric.hpp>

#include "ibl/color.hpp"
#include "ibl/error.hpp"
#include "ibl/light_extraction.hpp"
#include "ibl/log.hpp"
#include "core/barycentric.hpp"
#include "core/image_file_output.hpp"
#include "core/parallel_for.hpp"
#include "blinn_phong.hpp"
#include "pixel_camera.hpp"

namespace ibl {

namespace {

using detail::PixelCamera;
using glm::dvec3;

[[noreturn]] void fail(const CompositeJob& job, const std::string& field, const std::string& problem) {
    throw Error(job.name + ": " + field + ": " + problem);
}

std::string indexed(const char* list, std::size_t i) { return std::string(list) + "[" + std::to_string(i) + "]"; }

dvec3 pixel_rgb(const Image& image, int x, int y) {
    const float* p = image.pixel(x, y);
    return {p[0], p[1], p[2]};
}

/// The material's diffuse colour texture, or null.
const Texture* diffuse_texture(const Scene& model, const Material& material) {
    const int t = material.diffuse_texture;
    if (t < 0 || std::size_t(t) >= model.textures.size()) return nullptr;
    const Texture& texture = model.textures[std::size_t(t)];
    return texture.kind == TextureKind::Color && !texture.image.empty() ? &texture : nullptr;
}

dvec3 mean_rgb(const Image& image) {
    dvec3 sum(0.0);
    for (std::size_t i = 0; i < image.pixel_count(); ++i) {
        const float* p = image.data() + i * std::size_t(image.channels());
        sum += image.channels() >= 3 ? dvec3(p[0], p[1], p[2]) : dvec3(p[0]);
    }
    return sum / double(std::max<std::size_t>(1, image.pixel_count()));
}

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

/// A mesh of a model as a radiosity surface, placed in the world. Albedo from the material's
/// diffuse colour, kept below 1 so enclosures converge.
RadiositySurface placed_surface(const Scene& model, const Mesh& mesh, const glm::dmat4& to_world, SurfaceGroup group) {
    RadiositySurface s;
    s.name = mesh.name;
    s.group = group;
    s.positions.reserve(mesh.positions.size());
    for (const auto& p : mesh.positions) s.positions.push_back(dvec3(to_world * glm::dvec4(glm::dvec3(p), 1.0)));
    s.indices = mesh.indices;
    dvec3 diffuse(0.5);
    if (mesh.material >= 0 && std::size_t(mesh.material) < model.materials.size()) {
        diffuse = dvec3(model.materials[mesh.material].diffuse);
        // A textured surface reflects its texture's mean colour (times the colour) on the whole.
        if (const Texture* texture = diffuse_texture(model, model.materials[mesh.material])) diffuse *= mean_rgb(texture->image);
    }
    s.albedo = glm::clamp(diffuse, 0.0, 0.95);
    return s;
}

/// The mesh an object surface was made from: its material (for the highlights), its vertex
/// normals in the world (for the shading normal; empty when the mesh has none), and its diffuse
/// texture with the texture coordinates (uv_transform applied; empty without a texture).
struct ObjectMesh {
    Material material;
    std::vector<dvec3> normals;
    const Texture* texture = nullptr;
    std::vector<glm::dvec2> uvs;
};

/// What the job's geometry turns into before weights and albedo are known: lamps split into
/// light and body surfaces, each light part with the local image's mean RGB where it projects.
struct PreparedScene {
    std::vector<RadiositySurface> objects;
    std::vector<ObjectMesh> object_meshes;  ///< One an object surface, in the same order.
    std::vector<RadiositySurface> lamp_bodies;
    std::vector<RadiositySurface> lamp_lights;  ///< emission = local RGB × π (radiance to exitance).
    std::vector<dvec3> lamp_rgb;                ///< One a lamp: the local RGB its light parts show.
    std::optional<RadiositySurface> hemisphere;  ///< At distant weight 1.
};

/// The material of a mesh; none (an index outside the model's list) gives no highlight.
Material mesh_material(const Scene& model, const Mesh& mesh) {
    if (mesh.material >= 0 && std::size_t(mesh.material) < model.materials.size()) return model.materials[mesh.material];
    Material none;
    none.specular = glm::vec3(0.0f);
    return none;
}

/// A mesh's vertex normals placed in the world. Placement is a rotation about +Y and a uniform
/// scale, so normals turn with the rotation alone (the normalised linear part).
std::vector<dvec3> placed_normals(const Mesh& mesh, const glm::dmat4& to_world) {
    if (mesh.normals.size() != mesh.positions.size()) return {};
    const glm::dmat3 linear(to_world);
    std::vector<dvec3> normals;
    normals.reserve(mesh.normals.size());
    for (const auto& n : mesh.normals) {
        const dvec3 w = linear * dvec3(n);
        const double length = glm::length(w);
        normals.push_back(length > 0.0 ? w / length : dvec3(0.0));
    }
    return normals;
}

void check_lamp_names(const CompositeJob& job, std::size_t i) {
    const CompositeLamp& lamp = job.lamps[i];
    const std::string field = indexed("lamps", i);
    for (const auto& name : lamp.light_materials) {
        const bool found = std::any_of(lamp.model.materials.begin(), lamp.model.materials.end(),
                                       [&](const Material& m) { return m.name == name; });
        if (!found) fail(job, field + ".light_materials", "no material named '" + name + "' in " + lamp.source);
    }
    for (const auto& name : lamp.light_objects) {
        const bool found =
            std::any_of(lamp.model.meshes.begin(), lamp.model.meshes.end(), [&](const Mesh& m) { return m.name == name; }) ||
            std::any_of(lamp.model.nodes.begin(), lamp.model.nodes.end(), [&](const SceneNode& n) { return n.name == name; });
        if (!found) fail(job, field + ".light_objects", "no object named '" + name + "' in " + lamp.source);
    }
}

/// The local pixels a light part shows: those its corners and triangle centres project to, in
/// total, and among them those where the camera sees the light part itself.
struct LightSamples {
    dvec3 visible_sum{0.0}, projected_sum{0.0};
    std::size_t visible = 0, projected = 0;
};

/// The paper gives a light part E1 proportional to the lamp's RGB in the local image. Here that is
/// the mean of the pixels its corners and triangle centres project to, counting only points the
/// camera sees: the first thing a ray from the camera to the point meets is the point itself, not
/// a lamp's shade or stand (`lamps_seen` holds every lamp's meshes). The virtual objects are not in
/// the photograph, so they hide nothing here.
void sample_light_rgb(const CompositeJob& job, const PixelCamera& camera, const RadiosityModel& lamps_seen,
                      const RadiositySurface& light, LightSamples& samples) {
    auto add = [&](const dvec3& p) {
        const auto pixel = camera.project(p);
        if (!pixel) return;
        const int x = int(std::floor(pixel->x)), y = int(std::floor(pixel->y));
        if (x < 0 || y < 0 || x >= job.local.width() || y >= job.local.height()) return;
        const dvec3 rgb = pixel_rgb(job.local, x, y);
        samples.projected_sum += rgb;
        ++samples.projected;
        const dvec3 to_point = p - camera.origin();
        const double distance = glm::length(to_point);
        const auto hit = lamps_seen.trace(camera.origin(), to_point);
        // The point's own triangle is met at its distance, to the single-precision BVH's rounding.
        if (!hit || hit->distance >= distance * (1.0 - 1e-4)) {
            samples.visible_sum += rgb;
            ++samples.visible;
        }
    };
    for (const auto& p : light.positions) add(p);
    for (std::size_t t = 0; t + 2 < light.indices.size(); t += 3)
        add((light.positions[light.indices[t]] + light.positions[light.indices[t + 1]] +
             light.positions[light.indices[t + 2]]) / 3.0);
}

/// The lamps' light and body surfaces, each light part's E1 from the local image.
void add_lamps(const CompositeJob& job, const PixelCamera& camera, PreparedScene& scene) {
    // Every lamp's light parts first, then their colours: any lamp's meshes may hide another's.
    std::vector<std::vector<RadiositySurface>> lights(job.lamps.size());
    for (std::size_t i = 0; i < job.lamps.size(); ++i) {
        const CompositeLamp& lamp = job.lamps[i];
        check_lamp_names(job, i);
        const glm::dmat4 to_world = lamp.placement.matrix();
        for (const Mesh& mesh : lamp.model.meshes) {
            if (lamp.is_light_part(mesh))
                lights[i].push_back(placed_surface(lamp.model, mesh, to_world, SurfaceGroup::LampLight));
            else
                scene.lamp_bodies.push_back(placed_surface(lamp.model, mesh, to_world, SurfaceGroup::LampBody));
        }
        if (lights[i].empty())
            fail(job, indexed("lamps", i), lamp.source + " has no light part: name its glowing parts in light_materials or light_objects");
    }
    if (job.lamps.empty()) return;

    std::vector<RadiositySurface> seen = scene.lamp_bodies;
    for (const auto& parts : lights) seen.insert(seen.end(), parts.begin(), parts.end());
    for (auto& s : seen) s.subdivide = false;  // Visibility only: the triangles as they are.
    const RadiosityModel lamps_seen(std::move(seen), 1.0);
    for (std::size_t i = 0; i < job.lamps.size(); ++i) {
        const CompositeLamp& lamp = job.lamps[i];
        LightSamples samples;
        for (const auto& light : lights[i]) sample_light_rgb(job, camera, lamps_seen, light, samples);
        if (samples.projected == 0)
            fail(job, indexed("lamps", i) + ".translation", "the light part of " + lamp.source + " projects outside the local image");
        // Hidden everywhere, the light part's pixels show what hides it (often a shade lit from
        // inside): the best colour the photograph has, but the user should know.
        if (samples.visible == 0)
            warn(job.name + ": " + indexed("lamps", i) + ": the camera sees none of the light part of " + lamp.source +
                 " (a lamp's shade or stand hides it); its colour is taken from the pixels it projects to, which show "
                 "what hides it: name the parts the camera sees glow in light_materials or light_objects");
        const dvec3 rgb = samples.visible > 0 ? samples.visible_sum / double(samples.visible)
                                              : samples.projected_sum / double(samples.projected);
        scene.lamp_rgb.push_back(rgb);
        for (auto& light : lights[i]) {
            light.emission = std::numbers::pi * rgb;
            light.albedo = dvec3(0.0);  // What glows is taken from the photograph whole.
            scene.lamp_lights.push_back(std::move(light));
        }
    }
}

PreparedScene prepare(const CompositeJob& job, const PixelCamera& camera, const dvec3& probe_center) {
    PreparedScene scene;
    for (std::size_t i = 0; i < job.objects.size(); ++i) {
        const CompositeObject& object = job.objects[i];
        const glm::dmat4 to_world = object.placement.matrix();
        double lowest = std::numeric_limits<double>::infinity();
        for (const Mesh& mesh : object.model.meshes) {
            scene.objects.push_back(placed_surface(object.model, mesh, to_world, SurfaceGroup::Object));
            ObjectMesh placed{mesh_material(object.model, mesh), placed_normals(mesh, to_world), nullptr, {}};
            placed.texture = diffuse_texture(object.model, placed.material);
            if (placed.texture && mesh.uvs.size() != mesh.positions.size()) placed.texture = nullptr;
            if (placed.texture)
                for (const auto& uv : mesh.uvs)
                    placed.uvs.push_back(glm::dvec2(glm::dmat3(placed.material.uv_transform) * glm::dvec3(uv, 1.0)));
            scene.object_meshes.push_back(std::move(placed));
            for (const auto& p : scene.objects.back().positions) lowest = std::min(lowest, p.y);
        }
        // A millimetre of slack: models resting on the floor often sit a rounding error below it.
        if (lowest < job.floor.height - 1e-3) {
            std::ostringstream problem;
            problem << object.source << " reaches " << job.floor.height - lowest << " m below the floor (floor.height = "
                    << job.floor.height << ")";
            fail(job, indexed("objects", i) + ".translation", problem.str());
        }
    }
    add_lamps(job, camera, scene);
    if (job.distant) {
        DistantHemisphereOptions options;
        options.center = probe_center;
        options.subdivision = job.hemisphere_subdivision;
        scene.hemisphere = distant_hemisphere(*job.distant, options);
    }
    return scene;
}

/// The floor, front up: two triangles that the radiosity model splits into patches and shooting
/// patches (shared corners interpolate without seams).
RadiositySurface floor_surface(const CompositeFloor& floor, const dvec3& albedo) {
    RadiositySurface s;
    s.name = "floor";
    s.group = SurfaceGroup::Floor;
    s.albedo = albedo;
    const double x0 = floor.center.x - 0.5 * floor.size.x, z0 = floor.center.y - 0.5 * floor.size.y;
    const double x1 = x0 + floor.size.x, z1 = z0 + floor.size.y;
    s.positions = {{x0, floor.height, z0}, {x1, floor.height, z0}, {x1, floor.height, z1}, {x0, floor.height, z1}};
    // Counter-clockwise seen from above (normal +Y); the model splits both into patches.
    s.indices = {0, 3, 1, 1, 3, 2};
    return s;
}

std::vector<RadiositySurface> assemble(const CompositeJob& job, const PreparedScene& scene, const dvec3& floor_albedo,
                                       double near_weight, double distant_weight, bool with_objects) {
    std::vector<RadiositySurface> surfaces{floor_surface(job.floor, floor_albedo)};
    if (with_objects) surfaces.insert(surfaces.end(), scene.objects.begin(), scene.objects.end());
    surfaces.insert(surfaces.end(), scene.lamp_bodies.begin(), scene.lamp_bodies.end());
    for (RadiositySurface light : scene.lamp_lights) {
        light.emission *= near_weight;
        surfaces.push_back(std::move(light));
    }
    if (scene.hemisphere) {
        RadiositySurface sky = *scene.hemisphere;
        for (auto& e : sky.triangle_emission) e *= distant_weight;
        surfaces.push_back(std::move(sky));
    }
    return surfaces;
}

/// A pixel whose centre ray, with the objects left out, meets the floor.
struct FloorPixel {
    int x, y;
    PatchHit hit;
};

std::vector<FloorPixel> floor_pixels(const CompositeJob& job, const PixelCamera& camera, const RadiosityModel& model) {
    const std::vector<SurfaceGroup> no_objects{SurfaceGroup::Object};
    std::vector<std::vector<FloorPixel>> rows(std::size_t(job.local.height()));
    detail::parallel_for(job.local.height(), [&](std::int64_t begin, std::int64_t end) {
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

/// The composite's progress as a share of the whole: each stage an equal, fixed share (the solves
/// and the shading take comparable times on the scenes of docs/compositing.md). Reports never go
/// back, and come at most every thousandth, so a Python callback is not called for every step.
class StageProgress {
public:
    StageProgress(const CompositeProgress& callback, std::size_t stages) : callback_(callback), stages_(stages) {}

    /// Starts the next stage.
    void begin(const std::string& name) {
        ++current_;
        name_ = name;
        report(0.0);
    }
    /// The current stage's own share done, in [0, 1].
    void report(double fraction) {
        if (!callback_) return;
        const double overall = std::max(last_, (double(current_) + std::clamp(fraction, 0.0, 1.0)) / double(stages_));
        if (name_ == reported_name_ && overall < last_ + 1e-3) return;
        last_ = overall;
        reported_name_ = name_;
        callback_(name_, overall);
    }
    void finish() {
        if (callback_) callback_("done", 1.0);
    }

private:
    const CompositeProgress& callback_;
    std::size_t stages_;
    std::size_t current_ = std::size_t(-1);
    std::string name_, reported_name_;
    double last_ = 0.0;
};

RadiositySolution solve(const CompositeJob& job, const RadiosityModel& model, std::vector<SurfaceGroup> exclude, const char* what,
                        StageProgress& progress) {
    progress.begin(std::string(what) + " solve");
    RadiositySolveOptions options;
    options.threshold = job.threshold;
    options.exclude = std::move(exclude);
    options.progress = [&progress](double fraction) { progress.report(fraction); };
    RadiositySolution solution = model.solve(options);
    if (!solution.report().converged) {
        std::ostringstream message;
        message << job.name << ": the " << what << " radiosity solve stopped at unshot share "
                << solution.report().unshot_share << " above radiosity.threshold " << job.threshold;
        warn(message.str());
    }
    return solution;
}

/// Chosen weights and floor albedo (the paper sets its weight by trial and error and asks for an
/// automatic method). The unoccluded floor's pixels obey π L = ρ (w_near E_near + w_distant
/// E_distant), E the floor irradiance of unit-weight solves (linear in the emitters, and on a flat
/// floor nearly free of the floor's own albedo); least squares over the floor pixels gives the
/// unknowns. ρ and both weights together are not separable (only their products are).
struct Calibration {
    double near_weight, distant_weight;
    dvec3 albedo;
};

Calibration calibrate(const CompositeJob& job, const PixelCamera& camera, const PreparedScene& scene,
                      StageProgress& progress) {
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
    Calibration result{job.near_weight.value_or(1.0), job.distant_weight.value_or(1.0), provisional};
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
    return result;
}

/// A small piece of a lamp's light part, for the highlights: a point, its front normal, and its
/// radiance times its area (L A, W/sr per channel).
struct EmitterSample {
    dvec3 position, normal, radiance_area;
};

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

/// The objects' diffuse radiance where a camera ray meets them: the solved radiosity over π, or
/// for a textured material its colour times the texture at the hit times the solved irradiance
/// over π. (The solve gave the surface its texture's mean colour, so the light it sends into the
/// scene is right on the whole; the texture varies it across the surface.)
class ObjectDiffuse {
public:
    ObjectDiffuse(const PreparedScene& scene, const RadiositySolution& solution)
        : solution_(solution), meshes_(scene.object_meshes), surface_mesh_(object_surface_meshes(solution.model())) {}

    dvec3 radiance(const PatchHit& hit) const {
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
        const dvec3 w = detail::barycentric(p, surface.positions[corner[0]], surface.positions[corner[1]], surface.positions[corner[2]]);
        const glm::dvec2 uv = w.x * mesh->uvs[corner[0]] + w.y * mesh->uvs[corner[1]] + w.z * mesh->uvs[corner[2]];
        return dvec3(mesh->material.diffuse) * sample_rgb(mesh->texture->image, uv) * solution_.irradiance_at(hit) /
               std::numbers::pi;
    }

private:
    const RadiositySolution& solution_;
    const std::vector<ObjectMesh>& meshes_;
    std::vector<int> surface_mesh_;
};

/// The objects' Blinn-Phong specular (the first paper's shading model, the second paper's future
/// work), lit by the lamps' light parts as area emitters and by the distant probe's lights, with
/// shadow rays through the radiosity model. The lobe is the GL renderer's (blinn_phong.hpp).
/// Light from the floor and other objects is not reflected specularly; the diffuse part stays
/// the solved radiosity.
class ObjectSpecular {
public:
    ObjectSpecular(const CompositeJob& job, const PreparedScene& scene, const RadiosityModel& model, double distant_weight)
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

    /// Is there anything to reflect?
    bool lit() const noexcept { return !lamps_.empty() || !sky_.empty(); }

    /// One light's unshadowed share of a highlight; a thread's scratch space holds them.
    struct Candidate {
        dvec3 value;      ///< Radiance (W/(m² sr)) it adds when nothing hides it.
        double weight;    ///< Its luminance.
        dvec3 direction;  ///< Towards the light.
        double distance;  ///< To a lamp sample; infinity for a probe light.
    };

    /// Specular radiance towards the camera where its ray (unit `direction`) meets an object;
    /// exactly 0 for a material without specular colour.
    dvec3 radiance(const PatchHit& hit, const dvec3& direction, std::vector<Candidate>& candidates) const {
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
            const dvec3 value = ks * (detail::blinn_phong_lobe(n, l, v, shininess) * n_dot_l) * irradiance;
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

private:
    struct SkyLight {
        dvec3 direction, irradiance;
    };

    /// Every object patch's shading normals at its corners: the mesh's vertex normals interpolated
    /// over the triangle the patch was cut from, turned to the patch's front (the side its
    /// winding gives); the patch normal where the mesh has none.
    void shading_normals() {
        const auto& patches = model_.patches();
        const auto& vertices = model_.vertices();
        corner_normals_.resize(patches.size());
        detail::parallel_for(std::int64_t(patches.size()), [&](std::int64_t begin, std::int64_t end) {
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
                    const dvec3 w = glm::max(detail::barycentric(vertices[patch.vertices[k]], surface.positions[triangle[0]],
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

    const RadiosityModel& model_;
    const std::vector<ObjectMesh>& meshes_;
    std::vector<int> surface_mesh_;  ///< For each model surface, its index in meshes_; -1: not an object.
    std::vector<EmitterSample> lamps_;
    std::vector<SkyLight> sky_;
    std::vector<std::array<dvec3, 3>> corner_normals_;
};

}  // namespace

CompositeResult composite(const CompositeJob& job, const CompositeProgress& progress_callback) {
    const int width = job.local.width(), height = job.local.height();
    if (job.local.empty() || job.local.channels() < 3) fail(job, "local_image", "expected an RGB image");
    if (job.image_size && (job.image_size->x != width || job.image_size->y != height)) {
        std::ostringstream problem;
        problem << "the camera is calibrated for " << job.image_size->x << "x" << job.image_size->y
                << " but the local image is " << width << "x" << height;
        fail(job, "camera.image_size", problem.str());
    }
    if (!(job.patch_size > 0.0)) fail(job, "radiosity.patch_size", "must be a positive number");
    if (!(job.floor.size.x > 0.0 && job.floor.size.y > 0.0)) fail(job, "floor.size", "must be positive");
    if (job.supersampling < 1 || job.supersampling > 16) fail(job, "supersampling", "must lie in 1..16");
    if (job.specular_probe_lights < 0 || (job.specular_probe_lights & (job.specular_probe_lights - 1)) != 0)
        fail(job, "specular.probe_lights", "median cut needs 0 or a power of two, got " + std::to_string(job.specular_probe_lights));
    if (job.specular_lamp_samples < 0) fail(job, "specular.lamp_samples", "must not be negative");

    const PixelCamera camera(job.camera, {width, height});
    const dvec3 probe_center =
        job.probe_position.value_or(dvec3(job.floor.center.x, job.floor.height, job.floor.center.y));
    const PreparedScene scene = prepare(job, camera, probe_center);

    CompositeResult result;
    result.lamp_rgb = scene.lamp_rgb;
    const bool calibrating = !job.floor.albedo || !job.near_weight || !job.distant_weight;
    // The stages: calibrate()'s one or two solves, the with- and without-objects solves, shading.
    const bool near_and_distant = !scene.lamp_lights.empty() && scene.hemisphere;
    StageProgress progress(progress_callback, (calibrating ? (near_and_distant ? 2 : 1) : 0) +
                                                  (scene.objects.empty() ? 1 : 2) + 1);
    const Calibration chosen = calibrating ? calibrate(job, camera, scene, progress)
                                           : Calibration{*job.near_weight, *job.distant_weight, *job.floor.albedo};
    result.near_weight = chosen.near_weight;
    result.distant_weight = chosen.distant_weight;
    result.floor_albedo = chosen.albedo;
    result.floor_albedo_estimated = !job.floor.albedo;

    // One model for both solves: the floor's patches are the same, so their ratio has no meshing noise.
    const RadiosityModel model(assemble(job, scene, chosen.albedo, chosen.near_weight, chosen.distant_weight, true),
                               job.patch_size);
    const std::vector<FloorPixel> floor = floor_pixels(job, camera, model);
    const RadiositySolution with = solve(job, model, {}, "with-objects", progress);
    // Without objects the two solves are one: reusing it keeps the composite the local image exactly.
    const RadiositySolution without =
        scene.objects.empty() ? with : solve(job, model, {SurfaceGroup::Object}, "without-objects", progress);
    result.with = with.report();
    result.without = without.report();

    result.composite = Image(width, height, 3);
    result.mask = Image(width, height, 1);
    result.e2_with = Image(width, height, 3);
    result.e2_without = Image(width, height, 3);
    result.object = Image(width, height, 3);

    // Outside the objects: E2 with and without at the floor point each pixel sees, interpolated
    // over the patch corners (no seams).
    Image ratio(width, height, 3);
    for (std::size_t i = 0; i < ratio.pixel_count() * 3; ++i) ratio.data()[i] = 1.0f;
    for (const FloorPixel& p : floor) {
        const dvec3 a = with.radiosity_at(p.hit), b = without.radiosity_at(p.hit);
        for (int c = 0; c < 3; ++c) {
            result.e2_with.pixel(p.x, p.y)[c] = float(a[c]);
            result.e2_without.pixel(p.x, p.y)[c] = float(b[c]);
            // A floor point no light reaches without the objects cannot be darkened by them either.
            ratio.pixel(p.x, p.y)[c] = b[c] > 0.0 ? float(a[c] / b[c]) : 1.0f;
        }
    }

    // Inside: supersampled rays give the mask's coverage and the objects' radiance, premultiplied:
    // diffuse B / π (Lambertian exitance to radiance; textured where the material is) plus the
    // specular highlights.
    progress.begin("shading");
    const int s = job.supersampling;
    const bool any_object = !scene.objects.empty();
    const bool shiny = std::any_of(scene.object_meshes.begin(), scene.object_meshes.end(), [](const ObjectMesh& m) {
        return m.material.specular.r > 0.0f || m.material.specular.g > 0.0f || m.material.specular.b > 0.0f;
    });
    const ObjectDiffuse diffuse(scene, with);
    std::optional<ObjectSpecular> specular;
    if (shiny) specular.emplace(job, scene, model, chosen.distant_weight);
    if (specular && !specular->lit()) specular.reset();
    auto shade_row = [&](int y, std::vector<ObjectSpecular::Candidate>& scratch) {
        for (int x = 0; x < width; ++x) {
            int covered = 0;
            dvec3 radiance(0.0);
            for (int j = 0; any_object && j < s; ++j)
                for (int i = 0; i < s; ++i) {
                    const dvec3 direction = camera.ray(x + (i + 0.5) / s, y + (j + 0.5) / s);
                    const auto hit = model.trace(camera.origin(), direction);
                    if (!hit || model.patches()[hit->patch].group != SurfaceGroup::Object) continue;
                    ++covered;
                    radiance += diffuse.radiance(*hit);
                    if (specular) radiance += specular->radiance(*hit, direction, scratch);
                }
            const float coverage = float(covered) / float(s * s);
            result.mask.pixel(x, y)[0] = coverage;
            const float* local = job.local.pixel(x, y);
            const float* r = ratio.pixel(x, y);
            float* out = result.composite.pixel(x, y);
            float* object = result.object.pixel(x, y);
            for (int c = 0; c < 3; ++c) {
                object[c] = float(radiance[c] / double(s * s));
                out[c] = object[c] + (1.0f - coverage) * local[c] * r[c];
            }
        }
    };
    // In batches of rows spread over the image (batch b: rows b, b + batches, ...), so every batch
    // costs about the same and progress is reported between them, on this thread.
    const int batches = std::min(height, 32);
    for (int b = 0; b < batches; ++b) {
        const int rows = (height - b + batches - 1) / batches;
        detail::parallel_for(rows, [&](std::int64_t begin, std::int64_t end) {
            std::vector<ObjectSpecular::Candidate> scratch;
            for (std::int64_t k = begin; k < end; ++k) shade_row(b + int(k) * batches, scratch);
        }, 1);
        progress.report(double(b + 1) / batches);
    }
    progress.finish();
    return result;
}

void write_composite_exr(const CompositeResult& result, const std::filesystem::path& path) {
    detail::write_layered_exr(path,
                              {{"composite", result.composite},
                               {"mask", result.mask},
                               {"e2_with", result.e2_with},
                               {"e2_without", result.e2_without},
                               {"object", result.object}},
                              "cannot write the composite EXR");
}

}  // namespace ibl
