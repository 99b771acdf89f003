#pragma once
// The render job: "light this model with this probe and give me a picture" as one value — model,
// probe or sky, lights, their placement, shadows, size, camera, tone mapping, files — that every
// front end (the command line, the demo, the viewer, FreeCAD, VTK) fills in and runs, so a picture
// is the same whichever door it came through. docs/render-job.md gives the JSON form.
#include <filesystem>
#include <functional>
#include <optional>
#include <string>

#include "ibl/camera.hpp"
#include "ibl/export.hpp"
#include "ibl/image.hpp"
#include "ibl/indirect_light.hpp"
#include "ibl/light_extraction.hpp"
#include "ibl/light_rig.hpp"
#include "ibl/light_set.hpp"
#include "ibl/probe.hpp"
#include "ibl/renderer.hpp"
#include "ibl/scene.hpp"
#include "ibl/sky.hpp"
#include "ibl/tone_mapping.hpp"

namespace ibl {

/// Display images a render job writes (tone mapped, 8-bit) and linear HDR images it writes.
inline constexpr const char* render_display_extensions[] = {".png", ".jpg", ".jpeg", ".tif", ".tiff"};
inline constexpr const char* render_hdr_extensions[] = {".exr", ".hdr", ".pfm"};

struct RenderJob {
    /// The model file (.3ds, .obj, .gltf/.glb, .ply, .stl, .wrl); empty renders the built-in
    /// demo cloister.
    std::filesystem::path model;
    SceneLoadOptions model_options;
    /// The light probe; empty lights the model with the built-in sky of `sky`.
    std::filesystem::path probe;
    /// How the probe file is read; its rotation turns the built-in sky too.
    ProbeLoadOptions probe_options;
    SkyOptions sky;
    /// Lights found in the probe (count 0: the method's default).
    ExtractionOptions lights;
    RigOptions rig;
    /// Size, shadow maps, MSAA. `render.background` is replaced by `background` below.
    RenderOptions render;
    /// Draw the probe behind the model; empty: on for the built-in sky (the scene's own), off for
    /// a probe file (the model is usually not in the place the probe was taken).
    std::optional<bool> background;
    /// Bake the light the scene's surfaces reflect onto each other before rendering
    /// (bake_indirect_light with `indirect_light`, its progress ignored) and add it to the lights':
    /// without it shadowed and enclosed places are too dark. Its cost is bounded by
    /// indirect_light.max_rays (seconds on the demo). Off: the lights' direct light only, as the
    /// first paper rendered.
    bool indirect = true;
    IndirectLightOptions indirect_light;
    /// The view: `view` if set; else `camera`, one of the model's cameras by name or a view
    /// written "px,py,pz:tx,ty,tz[:fov[:ux,uy,uz]]" (position, target, vertical field of view in
    /// degrees, default 45, up, default +Y); else the model's first camera, else a three-quarter
    /// view of its bounds (default_camera).
    std::optional<Camera> view;
    std::string camera;
    /// The display image's operator. The renderer's units are absolute (the built-in sky puts a
    /// sunlit wall near 30), so the operators that take an exposure are auto-exposed by default.
    ToneMapOptions tone{.op = ToneOperator::Aces, .auto_exposure = true};
    /// Files to write; either may be empty. The display image: .png, .jpg, .tif (8-bit,
    /// display-encoded); the HDR image: .exr, .hdr, .pfm (linear RGB). Each is written whole or
    /// not at all.
    std::filesystem::path image;
    std::filesystem::path hdr;
};

/// One step of a running job: reported when a stage starts (done false; `stage` says what it
/// does, e.g. "loading probe sky.exr") and when it ends (done true, `detail` says what it made,
/// `seconds` how long it took). `fraction` is the share of the job's stages done before it.
struct RenderStep {
    std::string stage;
    bool done = false;
    std::string detail;
    double seconds = 0.0;
    double fraction = 0.0;
};
using RenderProgress = std::function<void(const RenderStep& step)>;

/// What a job made, for a front end to show, save or build on.
struct RenderJobResult {
    std::string model;       ///< The model's file name, or "the demo scene".
    Probe probe;             ///< The probe or sky the lights came from.
    LightSet lights;
    LightRig rig;
    Camera camera;           ///< The view it rendered.
    RenderReport report;     ///< What the renderer used: MSAA samples, shadow maps.
    Image hdr;               ///< Linear HDR RGB, row 0 at the top.
    Image display;           ///< Tone mapped, display-encoded RGB in [0, 1].
    std::string gl;          ///< The OpenGL renderer and version it ran on.
    double render_seconds = 0.0;
    double total_seconds = 0.0;
};

/// Checks everything that can be checked without loading a file or creating a GL context
/// (sizes, counts, ranges, output names and folders), so a mistake fails at once. Throws
/// ibl::Error naming the job's field, e.g. "lights.count 49: median-cut makes 2^k lights; ...".
IBL_API void validate(const RenderJob& job);

/// Runs a job: validates it, loads or builds the model and the probe, extracts and places the
/// lights, renders on a headless OpenGL context (EGL), tone maps on the GPU and writes the files
/// the job names. Throws ibl::Error for bad input (naming the file or the field) and when no GL
/// driver can give a context.
IBL_API RenderJobResult run_render_job(const RenderJob& job, const RenderProgress& progress = {});

/// Runs a job on a model the caller already holds (a FreeCAD document's shapes, a VTK
/// renderer's actors) instead of job.model, which then must be empty. Throws ibl::Error for a
/// scene without triangles, as for bad input to the job above.
IBL_API RenderJobResult run_render_job(const RenderJob& job, const Scene& scene, const RenderProgress& progress = {});

/// The job's model: its file (load_scene with model_options), or the built-in demo cloister.
IBL_API Scene job_scene(const RenderJob& job);

/// The job's light source: its probe file (Probe::load with probe_options), or the built-in sky
/// of `sky`, turned by probe_options.rotation_degrees.
IBL_API Probe job_probe(const RenderJob& job);

/// The view a job renders from `scene` (see RenderJob::view and RenderJob::camera). Throws
/// ibl::Error naming the camera field, listing the model's cameras, for a name that is neither
/// one of them nor a view.
IBL_API Camera job_camera(const RenderJob& job, const Scene& scene);

/// Reads a job file (JSON, docs/render-job.md). Relative paths are taken from the job file's
/// folder. Throws ibl::Error naming the file and the field ("job.json: lights.count: ...").
IBL_API RenderJob load_render_job(const std::filesystem::path& path);

/// The job as its JSON file holds it (docs/render-job.md), every field given, file names absolute.
IBL_API std::string render_job_to_json(const RenderJob& job);

/// Writes render_job_to_json(job) to `path`, whole or not at all: load_render_job(path) gives the
/// job back. For handing a job to another process (a front end's viewer). Throws ibl::Error
/// naming the path when it cannot be written.
IBL_API void save_render_job(const RenderJob& job, const std::filesystem::path& path);

}  // namespace ibl
