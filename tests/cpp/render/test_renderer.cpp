// The GLSL renderer against answers known without it: radiance under a uniform probe, the cosine
// law, where a box's shadow falls, which way a bump map tilts the normal, where a texture's corner
// lands, a CPU shading of a real probe's lights, the compositor's specular lobe, flat memory over
// many renders, refused sizes.
// Every test writes what it rendered as a PNG under /tmp/ibl_test_<name>_<pid>/ for a person to look at.
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iostream>
#include <memory>
#include <numbers>
#include <optional>
#include <string>
#include <vector>

#include <epoxy/gl.h>
#include <glm/geometric.hpp>
#include <glm/gtc/matrix_transform.hpp>
#include <gtest/gtest.h>

#include "address_sanitizer.hpp"
#include "ibl/error.hpp"
#include "ibl/gl_context.hpp"
#include "ibl/image_io.hpp"
#include "ibl/irradiance.hpp"
#include "ibl/light_extraction.hpp"
#include "ibl/renderer.hpp"
#include "test_data.hpp"
#include "test_shapes.hpp"
#include "test_support.hpp"
// Internal and header-only: the lobe of the compositor's highlights.
#include "../../../libibl/src/composite/blinn_phong.hpp"

namespace {

using ibl::test::sphere;

using glm::dvec3;
using std::numbers::pi;

// ---- Scenes built in code -------------------------------------------------------------------

/// A rectangle centred at `centre`, spanning ±half_u along unit `u` and ±half_v along unit `v`,
/// facing u × v, with texture coordinates (0,0) at centre - u - v and (1,1) at centre + u + v.
ibl::Mesh quad(const glm::vec3& centre, const glm::vec3& u, const glm::vec3& v, float half_u, float half_v, int material = 0) {
    ibl::Mesh m;
    m.name = "quad";
    const glm::vec3 n = glm::normalize(glm::cross(u, v));
    const glm::vec2 corners[4] = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
    for (const glm::vec2& c : corners) {
        m.positions.push_back(centre + u * (half_u * (2 * c.x - 1)) + v * (half_v * (2 * c.y - 1)));
        m.normals.push_back(n);
        m.uvs.push_back(c);
    }
    m.indices = {0, 1, 2, 0, 2, 3};
    m.material = material;
    return m;
}

/// An axis-aligned box with outward faces.
ibl::Mesh box(const glm::vec3& lo, const glm::vec3& hi, int material = 0) {
    ibl::Mesh m;
    m.name = "box";
    const glm::vec3 c = (lo + hi) * 0.5f, h = (hi - lo) * 0.5f;
    const glm::vec3 axes[3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
    for (int a = 0; a < 3; ++a)
        for (float side : {-1.0f, 1.0f}) {
            const glm::vec3 n = axes[a] * side, u = axes[(a + 1) % 3] * side, v = axes[(a + 2) % 3];
            ibl::Mesh face = quad(c + n * h[a], u, v, glm::dot(glm::abs(u), h), glm::dot(v, h), material);
            const auto base = std::uint32_t(m.positions.size());
            for (std::size_t i = 0; i < 4; ++i) {
                m.positions.push_back(face.positions[i]);
                m.normals.push_back(face.normals[i]);
                m.uvs.push_back(face.uvs[i]);
            }
            for (std::uint32_t i : face.indices) m.indices.push_back(base + i);
        }
    return m;
}

ibl::Material lambertian(const glm::vec3& albedo) {
    ibl::Material m;
    m.name = "lambertian";
    m.diffuse = albedo;
    m.specular = glm::vec3(0.0f);
    return m;
}

ibl::Scene scene_of(std::vector<ibl::Mesh> meshes, std::vector<ibl::Material> materials) {
    ibl::Scene s;
    s.name = "test scene";
    s.meshes = std::move(meshes);
    s.materials = std::move(materials);
    return s;
}

// ---- Lights ---------------------------------------------------------------------------------

/// SH projection of a probe of uniform radiance L: irradiance πL on every surface.
ibl::SphericalHarmonics9 uniform_ambient(const dvec3& radiance) {
    ibl::Image pixels(64, 32, 3);
    for (std::size_t i = 0; i < pixels.pixel_count(); ++i)
        for (int c = 0; c < 3; ++c) pixels.data()[3 * i + std::size_t(c)] = float(radiance[c]);
    return ibl::project_probe(ibl::Probe(std::move(pixels), ibl::ProbeLayout::LatLong, 0.0, "uniform"));
}

ibl::PlacedLight directional(const dvec3& towards, const dvec3& irradiance) {
    ibl::PlacedLight l;
    l.directional = true;
    l.direction = glm::normalize(towards);
    l.intensity = irradiance;
    return l;
}

// ---- Pixels and rays ------------------------------------------------------------------------

struct Ray {
    dvec3 origin, direction;
};

/// The ray through the centre of pixel (x, y), row 0 at the top, as the renderer's projection
/// sends it.
Ray pixel_ray(const ibl::Camera& camera, int width, int height, int x, int y) {
    const double t = std::tan(camera.vertical_fov_degrees * pi / 360.0), aspect = double(width) / height;
    const double sx = ((x + 0.5) / width * 2 - 1) * t * aspect, sy = (1 - (y + 0.5) / height * 2) * t;
    const glm::dmat4 to_world = glm::inverse(camera.view_matrix());
    return {camera.position, glm::normalize(dvec3(to_world * glm::dvec4(sx, sy, -1, 0)))};
}

/// Distance along the ray to the box, if it hits.
std::optional<double> hit_box(const Ray& r, const dvec3& lo, const dvec3& hi) {
    double t0 = 0, t1 = 1e30;
    for (int a = 0; a < 3; ++a) {
        const double inv = 1.0 / r.direction[a];
        double near_t = (lo[a] - r.origin[a]) * inv, far_t = (hi[a] - r.origin[a]) * inv;
        if (near_t > far_t) std::swap(near_t, far_t);
        t0 = std::max(t0, near_t);
        t1 = std::min(t1, far_t);
        if (t0 > t1) return std::nullopt;
    }
    return t0;
}

std::optional<double> hit_sphere(const Ray& r, const dvec3& centre, double radius) {
    const dvec3 oc = r.origin - centre;
    const double b = glm::dot(oc, r.direction), c = glm::dot(oc, oc) - radius * radius, disc = b * b - c;
    if (disc < 0) return std::nullopt;
    return -b - std::sqrt(disc);
}

dvec3 pixel(const ibl::Image& image, int x, int y) {
    const float* p = image.pixel(x, y);
    return {p[0], p[1], p[2]};
}

double luminance(const dvec3& c) { return 0.2126 * c.r + 0.7152 * c.g + 0.0722 * c.b; }

double max_relative_error(const dvec3& got, const dvec3& expected) {
    double e = 0;
    for (int c = 0; c < 3; ++c) e = std::max(e, std::abs(got[c] - expected[c]) / std::abs(expected[c]));
    return e;
}

void save(const ibl::Image& image, const std::filesystem::path& dir, const std::string& name, double exposure = 1.0) {
    ibl::Image scaled = image;
    for (std::size_t i = 0; i < scaled.pixel_count() * 3; ++i) scaled.data()[i] *= float(exposure);
    ibl::write_image(scaled, dir / (name + ".png"), ibl::ImageEncoding::Srgb);
}

// ---- One GL context for the whole suite -----------------------------------------------------

class Render : public ::testing::Test {
protected:
    static void SetUpTestSuite() { context_ = ibl::HeadlessGLContext::create(); }
    static void TearDownTestSuite() { context_.reset(); }
    void SetUp() override {
        ASSERT_TRUE(context_);
        context_->make_current();
        name_ = ::testing::UnitTest::GetInstance()->current_test_info()->name();
        dir_ = ibl::test::scratch_dir(name_);
    }
    static std::unique_ptr<ibl::HeadlessGLContext> context_;
    std::string name_;
    std::filesystem::path dir_;  // where the test's pictures go
};
std::unique_ptr<ibl::HeadlessGLContext> Render::context_;

ibl::RenderOptions small(int width, int height) {
    ibl::RenderOptions o;
    o.width = width;
    o.height = height;
    o.shadow_map_size = 1024;
    return o;
}

/// A camera at `position` looking at `target`.
ibl::Camera look(const dvec3& position, const dvec3& target, const dvec3& up = {0, 1, 0}) {
    ibl::Camera c;
    c.position = position;
    c.target = target;
    c.up = up;
    return c;
}

// ---- Tests ----------------------------------------------------------------------------------

TEST(GLContext, CreatesAnOpenGL4CoreContext) {
    const auto context = ibl::HeadlessGLContext::create();
    const std::string description = context->description();
    std::cout << "GL: " << description << "\n";
    EXPECT_NE(description.find(" 4."), std::string::npos) << description;
    // A second context lives beside the first.
    const auto second = ibl::HeadlessGLContext::create();
    second->make_current();
    EXPECT_FALSE(second->description().empty());
}

// Run only as the child of NoDriverGivesAClearError, in a process whose GLVND finds no EGL vendor
// (ctest leaves it out: tests/CMakeLists.txt).
TEST(GLContext, ChildWithoutDriver) {
    if (std::getenv("IBL_TEST_NO_DRIVER_CHILD") == nullptr) GTEST_SKIP() << "runs as NoDriverGivesAClearError's child";
    try {
        ibl::HeadlessGLContext::create();
        ADD_FAILURE() << "a context without a driver";
    } catch (const ibl::Error& e) {
        std::cout << "message: " << e.what() << "\n";
        EXPECT_NE(std::string(e.what()).find("no EGL display"), std::string::npos);
    }
}

TEST(GLContext, NoDriverGivesAClearError) {
    // What a machine without a GL driver sees: GLVND pointed at a vendor list that does not exist.
    const std::string self = std::filesystem::read_symlink("/proc/self/exe").string();
    const std::string command = "__EGL_VENDOR_LIBRARY_FILENAMES=/nonexistent.json IBL_TEST_NO_DRIVER_CHILD=1 '" + self +
                                "' --gtest_filter=GLContext.ChildWithoutDriver 2>&1";
    FILE* pipe = popen(command.c_str(), "r");
    ASSERT_NE(pipe, nullptr);
    std::string output;
    char buffer[4096];
    while (std::fgets(buffer, sizeof buffer, pipe)) output += buffer;
    const int status = pclose(pipe);
    EXPECT_EQ(status, 0) << output;
    EXPECT_NE(output.find("message: no EGL display"), std::string::npos) << output;
}

TEST_F(Render, UniformProbeGivesRadianceTimesAlbedo) {
    const dvec3 radiance(0.5, 1.0, 2.0);
    const glm::vec3 albedo(0.8f, 0.5f, 0.25f);
    ibl::LightRig rig;
    rig.ambient = uniform_ambient(radiance);
    ibl::Renderer renderer(small(128, 128));
    renderer.set_scene(scene_of({quad({0, 0, 0}, {1, 0, 0}, {0, 1, 0}, 2, 2)}, {lambertian(albedo)}));
    renderer.set_lights(rig);
    const ibl::Image image = renderer.render(look({0, 0, 3}, {0, 0, 0}));
    save(image, dir_, "uniform");
    double worst = 0;
    for (int y = 0; y < image.height(); ++y)
        for (int x = 0; x < image.width(); ++x) worst = std::max(worst, max_relative_error(pixel(image, x, y), radiance * dvec3(albedo)));
    std::cout << "uniform probe: worst relative error " << worst << "\n";
    EXPECT_LT(worst, 0.02);
}

TEST_F(Render, DirectionalLightFollowsTheCosineLaw) {
    const double albedo = 0.6, irradiance = 3.0;
    ibl::Renderer renderer(small(64, 64));
    renderer.set_scene(scene_of({quad({0, 0, 0}, {1, 0, 0}, {0, 1, 0}, 2, 2)}, {lambertian(glm::vec3(float(albedo)))}));
    for (double degrees : {0.0, 30.0, 60.0, 80.0, 100.0}) {
        const double theta = degrees * pi / 180;
        ibl::LightRig rig;
        rig.lights = {directional({std::sin(theta), 0, std::cos(theta)}, dvec3(irradiance))};
        renderer.set_lights(rig);  // shadowed (the default): the plane must not shadow itself
        const ibl::Image image = renderer.render(look({0, 0, 3}, {0, 0, 0}));
        save(image, dir_, "theta_" + std::to_string(int(degrees)));
        const double expected = albedo / pi * irradiance * std::max(0.0, std::cos(theta));
        double worst = 0;
        for (int y = 0; y < image.height(); ++y)
            for (int x = 0; x < image.width(); ++x) worst = std::max(worst, std::abs(pixel(image, x, y).g - expected));
        std::cout << "theta " << degrees << ": expected " << expected << ", worst absolute error " << worst << "\n";
        EXPECT_LT(worst, 0.01 * albedo / pi * irradiance) << degrees << " degrees";
    }
}

TEST_F(Render, PointLightFallsOffWithTheInverseSquare) {
    const double albedo = 0.5, intensity = 8.0;
    ibl::Renderer renderer(small(65, 65));
    renderer.set_scene(scene_of({quad({0, 0, 0}, {1, 0, 0}, {0, 1, 0}, 2, 2)}, {lambertian(glm::vec3(float(albedo)))}));
    ibl::LightRig rig;
    ibl::PlacedLight light;
    light.directional = false;
    light.position = {0, 0, 2};
    light.intensity = dvec3(intensity);
    rig.lights = {light};
    renderer.set_lights(rig);
    const ibl::Camera camera = look({0, 0, 3}, {0, 0, 0});
    const ibl::Image image = renderer.render(camera);
    save(image, dir_, "point");
    for (int x : {32, 45, 58}) {
        const Ray r = pixel_ray(camera, 65, 65, x, 32);
        const dvec3 p = r.origin + r.direction * (-r.origin.z / r.direction.z);
        const dvec3 to_light = light.position - p;
        const double d2 = glm::dot(to_light, to_light);
        const double expected = albedo / pi * intensity / d2 * (to_light.z / std::sqrt(d2));
        EXPECT_NEAR(pixel(image, x, 32).r, expected, 0.01 * expected) << "x " << x;
    }
}

TEST_F(Render, ThousandLightsSumLikeOne) {
    // No compile-time light limit: 1024 lights of E/1024 each are one light of E.
    ibl::Renderer renderer(small(32, 32));
    renderer.set_scene(scene_of({quad({0, 0, 0}, {1, 0, 0}, {0, 1, 0}, 2, 2)}, {lambertian(glm::vec3(1.0f))}));
    ibl::LightRig rig;
    rig.lights.assign(1024, directional({0, 0, 1}, dvec3(pi / 1024)));
    renderer.set_lights(rig);
    const ibl::Image image = renderer.render(look({0, 0, 3}, {0, 0, 0}));
    EXPECT_NEAR(pixel(image, 16, 16).g, 1.0, 0.01);
}

TEST_F(Render, BoxCastsItsShadowWhereTheGeometrySays) {
    const glm::vec3 lo(-0.5f, 0.0f, -0.5f), hi(0.5f, 1.0f, 0.5f);
    const double albedo = 0.7, irradiance = 2.0, ambient = 0.05;
    const dvec3 l = glm::normalize(dvec3(1.0, 0.8, 0.3));
    ibl::LightRig rig;
    rig.lights = {directional(l, dvec3(irradiance))};
    rig.ambient = uniform_ambient(dvec3(ambient));
    ibl::Renderer renderer(small(200, 200));
    renderer.set_scene(scene_of({quad({0, 0, 0}, {0, 0, 1}, {1, 0, 0}, 5, 5), box(lo, hi)}, {lambertian(glm::vec3(float(albedo)))}));
    renderer.set_lights(rig);
    // From straight above, screen up is -Z.
    const ibl::Camera camera = look({0, 8, 0}, {0, 0, 0}, {0, 0, -1});
    const ibl::Image image = renderer.render(camera);
    save(image, dir_, "box_shadow");

    const double lit = albedo / pi * (irradiance * l.y + pi * ambient), shadowed = albedo * ambient;
    const double margin = 0.1;  // metres: the PCF penumbra and the pixel footprint
    int n_lit = 0, n_shadowed = 0;
    double worst_lit = 0, worst_shadowed = 0;
    for (int y = 0; y < image.height(); ++y)
        for (int x = 0; x < image.width(); ++x) {
            const Ray r = pixel_ray(camera, image.width(), image.height(), x, y);
            if (hit_box(r, dvec3(lo) - margin, dvec3(hi) + margin)) continue;  // the box itself
            const Ray towards_light{r.origin + r.direction * (-r.origin.y / r.direction.y), l};
            const double value = pixel(image, x, y).g;
            if (hit_box(towards_light, dvec3(lo) + margin, dvec3(hi) - margin)) {
                ++n_shadowed;
                worst_shadowed = std::max(worst_shadowed, std::abs(value - shadowed) / shadowed);
            } else if (!hit_box(towards_light, dvec3(lo) - margin, dvec3(hi) + margin)) {
                ++n_lit;
                worst_lit = std::max(worst_lit, std::abs(value - lit) / lit);
            }
        }
    std::cout << n_shadowed << " shadowed pixels, worst relative error " << worst_shadowed << "; " << n_lit
              << " lit pixels, worst " << worst_lit << "\n";
    EXPECT_GT(n_shadowed, 400);
    EXPECT_GT(n_lit, 20000);
    EXPECT_LT(worst_shadowed, 0.03);
    EXPECT_LT(worst_lit, 0.02);
}

TEST_F(Render, ShadowMapsAreKeptWhileOnlyTheCameraMoves) {
    ibl::LightRig rig;
    rig.lights = {directional({0.3, 1.0, 0.2}, dvec3(1.0)), directional({-0.5, 0.7, 0.1}, dvec3(0.5))};
    ibl::RenderOptions options = small(64, 64);
    options.shadow_map_size = 256;
    ibl::Renderer renderer(options);
    renderer.set_scene(scene_of({quad({0, 0, 0}, {0, 0, 1}, {1, 0, 0}, 5, 5), box({-0.5f, 0, -0.5f}, {0.5f, 1, 0.5f})},
                                {lambertian(glm::vec3(0.5f))}));
    renderer.set_lights(rig);
    EXPECT_EQ(renderer.report().shadow_map_updates, 0);
    renderer.render(look({0, 8, 0.1}, {0, 0, 0}));
    EXPECT_EQ(renderer.report().shadow_map_updates, 1);
    EXPECT_EQ(renderer.report().shadowed_lights, 2);
    EXPECT_EQ(renderer.report().shadow_maps, 2);
    EXPECT_EQ(renderer.report().shadow_map_size, 256);
    for (double x : {-3.0, 0.0, 3.0}) renderer.render(look({x, 4, 6}, {0, 0, 0}));
    EXPECT_EQ(renderer.report().shadow_map_updates, 1);  // three new cameras, no new shadow maps
    options.width = 80;  // the picture's size is the camera's business too
    renderer.set_options(options);
    renderer.render(look({0, 4, 6}, {0, 0, 0}));
    EXPECT_EQ(renderer.report().shadow_map_updates, 1);
    renderer.set_lights(rig);  // new lights: new maps
    renderer.render(look({0, 4, 6}, {0, 0, 0}));
    EXPECT_EQ(renderer.report().shadow_map_updates, 2);
    options.shadowed_lights = 1;
    renderer.set_options(options);
    renderer.render(look({0, 4, 6}, {0, 0, 0}));
    EXPECT_EQ(renderer.report().shadow_map_updates, 3);
    EXPECT_EQ(renderer.report().shadowed_lights, 1);
}

TEST_F(Render, MsaaAboveTheGpusMaximumWarnsAndReportsWhatWasUsed) {
    GLint max_samples = 0;
    glGetIntegerv(GL_MAX_SAMPLES, &max_samples);
    ibl::RenderOptions options = small(32, 32);
    options.msaa_samples = max_samples * 2;
    ibl::Renderer renderer(options);
    renderer.set_scene(scene_of({quad({0, 0, 0}, {0, 0, 1}, {1, 0, 0}, 5, 5)}, {lambertian(glm::vec3(0.5f))}));
    const ibl::test::CapturedWarnings warnings;
    renderer.render(look({0, 4, 6}, {0, 0, 0}));
    EXPECT_EQ(renderer.report().msaa_samples, max_samples);
    EXPECT_TRUE(warnings.any_containing(std::to_string(max_samples * 2) + "x MSAA asked for; the GPU allows at most " +
                                        std::to_string(max_samples) + "x"));
}

TEST_F(Render, BumpMapTiltsTheNormalAsItsGradientSays) {
    const double albedo = 0.5, irradiance = 2.0, scale = 0.5;
    const int n = 64;
    // Two ramps: height = u (rising toward +X on screen), and height = v (rising toward +Y).
    for (int axis : {0, 1}) {
        ibl::Texture height;
        height.kind = ibl::TextureKind::Height;
        height.image = ibl::Image(n, n, 1);
        for (int y = 0; y < n; ++y)
            for (int x = 0; x < n; ++x) {
                const double u = (x + 0.5) / n, v = 1.0 - (y + 0.5) / n;  // image row 0 is v = 1
                *height.image.pixel(x, y) = float(axis == 0 ? u : v);
            }
        ibl::Material material = lambertian(glm::vec3(float(albedo)));
        material.bump_texture = 0;
        material.bump_scale = float(scale);
        ibl::Scene scene = scene_of({quad({0, 0, 0}, {1, 0, 0}, {0, 1, 0}, 1, 1)}, {material});
        scene.textures = {height};
        ibl::Renderer renderer(small(64, 64));
        renderer.set_scene(scene);
        // Tangent-space normal (-s ∂h/∂u, -s ∂h/∂v, 1): tilted away from the side the height rises.
        const dvec3 tilted = glm::normalize(axis == 0 ? dvec3(-scale, 0, 1) : dvec3(0, -scale, 1));
        const dvec3 side = axis == 0 ? dvec3(1, 0, 0) : dvec3(0, 1, 0);
        double values[2];
        for (int k = 0; k < 2; ++k) {
            const dvec3 l = glm::normalize(side * (k == 0 ? 1.0 : -1.0) + dvec3(0, 0, 1));
            ibl::LightRig rig;
            rig.lights = {directional(l, dvec3(irradiance))};
            renderer.set_lights(rig);
            const ibl::Image image = renderer.render(look({0, 0, 3}, {0, 0, 0}));
            save(image, dir_, "ramp_" + std::to_string(axis) + "_light_" + std::to_string(k));
            const double expected = albedo / pi * irradiance * glm::dot(tilted, l);
            values[k] = pixel(image, 32, 32).g;
            for (int y = 24; y < 40; y += 3)
                for (int x = 24; x < 40; x += 3) EXPECT_NEAR(pixel(image, x, y).g, expected, 0.02 * expected) << axis << k;
        }
        EXPECT_LT(values[0], values[1]) << "the normal tilts toward the falling side";
    }
}

TEST_F(Render, TextureCornerLandsTheRightWayRound) {
    // Red in the image's bottom-left quadrant, which texture coordinates near (0, 0) address.
    const int n = 64;
    ibl::Texture t;
    t.image = ibl::Image(n, n, 3);
    for (int y = 0; y < n; ++y)
        for (int x = 0; x < n; ++x) {
            float* p = t.image.pixel(x, y);
            const bool marked = x < n / 2 && y >= n / 2;
            p[0] = 1.0f;
            p[1] = p[2] = marked ? 0.0f : 1.0f;
        }
    ibl::Material m = lambertian(glm::vec3(1.0f));
    m.diffuse_texture = 0;
    ibl::Scene scene = scene_of({quad({0, 0, 0}, {1, 0, 0}, {0, 1, 0}, 1, 1)}, {m});
    scene.textures = {t};
    ibl::LightRig rig;
    rig.ambient = uniform_ambient(dvec3(1.0));
    ibl::Renderer renderer(small(64, 64));
    renderer.set_scene(scene);
    renderer.set_lights(rig);
    // Close enough that the quad fills the view: uv (0, 0) lands at the screen's bottom left.
    ibl::Camera camera = look({0, 0, 2}, {0, 0, 0});
    camera.vertical_fov_degrees = 40;
    const ibl::Image image = renderer.render(camera);
    save(image, dir_, "corner");
    const dvec3 bottom_left = pixel(image, 4, 59), top_left = pixel(image, 4, 4), bottom_right = pixel(image, 59, 59);
    EXPECT_GT(bottom_left.r, 0.9);
    EXPECT_LT(bottom_left.g, 0.1);
    EXPECT_GT(top_left.g, 0.9);
    EXPECT_GT(bottom_right.g, 0.9);
}

TEST_F(Render, SphereMatchesACpuShadingOfAProbesLights) {
    IBL_REQUIRE_FILE(path, ibl::test::blender_probe("sunrise"));
    const ibl::Probe probe = ibl::Probe::load(path);
    const ibl::LightSet set = ibl::extract_lights(probe, {});
    ibl::Material material;
    material.diffuse = {0.7f, 0.6f, 0.5f};
    material.specular = glm::vec3(0.04f);
    material.shininess = 20.0f;
    const ibl::Scene scene = scene_of({sphere({0, 0, 0}, 1.0f, 256, 128)}, {material});
    const ibl::LightRig rig = ibl::place_lights(set, ibl::Bounds{dvec3(-1), dvec3(1)});
    ibl::RenderOptions options = small(160, 160);
    options.msaa_samples = 1;  // one sample at each pixel centre, where the reference is evaluated
    options.light_groups = 0;  // every light on its own: the reference sums them one by one
    ibl::Renderer renderer(options);
    renderer.set_scene(scene);
    renderer.set_lights(rig);
    const ibl::Camera camera = look({0.5, 1.0, 3.5}, {0, 0, 0});
    const ibl::Image image = renderer.render(camera);
    save(image, dir_, "sphere", 1.0 / std::max(1e-6, luminance(pixel(image, 80, 80))) * 0.5);
    // The default groups' approximation of the same lights (a cluster's diffuse exact above the
    // horizon, its highlight widened by its spread).
    options.light_groups = ibl::RenderOptions{}.light_groups;
    renderer.set_options(options);
    const ibl::Image grouped = renderer.render(camera);

    const dvec3 kd(material.diffuse), ks(material.specular);
    const double s = material.shininess;
    double sum = 0, grouped_sum = 0;
    int count = 0;
    for (int y = 0; y < image.height(); ++y)
        for (int x = 0; x < image.width(); ++x) {
            const Ray r = pixel_ray(camera, image.width(), image.height(), x, y);
            const std::optional<double> t = hit_sphere(r, dvec3(0), 1.0);
            if (!t) continue;
            const dvec3 n = glm::normalize(r.origin + r.direction * *t), v = -r.direction;
            if (glm::dot(n, v) < 0.3) continue;  // the tessellated silhouette differs from the sphere's
            dvec3 expected = kd / pi * glm::max(rig.ambient.irradiance(n), dvec3(0));
            for (const ibl::PlacedLight& light : rig.lights) {
                const double n_dot_l = glm::dot(n, light.direction);
                if (n_dot_l <= 0) continue;
                const dvec3 h = glm::normalize(light.direction + v);
                expected += (kd / pi + ks * ((s + 8) / (8 * pi) * std::pow(std::max(0.0, glm::dot(n, h)), s))) *
                            light.intensity * n_dot_l;
            }
            sum += std::abs(luminance(pixel(image, x, y)) - luminance(expected)) / luminance(expected);
            grouped_sum += std::abs(luminance(pixel(grouped, x, y)) - luminance(expected)) / luminance(expected);
            ++count;
        }
    const double mean = sum / count, grouped_mean = grouped_sum / count;
    std::cout << rig.lights.size() << " lights, " << count << " pixels: mean relative error " << mean << "; in "
              << renderer.report().light_groups << " groups " << grouped_mean << "\n";
    EXPECT_GT(count, 5000);
    EXPECT_LT(mean, 0.01);
    EXPECT_LT(grouped_mean, 0.02);
}

// The compositor evaluates its objects' highlights on the CPU with the lobe this shader draws:
// a black quad of specular colour k_s under one directional light shows k_s f E (n·l), f the
// lobe, at every pixel; a change to either side (its exponent normalisation, say) shows here.
TEST_F(Render, SpecularLobeIsTheCompositors) {
    const dvec3 l = glm::normalize(dvec3(0.2, 0.1, 1.0)), ks(0.5, 0.25, 1.0), n(0, 0, 1);
    const double irradiance = 2.0;
    ibl::LightRig rig;
    rig.lights = {directional(l, dvec3(irradiance))};
    ibl::RenderOptions options = small(96, 96);
    options.msaa_samples = 1;     // one sample at each pixel centre, where the reference is evaluated
    options.shadowed_lights = 0;  // the lobe alone
    ibl::Renderer renderer(options);
    renderer.set_lights(rig);
    // The highlight's peak, the mirror point of l, lies at (0.6, 0.3, 0): peak and tails are in view.
    const ibl::Camera camera = look({0, 0, 3}, {0, 0, 0});
    for (const double s : {1.0, 8.0, 32.0, 128.0}) {
        ibl::Material material;
        material.diffuse = glm::vec3(0.0f);
        material.specular = glm::vec3(ks);
        material.shininess = float(s);
        renderer.set_scene(scene_of({quad({0, 0, 0}, {1, 0, 0}, {0, 1, 0}, 2, 2)}, {material}));
        const ibl::Image image = renderer.render(camera);
        save(image, dir_, "shininess_" + std::to_string(int(s)), 0.5);
        double worst = 0;
        for (int y = 0; y < image.height(); ++y)
            for (int x = 0; x < image.width(); ++x) {
                const Ray r = pixel_ray(camera, image.width(), image.height(), x, y);
                const dvec3 expected = ks * (ibl::detail::blinn_phong_lobe(n, l, -r.direction, s) * irradiance * l.z);
                worst = std::max(worst, max_relative_error(pixel(image, x, y), expected));
            }
        std::cout << "shininess " << s << ": worst relative error " << worst << "\n";
        EXPECT_LT(worst, 1e-3) << "shininess " << s;
    }
}

TEST_F(Render, ProbeBackgroundShowsTheProbeAlongEachViewRay) {
    IBL_REQUIRE_FILE(path, ibl::test::blender_probe("sunrise"));
    const ibl::Probe probe = ibl::Probe::load(path);
    ibl::RenderOptions options = small(96, 64);
    options.background = true;
    options.msaa_samples = 1;
    ibl::Renderer renderer(options);
    // A small quad off to the side, so most of the view is background.
    renderer.set_scene(scene_of({quad({3, 0, -10}, {1, 0, 0}, {0, 1, 0}, 0.5, 0.5)}, {lambertian(glm::vec3(0.5f))}));
    renderer.set_probe(probe);
    const ibl::Camera camera = look({0, 0, 0}, {0, 0.2, -1});
    const ibl::Image image = renderer.render(camera);
    save(image, dir_, "background", 0.5);
    double worst = 0;
    for (auto [x, y] : {std::pair{48, 32}, {10, 10}, {80, 50}, {20, 55}}) {
        const dvec3 expected = probe.radiance_at(pixel_ray(camera, 96, 64, x, y).direction);
        worst = std::max(worst, max_relative_error(pixel(image, x, y), expected));
    }
    EXPECT_LT(worst, 0.03);
}

long resident_pages() {
    std::ifstream statm("/proc/self/statm");
    long size = 0, resident = 0;
    statm >> size >> resident;
    return resident;
}

TEST_F(Render, ThousandRendersKeepMemoryFlat) {
#if defined(IBL_TEST_ASAN)
    // AddressSanitizer holds freed memory in quarantine, so resident size grows by design; in
    // that build LeakSanitizer checks for leaks instead.
    GTEST_SKIP() << "resident memory is not meaningful under AddressSanitizer";
#endif
    const ibl::Scene scene = scene_of({quad({0, 0, 0}, {0, 0, 1}, {1, 0, 0}, 3, 3), box({-0.5f, 0, -0.5f}, {0.5f, 1, 0.5f}),
                                       sphere({1.5f, 0.5f, 0}, 0.5f, 32, 16)},
                                      {lambertian(glm::vec3(0.6f))});
    ibl::LightRig rig;
    rig.lights = {directional({1, 2, 1}, dvec3(2)), directional({-1, 1, 0}, dvec3(1))};
    rig.ambient = uniform_ambient(dvec3(0.1));
    ibl::RenderOptions options = small(64, 64);
    options.shadow_map_size = 256;
    const ibl::Camera camera = ibl::Camera::framing(ibl::Bounds{{-3, 0, -3}, {3, 1, 3}});
    const auto cycle = [&](ibl::Renderer& renderer) {
        renderer.set_lights(rig);  // so every render draws its shadow maps again
        renderer.render(camera);
    };
    const auto fresh = [&] {
        ibl::Renderer renderer(options);
        renderer.set_scene(scene);
        cycle(renderer);
    };
    ibl::Renderer renderer(options);
    renderer.set_scene(scene);
    for (int i = 0; i < 20; ++i) cycle(renderer), fresh();
    // Two equal halves: one-time growth (driver caches, allocator arenas of llvmpipe's threads)
    // lands in the first, while a leak grows both alike, so the second half is what is judged.
    const auto half = [&] {
        for (int i = 0; i < 500; ++i) cycle(renderer);
        for (int i = 0; i < 25; ++i) fresh();
        return resident_pages();
    };
    const long start = resident_pages();
    const long middle = half();
    const long end = half();
    const double mib = double(sysconf(_SC_PAGESIZE)) / (1024.0 * 1024.0);
    std::cout << "resident memory grew by " << double(middle - start) * mib << " MiB, then "
              << double(end - middle) * mib << " MiB, over two halves of 500 renders and 25 renderers\n";
    EXPECT_LT(double(end - middle) * mib, 4.0);
}

TEST_F(Render, RefusesSizesOfZeroAndHundredThousand) {
    for (auto [w, h] : {std::pair{0, 64}, {64, 0}, {100000, 64}, {64, 100000}}) {
        try {
            ibl::Renderer renderer(small(w, h));
            ADD_FAILURE() << w << "x" << h << " was accepted";
        } catch (const ibl::Error& e) {
            EXPECT_NE(std::string(e.what()).find("render size"), std::string::npos) << e.what();
        }
    }
    ibl::Renderer renderer(small(16, 16));
    EXPECT_THROW(renderer.set_options(small(0, 16)), ibl::Error);
    EXPECT_THROW(renderer.render(look({0, 0, 3}, {0, 0, 0})), ibl::Error);  // no scene yet
}

}  // namespace
