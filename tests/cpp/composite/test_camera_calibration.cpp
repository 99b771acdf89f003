// The camera solved from 2D–3D point pairs (camera_calibration.hpp): a known camera projects
// points, the solve gives it back; 0.5 px of noise gives an RMS of about 0.5 px; floor markers
// alone, or with one point off the floor, work; bad input names its point.
#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>

#include <glm/geometric.hpp>
#include <glm/trigonometric.hpp>
#include <gtest/gtest.h>

#include "ibl/camera_calibration.hpp"
#include "test_support.hpp"

namespace {

using glm::dvec2;
using glm::dvec3;

const glm::ivec2 kSize(640, 480);

/// A camera with some roll, looking down at a floor region round the origin.
ibl::Camera known_camera() {
    ibl::Camera c;
    c.position = dvec3(1.3, 1.7, 4.2);
    c.target = dvec3(-0.2, 0.4, 0.1);
    c.up = glm::normalize(dvec3(0.08, 1.0, 0.0));
    c.vertical_fov_degrees = 52.0;
    return c;
}

/// The pairs the camera gives for the points, with Gaussian pixel noise of sigma px per axis.
std::vector<ibl::PointPair> pairs_for(const ibl::Camera& camera, const std::vector<dvec3>& world, double sigma = 0.0,
                                      unsigned seed = 1) {
    std::mt19937 rng(seed);
    std::normal_distribution<double> noise(0.0, sigma);
    std::vector<ibl::PointPair> pairs;
    for (const dvec3& w : world) {
        const auto pixel = ibl::project_to_pixel(camera, kSize, w);
        EXPECT_TRUE(pixel.has_value());
        pairs.push_back({*pixel + (sigma > 0.0 ? dvec2(noise(rng), noise(rng)) : dvec2(0.0)), w});
    }
    return pairs;
}

/// Points in a box in front of the camera: x, z in [-1, 1], y in [0, 1.2].
std::vector<dvec3> random_points(std::size_t n, unsigned seed) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> xz(-1.0, 1.0), y(0.0, 1.2);
    std::vector<dvec3> points;
    for (std::size_t i = 0; i < n; ++i) points.push_back({xz(rng), y(rng), xz(rng)});
    return points;
}

/// Floor tile corners: a 4×3 grid of 0.5 m tiles on y = 0.
std::vector<dvec3> floor_grid() {
    std::vector<dvec3> points;
    for (int i = 0; i < 4; ++i)
        for (int j = 0; j < 3; ++j) points.push_back({-0.75 + 0.5 * i, 0.0, -0.5 + 0.5 * j});
    return points;
}

dvec3 view_direction(const ibl::Camera& c) { return glm::normalize(c.target - c.position); }

/// The angle between unit vectors, precise near 0 (where acos of the dot product is not).
double degrees_between(const dvec3& a, const dvec3& b) {
    return glm::degrees(std::atan2(glm::length(glm::cross(a, b)), glm::dot(a, b)));
}

/// Position, view direction, roll (the up vector's component across the view) and fov agree.
void expect_same_camera(const ibl::Camera& solved, const ibl::Camera& truth, double position_m, double angle_degrees,
                        double fov_degrees) {
    EXPECT_LT(glm::length(solved.position - truth.position), position_m);
    EXPECT_LT(degrees_between(view_direction(solved), view_direction(truth)), angle_degrees);
    const dvec3 f = view_direction(truth);
    const dvec3 up_solved = glm::normalize(solved.up - glm::dot(solved.up, f) * f);
    const dvec3 up_truth = glm::normalize(truth.up - glm::dot(truth.up, f) * f);
    EXPECT_LT(degrees_between(up_solved, up_truth), angle_degrees) << "roll";
    EXPECT_NEAR(solved.vertical_fov_degrees, truth.vertical_fov_degrees, fov_degrees);
}

