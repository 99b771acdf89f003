// How well the renderer's shadows occlude a probe's light, against a closed form (issue 10): a
// sphere of radius R resting on a ground plane under a uniform probe of radiance L. A ground point
// at distance d from the contact point sees the sphere, wholly above its plane, with the view
// factor F = (R / D)² cos θ = R³ / (d² + R²)^(3/2) (Howell, "A Catalog of Radiation Heat Transfer
// Configuration Factors": differential element to a sphere), so its irradiance is πL (1 − F) and
// its radiance ρ L (1 − F) for albedo ρ. The ground is rendered from straight above, with and
// without the sphere, and compared at every pixel with 1.05 R < d < 4 R. Prints, for the default
// (64 median-cut lights, 16 shadowed) and for more lights all shadowed: the mean and largest
// relative error of the ground's radiance against ρ L (1 − F) (the lights' discretisation of the
// sky and the shadows together), the mean error of the occluded share 1 − with/without against F
// (the shadows alone), the share of the sphere's occlusion that leaks through, and the frame time.
// Figures, not a pass or fail.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <vector>

#include "ibl/error.hpp"
#include "ibl/gl_context.hpp"
#include "ibl/light_extraction.hpp"
#include "ibl/renderer.hpp"
#include "test_shapes.hpp"

namespace {

using std::numbers::pi;

constexpr double radius = 1.0, albedo = 0.5, sky = 1.0;
constexpr int image_size = 512;
constexpr double view_half = 4.5 * radius;  // the camera sees ground up to this far from the contact

ibl::Scene sphere_on_ground(bool with_sphere) {
    ibl::Scene scene;
    scene.name = "sphere on a plane";
    ibl::Material grey;
    grey.name = "grey";
    grey.diffuse = glm::vec3(float(albedo));
    grey.specular = glm::vec3(0.0f);
    scene.materials = {grey};
    ibl::Mesh ground;
    ground.name = "ground";
    ibl::test::add_quad(ground, {0, 0, 0}, {40, 0, 0}, {0, 0, 40}, {0, 1, 0});
    scene.meshes = {ground};
    if (with_sphere) scene.meshes.push_back(ibl::test::sphere({0, float(radius), 0}, float(radius), 128, 64));
    return scene;
}

struct Errors {
    double mean_relative = 0.0, max_relative = 0.0;  ///< Of the radiance, against ρ L (1 − F)
    double occlusion_error = 0.0;  ///< Mean |(1 − with / without) − F|
    double leaked = 0.0;           ///< Σ (F − occluded) / Σ F: the share of the occlusion that is missing
};

/// Compares the ground's pixels with the closed form, from a camera straight above the contact.
Errors ground_errors(const ibl::Image& with, const ibl::Image& without, double fov_degrees, double height) {
    Errors e;
    double missing = 0.0, occlusion = 0.0;
    int n = 0;
    const double tan_half = std::tan(fov_degrees * pi / 360.0);
    for (int y = 0; y < with.height(); ++y)
        for (int x = 0; x < with.width(); ++x) {
            // Screen right is +X, screen up is -Z (the camera's up); the pixel's ray meets y = 0 here.
            const double sx = (2.0 * (x + 0.5) / with.width() - 1.0) * tan_half;
            const double sy = (1.0 - 2.0 * (y + 0.5) / with.height()) * tan_half;
            const double d = std::hypot(sx * height, sy * height);
            if (d < 1.05 * radius || d > 4.0 * radius) continue;
            const double f = std::pow(radius, 3) / std::pow(d * d + radius * radius, 1.5);
            const double expected = albedo * sky * (1.0 - f);
            const double got = with.pixel(x, y)[1], open = without.pixel(x, y)[1];
            e.mean_relative += std::abs(got - expected) / expected;
            e.max_relative = std::max(e.max_relative, std::abs(got - expected) / expected);
            const double occluded = 1.0 - got / open;
            e.occlusion_error += std::abs(occluded - f);
            missing += f - occluded;
            occlusion += f;
            ++n;
        }
    e.mean_relative /= std::max(n, 1);
    e.occlusion_error /= std::max(n, 1);
    e.leaked = missing / occlusion;
    return e;
}

}  // namespace

int main() {
    try {
        const auto context = ibl::HeadlessGLContext::create();
        std::printf("sphere (R = %.1f m) on a plane under a uniform probe (L = %.1f), albedo %.1f; %s\n", radius, sky,
                    albedo, context->description().c_str());
        std::printf("ground at 1.05 R < d < 4 R against rho L (1 - F), F = R^3 / (d^2 + R^2)^1.5\n\n");
        ibl::Image white(256, 128, 3);
        for (std::size_t i = 0; i < white.pixel_count() * 3; ++i) white.data()[i] = float(sky);
        const ibl::Probe probe(white, ibl::ProbeLayout::LatLong, 0.0, "uniform");
        const ibl::Scene scene = sphere_on_ground(true), open_ground = sphere_on_ground(false);

        const double fov = 60.0, height = view_half / std::tan(fov * pi / 360.0);
        ibl::Camera camera;
        camera.position = {0, height, 0};
        camera.target = {0, 0, 0};
        camera.up = {0, 0, -1};
        camera.vertical_fov_degrees = fov;

        std::printf("%-32s %9s %9s %15s %8s %10s\n", "lights", "mean err", "max err", "occlusion err", "leaked",
                    "frame (s)");
        // Groups: the defaults (32) for 64 to 1024 lights, and each light on its own (0, the
        // first paper's shading) with its own shadow map.
        struct Row {
            int lights, groups;
        };
        for (const Row row : {Row{64, 32}, Row{256, 32}, Row{1024, 32}, Row{64, 0}, Row{256, 0}}) {
            ibl::ExtractionOptions extraction;
            extraction.count = row.lights;
            const ibl::LightRig rig = ibl::place_lights(ibl::extract_lights(probe, extraction), scene.bounds());
            ibl::RenderOptions options;
            options.width = options.height = image_size;
            options.light_groups = row.groups;
            ibl::Renderer renderer(options);
            renderer.set_lights(rig);
            renderer.set_scene(open_ground);
            const ibl::Image without = renderer.render(camera);
            renderer.set_scene(scene);
            renderer.render(camera);  // the first frame with the sphere draws its shadow maps
            const auto start = std::chrono::steady_clock::now();
            const ibl::Image with = renderer.render(camera);
            const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
            const Errors e = ground_errors(with, without, fov, height);
            char label[64];
            std::snprintf(label, sizeof label, "%d median cut, %d groups", row.lights, renderer.report().light_groups);
            std::printf("%-32s %8.2f%% %8.2f%% %14.2f%% %7.1f%% %10.2f\n", label, 100 * e.mean_relative,
                        100 * e.max_relative, 100 * e.occlusion_error, 100 * e.leaked, seconds);
        }
        std::printf("\nleaked: the share of the light the sphere should take from the ground that still arrives "
                    "(0%%: exact; negative: shadows too dark)\n");
        return 0;
    } catch (const ibl::Error& e) {
        std::fprintf(stderr, "bench_sphere_occlusion: %s\n", e.what());
        return 1;
    }
}
