// The GLFW viewer, driven without a person: a few frames under a virtual X server started here,
// keys typed from a script, the window's last frame written as a PNG and checked (written under
// /tmp/ibl_test_<name>_<pid>/ for a person to look at). And the error when there is no display at all.
#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "ibl/demo_scene.hpp"
#include "ibl/error.hpp"
#include "ibl/image_io.hpp"
#include "ibl/log.hpp"
#include "ibl/sky.hpp"
#include "ibl/viewer.hpp"
#include "test_data.hpp"
#include "test_shapes.hpp"
#include "virtual_display.hpp"

namespace {

using ibl::test::read_line;

class ViewerTest : public ibl::test::VirtualDisplayTest {
protected:
    static ibl::Probe sky() {
        ibl::SkyOptions o;
        o.width = 256;
        return ibl::make_sky_probe(o);
    }
};

/// Mean display value (linearised from the PNG's sRGB) over rows [top, bottom), one channel or all.
double mean_rows(const ibl::Image& image, int top, int bottom, int channel = -1) {
    double sum = 0.0;
    for (int y = top; y < bottom; ++y)
        for (int x = 0; x < image.width(); ++x)
            for (int c = 0; c < 3; ++c)
                if (channel < 0 || c == channel) sum += image.pixel(x, y)[c];
    return sum / (double(bottom - top) * image.width() * (channel < 0 ? 3 : 1));
}

ibl::Image read_png(const std::filesystem::path& path) {
    ibl::set_warning_handler([](const std::string&) {});  // "8-bit image read as sRGB": expected here
    ibl::Image image = ibl::read_image(path).image;
    ibl::set_warning_handler({});
    return image;
}

ibl::ViewerOptions small_window(const std::filesystem::path& screenshot, int frames) {
    ibl::ViewerOptions o;
    o.width = 320;
    o.height = 240;
    o.msaa_samples = 1;  // llvmpipe shades every sample: the tests' frames stay quick without it
    o.max_frames = frames;
    o.screenshot = screenshot;
    o.indirect = false;  // baked in a test of its own: the others look at other things
    return o;
}

TEST_F(ViewerTest, ShowsTheDemoUnderItsSkyAndReportsTheFrameTime) {
    const auto out = ibl::test::scratch_dir("viewer_demo") / "viewer.png";
    const ibl::Scene scene = ibl::make_demo_scene();
    ibl::ViewerOptions o = small_window(out, 2);
    // From the three-quarter view's place, looking nearly level: sky above, cloister below.
    ibl::Camera camera = ibl::Camera::framing(scene.bounds());
    camera.target = camera.position + glm::dvec3(-std::sin(0.61), -0.15, -std::cos(0.61));
    o.camera = camera;
    const ibl::ViewerSummary summary = ibl::run_viewer(scene, {sky()}, o);
    EXPECT_EQ(summary.frames, 2);
    EXPECT_GT(summary.last_frame_ms, 0.0);
    EXPECT_EQ(summary.title.rfind("libibl — 256 median-cut lights, shadows on — ", 0), 0u) << summary.title;
    EXPECT_EQ(summary.title.substr(summary.title.size() - 9), " ms/frame") << summary.title;

    const ibl::Image shot = read_png(out);
    ASSERT_EQ(shot.width(), 320);
    ASSERT_EQ(shot.height(), 240);
    const double top = mean_rows(shot, 0, 24), bottom = mean_rows(shot, 216, 240);
    EXPECT_GT(bottom, 0.02) << "the cloister is lit";
    EXPECT_GT(top, 1.5 * bottom) << "the sky is the brightest part";
    EXPECT_GT(mean_rows(shot, 0, 24, 2), mean_rows(shot, 0, 24, 0)) << "and blue";
}

TEST_F(ViewerTest, KeysSwitchMethodCountShadowsBackgroundAndProbe) {
    const auto out = ibl::test::scratch_dir("viewer_keys") / "viewer.png";
    ibl::Image grey(64, 32, 3);
    for (float* v = grey.data(); v != grey.data() + 64 * 32 * 3; ++v) *v = 0.5f;
    const std::vector<ibl::Probe> probes{sky(), ibl::Probe(grey, ibl::ProbeLayout::LatLong, 0.0, "overcast")};
    ibl::ViewerOptions o = small_window(out, 6);
    o.light_count = 64;      // Lloyd's relaxation after 'm' is slow with the default 256
    o.key_script = "m+sbp";  // one key after each frame: the sixth frame shows them all
    const ibl::ViewerSummary summary = ibl::run_viewer(ibl::make_demo_scene(), probes, o);
    EXPECT_EQ(summary.frames, 6);
    EXPECT_EQ(summary.title.rfind("libibl — overcast — 128 lloyd lights, shadows off — ", 0), 0u) << summary.title;
    // Without the background the corners, where the default view sees past the model, are black.
    const ibl::Image shot = read_png(out);
    EXPECT_EQ(shot.pixel(0, 0)[0] + shot.pixel(0, 0)[1] + shot.pixel(0, 0)[2], 0.0f);
    EXPECT_GT(mean_rows(shot, 100, 140), 0.02);
}

TEST_F(ViewerTest, BakesTheIndirectLightOncePerLightSet) {
    // A box on a floor under two probes: the first frame bakes for the sky, P bakes for the
    // overcast probe, P again returns to the sky's bake without baking it again.
    const auto out = ibl::test::scratch_dir("viewer_indirect") / "viewer.png";
    ibl::Scene scene = ibl::test::box_model(0.5);
    ibl::Mesh floor;
    floor.name = "floor";
    ibl::test::add_quad(floor, glm::dvec3(0.0), glm::dvec3(3, 0, 0), glm::dvec3(0, 0, 3), glm::dvec3(0, 1, 0));
    scene.meshes.push_back(floor);
    ibl::Image grey(64, 32, 3);
    for (float* v = grey.data(); v != grey.data() + 64 * 32 * 3; ++v) *v = 0.5f;
    const std::vector<ibl::Probe> probes{sky(), ibl::Probe(grey, ibl::ProbeLayout::LatLong, 0.0, "overcast")};
    ibl::ViewerOptions o = small_window(out, 3);
    o.indirect = true;
    o.indirect_light.spacing = 0.5;
    o.light_count = 16;
    o.key_script = "pp";
    const ibl::ViewerSummary summary = ibl::run_viewer(scene, probes, o);
    EXPECT_EQ(summary.frames, 3);
    EXPECT_EQ(summary.indirect_bakes, 2);
    EXPECT_EQ(summary.title.find("overcast"), std::string::npos) << summary.title;  // back on the sky
    o.indirect_light.rays = 8;
    EXPECT_THROW(ibl::run_viewer(scene, probes, o), ibl::Error);
}

TEST_F(ViewerTest, ExposureKeysChangeTheDisplayedFrame) {
    const auto dir = ibl::test::scratch_dir("viewer_exposure");
    const ibl::Scene scene = ibl::make_demo_scene();
    ibl::run_viewer(scene, {sky()}, small_window(dir / "plain.png", 1));
    ibl::ViewerOptions o = small_window(dir / "brighter.png", 2);
    o.key_script = "]";
    ibl::run_viewer(scene, {sky()}, o);
    EXPECT_GT(mean_rows(read_png(dir / "brighter.png"), 0, 240), 1.2 * mean_rows(read_png(dir / "plain.png"), 0, 240));
}

/// Mean absolute difference of two same-sized pictures, over all channels.
double mean_difference(const ibl::Image& a, const ibl::Image& b) {
    double sum = 0.0;
    const std::size_t n = std::size_t(a.width()) * a.height() * 3;
    for (std::size_t i = 0; i < n; ++i) sum += std::abs(a.data()[i] - b.data()[i]);
    return sum / double(n);
}

TEST_F(ViewerTest, ArrowKeysOrbitInSmallerFramesThenTheViewAtRestIsDrawnInFull) {
    const auto dir = ibl::test::scratch_dir("viewer_moving");
    const ibl::Scene scene = ibl::make_demo_scene();
    ibl::run_viewer(scene, {sky()}, small_window(dir / "start.png", 1));
    // No frame can keep 1000 a second: the first move is drawn in full (no full frame without
    // new shadow maps has been timed yet), the next ones at half size, then a quarter.
    ibl::ViewerOptions o = small_window(dir / "moving.png", 4);
    o.moving_frame_rate = 1000.0;
    o.key_script = "→→→";
    ibl::ViewerSummary summary = ibl::run_viewer(scene, {sky()}, o);
    EXPECT_EQ(summary.moving_frames, 2);
    EXPECT_EQ(summary.title.substr(summary.title.size() - 26), "ms/frame at a quarter size") << summary.title;
    // Once the script stops moving it, the view rests: its fifth frame is drawn in full ...
    o.max_frames = 5;
    o.screenshot = dir / "rested.png";
    summary = ibl::run_viewer(scene, {sky()}, o);
    EXPECT_EQ(summary.moving_frames, 2);
    EXPECT_EQ(summary.title.substr(summary.title.size() - 9), " ms/frame") << summary.title;
    // ... and is the picture of the same view with every frame in full.
    o.moving_frame_rate = 0.0;
    o.screenshot = dir / "full.png";
    summary = ibl::run_viewer(scene, {sky()}, o);
    EXPECT_EQ(summary.moving_frames, 0);
    const ibl::Image start = read_png(dir / "start.png"), rested = read_png(dir / "rested.png"),
                     full = read_png(dir / "full.png"), moving = read_png(dir / "moving.png");
    EXPECT_LT(mean_difference(rested, full), 0.005);
    EXPECT_GT(mean_difference(rested, start), 0.03) << "three 5° turns moved the view";
    EXPECT_LT(mean_difference(moving, full), 0.03) << "a quarter-size frame is a blurred picture of the same view";
    EXPECT_GT(mean_difference(moving, full), mean_difference(rested, full));
}

TEST_F(ViewerTest, RefusesBadOptionsBeforeOpeningAWindow) {
    const ibl::Scene scene = ibl::make_demo_scene();
    EXPECT_THROW(ibl::run_viewer(scene, {}, {}), ibl::Error);
    ibl::ViewerOptions o;
    o.gamma = 0.0;
    EXPECT_THROW(ibl::run_viewer(scene, {sky()}, o), ibl::Error);
    o = {};
    o.width = 0;
    EXPECT_THROW(ibl::run_viewer(scene, {sky()}, o), ibl::Error);
    o = {};
    o.moving_frame_rate = -1.0;
    EXPECT_THROW(ibl::run_viewer(scene, {sky()}, o), ibl::Error);
    o = {};
    o.key_script = "m\xE2\x86";  // an arrow's first two bytes
    EXPECT_THROW(ibl::run_viewer(scene, {sky()}, o), ibl::Error);
}

// In a child process, so the test can also tell a hang from an answer.
TEST(Viewer, WithoutADisplayRefusesClearly) {
    int fds[2];
    ASSERT_EQ(pipe(fds), 0);
    const pid_t pid = fork();
    ASSERT_GE(pid, 0);
    if (pid == 0) {
        close(fds[0]);
        unsetenv("DISPLAY");
        unsetenv("WAYLAND_DISPLAY");
        std::string answer = "no error";
        try {
            ibl::Scene scene;
            ibl::Mesh triangle;
            triangle.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
            triangle.normals = {{0, 0, 1}, {0, 0, 1}, {0, 0, 1}};
            triangle.indices = {0, 1, 2};
            scene.meshes = {triangle};
            scene.materials = {ibl::Material{}};
            ibl::Image grey(8, 4, 3);
            for (float* v = grey.data(); v != grey.data() + 8 * 4 * 3; ++v) *v = 1.0f;
            ibl::run_viewer(scene, {ibl::Probe(grey, ibl::ProbeLayout::LatLong)}, {});
        } catch (const ibl::Error& e) {
            answer = e.what();
        }
        answer += '\n';
        ssize_t written = write(fds[1], answer.data(), answer.size());
        _exit(written == ssize_t(answer.size()) ? 0 : 1);
    }
    close(fds[1]);
    const std::string answer = read_line(fds[0], 60);
    close(fds[0]);
    if (answer.empty()) kill(pid, SIGKILL);
    int status = 0;
    waitpid(pid, &status, 0);
    ASSERT_FALSE(answer.empty()) << "the viewer hung or crashed without a display (status " << status << ")";
    EXPECT_EQ(answer.rfind("cannot open a window: no display (set DISPLAY or run under Xvfb)", 0), 0u) << answer;
}

}  // namespace
