// The radiosity API (radiosity.hpp, docs/radiosity.md).
#include <vector>

#include "bind.hpp"
#include "ibl/radiosity.hpp"

namespace {

using DoubleArray = py::array_t<double, py::array::c_style | py::array::forcecast>;

}  // namespace

void bind_radiosity(py::module_& m) {
    py::enum_<ibl::SurfaceGroup>(m, "SurfaceGroup", "What a surface is in a near-light scene (docs/radiosity.md).")
        .value("Floor", ibl::SurfaceGroup::Floor, "The real floor the objects stand on.")
        .value("LampLight", ibl::SurfaceGroup::LampLight, "The light-emitting part of a near lamp.")
        .value("LampBody", ibl::SurfaceGroup::LampBody, "A lamp's other parts.")
        .value("Object", ibl::SurfaceGroup::Object, "The virtual objects.")
        .value("Hemisphere", ibl::SurfaceGroup::Hemisphere, "The distant hemisphere.");

    py::class_<ibl::RadiositySurface>(m, "RadiositySurface", R"doc(
One surface of a radiosity scene: triangles in world space (+Y up, metres), one-sided (the front is
the side from which a triangle's corners run counter-clockwise). Emission (E1) and radiosity are
radiant exitance, W/m2 per linear RGB channel. positions (n, 3) and indices (triangles, 3) read as
numpy copies; assign arrays to change them.)doc")
        .def(py::init<>())
        .def_readwrite("name", &ibl::RadiositySurface::name)
        .def_readwrite("group", &ibl::RadiositySurface::group)
        .def_property(
            "positions", [](const ibl::RadiositySurface& s) { return vectors_array(s.positions); },
            [](ibl::RadiositySurface& s, const DoubleArray& a) { s.positions = array_vectors<glm::dvec3>(a, "positions"); },
            "Corner positions, an (n, 3) float64 array (a copy).")
        .def_property(
            "indices", [](const ibl::RadiositySurface& s) { return triangles_array(s.indices); },
            [](ibl::RadiositySurface& s, const IndexArray& a) { s.indices = array_triangles(a); },
            "Corner indices, three a triangle, a (triangles, 3) uint32 array (a copy).")
        .def_readwrite("albedo", &ibl::RadiositySurface::albedo, "Diffuse reflectance per channel, each in [0, 1).")
        .def_readwrite("emission", &ibl::RadiositySurface::emission, "E1 of every triangle (W/m2).")
        .def_property(
            "triangle_emission", [](const ibl::RadiositySurface& s) { return vectors_array(s.triangle_emission); },
            [](ibl::RadiositySurface& s, const DoubleArray& a) {
                s.triangle_emission = array_vectors<glm::dvec3>(a, "triangle_emission");
            },
            "E1 per triangle, a (triangles, 3) array, or (0, 3) to use emission (a copy).")
        .def_readwrite("subdivide", &ibl::RadiositySurface::subdivide,
                       "Split into patches of the model's patch size (False: each triangle is one patch).")
        .def("__repr__", [](const ibl::RadiositySurface& s) {
            return "<RadiositySurface '" + s.name + "', " + std::to_string(s.indices.size() / 3) + " triangles>";
        });

    py::class_<ibl::DistantHemisphereOptions>(m, "DistantHemisphereOptions", "How distant_hemisphere builds it.")
        .def(py::init<>())
        .def_readwrite("center", &ibl::DistantHemisphereOptions::center)
        .def_readwrite("radius", &ibl::DistantHemisphereOptions::radius, "Metres (default 1000).")
        .def_readwrite("subdivision", &ibl::DistantHemisphereOptions::subdivision, "4 * 4**subdivision triangles.")
        .def_readwrite("samples", &ibl::DistantHemisphereOptions::samples, "samples**2 probe look-ups a triangle.");
    m.def("distant_hemisphere", &ibl::distant_hemisphere, "probe"_a, "options"_a = ibl::DistantHemisphereOptions(),
          "The distant hemisphere of a probe (the second paper, step 1): a geodesic upper half-sphere whose "
          "triangles emit pi times the probe's mean radiance over the directions they cover.");

    py::enum_<ibl::RadiosityMethod>(m, "RadiosityMethod", "Which solver RadiosityModel.solve runs.")
        .value("ProgressiveRefinement", ibl::RadiosityMethod::ProgressiveRefinement,
               "Progressive refinement with substructuring (default).")
        .value("Hierarchical", ibl::RadiosityMethod::Hierarchical, "Hierarchical radiosity with clustering.");

    py::class_<ibl::RadiosityReport>(m, "RadiosityReport", "What a solve did.")
        .def_readonly("patches", &ibl::RadiosityReport::patches)
        .def_readonly("shooters", &ibl::RadiosityReport::shooters, "Shooting patches (groups of up to 8x8 patches).")
        .def_readonly("steps", &ibl::RadiosityReport::steps, "Shooting steps (hierarchical: gathering iterations).")
        .def_readonly("links", &ibl::RadiosityReport::links, "Hierarchical: links at the end.")
        .def_readonly("refined_patches", &ibl::RadiosityReport::refined_patches,
                      "Patches split into finer elements after the solve.")
        .def_readonly("elements", &ibl::RadiosityReport::elements, "Elements in their trees, the patches included.")
        .def_readonly("unshot_share", &ibl::RadiosityReport::unshot_share)
        .def_readonly("converged", &ibl::RadiosityReport::converged)
        .def_readonly("seconds", &ibl::RadiosityReport::seconds)
        .def_readonly("emitted_power", &ibl::RadiosityReport::emitted_power)
        .def_readonly("reference_power", &ibl::RadiosityReport::reference_power);

    py::class_<ibl::RadiositySolution>(m, "RadiositySolution", R"doc(
The steady state of one solve: per patch radiosity B and irradiance E (W/m2, B = E1 + albedo E) as
(patches, 3) arrays, the same per patch corner, and the report.)doc")
        .def_property_readonly("radiosity", [](const ibl::RadiositySolution& s) { return vectors_array(s.radiosity()); })
        .def_property_readonly("irradiance", [](const ibl::RadiositySolution& s) { return vectors_array(s.irradiance()); })
        .def_property_readonly("vertex_radiosity",
                               [](const ibl::RadiositySolution& s) { return vectors_array(s.vertex_radiosity()); })
        .def_property_readonly("vertex_irradiance",
                               [](const ibl::RadiositySolution& s) { return vectors_array(s.vertex_irradiance()); })
        .def_property_readonly("report", &ibl::RadiositySolution::report)
        .def(
            "radiosity_at",
            [](const ibl::RadiositySolution& s, const glm::dvec3& point, const glm::dvec3& normal) {
                return s.radiosity_at(point, normal);
            },
            "point"_a, "normal"_a,
            "B interpolated over the patch under a surface point whose front faces `normal`; None where there is none.")
        .def(
            "irradiance_at",
            [](const ibl::RadiositySolution& s, const glm::dvec3& point, const glm::dvec3& normal) {
                return s.irradiance_at(point, normal);
            },
            "point"_a, "normal"_a, "E interpolated the same way; None where no patch lies under the point.");

    py::class_<ibl::RadiosityModel>(m, "RadiosityModel", R"doc(
A radiosity scene meshed into patches no longer than patch_size metres, with a BVH for visibility.
solve() runs progressive refinement (or hierarchical radiosity) to the steady radiosity
(docs/radiosity.md); exclude leaves
groups out of a solve (their surfaces neither emit, receive nor occlude).)doc")
        .def(py::init<std::vector<ibl::RadiositySurface>, double>(), "surfaces"_a, "patch_size"_a)
        .def_property_readonly("patch_count", [](const ibl::RadiosityModel& model) { return model.patches().size(); })
        .def_property_readonly("patch_size", &ibl::RadiosityModel::patch_size)
        .def_property_readonly(
            "patch_centroids",
            [](const ibl::RadiosityModel& model) {
                std::vector<glm::dvec3> c;
                for (const auto& p : model.patches()) c.push_back(p.centroid);
                return vectors_array(c);
            },
            "Each patch's centroid, a (patches, 3) array.")
        .def_property_readonly(
            "patch_areas",
            [](const ibl::RadiosityModel& model) {
                std::vector<double> area;
                for (const auto& p : model.patches()) area.push_back(p.area);
                return to_array(std::move(area), {py::ssize_t(model.patches().size())});
            },
            "Each patch's area (m2).")
        .def_property_readonly(
            "patch_surfaces",
            [](const ibl::RadiosityModel& model) {
                std::vector<std::uint32_t> surface;
                for (const auto& p : model.patches()) surface.push_back(p.surface);
                return to_array(std::move(surface), {py::ssize_t(model.patches().size())});
            },
            "Each patch's surface index.")
        .def(
            "solve",
            [](const ibl::RadiosityModel& model, std::vector<ibl::SurfaceGroup> exclude, double threshold, int max_steps,
               const py::object& progress, ibl::RadiosityMethod method, double tolerance, int refine_levels,
               double refine_tolerance) {
                ibl::RadiositySolveOptions options;
                options.exclude = std::move(exclude);
                options.threshold = threshold;
                options.max_steps = max_steps;
                options.method = method;
                options.tolerance = tolerance;
                options.refine_levels = refine_levels;
                options.refine_tolerance = refine_tolerance;
                if (!progress.is_none()) {
                    if (!PyCallable_Check(progress.ptr())) throw py::type_error("progress: expected a callable taking (fraction)");
                    options.progress = [&progress](double fraction) {
                        py::gil_scoped_acquire gil;
                        progress(fraction);
                    };
                }
                py::gil_scoped_release release;
                return model.solve(options);
            },
            "exclude"_a = std::vector<ibl::SurfaceGroup>(), "threshold"_a = 1e-3, "max_steps"_a = 100000,
            "progress"_a = py::none(), "method"_a = ibl::RadiosityMethod::ProgressiveRefinement,
            "tolerance"_a = ibl::RadiositySolveOptions().tolerance,
            "refine_levels"_a = ibl::RadiositySolveOptions().refine_levels,
            "refine_tolerance"_a = ibl::RadiositySolveOptions().refine_tolerance,
            "Solves until what is left to converge is at most `threshold` of the reference power (RadiositySolveOptions); "
            "then refines the patches where the light changes across them (refine_levels, refine_tolerance); "
            "progress(fraction) is called as it goes. Raises ibl.Error for a threshold or tolerance outside (0, 1), "
            "max_steps < 1 or refine_levels outside 0..6.")
        .def("occluded", &ibl::RadiosityModel::occluded, "start"_a, "end"_a,
             "exclude"_a = std::vector<ibl::SurfaceGroup>(), "Whether anything lies on the segment between two points.");
}
