// Known answers of near-light compositing (the second paper's Figures 12, 13 and 15): no object
// leaves the photograph as it is; a box under a lamp shadows the floor on its far side along the
// line from the lamp; a lamp at E1 = 0 gives the distant-only result; the lamp's shadow is in the
// near-light composite and not in the distant-only one; "auto" finds the weight that made the
// photograph; bad jobs name their field.
#include <sys/resource.h>

#include <csignal>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>

#include <glm/geometric.hpp>
#include <gtest/gtest.h>

#include "ibl/compositor.hpp"
#include "ibl/error.hpp"
#include "ibl/image_io.hpp"
#include "ibl/radiosity.hpp"
#include "test_shapes.hpp"
#include "test_support.hpp"

using ibl::test::add_quad;
using ibl::test::box_model;
using ibl::test::lamp_model;
using ibl::test::uniform_image;

namespace {

using glm::dvec3;

constexpr int kWidth = 64, kHeight = 48;

/// A grey photograph of a 3 m floor seen from above and in front; the lamp stands at x = -1.2.
ibl::CompositeJob base_job(bool lamp, bool distant, bool box) {
    ibl::CompositeJob job;
    job.local = uniform_image(kWidth, kHeight, 0.2f);
    job.camera.position = dvec3(0.0, 2.5, 3.5);
    job.camera.target = dvec3(0.0, 0.3, 0.0);
    job.camera.vertical_fov_degrees = 45.0;
    job.floor.size = glm::dvec2(3.0);
    job.floor.albedo = dvec3(0.5);
    job.patch_size = 0.15;
    job.threshold = 1e-4;
    job.supersampling = 2;
    if (lamp) {
        ibl::CompositeLamp l;
        l.source = "lamp";
        l.model = lamp_model();
        l.placement.translation = dvec3(-1.2, 0.0, 0.0);
        l.light_materials = {"bulb"};
        job.lamps.push_back(std::move(l));
        job.near_weight = 40.0;
    }
    if (distant) job.distant = ibl::Probe(uniform_image(32, 16, 0.05f), ibl::ProbeLayout::LatLong);
    if (box) job.objects.push_back({"box", box_model(0.2), {}});
    return job;
}

/// The pixel a floor point projects to.
std::pair<int, int> pixel_of(const ibl::CompositeJob& job, const dvec3& p) {
    const double aspect = double(kWidth) / kHeight;
    const glm::dvec4 clip = job.camera.projection_matrix(aspect, 0.1, 100.0) * job.camera.view_matrix() * glm::dvec4(p, 1.0);
    const double x = (clip.x / clip.w + 1.0) * 0.5 * kWidth, y = (1.0 - clip.y / clip.w) * 0.5 * kHeight;
    return {int(x), int(y)};
}

/// composite / local, green channel, at the pixel of a floor point.
double ratio_at(const ibl::CompositeJob& job, const ibl::CompositeResult& r, const dvec3& p) {
    const auto [x, y] = pixel_of(job, p);
    EXPECT_TRUE(x >= 0 && y >= 0 && x < kWidth && y < kHeight) << p.x << ", " << p.z;
    return double(r.composite.pixel(x, y)[1]) / double(job.local.pixel(x, y)[1]);
}

TEST(Compositor, NoObjectLeavesTheLocalImageExactly) {
    const ibl::CompositeJob job = base_job(true, true, false);
    const ibl::CompositeResult r = composite(job);
    for (std::size_t i = 0; i < job.local.pixel_count() * 3; ++i)
        ASSERT_EQ(r.composite.data()[i], job.local.data()[i]) << "value " << i;
    for (std::size_t i = 0; i < job.local.pixel_count(); ++i) ASSERT_EQ(r.mask.data()[i], 0.0f);
    EXPECT_DOUBLE_EQ(r.near_weight, 40.0);
}

TEST(Compositor, BoxUnderALampShadowsTheFarSide) {
    const ibl::CompositeJob job = base_job(true, false, true);
    const ibl::CompositeResult r = composite(job);
    EXPECT_TRUE(r.with.converged);
    // The lamp (-1.2, 1.5) over the box's far top edge (0.2, 0.4) reaches the floor at x ≈ 0.73:
    // the umbra runs from the box there along the line through the lamp and the box.
    for (double x : {0.3, 0.45, 0.6}) EXPECT_LT(ratio_at(job, r, dvec3(x, 0, 0)), 0.25) << "x = " << x;
    // Off the line and far from the box the floor keeps the photograph's value within 1%.
    for (auto [x, z] : {std::pair{1.3, 1.3}, std::pair{1.3, -1.3}, std::pair{-1.3, 1.3}, std::pair{0.6, 1.3}})
        EXPECT_NEAR(ratio_at(job, r, dvec3(x, 0, z)), 1.0, 0.01) << x << ", " << z;
    // Pixels that see no floor (the top rows look beyond it) keep the local image exactly.
    for (int x = 0; x < kWidth; ++x) EXPECT_EQ(r.composite.pixel(x, 0)[0], job.local.pixel(x, 0)[0]);
    // The box covers the pixel of its centre, and is shaded from the solved light.
    const auto [bx, by] = pixel_of(job, dvec3(0.0, 0.2, 0.0));
    EXPECT_FLOAT_EQ(r.mask.pixel(bx, by)[0], 1.0f);
    EXPECT_GT(r.object.pixel(bx, by)[1], 0.0f);
    // Its edges are covered in part (anti-aliased).
    int partial = 0;
    for (std::size_t i = 0; i < r.mask.pixel_count(); ++i) partial += r.mask.data()[i] > 0.0f && r.mask.data()[i] < 1.0f;
    EXPECT_GT(partial, 0);
}

TEST(Compositor, LampAtZeroEqualsDistantOnly) {
    ibl::CompositeJob dark_lamp = base_job(true, true, true);
    dark_lamp.near_weight = 0.0;
    const ibl::CompositeResult a = composite(dark_lamp);
    const ibl::CompositeResult b = composite(base_job(false, true, true));
    // The same but for the little sky the dark lamp's geometry hides.
    for (std::size_t i = 0; i < a.composite.pixel_count() * 3; ++i)
        ASSERT_NEAR(a.composite.data()[i], b.composite.data()[i], 0.01 * b.composite.data()[i] + 1e-6) << "value " << i;
}

TEST(Compositor, LampShadowOnlyInTheNearLightComposite) {
    const ibl::CompositeJob distant = base_job(false, true, true);
    const ibl::CompositeJob near = base_job(true, false, true);
    const double in_distant = ratio_at(distant, composite(distant), dvec3(0.45, 0, 0));
    const double in_near = ratio_at(near, composite(near), dvec3(0.45, 0, 0));
    // Under a uniform sky the box only hides part of it beside itself; the lamp's umbra is black.
    EXPECT_GT(in_distant, 0.7);
    EXPECT_LT(in_near, 0.25);
}

TEST(Compositor, AutoWeightFindsTheWeightThatMadeThePhotograph) {
    // Make the "photograph": the floor as the solve sees it at near weight 25 under the sky.
    ibl::CompositeJob truth = base_job(true, true, false);
    truth.near_weight = 25.0;
    const ibl::CompositeResult made = composite(truth);
    ibl::CompositeJob job = truth;
    for (std::size_t i = 0; i < job.local.pixel_count(); ++i)
        if (made.e2_without.data()[3 * i + 1] > 0.0f)
            for (int c = 0; c < 3; ++c) job.local.data()[3 * i + c] = made.e2_without.data()[3 * i + c] / float(M_PI);
    job.near_weight.reset();
    EXPECT_NEAR(composite(job).near_weight, 25.0, 0.25);
    // With the weights fixed and the albedo left out, the albedo is found instead.
    job.near_weight = 25.0;
    job.floor.albedo.reset();
    const ibl::CompositeResult estimated = composite(job);
    EXPECT_TRUE(estimated.floor_albedo_estimated);
    EXPECT_NEAR(estimated.floor_albedo.g, 0.5, 0.01);
}

void expect_error_naming(const std::function<void()>& f, const std::string& field) {
    try {
        f();
        ADD_FAILURE() << "no ibl::Error for " << field;
    } catch (const ibl::Error& e) {
        EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
    }
}

TEST(CompositorBadInput, ErrorsNameTheJobField) {
    ibl::CompositeJob job = base_job(true, false, true);
    job.name = "job.json";
    {
        auto bad = base_job(false, true, true);
        bad.name = "job.json";
        bad.camera.target = dvec3(0.0, 10.0, 3.0);  // Looks up at the sky.
        expect_error_naming([&] { composite(bad); }, "job.json: camera: no pixel");
        // A lamp the camera cannot see has no colour to take from the photograph.
        bad.lamps = job.lamps;
        expect_error_naming([&] { composite(bad); }, "lamps[0].translation: the light part");
    }
    {
        auto bad = job;
        bad.objects[0].placement.translation.y = -0.1;
        expect_error_naming([&] { composite(bad); }, "objects[0].translation");
    }
    {
        auto bad = job;
        bad.lamps[0].light_materials.clear();
        expect_error_naming([&] { composite(bad); }, "lamps[0]: lamp has no light part");
        bad.lamps[0].light_materials = {"glass"};
        expect_error_naming([&] { composite(bad); }, "lamps[0].light_materials: no material named 'glass' in lamp");
    }
    {
        auto bad = job;
        bad.image_size = glm::ivec2(640, 480);
        expect_error_naming([&] { composite(bad); }, "camera.image_size");
    }
    {
        auto bad = job;
        bad.specular_probe_lights = 50;
        expect_error_naming([&] { composite(bad); }, "job.json: specular.probe_lights: median cut needs 0 or a power of two");
    }
}

TEST(CompositorBadInput, JobFileNamesTheDistantLayoutAndTheRefinement) {
    const auto dir = std::filesystem::temp_directory_path() / "ibl_test_compositor";
    std::filesystem::create_directories(dir);
    ibl::write_image(uniform_image(kWidth, kHeight, 0.2f), dir / "local.exr");
    ibl::write_image(uniform_image(32, 16, 0.05f), dir / "probe.exr");
    auto write_job = [&](const std::string& layout, const std::string& radiosity = R"("patch_size": 0.3)") {
        std::ofstream(dir / "job.json") << R"({"local_image": "local.exr",
            "camera": {"position": [0, 2.5, 3.5], "target": [0, 0.3, 0], "vertical_fov_degrees": 45},
            "distant": {"image": "probe.exr", "layout": ")" << layout << R"("},
            "floor": {"albedo": [0.5, 0.5, 0.5]}, "radiosity": {)" << radiosity << "}}";
    };
    write_job("angular");
    expect_error_naming([&] { ibl::load_composite_job(dir / "job.json"); }, "job.json: distant.layout");
    write_job("latlong", R"("refine_levels": 7)");
    expect_error_naming([&] { ibl::load_composite_job(dir / "job.json"); }, "job.json: radiosity.refine_levels");
    write_job("latlong", R"("refine_tolerance": 1.5)");
    expect_error_naming([&] { ibl::load_composite_job(dir / "job.json"); }, "job.json: radiosity.refine_tolerance");
    EXPECT_EQ(ibl::CompositeJob().refine_levels, ibl::RadiositySolveOptions().refine_levels);
    EXPECT_EQ(ibl::CompositeJob().refine_tolerance, ibl::RadiositySolveOptions().refine_tolerance);
    write_job("latlong", R"("patch_size": 0.3, "refine_levels": 1, "refine_tolerance": 0.2)");
    const ibl::CompositeJob job = ibl::load_composite_job(dir / "job.json");
    EXPECT_EQ(job.local.width(), kWidth);
    EXPECT_DOUBLE_EQ(job.patch_size, 0.3);
    EXPECT_EQ(job.refine_levels, 1);
    EXPECT_DOUBLE_EQ(job.refine_tolerance, 0.2);
    ASSERT_TRUE(job.distant.has_value());
    std::filesystem::remove_all(dir);
}

