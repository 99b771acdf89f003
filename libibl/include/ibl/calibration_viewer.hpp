#pragma once
// A window for aligning a compositing job's camera with its photograph by eye (issue 5,
// "Calibration"; the second paper does this step by hand in an OpenGL viewer): the local image
// with the job's floor square, lamps and objects drawn over it from the job's camera, and the
// point pairs (clicked pixel against the reprojected world point) when the job has them. Keys
// nudge the camera and save it back into the job file. docs/compositing.md lists the keys.
#include <filesystem>
#include <functional>
#include <string>

#include <glm/vec2.hpp>

#include "ibl/camera.hpp"
#include "ibl/export.hpp"

namespace ibl {

struct CalibrationViewerOptions {
    /// Window size in screen coordinates; 0 takes the local image's size, scaled down to fit
    /// 1600x900. The image keeps its aspect ratio inside the window (bars at the sides).
    int width = 0;
    int height = 0;
    /// Close after this many frames (0: when the user closes the window).
    int max_frames = 0;
    /// Where to write the last frame as the window showed it (PNG), if anywhere.
    std::filesystem::path screenshot;
    /// Keys typed one a frame from the first frame on, before the user's own ("dd\n": orbit
    /// right twice, then save; '\n' stands for Enter): for tests and scripted runs.
    std::string key_script;
    /// Asked a few times a second; returning true closes the viewer (a host's Ctrl-C).
    std::function<bool()> interrupted;
};

struct CalibrationViewerSummary {
    int frames = 0;
    Camera camera;       ///< The camera when the viewer closed (nudged or not).
    bool saved = false;  ///< Whether it was written to the job file.
    std::string title;   ///< The window's last title: field of view and the points' error.
};

/// The keys, one line, for a front end to print when the viewer opens.
IBL_API std::string calibration_viewer_help();

/// Loads the job (load_composite_job) and opens the window until Esc, the close button or
/// max_frames. Keys (lower case a coarse step, upper case a fine one): A/D orbit left/right about
/// the target, W/S up/down (1°, 0.1°); Q/E roll (1°, 0.1°); J/L, I/K pan (1%, 0.1% of the view
/// height at the target); Z/X dolly in/out (2%, 0.2% of the distance); [ ] and { } field of view
/// (1°, 0.1°); R back to the job's camera; Enter saves it (save_job_camera). Throws ibl::Error for
/// whatever the job loader refuses, a camera.image_size that is not the local image's, and when
/// no window can be opened. Must be called from the main thread (GLFW's rule).
IBL_API CalibrationViewerSummary run_calibration_viewer(const std::filesystem::path& job,
                                                        const CalibrationViewerOptions& options = {});

/// Writes the camera into the job file's "camera" object: position, target, up and the field of
/// view (as focal_length_px over image_size.y rows when the file gives it that way, else as
/// vertical_fov_degrees), and "solve": false when the file has points, so that loading it again
/// keeps this camera and only measures the points against it. Every other field and the order
/// of the fields stay as they were; the file is written under a temporary name and renamed over
/// the old one, so it is whole at every moment. Throws ibl::Error naming the file.
IBL_API void save_job_camera(const std::filesystem::path& job, const Camera& camera, glm::ivec2 image_size);

}  // namespace ibl
