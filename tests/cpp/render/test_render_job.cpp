// The render job: the whole pipeline the front ends share, from its JSON file to the files it
// writes.
#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "ibl/color.hpp"
#include "ibl/demo_scene.hpp"
#include "ibl/image_io.hpp"
#include "ibl/render_job.hpp"
#include "ibl/tone_mapping.hpp"
#include "test_support.hpp"

namespace {

namespace fs = std::filesystem;
using ibl::test::error_of;

struct Folder {
    fs::path path = fs::temp_directory_path() /
                    ("ibl_render_job_" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()) + "_" +
                     ::testing::UnitTest::GetInstance()->current_test_info()->name());
    Folder() { fs::create_directories(path); }
    ~Folder() { fs::remove_all(path); }
    fs::path write(const std::string& name, const std::string& text) const {
        std::ofstream(path / name) << text;
        return path / name;
    }
};

/// A job small enough to render in a moment on llvmpipe.
ibl::RenderJob small_demo_job() {
    ibl::RenderJob job;
    job.render.width = 96;
    job.render.height = 54;
    job.render.shadow_map_size = 256;
    job.lights.count = 16;
    job.render.shadowed_lights = 4;
    job.sky.width = 128;
    // The bake, coarse: a twelfth of the default's rays (the sanitized build pays for every one).
    job.indirect_light.spacing = 4.0;
    job.indirect_light.rays = 16;
    return job;
}

double largest_difference(const ibl::Image& a, const ibl::Image& b) {
    EXPECT_EQ(a.width(), b.width());
    EXPECT_EQ(a.height(), b.height());
    EXPECT_EQ(a.channels(), b.channels());
    double worst = 0.0;
    for (std::size_t i = 0; i < a.pixel_count() * std::size_t(a.channels()); ++i) worst = std::max(worst, double(std::abs(a.data()[i] - b.data()[i])));
    return worst;
}

TEST(RenderJob, DefaultsAreTheCommandLinesDefaults) {
    const ibl::RenderJob job;
    EXPECT_TRUE(job.model.empty());
    EXPECT_TRUE(job.probe.empty());
    EXPECT_EQ(job.lights.method, ibl::LightMethod::MedianCut);
    EXPECT_EQ(job.render.width, 1280);
    EXPECT_EQ(job.render.height, 720);
    EXPECT_EQ(job.render.shadowed_lights, -1);
    EXPECT_EQ(job.render.light_groups, 32);
    EXPECT_EQ(job.tone.op, ibl::ToneOperator::Aces);
    EXPECT_TRUE(job.tone.auto_exposure);
    EXPECT_FALSE(job.background.has_value());
}

TEST(RenderJob, RendersTheDemoAndWritesBothFiles) {
    const Folder folder;
    ibl::RenderJob job = small_demo_job();
    job.image = folder.path / "render.png";
    job.hdr = folder.path / "render.exr";
    std::vector<ibl::RenderStep> steps;
    const ibl::RenderJobResult result = ibl::run_render_job(job, [&](const ibl::RenderStep& s) { steps.push_back(s); });

    EXPECT_EQ(result.model, "the demo scene");
    EXPECT_EQ(result.lights.lights.size(), 16u);
    EXPECT_EQ(result.report.shadowed_lights, 4);
    EXPECT_EQ(result.report.shadow_map_size, 256);
    EXPECT_EQ(result.report.shadow_map_updates, 1);
    EXPECT_EQ(result.camera.name, "overview");  // the cloister's first camera
    ASSERT_EQ(result.hdr.width(), 96);
    ASSERT_EQ(result.hdr.height(), 54);

    // The files hold what the result holds: the HDR frame exactly, the display image to 8 bits.
    EXPECT_EQ(largest_difference(ibl::read_image(job.hdr).image, result.hdr), 0.0);
    ibl::test::CapturedWarnings linearised;  // read_image decodes the PNG's sRGB, and says so
    ibl::Image stored = ibl::read_image(job.image).image;
    for (std::size_t i = 0; i < stored.pixel_count() * 3; ++i) stored.data()[i] = float(ibl::linear_to_srgb(stored.data()[i]));
    EXPECT_LE(largest_difference(stored, result.display), 0.5 / 255.0 + 1e-4);
    // The display image is the job's tone mapping of the frame (GPU pass within a code value of the CPU).
    EXPECT_LE(largest_difference(ibl::tone_map(result.hdr, job.tone), result.display), 1.0 / 255.0 + 1e-6);

    // Every stage reported its start then its end, in order, with the share done before it.
    ASSERT_EQ(steps.size(), 18u);  // nine stages, the indirect light's bake among them
    for (std::size_t i = 0; i < steps.size(); i += 2) {
        EXPECT_FALSE(steps[i].done) << steps[i].stage;
        EXPECT_TRUE(steps[i + 1].done) << steps[i].stage;
        EXPECT_EQ(steps[i].stage, steps[i + 1].stage);
        EXPECT_DOUBLE_EQ(steps[i].fraction, double(i / 2) / 9.0);
        EXPECT_GE(steps[i + 1].seconds, 0.0);
    }
    EXPECT_EQ(steps.front().stage, "building the demo cloister");
    EXPECT_NE(steps[1].detail.find("triangles"), std::string::npos);
    EXPECT_EQ(steps[6].stage, "baking the indirect light");
    EXPECT_NE(steps[7].detail.find("bounces"), std::string::npos);
    EXPECT_EQ(steps.back().stage, "writing");
}

