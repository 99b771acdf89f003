// Frame times of the GLSL renderer (first paper's table: plain OpenGL against IBL with 49 lights,
// 4x). Prints the first frame (which draws the shadow maps) and the median over several frames
// from moved cameras (which reuse them) at 1280x720 for plain (one light, no shadows), for the
// defaults (256 median-cut lights in 32 groups, all shadowed) and 64 and 1024 lights in groups,
// for the first paper's shading (each light alone, 49 brightest), the ratio IBL/plain, and how
// the time grows with faces and pixels. Lights come from a real probe (blender-data's
// sunrise.exr); the scene is the built-in demo cloister from its default camera, and for the faces
// series a generated courtyard of columns and spheres cut ever finer.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <numbers>
#include <string>
#include <vector>

#include "ibl/demo_scene.hpp"
#include "ibl/error.hpp"
#include "ibl/gl_context.hpp"
#include "ibl/light_extraction.hpp"
#include "ibl/renderer.hpp"
#include "test_shapes.hpp"

namespace {

using ibl::test::sphere;  // 2 * segments * rings triangles

using std::numbers::pi;

/// A column: a sphere stretched to a spindle of the given radius and height (normals by the
/// inverse scale), so one primitive makes the whole scene and `segments` cuts every curve.
ibl::Mesh column(const glm::vec3& base, float radius, float height, int segments, int material) {
    ibl::Mesh m = sphere({0, 0, 0}, 1.0f, segments, segments / 2, material);
    for (std::size_t i = 0; i < m.positions.size(); ++i) {
        glm::vec3& p = m.positions[i];
        p = base + glm::vec3(p.x * radius, (p.y + 1.0f) * 0.5f * height, p.z * radius);
        glm::vec3& n = m.normals[i];
        n = glm::normalize(glm::vec3(n.x / radius, n.y / (0.5f * height), n.z / radius));
    }
    return m;
}

ibl::Mesh ground(float half, int material) {
    ibl::Mesh m;
    m.name = "ground";
    m.positions = {{-half, 0, -half}, {-half, 0, half}, {half, 0, half}, {half, 0, -half}};
    m.normals.assign(4, glm::vec3(0, 1, 0));
    m.uvs = {{0, 0}, {0, half}, {half, half}, {half, 0}};
    m.indices = {0, 1, 2, 0, 2, 3};
    m.material = material;
    return m;
}

/// A courtyard: a ground plane ringed by 24 columns, with spheres on the ground; `segments` sets
/// how finely the curved parts are cut (faces grow with its square).
ibl::Scene courtyard(int segments) {
    ibl::Scene s;
    s.name = "generated courtyard";
    ibl::Material stone;
    stone.name = "stone";
    stone.diffuse = {0.6f, 0.55f, 0.5f};
    stone.specular = glm::vec3(0.04f);
    stone.shininess = 16.0f;
    ibl::Material polished = stone;
    polished.name = "polished";
    polished.diffuse = {0.3f, 0.35f, 0.5f};
    polished.specular = glm::vec3(0.3f);
    polished.shininess = 200.0f;
    s.materials = {stone, polished};
    s.meshes.push_back(ground(12.0f, 0));
    for (int side = 0; side < 4; ++side)
        for (int k = 0; k < 6; ++k) {
            const float t = -7.5f + 3.0f * float(k);
            const glm::vec3 base = side == 0 ? glm::vec3(t, 0, -8) : side == 1 ? glm::vec3(8, 0, t) : side == 2 ? glm::vec3(-t, 0, 8) : glm::vec3(-8, 0, -t);
            s.meshes.push_back(column(base, 0.35f, 4.0f, segments, 0));
        }
    for (int k = 0; k < 5; ++k)
        s.meshes.push_back(sphere({-4.0f + 2.0f * float(k), 0.8f, 0.0f}, 0.8f, segments, segments / 2, 1));
    return s;
}

struct Timing {
    double first_ms;   ///< First frame: uploads the light buffer and draws the shadow maps.
    double median_ms;  ///< Later frames: shadow maps reused (camera-only change).
};

/// The camera turned about the vertical through its target by `degrees`: an orbiting user.
ibl::Camera orbited(const ibl::Camera& camera, double degrees) {
    const double a = degrees * pi / 180.0;
    const glm::dvec3 d = camera.position - camera.target;
    ibl::Camera moved = camera;
    moved.position = camera.target + glm::dvec3(d.x * std::cos(a) + d.z * std::sin(a), d.y, -d.x * std::sin(a) + d.z * std::cos(a));
    return moved;
}

Timing time_frames(ibl::Renderer& renderer, const ibl::Camera& camera, int frames) {
    using clock = std::chrono::steady_clock;
    const auto ms = [](clock::duration d) { return std::chrono::duration<double, std::milli>(d).count(); };
    auto t0 = clock::now();
    renderer.render(camera);
    const double first = ms(clock::now() - t0);
    std::vector<double> times;
    for (int i = 0; i < frames; ++i) {
        const ibl::Camera moved = orbited(camera, 5.0 * (i + 1));
        t0 = clock::now();
        renderer.render(moved);
        times.push_back(ms(clock::now() - t0));
    }
    std::sort(times.begin(), times.end());
    return {first, times[times.size() / 2]};
}

ibl::LightRig rig_for(const ibl::Probe& probe, ibl::LightMethod method, int count, const ibl::Bounds& bounds) {
    ibl::ExtractionOptions options;
    options.method = method;
    options.count = count;
    return ibl::place_lights(ibl::extract_lights(probe, options), bounds);
}

}  // namespace