// --- specular highlights, the lamps' colour, progress, the EXR ----------------------------------

/// While it lives, writes beyond `bytes` into any file fail with EFBIG (the signal that would
/// kill the process ignored): a disk that fills up halfway through a file.
class FileSizeLimit {
public:
    explicit FileSizeLimit(rlim_t bytes) {
        previous_handler_ = std::signal(SIGXFSZ, SIG_IGN);
        getrlimit(RLIMIT_FSIZE, &previous_);
        rlimit limit = previous_;
        limit.rlim_cur = bytes;
        setrlimit(RLIMIT_FSIZE, &limit);
    }
    ~FileSizeLimit() {
        setrlimit(RLIMIT_FSIZE, &previous_);
        std::signal(SIGXFSZ, previous_handler_);
    }
    FileSizeLimit(const FileSizeLimit&) = delete;
    FileSizeLimit& operator=(const FileSizeLimit&) = delete;

private:
    rlimit previous_{};
    void (*previous_handler_)(int) = SIG_DFL;
};

/// Where the camera ray through the centre of pixel (x, y) meets the horizontal plane at `height`.
dvec3 plane_point(const ibl::CompositeJob& job, int x, int y, double height) {
    const glm::dmat4 inverse =
        glm::inverse(job.camera.projection_matrix(double(kWidth) / kHeight, 0.1, 100.0) * job.camera.view_matrix());
    const double nx = 2.0 * (x + 0.5) / kWidth - 1.0, ny = 1.0 - 2.0 * (y + 0.5) / kHeight;
    const glm::dvec4 a = inverse * glm::dvec4(nx, ny, -1.0, 1.0), b = inverse * glm::dvec4(nx, ny, 1.0, 1.0);
    const dvec3 from = dvec3(a) / a.w, to = dvec3(b) / b.w;
    return from + (to - from) * ((from.y - height) / (from.y - to.y));
}

