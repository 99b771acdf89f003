// Known answers of near-light compositing (the second paper's Figures 12, 13 and 15): no object
// leaves the photograph as it is; a box under a lamp shadows the floor on its far side along the
// line from the lamp; a lamp at E1 = 0 gives the distant-only result; the lamp's shadow is in the
// near-light composite and not in the distant-only one; "auto" finds the weight that made the
// photograph; bad jobs name their field.
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>

#include <glm/geometric.hpp>
#include <gtest/gtest.h>

#include "ibl/compositor.hpp"
#include "ibl/error.hpp"
#include "ibl/image_io.hpp"
#include "test_support.hpp"

using ibl::test::uniform_image;

namespace {

using glm::dvec3;

constexpr int kWidth = 64, kHeight = 48;

/// Adds the two triangles of the quad with corners c ± u ± v, front facing `normal`.
void add_quad(ibl::Mesh& mesh, dvec3 c, dvec3 u, dvec3 v, dvec3 normal) {
    if (glm::dot(glm::cross(u, v), normal) < 0.0) std::swap(u, v);
    const auto base = std::uint32_t(mesh.positions.size());
    for (const dvec3& p : {c - u - v, c + u - v, c + u + v, c - u + v}) {
        mesh.positions.push_back(glm::vec3(p));
        mesh.normals.push_back(glm::vec3(normal));
    }
    mesh.indices.insert(mesh.indices.end(), {base, base + 1, base + 2, base, base + 2, base + 3});
}

/// A box of half-size h standing on y = 0 at the origin, albedo 0.2 (little light reflected on
/// the floor, so the floor away from the shadow keeps its value).
ibl::Scene box_model(double h) {
    ibl::Scene scene;
    scene.materials.push_back({});
    scene.materials[0].name = "grey";
    scene.materials[0].diffuse = glm::vec3(0.2f);
    ibl::Mesh mesh;
    mesh.name = "box";
    for (int axis = 0; axis < 3; ++axis)
        for (double sign : {-1.0, 1.0}) {
            dvec3 n(0.0), u(0.0), v(0.0);
            n[axis] = sign;
            u[(axis + 1) % 3] = h;
            v[(axis + 2) % 3] = h;
            add_quad(mesh, dvec3(0.0, h, 0.0) + n * h, u, v, n);
        }
    scene.meshes.push_back(std::move(mesh));
    return scene;
}

/// A lamp: a 0.2 m "bulb" facing down at height 1.5, under a "shade" facing up.
ibl::Scene lamp_model() {
    ibl::Scene scene;
    scene.materials.resize(2);
    scene.materials[0].name = "bulb";
    scene.materials[1].name = "shade";
    ibl::Mesh bulb, shade;
    bulb.name = "bulb";
    add_quad(bulb, dvec3(0.0, 1.5, 0.0), dvec3(0.1, 0, 0), dvec3(0, 0, 0.1), dvec3(0, -1, 0));
    shade.name = "shade";
    shade.material = 1;
    add_quad(shade, dvec3(0.0, 1.55, 0.0), dvec3(0.15, 0, 0), dvec3(0, 0, 0.15), dvec3(0, 1, 0));
    scene.meshes = {bulb, shade};
    return scene;
}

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
}

TEST(CompositorBadInput, JobFileNamesTheDistantLayout) {
    const auto dir = std::filesystem::temp_directory_path() / "ibl_test_compositor";
    std::filesystem::create_directories(dir);
    ibl::write_image(uniform_image(kWidth, kHeight, 0.2f), dir / "local.exr");
    ibl::write_image(uniform_image(32, 16, 0.05f), dir / "probe.exr");
    auto write_job = [&](const std::string& layout) {
        std::ofstream(dir / "job.json") << R"({"local_image": "local.exr",
            "camera": {"position": [0, 2.5, 3.5], "target": [0, 0.3, 0], "vertical_fov_degrees": 45},
            "distant": {"image": "probe.exr", "layout": ")" << layout << R"("},
            "floor": {"albedo": [0.5, 0.5, 0.5]}, "radiosity": {"patch_size": 0.3}})";
    };
    write_job("angular");
    expect_error_naming([&] { ibl::load_composite_job(dir / "job.json"); }, "job.json: distant.layout");
    write_job("latlong");
    const ibl::CompositeJob job = ibl::load_composite_job(dir / "job.json");
    EXPECT_EQ(job.local.width(), kWidth);
    EXPECT_DOUBLE_EQ(job.patch_size, 0.3);
    ASSERT_TRUE(job.distant.has_value());
    std::filesystem::remove_all(dir);
}

}  // namespace
