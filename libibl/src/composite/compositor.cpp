// Near-light compositing: the second paper's step 3 on the radiosity of steps 1 and 2
// (ibl/radiosity.hpp), in the differential form of Debevec 1998 ("Rendering Synthetic Objects
// into Real Scenes", SIGGRAPH 98): the photograph is trusted wherever the object changes nothing,
// and elsewhere multiplied by the ratio of the computed light with and without the object, so
// errors in the modelled light cancel and only the object's effect remains.
#include "ibl/compositor.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <sstream>

#include "composite_scene.hpp"
#include "composite_solve.hpp"
#include "core/image_file_output.hpp"
#include "core/parallel_for.hpp"
#include "floor_fit.hpp"
#include "ibl/log.hpp"
#include "job_error.hpp"
#include "object_shading.hpp"
#include "pixel_camera.hpp"

namespace ibl {

using detail::FloorFit;
using detail::FloorPixel;
using detail::ObjectDiffuse;
using detail::ObjectMesh;
using detail::ObjectSpecular;
using detail::PixelCamera;
using detail::PreparedScene;
using detail::StageProgress;
using detail::fail;
using glm::dvec3;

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
    const PreparedScene scene = detail::prepare(job, camera, probe_center);

    CompositeResult result;
    result.lamp_rgb = scene.lamp_rgb;
    if (job.distant) result.distant_position = probe_center;
    if (job.distant && !job.probe_position && !scene.objects.empty()) {
        // The distant image stands for the light where the objects are; taken to be from the
        // floor's centre when the job does not say, it may be far from them without a word.
        dvec3 lo(std::numeric_limits<double>::max()), hi(-std::numeric_limits<double>::max());
        for (const auto& object : scene.objects)
            for (const dvec3& p : object.positions) lo = glm::min(lo, p), hi = glm::max(hi, p);
        const double dx = std::max({lo.x - probe_center.x, probe_center.x - hi.x, 0.0});
        const double dz = std::max({lo.z - probe_center.z, probe_center.z - hi.z, 0.0});
        if (std::hypot(dx, dz) > 0.5) {
            std::ostringstream message;
            message << job.name << ": distant.position is not given, so the distant image is taken to be from the floor's centre ("
                    << probe_center.x << ", " << probe_center.y << ", " << probe_center.z << "), " << std::hypot(dx, dz)
                    << " m from the objects; give where it was taken";
            warn(message.str());
        }
    }
    const bool calibrating = !job.floor.albedo || !job.near_weight || !job.distant_weight;
    // The stages: fit_floor()'s one or two solves, the with- and without-objects solves, shading.
    const bool near_and_distant = !scene.lamp_lights.empty() && scene.hemisphere;
    StageProgress progress(progress_callback, (calibrating ? (near_and_distant ? 2 : 1) : 0) +
                                                  (scene.objects.empty() ? 1 : 2) + 1);
    const FloorFit chosen = calibrating ? detail::fit_floor(job, camera, scene, progress)
                                        : FloorFit{*job.near_weight, *job.distant_weight, *job.floor.albedo};
    result.near_weight = chosen.near_weight;
    result.distant_weight = chosen.distant_weight;
    result.floor_albedo = chosen.albedo;
    result.floor_albedo_estimated = !job.floor.albedo;
    result.fit_residual = chosen.residual;

    // One model for both solves: the floor's patches are the same, so their ratio has no meshing noise.
    const RadiosityModel model(detail::assemble(job, scene, chosen.albedo, chosen.near_weight, chosen.distant_weight, true),
                               job.patch_size);
    const std::vector<FloorPixel> floor = detail::floor_pixels(job, camera, model);
    const RadiositySolution with = detail::solve(job, model, {}, "with-objects", progress);
    // Without objects the two solves are one: reusing it keeps the composite the local image exactly.
    const RadiositySolution without =
        scene.objects.empty() ? with : detail::solve(job, model, {SurfaceGroup::Object}, "without-objects", progress);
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