namespace shiny {

constexpr double kQuadHeight = 0.01;  // The shiny quad lies 1 cm above the floor.
// Tight enough that the highlight peaks at the mirror point: a broad lobe's peak moves towards
// the lamp's foot, where the irradiance is larger.
constexpr double kShininess = 500.0;
constexpr double kSpecular = 0.5;
constexpr double kBulbHalf = 0.02;  // A 4 cm square bulb, facing down.
const dvec3 kMirrorPoint(-0.3, kQuadHeight, 0.3);

/// The camera ray to the mirror point, reflected in the quad: towards where a light must be for
/// its highlight to sit there.
dvec3 reflected_view() {
    const dvec3 d = glm::normalize(kMirrorPoint - dvec3(0.0, 2.5, 3.5));
    return {d.x, -d.y, d.z};
}

/// The bulb's centre: at height 1 along the reflected view from the mirror point.
dvec3 bulb_center() {
    const dvec3 r = reflected_view();
    return kMirrorPoint + r * ((1.0 - kQuadHeight) / r.y);
}

/// A 1.4 m square facing up: black diffuse, grey Blinn-Phong specular.
ibl::Scene shiny_quad(double shininess = kShininess) {
    ibl::Scene scene;
    scene.materials.push_back({});
    scene.materials[0].name = "lacquer";
    scene.materials[0].diffuse = glm::vec3(0.0f);
    scene.materials[0].specular = glm::vec3(float(kSpecular));
    scene.materials[0].shininess = float(shininess);
    ibl::Mesh mesh;
    mesh.name = "quad";
    add_quad(mesh, dvec3(0.0, kQuadHeight, 0.3), dvec3(0.7, 0, 0), dvec3(0, 0, 0.7), dvec3(0, 1, 0));
    scene.meshes.push_back(std::move(mesh));
    return scene;
}

/// The shiny quad under the bulb (near weight 400, local image 0.2: bulb radiance 80); with
/// `blocker`, a 0.8 m lamp body halfway between the bulb and the mirror point, below the bulb,
/// where the camera sees past it to both.
ibl::CompositeJob job(bool blocker) {
    ibl::CompositeJob job = base_job(false, false, false);
    job.supersampling = 1;
    job.objects.push_back({"quad", shiny_quad(), {}});
    ibl::CompositeLamp lamp;
    lamp.source = "bulb";
    lamp.model.materials.resize(2);
    lamp.model.materials[0].name = "bulb";
    lamp.model.materials[1].name = "body";
    ibl::Mesh bulb;
    bulb.name = "bulb";
    add_quad(bulb, bulb_center(), dvec3(kBulbHalf, 0, 0), dvec3(0, 0, kBulbHalf), dvec3(0, -1, 0));
    lamp.model.meshes.push_back(bulb);
    if (blocker) {
        ibl::Mesh body;
        body.name = "blocker";
        body.material = 1;
        const dvec3 at = kMirrorPoint + reflected_view() * ((0.6 - kQuadHeight) / reflected_view().y);
        add_quad(body, at, dvec3(0.4, 0, 0), dvec3(0, 0, 0.4), dvec3(0, 1, 0));
        lamp.model.meshes.push_back(body);
    }
    lamp.light_materials = {"bulb"};
    job.lamps.push_back(std::move(lamp));
    job.near_weight = 400.0;
    return job;
}

/// The brightest pixel of a layer's green channel.
std::pair<int, int> brightest(const ibl::Image& image) {
    std::pair<int, int> best{0, 0};
    for (int y = 0; y < image.height(); ++y)
        for (int x = 0; x < image.width(); ++x)
            if (image.pixel(x, y)[1] > image.pixel(best.first, best.second)[1]) best = {x, y};
    return best;
}

/// Where the camera ray through the centre of pixel (x, y) meets the quad's plane.
dvec3 quad_point(const ibl::CompositeJob& job, int x, int y) { return plane_point(job, x, y, kQuadHeight); }

/// Blinn-Phong radiance towards the camera at quad point p from the bulb (radiance 400 × 0.2),
/// integrated over it on a fine grid: Σ k_s (s + 8) / (8π) (n·h)^s (n·l) L cos θ_bulb dA / r².
double bulb_highlight(const dvec3& p, double shininess = kShininess) {
    const dvec3 n(0, 1, 0), v = glm::normalize(dvec3(0.0, 2.5, 3.5) - p);
    constexpr int kSteps = 200;
    const double da = std::pow(2.0 * kBulbHalf / kSteps, 2.0);
    double sum = 0.0;
    for (int i = 0; i < kSteps; ++i)
        for (int j = 0; j < kSteps; ++j) {
            const dvec3 q = bulb_center() + dvec3((i + 0.5) / kSteps * 2.0 - 1.0, 0.0, (j + 0.5) / kSteps * 2.0 - 1.0) * kBulbHalf;
            const dvec3 d = q - p;
            const double r2 = glm::dot(d, d);
            const dvec3 l = d / std::sqrt(r2);
            const double n_dot_h = glm::dot(n, glm::normalize(l + v));
            sum += std::pow(n_dot_h, shininess) * glm::dot(n, l) * l.y * da / r2;  // The bulb faces -Y: cos θ_bulb = l.y.
        }
    return kSpecular * (shininess + 8.0) / (8.0 * M_PI) * 400.0 * 0.2 * sum;
}

}  // namespace shiny

