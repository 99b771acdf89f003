// Near-light compositing: the second paper's step 3 on the radiosity of steps 1 and 2
// (ibl/radiosity.hpp), in the differential form of Debevec 1998 ("Rendering Synthetic Objects
// into Real Scenes", SIGGRAPH 98): the photograph is trusted wherever the object changes nothing,
// and elsewhere multiplied by the ratio of the computed light with and without the object, so
// errors in the modelled light cancel and only the object's effect remains.
#include "ibl/compositor.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <numbers>
#include <set>
#include <sstream>

#include <glm/geometric.hpp>
#include <glm/gtc/matrix_transform.hpp>

#include <OpenImageIO/imageio.h>

#include "ibl/color.hpp"
#include "ibl/error.hpp"
#include "ibl/log.hpp"
#include "parallel_for.hpp"

namespace ibl {

glm::dmat4 Placement::matrix() const {
    glm::dmat4 m = glm::translate(glm::dmat4(1.0), translation);
    m = glm::rotate(m, glm::radians(rotation_y_degrees), glm::dvec3(0.0, 1.0, 0.0));
    return glm::scale(m, glm::dvec3(scale));
}

namespace {

using glm::dvec3;

[[noreturn]] void fail(const CompositeJob& job, const std::string& field, const std::string& problem) {
    throw Error(job.name + ": " + field + ": " + problem);
}

std::string indexed(const char* list, std::size_t i) { return std::string(list) + "[" + std::to_string(i) + "]"; }

/// The local image's pinhole camera: rays through pixels and the pixel a point projects to.
class PixelCamera {
public:
    PixelCamera(const Camera& camera, int width, int height)
        : origin_(camera.position), width_(width), height_(height) {
        forward_ = glm::normalize(camera.target - camera.position);
        right_ = glm::normalize(glm::cross(forward_, camera.up));
        up_ = glm::cross(right_, forward_);
        tan_y_ = std::tan(glm::radians(camera.vertical_fov_degrees) * 0.5);
        tan_x_ = tan_y_ * double(width) / double(height);
    }

    const dvec3& origin() const noexcept { return origin_; }

    /// Unit direction through the continuous pixel position (x, y), row 0 at the top.
    dvec3 ray(double x, double y) const noexcept {
        const double sx = (2.0 * x / width_ - 1.0) * tan_x_, sy = (1.0 - 2.0 * y / height_) * tan_y_;
        return glm::normalize(forward_ + sx * right_ + sy * up_);
    }