TEST(RenderJob, JobFileGivesTheSamePictureAsTheSameFieldsInCode) {
    const Folder folder;
    ibl::RenderJob in_code = small_demo_job();
    in_code.camera = "courtyard";
    in_code.tone.op = ibl::ToneOperator::Reinhard;
    const fs::path file = folder.write("job.json", R"({
        "lights": {"count": 16},
        "render": {"width": 96, "height": 54, "shadow_map_size": 256, "shadowed_lights": 4},
        "sky": {"width": 128},
        "camera": "courtyard",
        "tone": {"op": "reinhard", "auto_exposure": true},
        "indirect": {"bake": true, "spacing": 4, "rays": 16},
        "image": "out.png"
    })");
    const ibl::RenderJob loaded = ibl::load_render_job(file);
    EXPECT_EQ(loaded.image, folder.path / "out.png");  // relative to the job file's folder
    EXPECT_EQ(largest_difference(ibl::run_render_job(loaded).hdr, ibl::run_render_job(in_code).hdr), 0.0);
    EXPECT_TRUE(fs::exists(folder.path / "out.png"));
}

TEST(RenderJob, JobFileErrorsNameTheFileAndTheField) {
    const Folder folder;
    const auto error_for = [&](const std::string& text) {
        return error_of([&] { ibl::load_render_job(folder.write("job.json", text)); });
    };
    EXPECT_EQ(error_for(R"({"rendr": {}})").rfind("job.json: rendr: unknown field (expected one of: model,", 0), 0u);
    EXPECT_EQ(error_for(R"({"render": {"width": 0}})"), "job.json: render.width: expected an integer in 1..16384, got 0");
    EXPECT_EQ(error_for(R"({"lights": {"count": 49}})"),
              "job.json: lights: median-cut makes 2^k lights; 49 is not a power of two (try 32 or 64)");
    EXPECT_NE(error_for(R"({"lights": {"method": "best"}})").find("job.json: lights.method: "), std::string::npos);
    EXPECT_NE(error_for(R"({"tone": {"op": "aces", "gamma": -1}})").find("job.json: tone.gamma: must be positive"),
              std::string::npos);
    EXPECT_EQ(error_for(R"({"camera": {"position": [0, 1, 2], "target": [0, 1, 2]}})"),
              "job.json: camera: the position and the target coincide");
    EXPECT_EQ(error_for(R"({"camera": {"position": [0, 1, 5], "target": [0, 1, 0], "near_plane": 0.1}})"),
              "job.json: camera: give near_plane and far_plane together, or neither");
    const ibl::RenderJob clipped = ibl::load_render_job(folder.write(
        "job.json", R"({"camera": {"position": [0, 1, 5], "target": [0, 1, 0], "up": [0, 0, -1], "near_plane": 0.5, "far_plane": 80}})"));
    ASSERT_TRUE(clipped.view.has_value());
    EXPECT_EQ(clipped.view->up, glm::dvec3(0, 0, -1));
    EXPECT_EQ(clipped.view->near_plane, 0.5);
    EXPECT_EQ(clipped.view->far_plane, 80.0);
    EXPECT_EQ(error_for(R"({"background": "yes"})"), "job.json: background: expected true or false, got string");
    EXPECT_EQ(error_for("{\"model\": ").rfind("job.json: not valid JSON: ", 0), 0u);
    EXPECT_EQ(error_of([&] { ibl::load_render_job(folder.path / "none.json"); }),
              (folder.path / "none.json").string() + ": cannot open the job file");
}