TEST(CompositorSpecular, HighlightOfALampSitsAtTheMirrorPixelWithTheAnalyticPeak) {
    const ibl::CompositeJob job = shiny::job(false);
    const ibl::CompositeResult r = composite(job);
    ASSERT_EQ(r.lamp_rgb.size(), 1u);
    EXPECT_NEAR(r.lamp_rgb[0].g, 0.2, 1e-6);
    // The brightest pixel is the one where the camera-bulb half vector is the quad's normal.
    const auto [px, py] = shiny::brightest(r.object);
    const auto [mx, my] = pixel_of(job, shiny::kMirrorPoint);
    EXPECT_EQ(px, mx);
    EXPECT_EQ(py, my);
    // Its value (the quad is black but for its highlight; one ray a pixel) is the Blinn-Phong
    // integral over the bulb at the point the pixel's ray meets: 72 stratified points on the bulb
    // against 40 000 here.
    const double peak = r.object.pixel(px, py)[1], expected = shiny::bulb_highlight(shiny::quad_point(job, px, py));
    EXPECT_NEAR(peak, expected, 0.01 * expected);
    // Off the peak the same holds, and the highlight falls off: 4 pixels away it is under a tenth.
    for (auto [x, y] : {std::pair{px + 1, py}, std::pair{px, py - 1}, std::pair{px - 2, py + 1}}) {
        const double e = shiny::bulb_highlight(shiny::quad_point(job, x, y));
        EXPECT_NEAR(r.object.pixel(x, y)[1], e, 0.01 * e + 1e-6) << x << ", " << y;
    }
    EXPECT_LT(r.object.pixel(px + 4, py)[1], 0.1 * peak);
}