TEST(CameraCalibration, RecoversAKnownCameraFromPointsInSpace) {
    const ibl::Camera truth = known_camera();
    const ibl::CameraFit fit = ibl::solve_camera(pairs_for(truth, random_points(12, 7)), kSize);
    expect_same_camera(fit.camera, truth, 1e-6, 1e-6, 1e-6);
    EXPECT_LT(fit.rms_px, 1e-6);
    EXPECT_LT(fit.worst_px, 1e-6);
    EXPECT_EQ(fit.errors_px.size(), 12u);
    EXPECT_EQ(fit.pairs.size(), 12u);
    // The target lies on the view axis at the points' mean depth, so orbiting it turns about them.
    EXPECT_GT(glm::length(fit.camera.target - fit.camera.position), 2.0);
}

TEST(CameraCalibration, HalfAPixelOfNoiseGivesAboutHalfAPixelRms) {
    const ibl::Camera truth = known_camera();
    const std::vector<dvec3> world = random_points(40, 11);
    const ibl::CameraFit fit = ibl::solve_camera(pairs_for(truth, world, 0.5, 3), kSize);
    // Per axis σ = 0.5 gives a 2D error of RMS 0.5·√2 ≈ 0.71 before the fit; 7 fitted parameters
    // out of 80 numbers absorb a little of it: RMS ≈ 0.71·√(73/80) ≈ 0.67.
    EXPECT_GT(fit.rms_px, 0.5);
    EXPECT_LT(fit.rms_px, 0.85);
    EXPECT_LT(fit.worst_px, 2.5);
    expect_same_camera(fit.camera, truth, 0.05, 0.3, 0.5);
}

TEST(CameraCalibration, FloorMarkersAloneAreEnough) {
    const ibl::Camera truth = known_camera();
    const ibl::CameraFit fit = ibl::solve_camera(pairs_for(truth, floor_grid()), kSize);
    expect_same_camera(fit.camera, truth, 1e-6, 1e-6, 1e-6);
    // And with noise, the plane start still lands in the right place.
    const ibl::CameraFit noisy = ibl::solve_camera(pairs_for(truth, floor_grid(), 0.5, 5), kSize);
    EXPECT_LT(noisy.rms_px, 1.0);
    expect_same_camera(noisy.camera, truth, 0.15, 1.0, 2.0);
}

TEST(CameraCalibration, FloorMarkersWithOnePointOffTheFloor) {
    // A plane and one point is a degenerate set for the 11-parameter DLT (10 equations); the
    // plane start is what solves it.
    const ibl::Camera truth = known_camera();
    std::vector<dvec3> world = floor_grid();
    world.resize(6);
    world.push_back({0.3, 0.9, -0.2});  // a table corner
    const ibl::CameraFit fit = ibl::solve_camera(pairs_for(truth, world), kSize);
    expect_same_camera(fit.camera, truth, 1e-6, 1e-6, 1e-6);
}

TEST(CameraCalibration, FindsTheCameraFromManyViewpoints) {
    // Cameras all round the scene, 2-6 m away, fov 30-80°, rolled up to 10°: the linear starts
    // must land in the right basin every time, for points in space and for floor markers.
    std::mt19937 rng(42);
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    for (int trial = 0; trial < 40; ++trial) {
        const double azimuth = 2.0 * std::numbers::pi * unit(rng), elevation = glm::radians(15.0 + 55.0 * unit(rng));
        const double distance = 2.0 + 4.0 * unit(rng), roll = glm::radians(-10.0 + 20.0 * unit(rng));
        ibl::Camera truth;
        truth.position = distance * dvec3(std::cos(elevation) * std::sin(azimuth), std::sin(elevation),
                                          std::cos(elevation) * std::cos(azimuth));
        truth.target = dvec3(0.3 * unit(rng), 0.2 * unit(rng), -0.3 * unit(rng));
        const dvec3 forward = glm::normalize(truth.target - truth.position);
        const dvec3 right = glm::normalize(glm::cross(forward, dvec3(0.0, 1.0, 0.0)));
        truth.up = std::cos(roll) * glm::cross(right, forward) + std::sin(roll) * right;
        truth.vertical_fov_degrees = 30.0 + 50.0 * unit(rng);
        const bool floor = trial % 2 == 1;
        // Points within the view: those of the field that project inside the image.
        std::vector<dvec3> world;
        for (const dvec3& p : floor ? floor_grid() : random_points(30, unsigned(trial))) {
            const auto pixel = ibl::project_to_pixel(truth, kSize, p);
            if (pixel && pixel->x > 0 && pixel->y > 0 && pixel->x < kSize.x && pixel->y < kSize.y) world.push_back(p);
        }
        if (world.size() < 8) continue;
        const std::vector<ibl::PointPair> pairs = pairs_for(truth, world, 0.3, unsigned(trial));
        const ibl::CameraFit fit = ibl::solve_camera(pairs, kSize);
        SCOPED_TRACE("trial " + std::to_string(trial) + (floor ? " (floor)" : " (space)"));
        // The global minimum: no worse than the true camera on the same noisy clicks.
        EXPECT_LE(fit.rms_px, ibl::evaluate_camera(truth, pairs, kSize).rms_px + 1e-9);
        // A 1.5 m floor patch seen from 6 m leaves focal length against distance loosely held
        // (0.3 px of noise moves the camera by decimetres along that trade-off); points in space
        // pin it down, within 2.5 %: the minimum is flat enough along that trade-off that clang's
        // and GCC's arithmetic land 0.5 % apart in it (trial 4: 2.01 % under clang 14 -O1).
        if (!floor) {
            EXPECT_LT(glm::length(fit.camera.position - truth.position), 0.025 * distance);
        }
    }
}

