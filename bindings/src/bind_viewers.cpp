// The GLFW windows: the calibration viewer and the scene viewer (calibration_viewer.hpp, viewer.hpp).
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "bind.hpp"
#include "ibl/calibration_viewer.hpp"
#include "ibl/viewer.hpp"

namespace {

/// Runs a window's loop (run() returns its summary) without the GIL. Ctrl-C reaches Python's
/// handler through the options' `interrupted` poll, and is raised once the loop has closed.
template <class Options, class Run>
auto run_window(Options& options, Run run) {
    options.interrupted = [] {
        py::gil_scoped_acquire gil;
        return PyErr_CheckSignals() != 0;
    };
    decltype(run()) summary;
    {
        py::gil_scoped_release release;
        summary = run();
    }
    if (PyErr_Occurred()) throw py::error_already_set();
    return summary;
}

}  // namespace

void bind_viewers(py::module_& m) {
    py::class_<ibl::CalibrationViewerSummary>(m, "CalibrationViewerSummary",
                                              "What a calibration viewer session did (ibl.run_calibration_viewer's result).")
        .def_readonly("frames", &ibl::CalibrationViewerSummary::frames)
        .def_readonly("camera", &ibl::CalibrationViewerSummary::camera, "The camera when the viewer closed.")
        .def_readonly("saved", &ibl::CalibrationViewerSummary::saved, "Whether it was saved into the job file.")
        .def_readonly("title", &ibl::CalibrationViewerSummary::title, "The window's last title.");
    m.def("calibration_viewer_help", &ibl::calibration_viewer_help, "The calibration viewer's keys, one line.");
    m.def(
        "run_calibration_viewer",
        [](const std::filesystem::path& job, int width, int height, int frames,
           std::optional<std::filesystem::path> screenshot, std::string keys) {
            ibl::CalibrationViewerOptions o;
            o.width = width;
            o.height = height;
            o.max_frames = frames;
            o.screenshot = screenshot.value_or(std::filesystem::path());
            o.key_script = std::move(keys);
            return run_window(o, [&] { return ibl::run_calibration_viewer(job, o); });
        },
        "job"_a, py::kw_only(), "width"_a = 0, "height"_a = 0, "frames"_a = 0, "screenshot"_a = py::none(), "keys"_a = "",
        R"doc(
Opens the calibration viewer on a compositing job file: the local image with the floor, lamps
(light parts orange), objects and point pairs drawn over it from the job's camera; keys nudge the
camera and Enter saves it into the job (calibration_viewer_help() lists them). Returns a
CalibrationViewerSummary when it closes (Esc, the close button, Ctrl-C, or after `frames` frames).
keys: typed one after each frame ("\n" is Enter). Raises ibl.Error for a bad job or no display.)doc");

    // --- the GLFW viewer (viewer.hpp) ---------------------------------------------------------
    py::class_<ibl::ViewerSummary>(m, "ViewerSummary", "What a viewer session did (ibl.run_viewer's result).")
        .def_readonly("frames", &ibl::ViewerSummary::frames, "Frames rendered.")
        .def_readonly("moving_frames", &ibl::ViewerSummary::moving_frames,
                      "Of them, drawn smaller than the window while the view moved (moving_frame_rate).")
        .def_readonly("indirect_bakes", &ibl::ViewerSummary::indirect_bakes,
                      "Light sets whose indirect light was baked (each once).")
        .def_readonly("last_frame_ms", &ibl::ViewerSummary::last_frame_ms, "Render and display time of the last one.")
        .def_readonly("title", &ibl::ViewerSummary::title, "The window's last title (the frame-time readout).")
        .def("__repr__", [](const ibl::ViewerSummary& s) {
            return "<ibl.ViewerSummary " + std::to_string(s.frames) + " frames, '" + s.title + "'>";
        });
    const ibl::ViewerOptions vd;
    m.def(
        "run_viewer",
        [](const ibl::Scene& scene, const std::vector<ibl::Probe>& probes, int width, int height,
           const EnumOrName<ibl::LightMethod>& method, int lights, const EnumOrName<ibl::LightPlacement>& placement,
           bool shadows, int shadowed_lights, bool background, bool indirect, const ibl::IndirectLightOptions& indirect_light,
           int msaa_samples, double moving_frame_rate, double exposure, double gamma,
           std::optional<ibl::Camera> camera, int frames, std::optional<std::filesystem::path> screenshot,
           std::string keys) {
            ibl::ViewerOptions o;
            o.width = width;
            o.height = height;
            o.method = to_method(method);
            o.light_count = lights;
            o.placement = to_placement(placement);
            o.shadows = shadows;
            o.shadowed_lights = shadowed_lights;
            o.background = background;
            o.indirect = indirect;
            o.indirect_light = indirect_light;
            o.msaa_samples = msaa_samples;
            o.moving_frame_rate = moving_frame_rate;
            o.exposure = exposure;
            o.gamma = gamma;
            o.camera = std::move(camera);
            o.max_frames = frames;
            o.screenshot = screenshot.value_or(std::filesystem::path());
            o.key_script = std::move(keys);
            return run_window(o, [&] { return ibl::run_viewer(scene, probes, o); });
        },
        "scene"_a, "probes"_a, py::kw_only(), "width"_a = vd.width, "height"_a = vd.height, "method"_a = "median-cut",
        "lights"_a = 0, "placement"_a = "directional", "shadows"_a = vd.shadows, "shadowed_lights"_a = vd.shadowed_lights,
        "background"_a = vd.background, "indirect"_a = vd.indirect, "indirect_light"_a = vd.indirect_light,
        "msaa_samples"_a = vd.msaa_samples,
        "moving_frame_rate"_a = vd.moving_frame_rate, "exposure"_a = vd.exposure,
        "gamma"_a = vd.gamma, "camera"_a = py::none(), "frames"_a = 0, "screenshot"_a = py::none(), "keys"_a = "",
        R"doc(
Opens a GLFW window on the scene lit by lights extracted from probes[0] and returns a ViewerSummary
when it closes (Esc, Q, the close button, Ctrl-C, or after `frames` frames when that is above 0).
Mouse: left drag orbits, middle or shift-left drag pans, the wheel zooms, the arrow keys orbit
5 degrees a press. While the view moves, frames that cannot keep moving_frame_rate (frames a
second; 0: off) are drawn at half or a quarter of the size without MSAA, then once in full when it
rests. Keys: P next probe,
M next light method, + / - double or halve the light count, S shadows, B background, [ / ] exposure
-/+ half a stop, R reset the camera. indirect: bake the light the scene's surfaces reflect onto
each other for each light set shown (indirect_light: its IndirectLightOptions; seconds on the demo,
each set once). The title reads e.g. "libibl — 64 median-cut lights, shadows
on — 1830 ms/frame". Frames are shown with the gamma operator (gamma 1.8, clamp) after auto exposure.
screenshot: write the last frame as the window showed it (PNG). keys: typed one after each frame,
to drive the viewer without a person (the arrows as "←→↑↓"). Raises ibl.Error when no window can be opened (no display:
set DISPLAY or run under Xvfb). docs/viewer.md has the details.)doc");
}