TEST(CompositorSpecular, ALampHiddenBehindAnOccluderGivesNoHighlight) {
    const ibl::CompositeJob open = shiny::job(false), hidden = shiny::job(true);
    const ibl::CompositeResult a = composite(open), b = composite(hidden);
    // The camera still sees the bulb (its colour is the same), but the quad around the mirror
    // point does not.
    EXPECT_NEAR(b.lamp_rgb[0].g, 0.2, 1e-6);
    const auto [mx, my] = pixel_of(hidden, shiny::kMirrorPoint);
    const double open_peak = a.object.pixel(mx, my)[1];
    ASSERT_GT(open_peak, 0.5 * shiny::bulb_highlight(shiny::kMirrorPoint));
    for (int y = my - 2; y <= my + 2; ++y)
        for (int x = mx - 2; x <= mx + 2; ++x) EXPECT_EQ(b.object.pixel(x, y)[1], 0.0f) << x << ", " << y;
}

TEST(CompositorSpecular, HighlightOfAProbeLightSitsAtTheMirrorOfItsRotatedDirection) {
    // A black probe turned 90° about +Y with one bright pixel, where the reflected view from the
    // mirror point meets it: its light (median cut) must come back in the world direction the
    // probe gives that pixel, as the hemisphere's triangles do.
    ibl::Probe probe(uniform_image(256, 128, 1.0f), ibl::ProbeLayout::LatLong, 90.0);
    const glm::dvec2 at = probe.pixel_position(shiny::reflected_view());
    const int bx = int(at.x), by = int(at.y);
    ibl::Image radiance = uniform_image(256, 128, 0.0f);
    for (int c = 0; c < 3; ++c) radiance.pixel(bx, by)[c] = 1000.0f;
    probe = ibl::Probe(std::move(radiance), ibl::ProbeLayout::LatLong, 90.0);
    const dvec3 l = *probe.pixel_direction(bx, by);
    const double irradiance = 1000.0 * probe.solid_angles()[std::size_t(by) * 256 + std::size_t(bx)];

    ibl::CompositeJob job = base_job(false, false, false);
    job.supersampling = 1;
    job.objects.push_back({"quad", shiny::shiny_quad(50.0), {}});
    job.distant = probe;
    job.distant_weight = 2.0;
    const ibl::CompositeResult r = composite(job);

    // Where the camera ray reflects into l: the ray (l.x, -l.y, l.z) from the camera.
    const dvec3 camera(0.0, 2.5, 3.5), view(l.x, -l.y, l.z);
    const dvec3 mirror = camera + view * ((camera.y - shiny::kQuadHeight) / l.y);
    const auto [mx, my] = pixel_of(job, mirror);
    const auto [px, py] = shiny::brightest(r.object);
    EXPECT_LE(std::abs(px - mx), 1) << px << " vs " << mx;
    EXPECT_LE(std::abs(py - my), 1) << py << " vs " << my;
    // Blinn-Phong of a directional light at h = n: k_s (s + 8) / (8π) · w E cos θ.
    const double expected = shiny::kSpecular * (50.0 + 8.0) / (8.0 * M_PI) * 2.0 * irradiance * l.y;
    EXPECT_NEAR(r.object.pixel(px, py)[1], expected, 0.01 * expected);
}