int main(int argc, char** argv) try {
    std::setvbuf(stdout, nullptr, _IOLBF, 0);  // each figure as soon as it is measured
    const int frames = argc > 1 ? std::max(1, std::atoi(argv[1])) : 5;
    const std::filesystem::path probe_path = "/usr/share/blender/datafiles/studiolights/world/sunrise.exr";
    const auto context = ibl::HeadlessGLContext::create();
    std::printf("GL: %s\n", context->description().c_str());
    const ibl::Probe probe = ibl::Probe::load(probe_path);

    const ibl::Scene scene = ibl::make_demo_scene();
    const ibl::Bounds bounds = scene.bounds();
    const ibl::Camera camera = ibl::default_camera(scene);
    std::printf("scene: %s, %zu triangles, %zu meshes; median of %d frames after a first one\n\n", scene.name.c_str(),
                scene.triangle_count(), scene.meshes.size(), frames);

    ibl::RenderOptions options;  // 1280x720, 4x MSAA, 32 light groups all shadowed, 2048² maps
    ibl::Renderer renderer(options);
    renderer.set_scene(scene);

    // Plain OpenGL: one light (the probe's brightest), no shadows.
    ibl::RenderOptions plain_options = options;
    plain_options.shadowed_lights = 0;
    renderer.set_options(plain_options);
    renderer.set_lights(rig_for(probe, ibl::LightMethod::Brightest, 1, bounds));
    const Timing plain = time_frames(renderer, camera, frames);
    std::printf("%-34s %10s %12s %8s\n", "1280x720", "first ms", "median ms", "x plain");
    std::printf("%-34s %10.1f %12.1f %8.2f\n", "plain: 1 light, no shadows", plain.first_ms, plain.median_ms, 1.0);

    struct Set {
        ibl::LightMethod method;
        int count, groups;
    };
    const int groups = options.light_groups;
    const Set sets[] = {{ibl::LightMethod::MedianCut, 256, groups},   // the defaults
                        {ibl::LightMethod::MedianCut, 64, groups},
                        {ibl::LightMethod::MedianCut, 1024, groups},
                        {ibl::LightMethod::Brightest, 49, 0},         // the first paper: each light alone
                        {ibl::LightMethod::MedianCut, 64, 0}};
    for (const Set& set : sets) {
        ibl::RenderOptions o = options;
        o.light_groups = set.groups;
        renderer.set_options(o);
        renderer.set_lights(rig_for(probe, set.method, set.count, bounds));
        const Timing t = time_frames(renderer, camera, frames);
        const std::string label = "IBL: " + std::to_string(set.count) + " " + std::string(ibl::method_name(set.method)) +
                                  ", " + std::to_string(renderer.report().light_groups) + " groups";
        std::printf("%-34s %10.1f %12.1f %8.2f\n", label.c_str(), t.first_ms, t.median_ms, t.median_ms / plain.median_ms);
    }
    renderer.set_options(options);

    // Faces: the generated courtyard cut ever finer, 256 lights in the default groups.
    std::printf("\n%-34s %10s %12s\n", "faces (256 lights, defaults)", "first ms", "median ms");
    for (int segments : {16, 32, 64, 128}) {
        const ibl::Scene s = courtyard(segments);
        ibl::Renderer r(options);
        r.set_scene(s);
        r.set_lights(rig_for(probe, ibl::LightMethod::MedianCut, 256, s.bounds()));
        const Timing t = time_frames(r, ibl::Camera::framing(s.bounds()), frames);
        const std::string label = std::to_string(s.triangle_count()) + " triangles";
        std::printf("%-34s %10.1f %12.1f\n", label.c_str(), t.first_ms, t.median_ms);
    }

    // Pixels: the same scene and 256 lights at growing sizes.
    std::printf("\n%-34s %10s %12s %12s\n", "pixels (256 lights, defaults)", "first ms", "median ms", "ns / pixel");
    renderer.set_lights(rig_for(probe, ibl::LightMethod::MedianCut, 256, bounds));
    for (auto [w, h] : {std::pair{320, 180}, {640, 360}, {1280, 720}, {1920, 1080}}) {
        ibl::RenderOptions o = options;
        o.width = w;
        o.height = h;
        renderer.set_options(o);
        const Timing t = time_frames(renderer, camera, frames);
        const std::string label = std::to_string(w) + "x" + std::to_string(h);
        std::printf("%-34s %10.1f %12.1f %12.1f\n", label.c_str(), t.first_ms, t.median_ms, t.median_ms * 1e6 / (double(w) * h));
    }
    return 0;
} catch (const ibl::Error& e) {
    std::fprintf(stderr, "bench_renderer: %s\n", e.what());
    return 1;
}
