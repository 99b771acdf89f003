// A whole composite at 1280x720: a 4 m floor seen from a standing camera, a box and a shiny sphere
// (2 304 triangles) on it, a lamp with a shade beside them and a sky probe above. The photograph
// is the empty scene's floor as the solve sees it, so "auto" has a true answer (near weight 20,
// albedo 0.5). Prints each stage's seconds (from the progress callback) and the total, with fixed
// weights and with "auto" ones (which adds the calibration solves), at two patch sizes, and with
// fixed weights without the refinement after the solves as the baseline. Prints figures; passes or
// fails nothing.
#include <chrono>
#include <cstdio>
#include <numbers>
#include <string>
#include <vector>

#include <ibl/compositor.hpp>
#include <ibl/parallel.hpp>

#include "gradient_sky.hpp"
#include "test_shapes.hpp"

namespace {

using glm::dvec3;

/// The scene without its objects at near weight 20 and floor albedo 0.5; `photograph`: the local
/// image (else a grey stand-in).
ibl::CompositeJob empty_job(double patch_size, const ibl::Image* photograph) {
    ibl::CompositeJob job;
    job.name = "bench";
    if (photograph) {
        job.local = *photograph;
    } else {
        job.local = ibl::Image(1280, 720, 3);
        for (std::size_t i = 0; i < job.local.pixel_count() * 3; ++i) job.local.data()[i] = 0.3f;
    }
    job.camera.position = dvec3(0.0, 1.6, 3.2);
    job.camera.target = dvec3(0.0, 0.3, 0.0);
    job.camera.vertical_fov_degrees = 50.0;
    job.floor.size = glm::dvec2(4.0);
    job.patch_size = patch_size;
    job.distant = ibl::bench::gradient_sky();
    ibl::CompositeLamp lamp;
    lamp.source = "lamp";
    lamp.model = ibl::test::lamp_model();
    lamp.placement.translation = dvec3(-1.2, 0.0, -0.4);
    lamp.light_materials = {"bulb"};
    job.lamps.push_back(std::move(lamp));
    job.near_weight = 20.0;
    job.floor.albedo = dvec3(0.5);
    return job;
}

/// The "photograph": the empty scene's floor as the solve sees it (radiance B / π), grey elsewhere.
ibl::Image photograph(double patch_size) {
    const ibl::CompositeResult empty = ibl::composite(empty_job(patch_size, nullptr));
    ibl::Image image = empty.e2_with;
    for (std::size_t i = 0; i < image.pixel_count() * 3; ++i)
        image.data()[i] = image.data()[i] > 0.0f ? image.data()[i] / float(std::numbers::pi) : 0.3f;
    return image;
}

/// The whole job: the photograph, a box and a shiny sphere; weights and albedo given or "auto".
ibl::CompositeJob job(double patch_size, const ibl::Image& photo, bool automatic) {
    ibl::CompositeJob job = empty_job(patch_size, &photo);
    if (automatic) {
        job.near_weight.reset();
        job.floor.albedo.reset();
    }
    job.objects.push_back({"box", ibl::test::box_model(0.25), {dvec3(0.3, 0.0, 0.0), 30.0, 1.0}});
    ibl::Scene sphere;
    sphere.materials.push_back({});
    sphere.materials[0].diffuse = glm::vec3(0.6f, 0.1f, 0.1f);
    sphere.materials[0].specular = glm::vec3(0.5f);
    sphere.materials[0].shininess = 80.0f;
    sphere.meshes.push_back(ibl::test::sphere(glm::vec3(0.0f, 0.2f, 0.0f), 0.2f, 48, 24));
    job.objects.push_back({"sphere", std::move(sphere), {dvec3(-0.4, 0.0, 0.5), 0.0, 1.0}});
    return job;
}

void run(double patch_size, const ibl::Image& photo, bool automatic, int refine_levels = ibl::CompositeJob().refine_levels) {
    ibl::CompositeJob j = job(patch_size, photo, automatic);
    j.refine_levels = refine_levels;
    using clock = std::chrono::steady_clock;
    std::vector<std::pair<std::string, double>> stages;
    auto stage_start = clock::now();
    std::string current;
    auto progress = [&](const std::string& stage, double) {
        if (stage == current) return;
        const auto now = clock::now();
        if (!current.empty()) stages.push_back({current, std::chrono::duration<double>(now - stage_start).count()});
        current = stage, stage_start = now;
    };
    const auto start = clock::now();
    const ibl::CompositeResult r = ibl::composite(j, progress);
    const double total = std::chrono::duration<double>(clock::now() - start).count();
    std::printf("  patch size %.3f m, weights %s, refine levels %d: %.2f s total (%zu patches, %zu shooters, %d + %d steps, "
                "%zu + %zu refined)",
                patch_size, automatic ? "auto " : "fixed", refine_levels, total, r.with.patches, r.with.shooters, r.with.steps,
                r.without.steps, r.with.refined_patches, r.without.refined_patches);
    if (automatic) std::printf(", found near weight %.2f, albedo %.3f", r.near_weight, r.floor_albedo.y);
    std::printf("\n");
    progress("done", 1.0);
    for (const auto& [name, seconds] : stages) std::printf("    %-28s %6.2f s\n", name.c_str(), seconds);
}

}  // namespace

int main() {
    std::setvbuf(stdout, nullptr, _IOLBF, 0);
    ibl::set_thread_count(0);
    std::printf("composite at 1280x720, %d threads, supersampling 3x3, threshold 1e-4\n", ibl::thread_count());
    for (const double patch_size : {0.1, 0.05}) {
        const ibl::Image photo = photograph(patch_size);
        run(patch_size, photo, false, 0);  // the baseline: no refinement
        for (const bool automatic : {false, true}) run(patch_size, photo, automatic);
    }
}
