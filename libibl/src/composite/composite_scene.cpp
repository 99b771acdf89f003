#include "composite_scene.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>
#include <optional>
#include <sstream>
#include <string>
#include <utility>

#include <glm/geometric.hpp>

#include "ibl/log.hpp"
#include "scene/diffuse_albedo.hpp"
#include "job_error.hpp"

namespace ibl::detail {

using glm::dvec3;

namespace {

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
    // A textured surface reflects its texture's mean colour (times the colour) on the whole.
    if (mesh.material >= 0 && std::size_t(mesh.material) < model.materials.size())
        diffuse = mean_diffuse(model, model.materials[mesh.material]);
    s.albedo = glm::clamp(diffuse, 0.0, 0.95);
    return s;
}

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

/// The local pixels a light part shows: those it covers in the photograph, in total, and among
/// them those where the camera sees the light part itself.
struct LightSamples {
    dvec3 visible_sum{0.0}, projected_sum{0.0};
    std::size_t visible = 0, projected = 0;
    void add(const dvec3& rgb, bool seen) {
        projected_sum += rgb;
        ++projected;
        if (seen) visible_sum += rgb, ++visible;
    }
};

/// The paper gives a light part E1 proportional to the lamp's RGB in the local image. Here that is
/// the mean of the pixels whose centres its triangles cover, counting only those where the camera
/// sees it: the first surface the pixel's ray meets is one of the lamp's light parts (surfaces
/// `own.begin` .. `own.end` of `lamps_seen`, which holds every lamp's meshes), not a shade or a
/// stand. The virtual objects are not in the photograph, so they hide nothing here.
void cover_light_rgb(const CompositeJob& job, const PixelCamera& camera, const RadiosityModel& lamps_seen,
                     const RadiositySurface& light, std::pair<std::uint32_t, std::uint32_t> own, LightSamples& samples) {
    for (std::size_t t = 0; t + 2 < light.indices.size(); t += 3) {
        std::optional<glm::dvec2> corner[3];
        for (int k = 0; k < 3; ++k) corner[k] = camera.project(light.positions[light.indices[t + std::size_t(k)]]);
        if (!corner[0] || !corner[1] || !corner[2]) continue;  // across the camera's plane: left to the points
        const glm::dvec2 a = *corner[0], b = *corner[1], c = *corner[2];
        const double area = (b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x);
        if (area == 0.0) continue;
        const int x0 = std::max(0, int(std::floor(std::min({a.x, b.x, c.x})))), x1 = std::min(job.local.width() - 1, int(std::floor(std::max({a.x, b.x, c.x}))));
        const int y0 = std::max(0, int(std::floor(std::min({a.y, b.y, c.y})))), y1 = std::min(job.local.height() - 1, int(std::floor(std::max({a.y, b.y, c.y}))));
        for (int y = y0; y <= y1; ++y)
            for (int x = x0; x <= x1; ++x) {
                // The pixel's centre inside the projected triangle: all three edge functions of
                // the triangle's own sign.
                const glm::dvec2 p(x + 0.5, y + 0.5);
                const auto edge = [&](const glm::dvec2& u, const glm::dvec2& v) { return ((v.x - u.x) * (p.y - u.y) - (v.y - u.y) * (p.x - u.x)) / area; };
                if (edge(a, b) < 0.0 || edge(b, c) < 0.0 || edge(c, a) < 0.0) continue;
                const auto hit = lamps_seen.trace(camera.origin(), camera.ray(p.x, p.y));
                const bool seen = hit && lamps_seen.patches()[hit->patch].surface >= own.first && lamps_seen.patches()[hit->patch].surface < own.second;
                samples.add(pixel_rgb(job.local, x, y), seen);
            }
    }
}

/// For a light part smaller than a pixel (no pixel centre inside it): the pixels its corners and
/// triangle centres project to, seen where the first thing a ray from the camera to the point
/// meets is the point itself.
void point_light_rgb(const CompositeJob& job, const PixelCamera& camera, const RadiosityModel& lamps_seen,
                     const RadiositySurface& light, LightSamples& samples) {
    auto add = [&](const dvec3& p) {
        const auto pixel = camera.project(p);
        if (!pixel) return;
        const int x = int(std::floor(pixel->x)), y = int(std::floor(pixel->y));
        if (x < 0 || y < 0 || x >= job.local.width() || y >= job.local.height()) return;
        const dvec3 to_point = p - camera.origin();
        const double distance = glm::length(to_point);
        const auto hit = lamps_seen.trace(camera.origin(), to_point);
        // The point's own triangle is met at its distance, to the single-precision BVH's rounding.
        samples.add(pixel_rgb(job.local, x, y), !hit || hit->distance >= distance * (1.0 - 1e-4));
    };
    for (const auto& p : light.positions) add(p);
    for (std::size_t t = 0; t + 2 < light.indices.size(); t += 3)
        add((light.positions[light.indices[t]] + light.positions[light.indices[t + 1]] +
             light.positions[light.indices[t + 2]]) / 3.0);
}

/// A lamp's light parts into the scene, sending radiance L from their fronts (exitance πL) and
/// reflecting nothing: what glows is taken whole, from the photograph or the job.
void emit(std::vector<RadiositySurface>& lights, const dvec3& radiance, PreparedScene& scene) {
    scene.lamp_rgb.push_back(radiance);
    for (auto& light : lights) {
        light.emission = std::numbers::pi * radiance;
        light.albedo = dvec3(0.0);
        scene.lamp_lights.push_back(std::move(light));
    }
}

/// Lamp i's light parts emitting what the job gives: its radiance L, or its power Φ as
/// L = Φ / (π A) over their area A (a Lambertian emitter's exitance πL over A).
void add_given_lamp(const CompositeJob& job, std::size_t i, std::vector<RadiositySurface>& lights, PreparedScene& scene) {
    const CompositeLamp& lamp = job.lamps[i];
    dvec3 radiance(0.0);
    if (lamp.radiance) {
        radiance = *lamp.radiance;
    } else {
        double area = 0.0;
        for (const auto& light : lights)
            for (std::size_t t = 0; t + 2 < light.indices.size(); t += 3) {
                const dvec3 a = light.positions[light.indices[t]], b = light.positions[light.indices[t + 1]],
                            c = light.positions[light.indices[t + 2]];
                area += 0.5 * glm::length(glm::cross(b - a, c - a));
            }
        if (!(area > 0.0)) fail(job, indexed("lamps", i) + ".power", "the light parts of " + lamp.source + " have no area to emit it from");
        radiance = *lamp.power / (std::numbers::pi * area);
    }
    emit(lights, radiance, scene);
}

/// The lamps' light and body surfaces, each light part's E1 from the local image or the job.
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
    std::vector<std::pair<std::uint32_t, std::uint32_t>> own;  // each lamp's light parts among `seen`
    for (const auto& parts : lights) {
        own.emplace_back(std::uint32_t(seen.size()), std::uint32_t(seen.size() + parts.size()));
        seen.insert(seen.end(), parts.begin(), parts.end());
    }
    for (auto& s : seen) s.subdivide = false;  // Visibility only: the triangles as they are.
    const RadiosityModel lamps_seen(std::move(seen), 1.0);
    for (std::size_t i = 0; i < job.lamps.size(); ++i) {
        const CompositeLamp& lamp = job.lamps[i];
        if (lamp.radiance || lamp.power) {
            add_given_lamp(job, i, lights[i], scene);
            continue;
        }
        LightSamples samples;
        for (const auto& light : lights[i]) cover_light_rgb(job, camera, lamps_seen, light, own[i], samples);
        if (samples.projected == 0)
            for (const auto& light : lights[i]) point_light_rgb(job, camera, lamps_seen, light, samples);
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
        emit(lights[i], rgb, scene);
    }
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

}  // namespace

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
        // A lamp near where the distant image was taken shows in it: those pixels are the job's
        // lamp, which emits and hides light itself, and are left out so its light counts once.
        std::vector<RadiositySurface> lamps = scene.lamp_bodies;
        lamps.insert(lamps.end(), scene.lamp_lights.begin(), scene.lamp_lights.end());
        for (auto& s : lamps) s.subdivide = false;  // visibility only
        std::optional<RadiosityModel> lamps_seen;
        // The lamp's pixels reach past its outline by the probe's look-ups (bilinear): a margin
        // of two pixels' angle round it is hidden too, and filled from the sky beyond.
        const double margin = 2.0 * std::sqrt(4.0 * std::numbers::pi / double(job.distant->width() * job.distant->height()));
        if (!lamps.empty()) {
            lamps_seen.emplace(std::move(lamps), 1.0);
            options.hidden = [&](const dvec3& d) {
                const dvec3 t = glm::normalize(glm::cross(d, std::abs(d.y) < 0.9 ? dvec3(0, 1, 0) : dvec3(1, 0, 0)));
                const dvec3 b = glm::cross(d, t);
                for (const dvec3& o : {dvec3(0.0), t, -t, b, -b, (t + b) * 0.7071, (t - b) * 0.7071, (b - t) * 0.7071, -(t + b) * 0.7071})
                    if (lamps_seen->trace(probe_center, glm::normalize(d + margin * o))) return true;
                return false;
            };
        }
        scene.hemisphere = distant_hemisphere(*job.distant, options);
    }
    return scene;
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

}  // namespace ibl::detail