TEST(CompositorSpecular, ZeroSpecularAddsExactlyNothing) {
    // A black-specular box under a lamp and a probe gives, bit for bit, the composite of a shiny
    // box with every highlight source switched off: the diffuse-only path, untouched.
    ibl::CompositeJob dull = base_job(true, true, true), unlit = base_job(true, true, true);
    dull.objects[0].model.materials[0].specular = glm::vec3(0.0f);
    unlit.objects[0].model.materials[0].specular = glm::vec3(0.5f);
    unlit.specular_probe_lights = 0;
    unlit.specular_lamp_samples = 0;
    const ibl::CompositeResult a = composite(dull), b = composite(unlit);
    for (std::size_t i = 0; i < a.composite.pixel_count() * 3; ++i) {
        ASSERT_EQ(a.composite.data()[i], b.composite.data()[i]) << "value " << i;
        ASSERT_EQ(a.object.data()[i], b.object.data()[i]) << "value " << i;
    }
    // And the highlights are there when the sources are.
    unlit.specular_probe_lights = 64;
    unlit.specular_lamp_samples = 64;
    const ibl::CompositeResult shiny = composite(unlit);
    double added = 0.0;
    for (std::size_t i = 0; i < a.object.pixel_count() * 3; ++i) added += shiny.object.data()[i] - a.object.data()[i];
    EXPECT_GT(added, 0.0);
}


/// A horizontal square of the lamp (placed at x = -1.2): its mesh, and whether the ray through
/// pixel (x, y)'s centre crosses it.
struct LampSquare {
    double x, height, half;
    std::vector<glm::vec3> corners() const {
        const float lo = float(x - half), hi = float(x + half), h = float(height), z = float(half);
        return {glm::vec3(lo, h, -z), glm::vec3(hi, h, -z), glm::vec3(hi, h, z), glm::vec3(lo, h, z)};
    }
    bool covers(const ibl::CompositeJob& job, int px, int py) const {
        const dvec3 q = plane_point(job, px, py, height);
        return std::abs(q.x - (x - 1.2)) <= half && std::abs(q.z) <= half;
    }
};

/// The base lamp with a bulb (y = 1.5) large enough to cover tens of pixels and its shade
/// (y = 1.55, above it, between it and the camera) where `shade` puts it.
ibl::CompositeJob large_bulb_job(const LampSquare& bulb, const LampSquare& shade) {
    ibl::CompositeJob job = base_job(true, false, false);
    job.lamps[0].model.meshes[0].positions = bulb.corners();
    job.lamps[0].model.meshes[1].positions = shade.corners();
    return job;
}

TEST(CompositorLampColour, ComesOnlyFromThePixelsWhereTheCameraSeesTheLightPart) {
    // The shade hides part of the bulb from the camera (which looks down on both). A local image
    // whose every pixel differs tells which pixels the colour came from: those whose centres the
    // bulb covers and the shade does not.
    const LampSquare bulb{0.0, 1.5, 0.4}, shade{0.3, 1.55, 0.3};
    ibl::CompositeJob job = large_bulb_job(bulb, shade);
    for (int y = 0; y < kHeight; ++y)
        for (int x = 0; x < kWidth; ++x)
            for (int c = 0; c < 3; ++c) job.local.pixel(x, y)[c] = float(0.1 + 0.01 * x + 0.001 * y);
    double visible_sum = 0.0, all_sum = 0.0;
    int visible = 0, covered = 0;
    for (int y = 0; y < kHeight; ++y)
        for (int x = 0; x < kWidth; ++x) {
            if (!bulb.covers(job, x, y)) continue;
            const double value = job.local.pixel(x, y)[1];
            all_sum += value;
            ++covered;
            if (shade.covers(job, x, y)) continue;
            visible_sum += value;
            ++visible;
        }
    ASSERT_GT(visible, 10);
    ASSERT_LT(visible, covered - 10);  // Many hidden: the test tells the two apart.
    const ibl::CompositeResult r = composite(job);
    EXPECT_NEAR(r.lamp_rgb[0].g, visible_sum / visible, 1e-6) << "all covered: " << all_sum / covered;

    // A shade that hides the whole bulb: a warning naming the lamp, and the colour of the pixels
    // the bulb covers (the shade's, in a photograph).
    job.lamps[0].model.meshes[1].positions = LampSquare{0.0, 1.55, 1.0}.corners();
    job.name = "job.json";
    ibl::test::CapturedWarnings warnings;
    const ibl::CompositeResult hidden = composite(job);
    EXPECT_TRUE(warnings.any_containing("job.json: lamps[0]: the camera sees none of the light part of lamp"));
    EXPECT_NEAR(hidden.lamp_rgb[0].g, all_sum / covered, 1e-6);
}