TEST(RenderJob, MistakesFailBeforeAnyWork) {
    const Folder folder;
    ibl::RenderJob job = small_demo_job();
    job.render.width = 0;
    EXPECT_EQ(error_of([&] { ibl::validate(job); }), "render size 0x54: width and height must be 1 to 16384 pixels");
    job = small_demo_job();
    job.lights.count = 49;
    EXPECT_EQ(error_of([&] { ibl::run_render_job(job); }),
              "lights: median-cut makes 2^k lights; 49 is not a power of two (try 32 or 64)");
    job = small_demo_job();
    job.image = folder.path / "render.exr";
    EXPECT_EQ(error_of([&] { ibl::validate(job); }),
              job.image.string() + ": the display image must be .png, .jpg, .jpeg, .tif, .tiff");
    job = small_demo_job();
    job.hdr = folder.path / "no" / "render.exr";
    EXPECT_NE(error_of([&] { ibl::validate(job); }).find("does not exist"), std::string::npos);
    job = small_demo_job();
    job.probe = folder.path / "missing.exr";
    EXPECT_EQ(error_of([&] { ibl::validate(job); }), job.probe.string() + ": no such file");
    EXPECT_FALSE(fs::exists(folder.path / "render.exr"));
}

TEST(RenderJob, ModelAndProbeComeByTheJobsRules) {
    const Folder folder;
    ibl::RenderJob job = small_demo_job();
    job.probe_options.rotation_degrees = 90.0;
    const ibl::Probe sky = ibl::job_probe(job);  // no probe file: the built-in sky, turned as asked
    EXPECT_EQ(sky.width(), 128);
    EXPECT_EQ(sky.rotation_degrees(), 90.0);
    EXPECT_EQ(ibl::job_scene(job).triangle_count(), ibl::make_demo_scene().triangle_count());
    job.model = folder.path / "missing.obj";
    EXPECT_EQ(error_of([&] { ibl::job_scene(job); }), job.model.string() + ": no such file");
}

TEST(RenderJob, CameraByNameByViewOrByDefault) {
    ibl::Scene scene;
    ibl::Mesh mesh;
    mesh.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
    mesh.normals = {{0, 0, 1}, {0, 0, 1}, {0, 0, 1}};
    mesh.indices = {0, 1, 2};
    scene.meshes.push_back(mesh);
    ibl::RenderJob job;
    // No cameras in the scene: a three-quarter view of the bounds.
    const ibl::Camera framing = ibl::Camera::framing(scene.bounds());
    EXPECT_EQ(ibl::job_camera(job, scene).position, framing.position);

    ibl::Camera saved;
    saved.name = "front";
    saved.position = {0, 0, 9};
    scene.cameras.push_back(saved);
    EXPECT_EQ(ibl::job_camera(job, scene).position, saved.position);  // the first camera
    job.camera = "front";
    EXPECT_EQ(ibl::job_camera(job, scene).name, "front");

    job.camera = "1,2,3:0,0,0:30";
    const ibl::Camera view = ibl::job_camera(job, scene);
    EXPECT_EQ(view.position, glm::dvec3(1, 2, 3));
    EXPECT_EQ(view.target, glm::dvec3(0, 0, 0));
    EXPECT_EQ(view.vertical_fov_degrees, 30.0);
    EXPECT_EQ(view.up, glm::dvec3(0, 1, 0));
    job.camera = "0,9,0:0,0,0:40:0,0,-1";  // straight down, screen up towards -Z
    EXPECT_EQ(ibl::job_camera(job, scene).up, glm::dvec3(0, 0, -1));
    job.camera = "0,9,0:0,0,0:40:0,2,0";
    EXPECT_NE(error_of([&] { ibl::job_camera(job, scene); }).find("the up vector is zero or along the view direction"),
              std::string::npos);

    job.camera = "1,2:3";
    const std::string error = error_of([&] { ibl::job_camera(job, scene); });
    EXPECT_NE(error.find("camera 1,2:3: expected a camera name or \"px,py,pz:tx,ty,tz[:fov[:ux,uy,uz]]\""),
              std::string::npos);
    EXPECT_NE(error.find("the model has cameras: front"), std::string::npos);
    job.camera = "1,1,1:1,1,1";
    EXPECT_EQ(error_of([&] { ibl::job_camera(job, scene); }), "camera 1,1,1:1,1,1: the position and the target coincide");
    job.camera = "0,0,5:0,0,0:180";
    EXPECT_NE(error_of([&] { ibl::job_camera(job, scene); }).find("0 to 180"), std::string::npos);
}

}  // namespace
