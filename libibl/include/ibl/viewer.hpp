#pragma once
// An interactive window on the renderer (GLFW): orbit, pan and zoom with the mouse, keys to switch
// probe, light method and light count and to toggle shadows, the frame time in the title.
// docs/viewer.md lists the keys.
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "ibl/camera.hpp"
#include "ibl/export.hpp"
#include "ibl/light_extraction.hpp"
#include "ibl/light_rig.hpp"
#include "ibl/indirect_light.hpp"
#include "ibl/probe.hpp"
#include "ibl/scene.hpp"

namespace ibl {

struct ViewerOptions {
    int width = 1280;   ///< Window size at the start, in screen coordinates.
    int height = 720;
    LightMethod method = LightMethod::MedianCut;
    /// Lights to extract; 0 takes the method's default. Median cut uses the largest power of two
    /// not above it.
    int light_count = 0;
    LightPlacement placement = LightPlacement::Directional;
    bool shadows = true;
    int shadowed_lights = -1;    ///< While shadows are on (RenderOptions::shadowed_lights; -1 all).
    bool background = true;      ///< The probe behind the model.
    /// Bake the light the scene's surfaces reflect onto each other (bake_indirect_light with
    /// `indirect_light`) for each light set the viewer shows, and add it: seconds on the demo
    /// before the first frame and after each change of probe, method or count (the title says
    /// so); each light set's bake is kept, so switching back to one shows it at once.
    bool indirect = true;
    IndirectLightOptions indirect_light;
    int msaa_samples = 4;
    /// While the view moves (a drag, the wheel, the arrow keys), frames that could not keep
    /// this rate at the window's size are drawn at half or a quarter of it, without MSAA, and
    /// stretched over the window; once the view rests (a quarter of a second after the last
    /// move), it is drawn once in full. 0 draws every frame in full.
    double moving_frame_rate = 10.0;
    /// Display: the first paper's operator (ToneOperator::Gamma) after auto exposure, which
    /// scales the frame's log-average luminance to 0.18; `exposure` adds stops on top.
    double exposure = 0.0;
    double gamma = 1.8;
    /// The camera at the start and after R; empty takes the scene's first camera, or a
    /// three-quarter view of its bounds.
    std::optional<Camera> camera;
    /// Close after this many frames (0: when the user closes the window).
    int max_frames = 0;
    /// Where to write the last frame as the window showed it (PNG, tone mapped), if anywhere.
    std::filesystem::path screenshot;
    /// Keys typed one a frame from the first frame on, before the user's own ("m+s"; the arrow
    /// keys as ← → ↑ ↓, in UTF-8): drives the viewer without a person, for tests and scripted
    /// demonstrations.
    std::string key_script;
    /// Asked a few times a second; returning true closes the viewer (a host's Ctrl-C).
    std::function<bool()> interrupted;
};

/// What a viewer session did, for the caller to report or check.
struct ViewerSummary {
    int frames = 0;               ///< Frames rendered.
    int moving_frames = 0;        ///< Of them, drawn smaller than the window while the view moved.
    int indirect_bakes = 0;       ///< Light sets whose indirect light was baked (ViewerOptions::indirect).
    double last_frame_ms = 0.0;   ///< Render and display time of the last one.
    std::string title;            ///< The window's last title (the frame-time readout).
};

/// Opens a window and shows the scene lit by lights extracted from the first probe until the user
/// closes it (Esc, Q, the window's close button) or max_frames have been drawn. Lights are
/// extracted again only when the probe, method or count changes. Throws ibl::Error when no window
/// can be opened ("cannot open a window: no display (set DISPLAY or run under Xvfb)"), when the
/// display gives no OpenGL 4.3 core context, for an empty probe list, and for whatever the
/// renderer or light extraction refuses. Must be called from the main thread (GLFW's rule).
IBL_API ViewerSummary run_viewer(const Scene& scene, const std::vector<Probe>& probes,
                                 const ViewerOptions& options = {});

}  // namespace ibl