    /// The continuous pixel position of a point in front of the camera.
    std::optional<glm::dvec2> project(const dvec3& p) const noexcept {
        const dvec3 d = p - origin_;
        const double depth = glm::dot(d, forward_);
        if (depth <= 0.0) return std::nullopt;
        const double sx = glm::dot(d, right_) / (depth * tan_x_), sy = glm::dot(d, up_) / (depth * tan_y_);
        return glm::dvec2((sx + 1.0) * 0.5 * width_, (1.0 - sy) * 0.5 * height_);
    }

private:
    dvec3 origin_, forward_, right_, up_;
    double tan_x_ = 1.0, tan_y_ = 1.0;
    int width_, height_;
};

dvec3 pixel_rgb(const Image& image, int x, int y) {
    const float* p = image.pixel(x, y);
    return {p[0], p[1], p[2]};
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
    const glm::vec3 diffuse =
        mesh.material >= 0 && std::size_t(mesh.material) < model.materials.size() ? model.materials[mesh.material].diffuse
                                                                                  : glm::vec3(0.5f);
    s.albedo = glm::clamp(dvec3(diffuse), 0.0, 0.95);
    return s;
}

bool named_in(const std::vector<std::string>& names, const std::string& name) {
    return std::find(names.begin(), names.end(), name) != names.end();
}

/// Is the mesh a lamp's light part: its material is named, or it or a node above it is?
bool is_light_part(const CompositeLamp& lamp, const Mesh& mesh) {
    if (mesh.material >= 0 && std::size_t(mesh.material) < lamp.model.materials.size() &&
        named_in(lamp.light_materials, lamp.model.materials[mesh.material].name))
        return true;
    if (named_in(lamp.light_objects, mesh.name)) return true;
    for (int n = mesh.node; n >= 0 && std::size_t(n) < lamp.model.nodes.size(); n = lamp.model.nodes[n].parent)
        if (named_in(lamp.light_objects, lamp.model.nodes[n].name)) return true;
    return false;
}

/// What the job's geometry turns into before weights and albedo are known: lamps split into
/// light and body surfaces, each light part with the local image's mean RGB where it projects.
struct PreparedScene {
    std::vector<RadiositySurface> objects;
    std::vector<RadiositySurface> lamp_bodies;
    std::vector<RadiositySurface> lamp_lights;  ///< emission = local RGB × π (radiance to exitance).
    std::optional<RadiositySurface> hemisphere;  ///< At distant weight 1.
};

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

/// The paper gives a light part E1 proportional to the lamp's RGB in the local image: here the
/// mean of the pixels its corners and triangle centres project to (occlusion by the lamp's own
/// shade is not tested; light parts are meant to be the parts the camera sees glow).
dvec3 sampled_light_rgb(const CompositeJob& job, const PixelCamera& camera, const RadiositySurface& light,
                        std::size_t& samples) {
    dvec3 sum(0.0);
    auto add = [&](const dvec3& p) {
        const auto pixel = camera.project(p);
        if (!pixel) return;
        const int x = int(std::floor(pixel->x)), y = int(std::floor(pixel->y));
        if (x < 0 || y < 0 || x >= job.local.width() || y >= job.local.height()) return;
        sum += pixel_rgb(job.local, x, y);
        ++samples;
    };
    for (const auto& p : light.positions) add(p);
    for (std::size_t t = 0; t + 2 < light.indices.size(); t += 3)
        add((light.positions[light.indices[t]] + light.positions[light.indices[t + 1]] +
             light.positions[light.indices[t + 2]]) / 3.0);
    return sum;
}

PreparedScene prepare(const CompositeJob& job, const PixelCamera& camera, const dvec3& probe_center) {
    PreparedScene scene;
    for (std::size_t i = 0; i < job.objects.size(); ++i) {
        const CompositeObject& object = job.objects[i];
        const glm::dmat4 to_world = object.placement.matrix();
        double lowest = std::numeric_limits<double>::infinity();
        for (const Mesh& mesh : object.model.meshes) {
            scene.objects.push_back(placed_surface(object.model, mesh, to_world, SurfaceGroup::Object));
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
    for (std::size_t i = 0; i < job.lamps.size(); ++i) {
        const CompositeLamp& lamp = job.lamps[i];
        check_lamp_names(job, i);
        const glm::dmat4 to_world = lamp.placement.matrix();
        std::vector<RadiositySurface> lights;
        for (const Mesh& mesh : lamp.model.meshes) {
            if (is_light_part(lamp, mesh))
                lights.push_back(placed_surface(lamp.model, mesh, to_world, SurfaceGroup::LampLight));
            else
                scene.lamp_bodies.push_back(placed_surface(lamp.model, mesh, to_world, SurfaceGroup::LampBody));
        }
        if (lights.empty())
            fail(job, indexed("lamps", i), lamp.source + " has no light part: name its glowing parts in light_materials or light_objects");
        dvec3 sum(0.0);
        std::size_t samples = 0;
        for (const auto& light : lights) sum += sampled_light_rgb(job, camera, light, samples);
        if (samples == 0) fail(job, indexed("lamps", i) + ".translation", "the light part of " + lamp.source + " projects outside the local image");
        const dvec3 emission = std::numbers::pi * sum / double(samples);
        for (auto& light : lights) {
            light.emission = emission;
            light.albedo = dvec3(0.0);  // What glows is taken from the photograph whole.
            scene.lamp_lights.push_back(std::move(light));
        }
    }
    if (job.distant) {
        DistantHemisphereOptions options;
        options.center = probe_center;
        options.subdivision = job.hemisphere_subdivision;
        scene.hemisphere = distant_hemisphere(*job.distant, options);
    }
    return scene;
}

/// The floor as a grid of patch-sized cells, front up; shared corners interpolate without seams.
RadiositySurface floor_surface(const CompositeFloor& floor, double patch_size, const dvec3& albedo) {
    RadiositySurface s;
    s.name = "floor";
    s.group = SurfaceGroup::Floor;
    s.albedo = albedo;
    s.subdivide = false;
    const int nx = std::max(1, int(std::ceil(floor.size.x / patch_size))), nz = std::max(1, int(std::ceil(floor.size.y / patch_size)));
    const double x0 = floor.center.x - 0.5 * floor.size.x, z0 = floor.center.y - 0.5 * floor.size.y;
    for (int j = 0; j <= nz; ++j)
        for (int i = 0; i <= nx; ++i)
            s.positions.push_back({x0 + floor.size.x * i / nx, floor.height, z0 + floor.size.y * j / nz});
    auto at = [&](int i, int j) { return std::uint32_t(j * (nx + 1) + i); };
    for (int j = 0; j < nz; ++j)
        for (int i = 0; i < nx; ++i) {
            // Corners in this order run counter-clockwise seen from above: normal +Y.
            s.indices.insert(s.indices.end(), {at(i, j), at(i, j + 1), at(i + 1, j)});
            s.indices.insert(s.indices.end(), {at(i + 1, j), at(i, j + 1), at(i + 1, j + 1)});
        }
    return s;
}

std::vector<RadiositySurface> assemble(const CompositeJob& job, const PreparedScene& scene, const dvec3& floor_albedo,
                                       double near_weight, double distant_weight, bool with_objects) {
    std::vector<RadiositySurface> surfaces{floor_surface(job.floor, job.patch_size, floor_albedo)};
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

RadiositySolution solve(const CompositeJob& job, const RadiosityModel& model, std::vector<SurfaceGroup> exclude, const char* what) {
    RadiositySolveOptions options;
    options.threshold = job.threshold;
    options.exclude = std::move(exclude);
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

Calibration calibrate(const CompositeJob& job, const PixelCamera& camera, const PreparedScene& scene) {
    const dvec3 provisional = job.floor.albedo.value_or(dvec3(0.5));
    const RadiosityModel model(assemble(job, scene, provisional, 1.0, 1.0, false), job.patch_size);
    const std::vector<FloorPixel> pixels = floor_pixels(job, camera, model);
    const RadiositySolution both = solve(job, model, {}, "calibration");
    const bool has_near = !scene.lamp_lights.empty(), has_distant = scene.hemisphere.has_value();
    std::optional<RadiositySolution> near_only;
    if (has_near && has_distant) near_only = solve(job, model, {SurfaceGroup::Hemisphere}, "calibration (near light)");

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

}  // namespace

CompositeResult composite(const CompositeJob& job) {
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

    const PixelCamera camera(job.camera, width, height);
    const dvec3 probe_center =
        job.probe_position.value_or(dvec3(job.floor.center.x, job.floor.height, job.floor.center.y));
    const PreparedScene scene = prepare(job, camera, probe_center);

    CompositeResult result;
    const bool calibrating = !job.floor.albedo || !job.near_weight || !job.distant_weight;
    const Calibration chosen = calibrating ? calibrate(job, camera, scene)
                                           : Calibration{*job.near_weight, *job.distant_weight, *job.floor.albedo};
    result.near_weight = chosen.near_weight;
    result.distant_weight = chosen.distant_weight;
    result.floor_albedo = chosen.albedo;
    result.floor_albedo_estimated = !job.floor.albedo;

    // One model for both solves: the floor's patches are the same, so their ratio has no meshing noise.
    const RadiosityModel model(assemble(job, scene, chosen.albedo, chosen.near_weight, chosen.distant_weight, true),
                               job.patch_size);
    const std::vector<FloorPixel> floor = floor_pixels(job, camera, model);
    const RadiositySolution with = solve(job, model, {}, "with-objects");
    // Without objects the two solves are one: reusing it keeps the composite the local image exactly.
    const RadiositySolution without = scene.objects.empty() ? with : solve(job, model, {SurfaceGroup::Object}, "without-objects");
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

    // Inside: supersampled rays give the mask's coverage and the objects' radiance B / π
    // (diffuse: Lambertian exitance to radiance), premultiplied.
    const int s = job.supersampling;
    const bool any_object = !scene.objects.empty();
    detail::parallel_for(height, [&](std::int64_t begin, std::int64_t end) {
        for (std::int64_t y = begin; y < end; ++y)
            for (int x = 0; x < width; ++x) {
                int covered = 0;
                dvec3 radiance(0.0);
                for (int j = 0; any_object && j < s; ++j)
                    for (int i = 0; i < s; ++i) {
                        const auto hit = model.trace(camera.origin(), camera.ray(x + (i + 0.5) / s, y + (j + 0.5) / s));
                        if (!hit || model.patches()[hit->patch].group != SurfaceGroup::Object) continue;
                        ++covered;
                        radiance += with.radiosity_at(*hit) / std::numbers::pi;
                    }
                const float coverage = float(covered) / float(s * s);
                result.mask.pixel(x, int(y))[0] = coverage;
                const float* local = job.local.pixel(x, int(y));
                const float* r = ratio.pixel(x, int(y));
                float* out = result.composite.pixel(x, int(y));
                float* object = result.object.pixel(x, int(y));
                for (int c = 0; c < 3; ++c) {
                    object[c] = float(radiance[c] / double(s * s));
                    out[c] = object[c] + (1.0f - coverage) * local[c] * r[c];
                }
            }
    }, 4);
    return result;
}

void write_composite_exr(const CompositeResult& result, const std::filesystem::path& path) {
    const Image* layers[] = {&result.composite, &result.mask, &result.e2_with, &result.e2_without, &result.object};
    const char* names[] = {"composite", "mask", "e2_with", "e2_without", "object"};
    const int width = result.composite.width(), height = result.composite.height();
    OIIO::ImageSpec spec(width, height, 13, OIIO::TypeDesc::FLOAT);
    spec.channelnames.clear();
    for (int l = 0; l < 5; ++l) {
        if (layers[l]->width() != width || layers[l]->height() != height)
            throw Error(path.string() + ": composite layer '" + names[l] + "' has another size");
        if (layers[l]->channels() == 1)
            spec.channelnames.push_back(std::string(names[l]) + ".Y");
        else
            for (const char* c : {".R", ".G", ".B"}) spec.channelnames.push_back(std::string(names[l]) + c);
    }
    spec.alpha_channel = -1;
    std::vector<float> pixels(std::size_t(width) * std::size_t(height) * 13);
    for (std::size_t i = 0, k = 0; i < std::size_t(width) * std::size_t(height); ++i)
        for (const Image* layer : layers)
            for (int c = 0; c < layer->channels(); ++c) pixels[k++] = layer->data()[i * std::size_t(layer->channels()) + c];
    auto output = OIIO::ImageOutput::create(path.string());
    if (!output || !output->open(path.string(), spec) || !output->write_image(OIIO::TypeDesc::FLOAT, pixels.data()) ||
        !output->close())
        throw Error(path.string() + ": cannot write the composite EXR: " + (output ? output->geterror() : OIIO::geterror()));
}

}  // namespace ibl
