// RenderOptions and the Renderer.
#include <memory>
#include <string>

#include "bind.hpp"
#include "ibl/renderer.hpp"

void bind_render(py::module_& m) {
    const ibl::RenderOptions d;
    py::class_<ibl::RenderOptions>(m, "RenderOptions", "Options of a Renderer.")
        .def(py::init([](int width, int height, int shadowed_lights, int shadow_map_size, int msaa_samples,
                         bool background, bool reflections) {
                 return ibl::RenderOptions{width, height, shadowed_lights, shadow_map_size, msaa_samples, background,
                                           reflections};
             }),
             "width"_a = d.width, "height"_a = d.height, "shadowed_lights"_a = d.shadowed_lights,
             "shadow_map_size"_a = d.shadow_map_size, "msaa_samples"_a = d.msaa_samples,
             "background"_a = d.background, "reflections"_a = d.reflections)
        .def_readwrite("width", &ibl::RenderOptions::width, "Image width in pixels.")
        .def_readwrite("height", &ibl::RenderOptions::height, "Image height in pixels.")
        .def_readwrite("shadowed_lights", &ibl::RenderOptions::shadowed_lights,
                       "Shadow maps for the strongest this many lights (by irradiance); -1 for all, 0 for none.")
        .def_readwrite("shadow_map_size", &ibl::RenderOptions::shadow_map_size, "Side of each shadow map in texels.")
        .def_readwrite("msaa_samples", &ibl::RenderOptions::msaa_samples, "MSAA samples; 1 turns antialiasing off.")
        .def_readwrite("background", &ibl::RenderOptions::background,
                       "Draw the probe behind the model (needs Renderer.set_probe).")
        .def_readwrite("reflections", &ibl::RenderOptions::reflections,
                       "Glossy reflections of the probe on specular materials (not implemented yet: warns).")
        .def("__repr__", [](const ibl::RenderOptions& o) {
            return py::str("RenderOptions(width={}, height={}, shadowed_lights={}, shadow_map_size={}, "
                           "msaa_samples={}, background={}, reflections={})")
                .format(o.width, o.height, o.shadowed_lights, o.shadow_map_size, o.msaa_samples, o.background,
                        o.reflections)
                .cast<std::string>();
        });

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
        .def("__repr__", [](PyRenderer& r) {
            if (!r.renderer) return std::string("<ibl.Renderer closed>");
            const auto& o = r.renderer->options();
            return "<ibl.Renderer " + std::to_string(o.width) + "x" + std::to_string(o.height) + ">";
        });
}
