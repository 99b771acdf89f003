// The calibration viewer under a virtual X server: the floor square is drawn where the
// compositor's projection puts it, lamps' light parts and objects in their colours, the point
// pairs' marks at the clicked pixels; a nudge key moves the camera as documented; Enter saves a
// job that loads back with the nudged camera and every other field as it was. Screenshots are
// left under /tmp/ibl_test_<name>_<pid>/ for a person to look at.
#include <cmath>
#include <fstream>
#include <optional>

#include <glm/geometric.hpp>
#include <glm/trigonometric.hpp>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "ibl/calibration_viewer.hpp"
#include "ibl/camera_calibration.hpp"
#include "ibl/compositor.hpp"
#include "ibl/image_io.hpp"
#include "ibl/log.hpp"
#include "test_data.hpp"
#include "test_support.hpp"
#include "virtual_display.hpp"

namespace {

using glm::dvec2;
using glm::dvec3;
using Json = nlohmann::ordered_json;

const glm::ivec2 kSize(320, 240);

using CalibrationViewerTest = ibl::test::VirtualDisplayTest;

ibl::Camera job_camera() {
    ibl::Camera c;
    c.position = dvec3(0.0, 2.5, 3.5);
    c.target = dvec3(0.0, 0.3, 0.0);
    c.vertical_fov_degrees = 45.0;
    return c;
}

/// A job in `dir`: a grey 320x240 photograph, a 2 m floor, a 0.2 m box at the centre, a lamp whose
/// bulb hangs at 0.6 m; with `points`, eight points on the floor's edges as the job camera sees
/// them (so the camera solves to itself).
std::filesystem::path write_job(const std::filesystem::path& dir, bool points) {
    ibl::write_image(ibl::test::uniform_image(kSize.x, kSize.y, 0.1f), dir / "local.exr");
    std::ofstream(dir / "box.obj") << "o box\nv -0.1 0 -0.1\nv 0.1 0 -0.1\nv 0.1 0.2 -0.1\nv -0.1 0.2 -0.1\n"
                                      "v -0.1 0 0.1\nv 0.1 0 0.1\nv 0.1 0.2 0.1\nv -0.1 0.2 0.1\n"
                                      "f 5 6 7 8\nf 2 1 4 3\nf 4 8 7 3\nf 1 2 6 5\nf 1 5 8 4\nf 6 2 3 7\n";
    std::ofstream(dir / "lamp.mtl") << "newmtl bulb\nKd 0 0 0\nnewmtl shade\nKd 0.6 0.6 0.6\n";
    std::ofstream(dir / "lamp.obj") << "mtllib lamp.mtl\no bulb\nusemtl bulb\nv -0.1 0.6 -0.1\nv 0.1 0.6 -0.1\nv 0.1 0.6 0.1\n"
                                       "v -0.1 0.6 0.1\nf 1 2 3 4\no shade\nusemtl shade\nv -0.15 0.65 -0.15\n"
                                       "v -0.15 0.65 0.15\nv 0.15 0.65 0.15\nv 0.15 0.65 -0.15\nf 5 6 7 8\n";
    Json job;
    job["local_image"] = "local.exr";
    job["camera"] = {{"position", {0, 2.5, 3.5}}, {"target", {0, 0.3, 0}}, {"vertical_fov_degrees", 45},
                     {"image_size", {kSize.x, kSize.y}}};
    if (points) {
        Json list = Json::array();
        // Off the corners and edge midpoints, where the test looks for the outline.
        for (const dvec3 w : {dvec3(-0.5, 0, -1), dvec3(0.5, 0, -1), dvec3(-0.5, 0, 1), dvec3(0.5, 0, 1),
                              dvec3(-1, 0, -0.5), dvec3(-1, 0, 0.5), dvec3(1, 0, -0.5), dvec3(1, 0, 0.5)}) {
            const auto pixel = *ibl::project_to_pixel(job_camera(), kSize, w);
            list.push_back({{"pixel", {pixel.x, pixel.y}}, {"world", {w.x, w.y, w.z}}});
        }
        job["camera"]["points"] = list;
    }
    job["objects"] = {{{"model", "box.obj"}, {"translation", {0, 0, 0}}}};
    job["lamps"] = {{{"model", "lamp.obj"}, {"translation", {0.6, 0, 0.2}}, {"light_materials", {"bulb"}}}};
    job["floor"] = {{"height", 0}, {"center", {0, 0}}, {"size", {2, 2}}, {"albedo", {0.5, 0.5, 0.5}}};
    job["weights"] = {{"near", "auto"}, {"distant", 1}};
    const auto path = dir / "job.json";
    std::ofstream(path) << job.dump(2) << '\n';
    return path;
}

Json read_json(const std::filesystem::path& path) { return Json::parse(std::ifstream(path)); }

ibl::Image read_png(const std::filesystem::path& path) {
    ibl::set_warning_handler([](const std::string&) {});  // "8-bit image read as sRGB": expected here
    ibl::Image image = ibl::read_image(path).image;
    ibl::set_warning_handler({});
    return image;
}

ibl::CalibrationViewerOptions driven(const std::filesystem::path& screenshot, int frames, std::string keys = "") {
    ibl::CalibrationViewerOptions o;
    o.max_frames = frames;
    o.screenshot = screenshot;
    o.key_script = std::move(keys);
    return o;
}

/// The largest value of f(pixel) within `radius` pixels of the continuous position p.
template <typename F>
double near_max(const ibl::Image& image, dvec2 p, int radius, F f) {
    double best = -1e9;
    for (int y = int(p.y) - radius; y <= int(p.y) + radius; ++y)
        for (int x = int(p.x) - radius; x <= int(p.x) + radius; ++x)
            if (x >= 0 && y >= 0 && x < image.width() && y < image.height()) best = std::max(best, double(f(image.pixel(x, y))));
    return best;
}

double blue_over_red(const float* p) { return p[2] - p[0]; }

TEST_F(CalibrationViewerTest, DrawsTheFloorWhereTheCompositorProjectsIt) {
    const auto dir = ibl::test::scratch_dir("calibration_overlay");
    const auto job = write_job(dir, true);
    const ibl::CalibrationViewerSummary summary = ibl::run_calibration_viewer(job, driven(dir / "overlay.png", 1));
    EXPECT_EQ(summary.frames, 1);
    EXPECT_FALSE(summary.saved);
    EXPECT_NE(summary.title.find("job.json — fov 45.00° — 8 points: RMS 0.00 px"), std::string::npos) << summary.title;

    const ibl::Image shot = read_png(dir / "overlay.png");
    ASSERT_EQ(shot.width(), kSize.x);  // the window takes the image's size
    ASSERT_EQ(shot.height(), kSize.y);
    const ibl::Camera camera = job_camera();
    const auto pixel = [&](dvec3 p) { return *ibl::project_to_pixel(camera, kSize, p); };
    // The outline (light blue, nearly opaque) passes through the projected corners and the
    // projected edge midpoints; a few pixels outside the square nothing is drawn.
    for (const dvec3 corner : {dvec3(-1, 0, -1), dvec3(1, 0, -1), dvec3(1, 0, 1), dvec3(-1, 0, 1)})
        EXPECT_GT(near_max(shot, pixel(corner), 1, blue_over_red), 0.4) << "corner " << corner.x << ", " << corner.z;
    for (const dvec3 mid : {dvec3(0, 0, -1), dvec3(1, 0, 0), dvec3(0, 0, 1), dvec3(-1, 0, 0)}) {
        EXPECT_GT(near_max(shot, pixel(mid), 1, blue_over_red), 0.4) << "edge " << mid.x << ", " << mid.z;
        EXPECT_LT(near_max(shot, pixel(mid * 1.08), 1, blue_over_red), 0.02) << "outside " << mid.x << ", " << mid.z;
    }
    // The lamp's light part is orange, the object green.
    const float* bulb = shot.pixel(int(pixel({0.6, 0.6, 0.2}).x), int(pixel({0.6, 0.6, 0.2}).y));
    EXPECT_GT(bulb[0], bulb[2] + 0.1f);
    const float* box = shot.pixel(int(pixel({0.05, 0.1, 0.1}).x), int(pixel({0.05, 0.1, 0.1}).y));
    EXPECT_GT(box[1], box[0] + 0.05f);
    EXPECT_GT(box[1], box[2] + 0.05f);
    // Each clicked pixel carries a magenta cross.
    const auto magenta = [](const float* p) { return std::min(p[0], p[2]) - p[1]; };
    EXPECT_GT(near_max(shot, pixel({-0.5, 0.0, 1.0}), 1, magenta), 0.4);
}

TEST_F(CalibrationViewerTest, NudgeKeysMoveTheCameraAsDocumented) {
    const auto dir = ibl::test::scratch_dir("calibration_nudge");
    const auto job = write_job(dir, false);
    const Json original = read_json(job);
    // d: orbit 1° to the right about +Y; D: 0.1° more; x: 2% farther; ]: 1° wider.
    const ibl::CalibrationViewerSummary summary = ibl::run_calibration_viewer(job, driven({}, 5, "dDx]"));
    const ibl::Camera start = job_camera(), c = summary.camera;
    EXPECT_LT(glm::length(c.target - start.target), 1e-12);
    const dvec3 before = start.position - start.target, after = c.position - c.target;
    EXPECT_NEAR(after.y, before.y * 1.02, 1e-9);
    EXPECT_NEAR(glm::length(after), glm::length(before) * 1.02, 1e-9);
    // Counter-clockwise seen from above: +Z turns towards +X.
    EXPECT_NEAR(glm::degrees(std::atan2(after.x, after.z) - std::atan2(before.x, before.z)), 1.1, 1e-9);
    EXPECT_NEAR(c.vertical_fov_degrees, 46.0, 1e-12);
    EXPECT_LT(glm::length(c.up - dvec3(0, 1, 0)), 1e-12) << "turning about +Y leaves +Y up";
    EXPECT_FALSE(summary.saved);
    EXPECT_EQ(read_json(job), original) << "the job file is untouched without Enter";

    // R returns to the job's camera.
    const ibl::CalibrationViewerSummary reset = ibl::run_calibration_viewer(job, driven({}, 3, "wR"));
    EXPECT_LT(glm::length(reset.camera.position - start.position), 1e-12);
}

TEST_F(CalibrationViewerTest, EnterSavesTheNudgedCameraAndKeepsTheRest) {
    const auto dir = ibl::test::scratch_dir("calibration_save");
    const auto path = write_job(dir, true);
    const Json original = read_json(path);
    const ibl::CalibrationViewerSummary summary = ibl::run_calibration_viewer(path, driven(dir / "saved.png", 4, "wl\n"));
    EXPECT_TRUE(summary.saved);
    EXPECT_NE(summary.title.find(" — saved"), std::string::npos) << summary.title;

    const ibl::CompositeJob job = ibl::load_composite_job(path);
    EXPECT_LT(glm::length(job.camera.position - summary.camera.position), 1e-12);
    EXPECT_LT(glm::length(job.camera.target - summary.camera.target), 1e-12);
    EXPECT_LT(glm::length(job.camera.up - summary.camera.up), 1e-12);
    EXPECT_NEAR(job.camera.vertical_fov_degrees, summary.camera.vertical_fov_degrees, 1e-12);
    EXPECT_GT(glm::length(job.camera.position - job_camera().position), 0.01) << "the nudge was kept";
    // The points are now measured against the saved camera, not solved again.
    ASSERT_TRUE(job.camera_fit.has_value());
    EXPECT_GT(job.camera_fit->rms_px, 1.0);

    Json saved = read_json(path);
    EXPECT_EQ(saved["camera"]["solve"], false);
    EXPECT_EQ(saved["camera"]["points"], original["camera"]["points"]);
    EXPECT_EQ(saved["camera"]["image_size"], original["camera"]["image_size"]);
    Json rest = saved, original_rest = original;
    rest.erase("camera");
    original_rest.erase("camera");
    EXPECT_EQ(rest.dump(), original_rest.dump()) << "every other field, in its order";
    for (const auto& entry : std::filesystem::directory_iterator(dir))
        EXPECT_EQ(entry.path().filename().string().find(".partial-"), std::string::npos) << "no temporary file left";
}

TEST_F(CalibrationViewerTest, SavingKeepsAFocalLengthAJobGaveAsOne) {
    const auto dir = ibl::test::scratch_dir("calibration_focal");
    const auto path = write_job(dir, false);
    Json doc = read_json(path);
    doc["camera"].erase("vertical_fov_degrees");
    doc["camera"]["focal_length_px"] = 300.0;
    std::ofstream(path) << doc.dump(2);
    ibl::Camera camera = ibl::load_composite_job(path).camera;
    camera.vertical_fov_degrees = 50.0;
    ibl::save_job_camera(path, camera, kSize);
    const Json saved = read_json(path);
    EXPECT_FALSE(saved["camera"].contains("vertical_fov_degrees"));
    EXPECT_NEAR(saved["camera"]["focal_length_px"].get<double>(), 120.0 / std::tan(glm::radians(25.0)), 1e-9);
    EXPECT_NEAR(ibl::load_composite_job(path).camera.vertical_fov_degrees, 50.0, 1e-9);
}

TEST(CalibrationViewer, BadJobsNameTheirField) {
    const auto dir = ibl::test::scratch_dir("calibration_bad");
    ibl::write_image(ibl::test::uniform_image(kSize.x, kSize.y, 0.1f), dir / "local.exr");
    std::ofstream(dir / "job.json") << R"({"local_image": "local.exr", "camera": {"points": [{"pixel": [1, 2], "world": [0, 0, 0]}]}})";
    EXPECT_EQ(ibl::test::error_of([&] { ibl::run_calibration_viewer(dir / "job.json"); }),
              "job.json: camera.points: 1 point pairs given; solving a camera needs at least 6");
    std::ofstream(dir / "job.json") << R"({"local_image": "local.exr", "camera": {"points": [{"pixel": [1, "a"], "world": [0, 0, 0]}]}})";
    EXPECT_EQ(ibl::test::error_of([&] { ibl::load_composite_job(dir / "job.json"); }),
              "job.json: camera.points[0].pixel[1]: expected a number, got string");
    EXPECT_NE(ibl::test::error_of([&] { ibl::save_job_camera(dir / "missing.json", {}, kSize); }).find("missing.json: cannot open"),
              std::string::npos);
}

}  // namespace