TEST(CompositorLampColour, AUniformlyBrightQuadReadsExactlyItsValue) {
    // Every pixel the bulb covers is 1.0, the background beside it 0.1: the colour is 1.0, not a
    // blend with the background at its silhouette (its corners and centres read 0.367 before).
    const LampSquare bulb{0.0, 1.5, 0.4}, shade{6.0, 1.55, 0.1};  // the shade out of the way
    ibl::CompositeJob job = large_bulb_job(bulb, shade);
    int covered = 0;
    for (int y = 0; y < kHeight; ++y)
        for (int x = 0; x < kWidth; ++x) {
            covered += bulb.covers(job, x, y);
            for (int c = 0; c < 3; ++c) job.local.pixel(x, y)[c] = bulb.covers(job, x, y) ? 1.0f : 0.1f;
        }
    ASSERT_GT(covered, 10);
    const ibl::CompositeResult r = composite(job);
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(r.lamp_rgb[0][c], 1.0, 1e-6);
}

TEST(CompositorLampEmission, AGivenRadianceOrPowerLightsAsThePhotographedBulbDoes) {
    // The shiny quad's bulb photographed at 0.2 with near weight 400 emits radiance 80; given as
    // radiance 80, or as its power Φ = π L A over its 4 cm square, at weight 1, over a photograph
    // whose pixels no longer matter (the bulb's now read 0.05), it lights the quad the same.
    const ibl::CompositeResult photographed = composite(shiny::job(false));
    const double area = std::pow(2.0 * shiny::kBulbHalf, 2.0);
    for (const bool as_power : {false, true}) {
        ibl::CompositeJob given = shiny::job(false);
        given.near_weight = 1.0;
        given.local = uniform_image(kWidth, kHeight, 0.05f);
        (as_power ? given.lamps[0].power : given.lamps[0].radiance) = dvec3(as_power ? 80.0 * M_PI * area : 80.0);
        const ibl::CompositeResult r = composite(given);
        ASSERT_EQ(r.lamp_rgb.size(), 1u);
        // The area from the mesh's float corners: 80 within float rounding.
        for (int c = 0; c < 3; ++c) EXPECT_NEAR(r.lamp_rgb[0][c], 80.0, 80.0 * 1e-6) << as_power;
        const auto [px, py] = shiny::brightest(photographed.object);
        const double peak = photographed.object.pixel(px, py)[1];
        ASSERT_GT(peak, 0.0);
        EXPECT_NEAR(r.object.pixel(px, py)[1], peak, 1e-5 * peak) << as_power;
    }
    // Given, the lamp may stand outside the picture; photographed, it may not.
    ibl::CompositeJob outside = shiny::job(false);
    outside.lamps[0].placement.translation = dvec3(40.0, 0.0, 0.0);
    EXPECT_THROW(composite(outside), ibl::Error);
    outside.lamps[0].radiance = dvec3(80.0);
    outside.near_weight = 1.0;
    EXPECT_NO_THROW(composite(outside));
}

TEST(CompositorProgress, ReportsEveryStageUpToOneAndCancelsByThrowing) {
    ibl::CompositeJob job = base_job(true, true, true);
    job.near_weight.reset();  // "auto": two calibration solves as well.
    std::vector<std::pair<std::string, double>> calls;
    composite(job, [&](const std::string& stage, double fraction) { calls.emplace_back(stage, fraction); });
    ASSERT_GE(calls.size(), 5u);
    for (std::size_t i = 1; i < calls.size(); ++i) EXPECT_GE(calls[i].second, calls[i - 1].second) << i;
    EXPECT_EQ(calls.back(), (std::pair<std::string, double>{"done", 1.0}));
    std::vector<std::string> stages;
    for (const auto& [stage, fraction] : calls)
        if (stages.empty() || stages.back() != stage) stages.push_back(stage);
    EXPECT_EQ(stages, (std::vector<std::string>{"calibration solve", "calibration (near light) solve", "with-objects solve",
                                                "without-objects solve", "shading", "done"}));

    // A callback that throws stops the composite with its exception.
    struct Cancelled {};
    EXPECT_THROW(composite(job, [](const std::string& stage, double) {
                     if (stage == "shading") throw Cancelled{};
                 }),
                 Cancelled);
}

