// The indirect-light bake (indirect_light.hpp, docs/indirect-light.md).
#include <utility>

#include "bind.hpp"
#include "ibl/indirect_light.hpp"

void bind_indirect(py::module_& m) {
    const ibl::IndirectLightOptions d;
    py::class_<ibl::IndirectLightOptions>(m, "IndirectLightOptions", "Options of bake_indirect_light.")
        .def(py::init([](double spacing, int rays, double threshold, std::size_t max_rays, std::size_t max_triangles) {
                 ibl::IndirectLightOptions o;
                 o.spacing = spacing;
                 o.rays = rays;
                 o.threshold = threshold;
                 o.max_rays = max_rays;
                 o.max_triangles = max_triangles;
                 return o;
             }),
             py::kw_only(), "spacing"_a = d.spacing, "rays"_a = d.rays, "threshold"_a = d.threshold,
             "max_rays"_a = d.max_rays, "max_triangles"_a = d.max_triangles)
        .def_readwrite("spacing", &ibl::IndirectLightOptions::spacing,
                       "Longest edge of the refined mesh in metres; 0: the scene's diagonal / 64.")
        .def_readwrite("rays", &ibl::IndirectLightOptions::rays, "Gather rays a vertex, 16..4096.")
        .def_readwrite("threshold", &ibl::IndirectLightOptions::threshold,
                       "Bounces are added until one changes the indirect light by at most this share.")
        .def_readwrite("max_rays", &ibl::IndirectLightOptions::max_rays,
                       "Fewer rays a vertex where vertices times rays would pass this (bounds time and memory).")
        .def_readwrite("max_triangles", &ibl::IndirectLightOptions::max_triangles,
                       "The refined scene stays within this many triangles (a coarser spacing, with a warning).");

    py::class_<ibl::IndirectLightReport>(m, "IndirectLightReport", "What bake_indirect_light did.")
        .def_readonly("vertices", &ibl::IndirectLightReport::vertices, "Vertices that gathered.")
        .def_readonly("triangles", &ibl::IndirectLightReport::triangles, "Triangles of the refined scene.")
        .def_readonly("rays", &ibl::IndirectLightReport::rays, "Gather rays a vertex.")
        .def_readonly("bounces", &ibl::IndirectLightReport::bounces, "Bounces summed.")
        .def_readonly("seconds", &ibl::IndirectLightReport::seconds)
        .def_readonly("mean_direct", &ibl::IndirectLightReport::mean_direct,
                      "Area-weighted mean luminance of the lights' shadowed irradiance (W/m2).")
        .def_readonly("mean_indirect", &ibl::IndirectLightReport::mean_indirect,
                      "Area-weighted mean luminance of the indirect irradiance (W/m2).");

    m.def(
        "bake_indirect_light",
        [](const ibl::Scene& scene, const ibl::LightRig& rig, ibl::IndirectLightOptions options, const py::object& progress) {
            if (!progress.is_none()) {
                if (!PyCallable_Check(progress.ptr())) throw py::type_error("progress: expected a callable taking (fraction)");
                options.progress = [&progress](double fraction) {
                    py::gil_scoped_acquire gil;
                    progress(fraction);
                };
            }
            ibl::IndirectLightReport report;
            ibl::Scene baked;
            {
                py::gil_scoped_release release;
                baked = ibl::bake_indirect_light(scene, rig, options, &report);
            }
            return std::pair{std::move(baked), report};
        },
        "scene"_a, "rig"_a, "options"_a = ibl::IndirectLightOptions(), "progress"_a = py::none(),
        "The scene's interreflected light under the rig: (a copy of the scene refined to options.spacing whose "
        "opaque meshes carry Mesh.indirect_irradiance, the IndirectLightReport). Render the copy to see it; "
        "progress(fraction) is called as it goes. Raises ibl.Error for options out of range.");
}