TEST(CameraCalibration, AStartCameraIsUsedWhenGiven) {
    const ibl::Camera truth = known_camera();
    ibl::Camera start = truth;
    start.position += dvec3(0.2, -0.1, 0.3);
    start.vertical_fov_degrees = 45.0;
    const ibl::CameraFit fit = ibl::solve_camera(pairs_for(truth, random_points(8, 2)), kSize, start);
    expect_same_camera(fit.camera, truth, 1e-6, 1e-6, 1e-6);
}

TEST(CameraCalibration, EvaluateReportsTheErrorsOfAGivenCamera) {
    const ibl::Camera truth = known_camera();
    std::vector<ibl::PointPair> pairs = pairs_for(truth, random_points(6, 4));
    pairs[2].pixel.x += 3.0;
    pairs[2].pixel.y -= 4.0;
    const ibl::CameraFit fit = ibl::evaluate_camera(truth, pairs, kSize);
    EXPECT_NEAR(fit.worst_px, 5.0, 1e-9);
    EXPECT_EQ(fit.worst, 2u);
    EXPECT_NEAR(fit.rms_px, 5.0 / std::sqrt(6.0), 1e-9);
}

TEST(CameraCalibration, BadInputNamesThePoint) {
    using ibl::test::error_of;
    const ibl::Camera truth = known_camera();
    const std::vector<ibl::PointPair> good = pairs_for(truth, random_points(8, 9));

    std::vector<ibl::PointPair> pairs(good.begin(), good.begin() + 5);
    EXPECT_EQ(error_of([&] { ibl::solve_camera(pairs, kSize); }),
              "points: 5 point pairs given; solving a camera needs at least 6");

    pairs = good;
    pairs[3].pixel.x = std::nan("");
    EXPECT_EQ(error_of([&] { ibl::solve_camera(pairs, kSize); }), "points[3].pixel: not a finite number");
    pairs = good;
    pairs[4].world.z = INFINITY;
    EXPECT_EQ(error_of([&] { ibl::solve_camera(pairs, kSize); }), "points[4].world: not a finite number");
    pairs = good;
    pairs[1].pixel = dvec2(700.0, 10.0);
    EXPECT_EQ(error_of([&] { ibl::solve_camera(pairs, kSize); }), "points[1].pixel: (700, 10) lies outside the 640x480 image");

    // All on one line: no camera follows.
    pairs = good;
    for (std::size_t i = 0; i < pairs.size(); ++i) pairs[i].world = dvec3(0.1 * double(i), 0.0, 0.0);
    EXPECT_NE(error_of([&] { ibl::solve_camera(pairs, kSize); }).find("points: the world points lie on one line"),
              std::string::npos);

    // A floor seen straight from above: focal length and height trade off.
    ibl::Camera above;
    above.position = dvec3(0.0, 3.0, 0.0);
    above.target = dvec3(0.0);
    above.up = dvec3(0.0, 0.0, -1.0);
    above.vertical_fov_degrees = 60.0;
    EXPECT_NE(error_of([&] { ibl::solve_camera(pairs_for(above, floor_grid()), kSize); }).find("face-on"),
              std::string::npos);

    // A point mirrored through the camera centre projects to the same pixel but lies behind it:
    // the projective DLT cannot tell, the pinhole can.
    pairs = good;
    pairs[5].world = 2.0 * truth.position - pairs[5].world;
    EXPECT_EQ(error_of([&] { ibl::solve_camera(pairs, kSize); }).rfind("points[5].world: lies behind the camera", 0), 0u)
        << error_of([&] { ibl::solve_camera(pairs, kSize); });
}

}  // namespace