TEST(CompositorOutput, AFailedExrWriteLeavesNoPartialFile) {
    const auto dir = std::filesystem::temp_directory_path() / "ibl_test_composite_exr";
    std::filesystem::remove_all(dir);
    std::filesystem::create_directories(dir);
    auto layers = [](int size, unsigned seed) {
        ibl::CompositeResult r;
        for (ibl::Image* image : {&r.composite, &r.e2_with, &r.e2_without, &r.object}) *image = ibl::Image(size, size, 3);
        r.mask = ibl::Image(size, size, 1);
        // Noise does not compress: the file is about its raw size.
        for (ibl::Image* image : {&r.composite, &r.mask, &r.e2_with, &r.e2_without, &r.object})
            for (std::size_t i = 0; i < image->pixel_count() * std::size_t(image->channels()); ++i)
                image->data()[i] = float((seed = seed * 1664525u + 1013904223u) >> 8) / float(1 << 24);
        return r;
    };
    const auto path = dir / "composite.exr";
    ibl::write_composite_exr(layers(8, 1), path);
    std::ifstream before_file(path, std::ios::binary);
    const std::string before((std::istreambuf_iterator<char>(before_file)), {});
    ASSERT_GT(before.size(), 0u);

    // Writes beyond 64 KiB fail (EFBIG): the 3.4 MB composite fails half-written.
    {
        FileSizeLimit limit(64 * 1024);
        const std::string error = ibl::test::error_of([&] { ibl::write_composite_exr(layers(256, 2), path); });
        EXPECT_NE(error.find(path.string() + ": cannot write the composite EXR"), std::string::npos) << error;
        const std::string fresh = ibl::test::error_of([&] { ibl::write_composite_exr(layers(256, 3), dir / "new.exr"); });
        EXPECT_FALSE(fresh.empty());
    }
    // The old file is there whole, the new one not at all, and no temporary is left behind.
    std::ifstream after_file(path, std::ios::binary);
    const std::string after((std::istreambuf_iterator<char>(after_file)), {});
    EXPECT_EQ(after, before);
    EXPECT_FALSE(std::filesystem::exists(dir / "new.exr"));
    std::vector<std::string> names;
    for (const auto& entry : std::filesystem::directory_iterator(dir)) names.push_back(entry.path().filename().string());
    EXPECT_EQ(names, std::vector<std::string>{"composite.exr"});
    std::filesystem::remove_all(dir);
}

}  // namespace

namespace {

/// A 1.4 m square facing up, matte, its material's colour times a texture whose left half (u < 0.5,
/// towards -x) is red and right half green; or without the texture and the colour its mean.
ibl::Scene textured_quad(bool textured) {
    ibl::Scene scene;
    scene.materials.push_back({});
    scene.materials[0].name = "painted";
    scene.materials[0].specular = glm::vec3(0.0f);
    scene.materials[0].diffuse = textured ? glm::vec3(1.0f) : glm::vec3(0.5f, 0.5f, 0.0f);
    ibl::Mesh mesh;
    mesh.name = "quad";
    add_quad(mesh, dvec3(0.0, shiny::kQuadHeight, 0.3), dvec3(0.7, 0, 0), dvec3(0, 0, 0.7), dvec3(0, 1, 0));
    for (const auto& p : mesh.positions) mesh.uvs.push_back({(p.x + 0.7f) / 1.4f, (p.z - 0.3f + 0.7f) / 1.4f});
    if (textured) {
        ibl::Texture texture;
        texture.image = ibl::Image(8, 8, 3);
        for (int y = 0; y < 8; ++y)
            for (int x = 0; x < 8; ++x) texture.image.pixel(x, y)[x < 4 ? 0 : 1] = 1.0f;
        scene.textures.push_back(std::move(texture));
        scene.materials[0].diffuse_texture = 0;
    }
    scene.meshes.push_back(std::move(mesh));
    return scene;
}

}  // namespace

// A textured object is shaded with its texture's colour at each point, lit by the solved light:
// with the texture's mean as its albedo the solve is the untextured quad's, so the red half shows
// twice the untextured red and no green, the green half the reverse.
TEST(CompositorTexture, ObjectsShowTheirDiffuseTexture) {
    auto run = [](bool textured) {
        ibl::CompositeJob job = base_job(true, true, false);
        job.supersampling = 1;
        job.objects.push_back({"quad", textured_quad(textured), {}});
        return ibl::composite(job);
    };
    const ibl::CompositeResult textured = run(true), plain = run(false);
    const ibl::CompositeJob probe_job = base_job(false, false, false);
    int red = 0, green = 0;
    for (int y = 0; y < kHeight; ++y)
        for (int x = 0; x < kWidth; ++x) {
            const dvec3 p = shiny::quad_point(probe_job, x, y);
            const double u = (p.x + 0.7) / 1.4, v = (p.z - 0.3 + 0.7) / 1.4;
            if (textured.mask.pixel(x, y)[0] < 1.0f || v < 0.1 || v > 0.9) continue;
            const float* t = textured.object.pixel(x, y);
            const float* q = plain.object.pixel(x, y);
            if (u > 0.1 && u < 0.4) {
                ++red;
                EXPECT_NEAR(t[0], 2.0f * q[0], 0.02f * q[0]) << x << ", " << y;
                EXPECT_LT(t[1], 0.01f * t[0]) << x << ", " << y;
            } else if (u > 0.6 && u < 0.9) {
                ++green;
                EXPECT_NEAR(t[1], 2.0f * q[1], 0.02f * q[1]) << x << ", " << y;
                EXPECT_LT(t[0], 0.01f * t[1]) << x << ", " << y;
            }
        }
    EXPECT_GT(red, 20);
    EXPECT_GT(green, 20);
}
