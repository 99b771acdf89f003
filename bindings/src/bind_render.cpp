// RenderOptions, the Renderer and the render job.
#include <filesystem>
#include <memory>
#include <optional>
#include <string>

#include "bind.hpp"
#include "ibl/render_job.hpp"
#include "ibl/renderer.hpp"

namespace {

// The job's files read as None when empty, so Python says "no file" the way it does elsewhere.
auto optional_path(std::filesystem::path ibl::RenderJob::*field) {
    return [field](const ibl::RenderJob& job) {
        return job.*field == std::filesystem::path() ? std::nullopt : std::optional(job.*field);
    };
}
auto set_optional_path(std::filesystem::path ibl::RenderJob::*field) {
    return [field](ibl::RenderJob& job, const std::optional<std::filesystem::path>& path) {
        job.*field = path.value_or(std::filesystem::path());
    };
}

}  // namespace

void bind_render(py::module_& m) {
    const ibl::RenderOptions d;
    py::class_<ibl::RenderOptions>(m, "RenderOptions", "Options of a Renderer.")
        .def(py::init([](int width, int height, int shadowed_lights, int shadow_map_size, int msaa_samples,
                         bool background, bool reflections, int light_groups) {
                 return ibl::RenderOptions{width, height, shadowed_lights, shadow_map_size, msaa_samples, background,
                                           reflections, light_groups};
             }),
             "width"_a = d.width, "height"_a = d.height, "shadowed_lights"_a = d.shadowed_lights,
             "shadow_map_size"_a = d.shadow_map_size, "msaa_samples"_a = d.msaa_samples,
             "background"_a = d.background, "reflections"_a = d.reflections, "light_groups"_a = d.light_groups)
        .def_readwrite("width", &ibl::RenderOptions::width, "Image width in pixels.")
        .def_readwrite("height", &ibl::RenderOptions::height, "Image height in pixels.")
        .def_readwrite("shadowed_lights", &ibl::RenderOptions::shadowed_lights,
                       "Shadow maps for the strongest this many light groups (by irradiance); -1 for all, 0 for none.")
        .def_readwrite("shadow_map_size", &ibl::RenderOptions::shadow_map_size, "Side of each shadow map in texels.")
        .def_readwrite("msaa_samples", &ibl::RenderOptions::msaa_samples, "MSAA samples; 1 turns antialiasing off.")
        .def_readwrite("background", &ibl::RenderOptions::background,
                       "Draw the probe behind the model (needs Renderer.set_probe).")
        .def_readwrite("reflections", &ibl::RenderOptions::reflections,
                       "Glossy reflections of the probe on specular materials (needs Renderer.set_probe), in place "
                       "of the lights' highlights.")
        .def_readwrite("light_groups", &ibl::RenderOptions::light_groups,
                       "Lights are shaded and shadowed in at most this many groups (strong lights alone, the rest "
                       "clustered by direction, each with one soft shadow), so a frame's cost does not grow with the "
                       "lights; 0 shades every light on its own, as the first paper.")
        .def("__repr__", [](const ibl::RenderOptions& o) {
            return py::str("RenderOptions(width={}, height={}, shadowed_lights={}, shadow_map_size={}, "
                           "msaa_samples={}, background={}, reflections={}, light_groups={})")
                .format(o.width, o.height, o.shadowed_lights, o.shadow_map_size, o.msaa_samples, o.background,
                        o.reflections, o.light_groups)
                .cast<std::string>();
        });

    py::class_<ibl::RenderReport>(m, "RenderReport",
                                  "What a Renderer used for its last render, after fitting the request to the GPU.")
        .def_readonly("msaa_samples", &ibl::RenderReport::msaa_samples, "The framebuffer's samples.")
        .def_readonly("light_groups", &ibl::RenderReport::light_groups, "Groups the lights were shaded in.")
        .def_readonly("shadowed_lights", &ibl::RenderReport::shadowed_lights, "Lights in groups with a shadow map.")
        .def_readonly("shadow_maps", &ibl::RenderReport::shadow_maps, "Shadow-map layers (a point group's cube takes six).")
        .def_readonly("shadow_map_size", &ibl::RenderReport::shadow_map_size, "Their side in texels.")
        .def_readonly("shadow_map_updates", &ibl::RenderReport::shadow_map_updates,
                      "How often the shadow maps were drawn; a render from a new camera draws none.")
        .def_readonly("shadow_lookup_pixels", &ibl::RenderReport::shadow_lookup_pixels,
                      "Pixels of the last frame that looked their shadows up; after a camera move most reuse the last "
                      "frame's.");

    py::class_<PyRenderer>(m, "Renderer", R"doc(
The GLSL Blinn-Phong renderer (first paper): material and texture, the rig's ambient (SH
irradiance) once, then diffuse and energy-normalised Blinn-Phong specular for every light, with
PCF shadow maps for the strongest lights, into a float HDR framebuffer.

It needs a current OpenGL 4.3+ core context: by default the HeadlessGLContext Python last made
current on this thread (the renderer then belongs to it, see HeadlessGLContext), or pass one as
`context`; with none, whatever context is current (one made outside Python). Every call releases
the GIL, but the context is thread-bound: call a renderer from the thread its context is current
on, and never from two threads at once.

    with ibl.HeadlessGLContext.create():
        renderer = ibl.Renderer(ibl.RenderOptions(width=640, height=360))
        renderer.set_scene(scene)
        renderer.set_lights(rig)
        hdr = renderer.render(camera)        # ibl.Image, linear RGB, row 0 at the top
        ibl.write_image(ibl.tonemap(hdr), "render.png", ibl.ImageEncoding.Encoded))doc")
        .def(py::init([](const ibl::RenderOptions& options, std::shared_ptr<PyGLContext> context) {
                 if (!context) context = t_current_context.lock();
                 return std::make_unique<PyRenderer>(options, std::move(context));
             }),
             "options"_a = ibl::RenderOptions{}, "context"_a = py::none(),
             "Raises ibl.Error for sizes out of range (0, or above the GL limit) or when no OpenGL 4.3 context is "
             "current.")
        .def_property(
            "options", [](PyRenderer& r) { return r.use().options(); },
            [](PyRenderer& r, const ibl::RenderOptions& o) { r.use().set_options(o); },
            "The RenderOptions (a copy; assign new options to change them, e.g. the size between renders).")
        .def(
            "set_scene",
            [](PyRenderer& r, const ibl::Scene& scene) {
                ibl::Renderer& renderer = r.use();
                py::gil_scoped_release release;
                renderer.set_scene(scene);
            },
            "scene"_a,
            "Uploads a Scene (meshes, textures with mipmaps), replacing the previous one; later changes to the Scene "
            "need another set_scene. Raises ibl.Error for a scene with no vertices or a mesh naming a missing material.")
        .def(
            "set_lights",
            [](PyRenderer& r, const ibl::LightRig& rig) {
                ibl::Renderer& renderer = r.use();
                py::gil_scoped_release release;
                renderer.set_lights(rig);
            },
            "rig"_a, "Sets the lights (a LightRig from place_lights, or one built by hand).")
        .def(
            "set_probe",
            [](PyRenderer& r, const ibl::Probe& probe) {
                ibl::Renderer& renderer = r.use();
                py::gil_scoped_release release;
                renderer.set_probe(probe);
            },
            "probe"_a, "The probe drawn as the background (RenderOptions.background).")
        .def(
            "render",
            [](PyRenderer& r, const ibl::Camera& camera) {
                ibl::Renderer& renderer = r.use();
                py::gil_scoped_release release;
                return renderer.render(camera);
            },
            "camera"_a,
            "Renders the scene from a Camera and returns a linear HDR RGB Image (row 0 at the top; its .array is a "
            "numpy view). Pixels the scene does not cover are 0 unless the background is drawn.")
        .def_property_readonly(
            "report", [](PyRenderer& r) { return r.use().report(); },
            "The RenderReport of the last render (a copy): MSAA samples and shadow maps as used.")
        .def("__repr__", [](PyRenderer& r) {
            if (!r.renderer) return std::string("<ibl.Renderer closed>");
            const auto& o = r.renderer->options();
            return "<ibl.Renderer " + std::to_string(o.width) + "x" + std::to_string(o.height) + ">";
        });

    m.attr("max_render_size") = ibl::max_render_size;
    py::class_<ibl::RenderJob>(m, "RenderJob", R"doc(
The whole render — model (None: the demo cloister), probe (None: the built-in sky), lights, their
placement, shadows, size, camera, tone mapping, files — as one value that run_render_job runs, the
same for the command line, the demo, FreeCAD and VTK. Fields are those of a job file
(docs/render-job.md); nested options (render, lights, rig, sky, tone, model_options,
probe_options) are changed in place: job.render.width = 640.)doc")
        .def(py::init<>())
        .def_property("model", optional_path(&ibl::RenderJob::model), set_optional_path(&ibl::RenderJob::model),
                      "Model file; None renders the built-in demo cloister.")
        .def_readwrite("model_options", &ibl::RenderJob::model_options, "SceneLoadOptions.")
        .def_property("probe", optional_path(&ibl::RenderJob::probe), set_optional_path(&ibl::RenderJob::probe),
                      "Probe file; None lights with the built-in sky of `sky`.")
        .def_readwrite("probe_options", &ibl::RenderJob::probe_options,
                       "ProbeLoadOptions; their rotation turns the built-in sky too.")
        .def_readwrite("sky", &ibl::RenderJob::sky, "SkyOptions of the built-in sky.")
        .def_readwrite("lights", &ibl::RenderJob::lights, "ExtractionOptions (count 0: the method's default).")
        .def_readwrite("rig", &ibl::RenderJob::rig, "RigOptions: where the lights go.")
        .def_readwrite("render", &ibl::RenderJob::render, "RenderOptions (its background is replaced by `background`).")
        .def_readwrite("background", &ibl::RenderJob::background,
                       "Draw the probe behind the model; None: on for the built-in sky, off for a probe file.")
        .def_readwrite("indirect", &ibl::RenderJob::indirect,
                       "Bake the light the scene's surfaces reflect onto each other and add it (default on).")
        .def_readwrite("indirect_light", &ibl::RenderJob::indirect_light, "IndirectLightOptions of that bake.")
        .def_readwrite("view", &ibl::RenderJob::view, "A Camera to render from, or None.")
        .def_readwrite("camera", &ibl::RenderJob::camera,
                       "Without `view`: one of the model's cameras by name, or "
                       "\"px,py,pz:tx,ty,tz[:fov[:ux,uy,uz]]\"; empty: the model's first camera, else a "
                       "three-quarter view.")
        .def_readwrite("tone", &ibl::RenderJob::tone, "ToneMapOptions of the display image (default aces, auto-exposed).")
        .def_property("image", optional_path(&ibl::RenderJob::image), set_optional_path(&ibl::RenderJob::image),
                      "Display image to write (.png, .jpg, .tif), or None.")
        .def_property("hdr", optional_path(&ibl::RenderJob::hdr), set_optional_path(&ibl::RenderJob::hdr),
                      "Linear HDR image to write (.exr, .hdr, .pfm), or None.");

    py::class_<ibl::RenderStep>(m, "RenderStep", "One step of a running render job (see run_render_job).")
        .def_readonly("stage", &ibl::RenderStep::stage, "What the stage does, e.g. 'loading probe sky.exr'.")
        .def_readonly("done", &ibl::RenderStep::done, "False when the stage starts, True when it has ended.")
        .def_readonly("detail", &ibl::RenderStep::detail, "At the end: what it made.")
        .def_readonly("seconds", &ibl::RenderStep::seconds, "At the end: how long it took.")
        .def_readonly("fraction", &ibl::RenderStep::fraction, "Share of the job's stages done before this one.");

    py::class_<ibl::RenderJobResult>(m, "RenderJobResult", "What run_render_job made.")
        .def_readonly("model", &ibl::RenderJobResult::model, "The model's file, or 'the demo scene'.")
        .def_readonly("probe", &ibl::RenderJobResult::probe, "The Probe (or sky) the lights came from.")
        .def_readonly("lights", &ibl::RenderJobResult::lights, "The LightSet.")
        .def_readonly("rig", &ibl::RenderJobResult::rig, "The LightRig as placed.")
        .def_readonly("camera", &ibl::RenderJobResult::camera, "The Camera it rendered from.")
        .def_readonly("report", &ibl::RenderJobResult::report, "The RenderReport: what the renderer used.")
        .def_readonly("hdr", &ibl::RenderJobResult::hdr, "Linear HDR Image, row 0 at the top.")
        .def_readonly("display", &ibl::RenderJobResult::display, "Tone-mapped, display-encoded Image.")
        .def_readonly("gl", &ibl::RenderJobResult::gl, "The OpenGL renderer and version it ran on.")
        .def_readonly("render_seconds", &ibl::RenderJobResult::render_seconds, "Seconds of the render itself.")
        .def_readonly("total_seconds", &ibl::RenderJobResult::total_seconds, "Seconds of the whole job.");

    m.def("validate", py::overload_cast<const ibl::RenderJob&>(&ibl::validate), "job"_a,
          "Checks what can be checked without reading a file or making a GL context (sizes, counts, outputs); raises "
          "ibl.Error naming the job's field.");
    m.def(
        "job_scene",
        [](const ibl::RenderJob& job) {
            py::gil_scoped_release release;
            return ibl::job_scene(job);
        },
        "job"_a, "The job's model: load_scene of its file with its model_options, or the demo cloister.");
    m.def(
        "job_probe",
        [](const ibl::RenderJob& job) {
            py::gil_scoped_release release;
            return ibl::job_probe(job);
        },
        "job"_a, "The job's probe (Probe.load with its probe_options), or its built-in sky turned by their rotation.");
    m.def("job_camera", &ibl::job_camera, "job"_a, "scene"_a,
          "The Camera the job renders `scene` from; raises ibl.Error listing the model's cameras for an unknown name.");
    m.def("load_render_job", &ibl::load_render_job, "path"_a,
          "Reads a render job file (JSON, docs/render-job.md); relative paths are taken from its folder. Raises "
          "ibl.Error naming the file and the field.");
    m.def("save_render_job", &ibl::save_render_job, "job"_a, "path"_a,
          "Writes a render job file that load_render_job reads back as the same job (every field given, file names "
          "absolute), whole or not at all: for handing a job to another process.");
    m.def("render_job_to_json", &ibl::render_job_to_json, "job"_a, "The job as its JSON file holds it.");
    m.def(
        "run_render_job",
        [](const ibl::RenderJob& job, const py::object& progress, const std::optional<ibl::Scene>& scene) {
            ibl::RenderProgress report;
            if (!progress.is_none()) {
                if (!PyCallable_Check(progress.ptr())) throw py::type_error("progress: expected a callable taking a RenderStep");
                // The job runs without the GIL; the call takes it back (see composite_job).
                report = [&progress](const ibl::RenderStep& step) {
                    py::gil_scoped_acquire gil;
                    progress(step);
                };
            }
            py::gil_scoped_release release;
            return scene ? ibl::run_render_job(job, *scene, report) : ibl::run_render_job(job, report);
        },
        "job"_a, "progress"_a = py::none(), "scene"_a = py::none(), R"doc(
Runs a RenderJob: loads or builds the model and the probe, extracts and places the lights, renders
on a headless OpenGL context of its own (EGL), tone maps on the GPU, writes the job's files, and
returns a RenderJobResult. progress, when given, is called with a RenderStep as each stage starts
and ends; an exception it raises stops the job and is raised from here. scene, when given, is
rendered instead of a model file (job.model must then be empty): a front end's own model, such
as a FreeCAD document's. Raises ibl.Error for bad input (naming the file or the field) and when
no GL driver can give a context.)doc");
}
