// Radiosity time to convergence for about 5 000, 20 000 and 80 000 patches: a 6 m room (floor and
// three walls, open above) with a box on the floor and a lamp over it, under the distant hemisphere
// of a sky probe (256 triangles); then with a tessellated sphere of 5 000 and 20 000 triangles
// instead of the box. Each by the hierarchical solver and by progressive refinement (the baseline,
// in the same run). Prints patches, shooting patches, steps (iterations), links, the share left
// and seconds, with and without the object (the two solves a composite needs). Prints figures;
// passes or fails nothing.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include <ibl/parallel.hpp>
#include <ibl/probe.hpp>
#include <ibl/radiosity.hpp>

#include "gradient_sky.hpp"
#include "test_shapes.hpp"

namespace {

using glm::dvec3;
using ibl::RadiositySurface;
using ibl::SurfaceGroup;

RadiositySurface quad(const char* name, SurfaceGroup group, const dvec3& o, const dvec3& u, const dvec3& v, double albedo) {
    RadiositySurface s;
    s.name = name, s.group = group, s.albedo = dvec3(albedo);
    s.positions = {o, o + u, o + u + v, o + v};
    s.indices = {0, 1, 2, 0, 2, 3};
    return s;
}

std::vector<RadiositySurface> room(const ibl::Probe& probe) {
    const double w = 6.0, h = 2.5;
    std::vector<RadiositySurface> s = {
        quad("floor", SurfaceGroup::Floor, dvec3(-3, 0, -3), dvec3(0, 0, w), dvec3(w, 0, 0), 0.5),
        quad("back wall", SurfaceGroup::Floor, dvec3(-3, 0, -3), dvec3(w, 0, 0), dvec3(0, h, 0), 0.6),
        quad("left wall", SurfaceGroup::Floor, dvec3(-3, 0, -3), dvec3(0, h, 0), dvec3(0, 0, w), 0.6),
        quad("right wall", SurfaceGroup::Floor, dvec3(3, 0, -3), dvec3(0, 0, w), dvec3(0, h, 0), 0.6),
        quad("lamp light", SurfaceGroup::LampLight, dvec3(-1.6, 1.8, -0.2), dvec3(0.4, 0, 0), dvec3(0, 0, 0.4), 0.0),
        quad("lamp shade", SurfaceGroup::LampBody, dvec3(-1.6, 1.81, -0.2), dvec3(0, 0, 0.4), dvec3(0.4, 0, 0), 0.3),
    };
    s[4].emission = dvec3(300.0, 280.0, 240.0);
    // A 0.6 m box at the centre, faces out.
    const dvec3 lo(-0.3, 0, -0.3), x(0.6, 0, 0), y(0, 0.6, 0), z(0, 0, 0.6);
    s.push_back(quad("box bottom", SurfaceGroup::Object, lo, x, z, 0.5));
    s.push_back(quad("box top", SurfaceGroup::Object, lo + y, z, x, 0.5));
    s.push_back(quad("box back", SurfaceGroup::Object, lo, y, x, 0.5));
    s.push_back(quad("box front", SurfaceGroup::Object, lo + z, x, y, 0.5));
    s.push_back(quad("box left", SurfaceGroup::Object, lo, z, y, 0.5));
    s.push_back(quad("box right", SurfaceGroup::Object, lo + x, y, z, 0.5));
    ibl::DistantHemisphereOptions hemisphere;
    hemisphere.subdivision = 3;
    s.push_back(ibl::distant_hemisphere(probe, hemisphere));
    return s;
}

/// A latitude-longitude sphere of about `triangles` triangles (test_shapes.hpp), 0.4 m in radius,
/// standing on the floor: a tessellated part.
RadiositySurface sphere(int triangles) {
    const int rings = int(std::lround(std::sqrt(triangles / 4.0)));
    const ibl::Mesh mesh = ibl::test::sphere(glm::vec3(0.0f, 0.4f, 0.0f), 0.4f, 2 * rings, rings);
    RadiositySurface s;
    s.name = "sphere", s.group = SurfaceGroup::Object, s.albedo = dvec3(0.5);
    for (const glm::vec3& p : mesh.positions) s.positions.push_back(dvec3(p));
    s.indices = mesh.indices;
    return s;
}

void report(const char* what, const ibl::RadiositySolution& s) {
    const ibl::RadiosityReport& r = s.report();
    std::printf("    %-8s %7zu patches %6zu shooters %6d steps %8zu links  unshot %.2e%s  %7.2f s\n", what, r.patches,
                r.shooters, r.steps, r.links, r.unshot_share, r.converged ? "" : " (not converged)", r.seconds);
}

}  // namespace

int main() {
    std::setvbuf(stdout, nullptr, _IOLBF, 0);  // Figures appear as each solve ends.
    ibl::set_thread_count(0);
    std::printf("radiosity, %d threads, threshold 1e-3\n", ibl::thread_count());
    const ibl::Probe probe = ibl::bench::gradient_sky();
    const auto surfaces = room(probe);
    // Patch sizes for about 5k, 20k and 80k patches (≈ 405 m² / s² over the room's quads; meshing
    // rounds each triangle's split up to whole shooting patches).
    const std::pair<ibl::RadiosityMethod, const char*> methods[] = {
        {ibl::RadiosityMethod::Hierarchical, "hierarchical"},
        {ibl::RadiosityMethod::ProgressiveRefinement, "progressive refinement (baseline)"}};
    for (const double patch_size : {0.3, 0.15, 0.075}) {
        const ibl::RadiosityModel model(surfaces, patch_size);
        std::printf("  patch size %.3f m: %zu patches\n", patch_size, model.patches().size());
        for (const auto& [method, name] : methods) {
            std::printf("   %s\n", name);
            ibl::RadiositySolveOptions options;
            options.method = method;
            report("with", model.solve(options));
            options.exclude = {SurfaceGroup::Object};
            report("without", model.solve(options));
        }
    }
    // A tessellated part (a sphere of 0.4 m radius standing on the floor) instead of the box:
    // the solve's growth with the object's triangles. Progressive refinement only at 5 000: at
    // 20 000 one solve takes over five minutes (docs/radiosity.md); 80 000 would want more memory
    // for the hierarchical solver's links than this machine has.
    for (const int triangles : {5000, 20000}) {
        std::vector<RadiositySurface> scene = room(probe);
        scene.erase(scene.begin() + 6, scene.begin() + 12);  // the box's six faces
        scene.insert(scene.begin() + 6, sphere(triangles));
        const ibl::RadiosityModel model(scene, 0.15);
        std::printf("  sphere of %zu triangles, patch size 0.15 m: %zu patches\n", scene[6].indices.size() / 3,
                    model.patches().size());
        for (const auto& [method, name] : methods) {
            if (method == ibl::RadiosityMethod::ProgressiveRefinement && triangles > 5000) continue;
            std::printf("   %s\n", name);
            ibl::RadiositySolveOptions options;
            options.method = method;
            report("with", model.solve(options));
        }
    }
}