// Six points on a guest book (examples/composite_desk.py): four on the desk (three of them on one
// line), two on a page 5 mm above it, small and far in a tall photograph. The linear estimates
// from so flat a set are poor, and with clicks 0.7 px off refinement from them alone lands at a
// 0.3° telephoto lens in 3 of 10 trials; the solve still finds the camera without a start.
TEST(CameraCalibration, NearlyCoplanarBookPointsNeedNoStart) {
    const glm::ivec2 size(644, 874);
    ibl::Camera truth;
    truth.position = dvec3(-0.38, 0.55, 1.53);
    truth.target = dvec3(0.2, 0.0, 0.05);
    truth.vertical_fov_degrees = 32.6;
    const std::vector<dvec3> world = {{0, 0, 0},         {0, 0, 0.18},           {0.45, 0, 0.18},
                                      {0.225, 0, 0.18},  {0.447, 0.005, 0.177}, {0.447, 0.005, 0.003}};
    std::vector<ibl::PointPair> pairs;
    for (const dvec3& w : world) pairs.push_back({*ibl::project_to_pixel(truth, size, w), w});
    const ibl::CameraFit exact = ibl::solve_camera(pairs, size);
    EXPECT_LT(exact.rms_px, 1e-3);
    expect_same_camera(exact.camera, truth, 1e-3, 1e-3, 1e-3);
    for (unsigned seed = 0; seed < 10; ++seed) {
        std::mt19937 rng(seed);
        std::normal_distribution<double> noise(0.0, 0.7);
        std::vector<ibl::PointPair> clicked = pairs;
        for (auto& p : clicked) p.pixel += dvec2(noise(rng), noise(rng));
        const ibl::CameraFit fit = ibl::solve_camera(clicked, size);
        EXPECT_LT(fit.rms_px, 1.5) << "seed " << seed;
        EXPECT_NEAR(fit.camera.vertical_fov_degrees, truth.vertical_fov_degrees, 4.0) << "seed " << seed;
    }
}

// Pairs that no camera explains (pixels shuffled among floor markers) are an error naming the
// points, not a fit thousands of pixels off; one mistyped point is the fit's worst.
TEST(CameraCalibration, PairsNoCameraFitsAreAnError) {
    std::vector<ibl::PointPair> pairs = pairs_for(known_camera(), floor_grid());
    std::mt19937 rng(3);
    std::vector<dvec2> pixels;
    for (const auto& p : pairs) pixels.push_back(p.pixel);
    std::shuffle(pixels.begin(), pixels.end(), rng);
    std::vector<ibl::PointPair> shuffled = pairs;
    for (std::size_t i = 0; i < pairs.size(); ++i) shuffled[i].pixel = pixels[i];
    const std::string error = ibl::test::error_of([&] { ibl::solve_camera(shuffled, kSize); });
    EXPECT_EQ(error.rfind("points", 0), 0u) << error;
    EXPECT_EQ(error.find("face-on"), std::string::npos) << error;

    pairs[5].world += dvec3(0.3, 0.0, -0.2);
    const ibl::CameraFit fit = ibl::solve_camera(pairs, kSize);
    EXPECT_EQ(fit.worst, 5u);
    EXPECT_GT(fit.worst_px, 2.0 * fit.rms_px);
}
