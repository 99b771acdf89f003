// Light extraction, light sets, irradiance and its error, light rigs, light previews.
#include <string>
#include <vector>

#include "bind.hpp"
#include "ibl/irradiance.hpp"
#include "ibl/light_extraction.hpp"
#include "ibl/light_preview.hpp"
#include "ibl/light_rig.hpp"
#include "ibl/light_set.hpp"

void bind_lights(py::module_& m) {
    py::class_<ibl::LatLongRect>(m, "LatLongRect",
                                 "A rectangle of the lat-long parameterisation in the world frame: u across, v "
                                 "down from +Y, both in [0, 1]. Median cut's regions are such.")
        .def(py::init([](double u0, double v0, double u1, double v1) { return ibl::LatLongRect{u0, v0, u1, v1}; }),
             "u0"_a = 0.0, "v0"_a = 0.0, "u1"_a = 1.0, "v1"_a = 1.0)
        .def_readwrite("u0", &ibl::LatLongRect::u0)
        .def_readwrite("v0", &ibl::LatLongRect::v0)
        .def_readwrite("u1", &ibl::LatLongRect::u1)
        .def_readwrite("v1", &ibl::LatLongRect::v1)
        .def("__repr__", [](const ibl::LatLongRect& r) {
            return py::str("LatLongRect(u0={}, v0={}, u1={}, v1={})")
                .format(r.u0, r.v0, r.u1, r.v1)
                .cast<std::string>();
        });

    py::class_<ibl::Light>(m, "Light", "One light found in a probe: a distant source in a world direction.")
        .def(py::init([](const glm::dvec3& direction, const glm::dvec3& irradiance, double solid_angle,
                         std::vector<ibl::LatLongRect> region) {
                 return ibl::Light{direction, irradiance, solid_angle, std::move(region)};
             }),
             "direction"_a = glm::dvec3(0.0, 1.0, 0.0), "irradiance"_a = glm::dvec3(0.0), "solid_angle"_a = 0.0,
             "region"_a = std::vector<ibl::LatLongRect>{})
        .def_readwrite("direction", &ibl::Light::direction, "Unit world direction towards the light.")
        .def_readwrite("irradiance", &ibl::Light::irradiance,
                       "Sum of L dw over the pixels it stands for (RGB): the irradiance it gives a surface facing "
                       "it, a directional light's colour.")
        .def_readwrite("solid_angle", &ibl::Light::solid_angle, "Solid angle (sr) of the region it stands for.")
        .def_readwrite("region", &ibl::Light::region,
                       "Its region as lat-long rectangles (median cut), or an empty list when the region is the "
                       "pixels closer to it than to any other light.")
        .def("__repr__", [](const ibl::Light& l) {
            return "Light(direction=" + vec_repr(l.direction) + ", irradiance=" + vec_repr(l.irradiance) +
                   ", solid_angle=" + py::repr(py::float_(l.solid_angle)).cast<std::string>() + ")";
        });

    py::class_<ibl::LightSet>(m, "LightSet", R"doc(
Lights found in a probe, the residual ambient they leave (nine SH coefficients) and where they
came from. Irradiance at normal n is sum(max(0, n.l) E_l) + residual.irradiance(n). Lists and
dicts read from its fields are copies: assign a new one to change a field.)doc")
        .def(py::init<>(), "An empty light set.")
        .def_readwrite("lights", &ibl::LightSet::lights, "The lights (a list of Light).")
        .def_readwrite("residual", &ibl::LightSet::residual,
                       "The part of the probe the lights do not carry: SH(probe) - SH(lights).")
        .def_readwrite("method", &ibl::LightSet::method, "\"brightest\", \"median-cut\" or \"lloyd\".")
        .def_readwrite("parameters", &ibl::LightSet::parameters, "The method's parameters (a dict of floats).")
        .def_readwrite("probe_file", &ibl::LightSet::probe_file, "The probe's file (empty for a probe made in memory).")
        .def_readwrite("probe_sha256", &ibl::LightSet::probe_sha256, "SHA-256 of the probe file's bytes, or empty.")
        .def_readwrite("probe_layout", &ibl::LightSet::probe_layout, "The probe's layout.")
        .def_readwrite("probe_width", &ibl::LightSet::probe_width, "The probe's width in pixels.")
        .def_readwrite("probe_height", &ibl::LightSet::probe_height, "The probe's height in pixels.")
        .def_readwrite("probe_rotation_degrees", &ibl::LightSet::probe_rotation_degrees,
                       "The probe's rotation about +Y (degrees).")
        .def("light_power", &ibl::LightSet::light_power, "Total irradiance the lights carry (sum of E_l, RGB).")
        .def("irradiance", &ibl::LightSet::irradiance, "n"_a,
             "Irradiance (RGB) at unit normal n: the lights (clamped cosine) plus the residual.")
        .def("to_json", &ibl::light_set_to_json, "The set as JSON text (schema in docs/light-set.md).")
        .def_static("from_json", &ibl::light_set_from_json, "text"_a, "what"_a = "JSON",
                    "A set from JSON text written by to_json. Raises ibl.Error naming `what` and the field.")
        .def("save", &ibl::save_light_set, "path"_a, py::call_guard<py::gil_scoped_release>(),
             "Writes the set as JSON, atomically. Raises ibl.Error naming the file.")
        .def_static("load", &ibl::load_light_set, "path"_a, py::call_guard<py::gil_scoped_release>(),
                    "Reads a set written by save. Raises ibl.Error naming the file and the field.")
        .def("__len__", [](const ibl::LightSet& s) { return s.lights.size(); })
        .def("__repr__", [](const ibl::LightSet& s) {
            return "<ibl.LightSet " + std::to_string(s.lights.size()) + " lights (" + s.method + ")>";
        });

    py::enum_<ibl::LightMethod>(m, "LightMethod", "How lights are chosen from a probe.")
        .value("Brightest", ibl::LightMethod::Brightest,
               "The first paper's method: the N pixels of largest luminance, optionally no two closer than a "
               "separation angle.")
        .value("MedianCut", ibl::LightMethod::MedianCut,
               "Debevec 2005: 2^k regions of equal energy, a light at each region's energy centroid.")
        .value("Lloyd", ibl::LightMethod::Lloyd,
               "Kollig & Keller 2003: importance-placed sites relaxed by Lloyd's algorithm on the sphere.");
    m.def("method_name", [](ibl::LightMethod method) { return std::string(ibl::method_name(method)); }, "method"_a,
          "\"brightest\", \"median-cut\" or \"lloyd\".");
    m.def("parse_method", [](const std::string& name) { return ibl::parse_method(name); }, "name"_a,
          "The method a name stands for. Raises ibl.Error listing the valid names.");
    m.def("default_light_count", &ibl::default_light_count, "method"_a,
          "The count a method uses when asked for 0 lights (49 brightest, 64 median cut and Lloyd).");

    py::class_<ibl::ExtractionOptions>(m, "ExtractionOptions", "Options of extract_lights.")
        .def(py::init<>())
        .def_property(
            "method", [](const ibl::ExtractionOptions& o) { return o.method; },
            [](ibl::ExtractionOptions& o, const EnumOrName<ibl::LightMethod>& m) { o.method = to_method(m); },
            "The method (a LightMethod, or its name when set).")
        .def_readwrite("count", &ibl::ExtractionOptions::count,
                       "Number of lights; 0 picks the method's default. Median cut needs a power of two.")
        .def_readwrite("separation_degrees", &ibl::ExtractionOptions::separation_degrees,
                       "Brightest only: minimum angle between two lights; 0 keeps raw brightest pixels.")
        .def_readwrite("iterations", &ibl::ExtractionOptions::iterations, "Lloyd only: relaxation iterations.")
        .def_readwrite("working_width", &ibl::ExtractionOptions::working_width,
                       "Width of the lat-long image median cut and Lloyd work on (0: the probe's own, at least "
                       "256).");

    m.def("extract_lights", &ibl::extract_lights, "probe"_a, "options"_a, py::call_guard<py::gil_scoped_release>(),
          "Finds lights in a probe and the residual ambient they leave.");
    m.def(
        "extract_lights",
        [](const ibl::Probe& probe, const EnumOrName<ibl::LightMethod>& method, int count, double separation_degrees,
           int iterations, int working_width) {
            ibl::ExtractionOptions options;
            options.method = to_method(method);
            options.count = count;
            options.separation_degrees = separation_degrees;
            options.iterations = iterations;
            options.working_width = working_width;
            py::gil_scoped_release release;
            return ibl::extract_lights(probe, options);
        },
        "probe"_a, "method"_a = "median-cut", "count"_a = 0, "separation_degrees"_a = 0.0, "iterations"_a = 20,
        "working_width"_a = 0, R"doc(
Finds lights in a probe and the residual ambient they leave, returning a LightSet. `method` is a
LightMethod or its name ("brightest", "median-cut", "lloyd"); see ExtractionOptions for the rest.
Raises ibl.Error for invalid options (a count below 1, a median cut count that is not a power of
two); a count above the pixels that can hold a light is clamped with a warning.)doc");

    m.def("probe_irradiance", &ibl::probe_irradiance, "probe"_a, "n"_a, py::call_guard<py::gil_scoped_release>(),
          "Irradiance (RGB) at unit normal n by direct integration of the probe: sum of L max(0, n.d) dw.");
    m.def("project_probe", &ibl::project_probe, "probe"_a, py::call_guard<py::gil_scoped_release>(),
          "Projection of the probe's radiance onto nine spherical harmonics.");
    m.def(
        "sphere_normals",
        [](int count) {
            const auto normals = ibl::sphere_normals(count);
            py::array_t<double> a({py::ssize_t(normals.size()), py::ssize_t(3)});
            std::memcpy(a.mutable_data(), normals.data(), normals.size() * sizeof(glm::dvec3));
            return a;
        },
        "count"_a, "`count` unit normals spread evenly over the sphere (a Fibonacci lattice), as a (count, 3) array.");

    py::class_<ibl::IrradianceError>(m, "IrradianceError",
                                     "How well a light set reproduces a probe's irradiance over a set of normals "
                                     "(luminance; relative to the probe's, floored at 1% of its largest).")
        .def_readonly("mean_relative", &ibl::IrradianceError::mean_relative, "Mean relative error.")
        .def_readonly("rms_relative", &ibl::IrradianceError::rms_relative, "Root-mean-square relative error.")
        .def_readonly("max_relative", &ibl::IrradianceError::max_relative, "Largest relative error.")
        .def_readonly("normals", &ibl::IrradianceError::normals, "Number of normals compared.")
        .def("__repr__", [](const ibl::IrradianceError& e) {
            return py::str("<ibl.IrradianceError mean {:.4f}, rms {:.4f}, max {:.4f} over {} normals>")
                .format(e.mean_relative, e.rms_relative, e.max_relative, e.normals)
                .cast<std::string>();
        });
    m.def(
        "irradiance_error",
        [](const ibl::Probe& probe, const ibl::LightSet& lights,
           const py::array_t<double, py::array::c_style | py::array::forcecast>& normals) {
            if (normals.ndim() != 2 || normals.shape(1) != 3)
                throw ibl::Error("normals need shape (N, 3), got " + std::to_string(normals.ndim()) + " dimensions");
            std::vector<glm::dvec3> n(std::size_t(normals.shape(0)));
            std::memcpy(n.data(), normals.data(), n.size() * sizeof(glm::dvec3));
            py::gil_scoped_release release;
            return ibl::irradiance_error(probe, lights, n);
        },
        "probe"_a, "lights"_a, "normals"_a,
        "Compares a light set's irradiance with the probe's (direct integration) over an (N, 3) array of unit "
        "normals, such as sphere_normals(256).");

    // --- light rigs and previews -------------------------------------------------------------

    py::enum_<ibl::LightPlacement>(m, "LightPlacement", "Where the first paper puts a probe's lights around a model.")
        .value("Directional", ibl::LightPlacement::Directional, "Infinitely far: directional lights.")
        .value("Sphere", ibl::LightPlacement::Sphere, "Point lights on a sphere around the scene.")
        .value("Hemisphere", ibl::LightPlacement::Hemisphere,
               "Point lights on the upper hemisphere; lights below the horizon fold into the ambient.")
        .value("Box", ibl::LightPlacement::Box, "Point lights where their directions leave a box around the scene.");
    m.def("placement_name", [](ibl::LightPlacement p) { return std::string(ibl::placement_name(p)); }, "placement"_a,
          "\"directional\", \"sphere\", \"hemisphere\" or \"box\".");
    m.def("parse_placement", [](const std::string& name) { return ibl::parse_placement(name); }, "name"_a,
          "The placement a name stands for. Raises ibl.Error listing the valid names.");

    py::class_<ibl::Bounds>(m, "Bounds", "Axis-aligned bounds of a scene, in metres.")
        .def(py::init([](const glm::dvec3& min, const glm::dvec3& max) { return ibl::Bounds{min, max}; }),
             "min"_a = glm::dvec3(-1.0), "max"_a = glm::dvec3(1.0))
        .def_readwrite("min", &ibl::Bounds::min, "Smallest corner.")
        .def_readwrite("max", &ibl::Bounds::max, "Largest corner.")
        .def("center", &ibl::Bounds::center, "The centre of the box.")
        .def("__repr__", [](const ibl::Bounds& b) {
            return "Bounds(min=" + vec_repr(b.min) + ", max=" + vec_repr(b.max) + ")";
        });

    py::class_<ibl::PlacedLight>(m, "PlacedLight", "A light placed in the world, ready for a renderer.")
        .def(py::init<>())
        .def_readwrite("directional", &ibl::PlacedLight::directional, "True for a directional light.")
        .def_readwrite("direction", &ibl::PlacedLight::direction, "Unit direction towards the light.")
        .def_readwrite("position", &ibl::PlacedLight::position, "Position (point lights only).")
        .def_readwrite("intensity", &ibl::PlacedLight::intensity,
                       "Directional: irradiance at normal incidence (RGB). Point: radiant intensity I = E r^2, so "
                       "the irradiance at the rig's centre equals the source light's.")
        .def("__repr__", [](const ibl::PlacedLight& l) {
            return std::string(l.directional ? "<ibl.PlacedLight directional " + vec_repr(l.direction)
                                             : "<ibl.PlacedLight point at " + vec_repr(l.position)) +
                   ", intensity " + vec_repr(l.intensity) + ">";
        });

    py::class_<ibl::LightRig>(m, "LightRig", "Placed lights plus the ambient a renderer adds once.")
        .def(py::init<>())
        .def_readwrite("placement", &ibl::LightRig::placement, "How the lights were placed.")
        .def_readwrite("center", &ibl::LightRig::center, "The centre the lights surround.")
        .def_readwrite("radius", &ibl::LightRig::radius, "Distance of the lights from the centre.")
        .def_readwrite("lights", &ibl::LightRig::lights, "The placed lights (a list; a copy).")
        .def_readwrite("ambient", &ibl::LightRig::ambient, "The ambient, as nine SH coefficients.")
        .def("__len__", [](const ibl::LightRig& r) { return r.lights.size(); })
        .def("__repr__", [](const ibl::LightRig& r) {
            return "<ibl.LightRig " + std::to_string(r.lights.size()) + " lights, " +
                   std::string(ibl::placement_name(r.placement)) + ">";
        });

    const ibl::RigOptions rd;
    py::class_<ibl::RigOptions>(m, "RigOptions", "Options of place_lights.")
        .def(py::init([](const EnumOrName<ibl::LightPlacement>& placement, double radius_factor, bool ambient) {
                 ibl::RigOptions o;
                 o.placement = to_placement(placement);
                 o.radius_factor = radius_factor;
                 o.ambient = ambient;
                 return o;
             }),
             py::kw_only(), "placement"_a = ibl::placement_name(rd.placement), "radius_factor"_a = rd.radius_factor,
             "ambient"_a = rd.ambient)
        .def_property(
            "placement", [](const ibl::RigOptions& o) { return o.placement; },
            [](ibl::RigOptions& o, const EnumOrName<ibl::LightPlacement>& p) { o.placement = to_placement(p); },
            "Where the lights go (a LightPlacement, or its name when set).")
        .def_readwrite("radius_factor", &ibl::RigOptions::radius_factor,
                       "Distance of the lights from the bounds' centre, as a multiple of the half-diagonal.")
        .def_readwrite("ambient", &ibl::RigOptions::ambient,
                       "The residual ambient goes with the lights (default); off, the lights alone.");

    m.def("place_lights", &ibl::place_lights, "lights"_a, "bounds"_a, "options"_a,
          "Places a light set around bounds, returning a LightRig.");
    m.def(
        "place_lights",
        [](const ibl::LightSet& set, const ibl::Bounds& bounds, const EnumOrName<ibl::LightPlacement>& placement,
           double radius_factor) {
            ibl::RigOptions options;
            options.placement = to_placement(placement);
            options.radius_factor = radius_factor;
            return ibl::place_lights(set, bounds, options);
        },
        "lights"_a, "bounds"_a, "placement"_a = "directional", "radius_factor"_a = 2.0,
        "Places a light set around bounds (placement a LightPlacement or its name), returning a LightRig. Raises "
        "ibl.Error for a radius factor below 1 or empty bounds.");

    m.def("draw_light_preview", &ibl::draw_light_preview, "probe"_a, "lights"_a, "width"_a = 1024,
          py::call_guard<py::gil_scoped_release>(),
          "The probe as a tone-mapped lat-long image in world orientation, each light's region outlined and each "
          "light marked by a cross sized by its share of the energy. Returns an sRGB-encoded Image in [0, 1].");
    m.def("write_light_preview", &ibl::write_light_preview, "probe"_a, "lights"_a, "path"_a, "width"_a = 1024,
          py::call_guard<py::gil_scoped_release>(),
          "draw_light_preview written to a PNG (or any display format), atomically.");
}
