// Probe layouts and their pixel <-> direction maps, Probe (loading, resampling, sampling),
// statistics, and the clear-sky probe.
#include <filesystem>
#include <limits>
#include <optional>
#include <string>

#include "bind.hpp"
#include "ibl/probe.hpp"
#include "ibl/probe_layout.hpp"
#include "ibl/probe_mapping.hpp"
#include "ibl/probe_stats.hpp"
#include "ibl/sky.hpp"

namespace {

ibl::ProbeLayout to_layout(const EnumOrName<ibl::ProbeLayout>& v) { return resolve(v, ibl::parse_layout); }

}  // namespace

void bind_probe(py::module_& m) {
    py::enum_<ibl::ProbeLayout>(m, "ProbeLayout",
                                "How a light probe image stores the sphere of directions (docs/probes.md).")
        .value("LatLong", ibl::ProbeLayout::LatLong,
               "Equirectangular, 2:1; centre -Z, three quarters across +X, row 0 up (+Y).")
        .value("Angular", ibl::ProbeLayout::Angular,
               "Debevec's angular map, 1:1; centre -Z, radius linear in angle from -Z.")
        .value("MirrorBall", ibl::ProbeLayout::MirrorBall,
               "Photograph of a mirror sphere, 1:1, seen by a camera looking down -Z.")
        .value("VerticalCross", ibl::ProbeLayout::VerticalCross,
               "HDRShop cube cross, 3:4; front (-Z) in the middle, back cell rotated 180 degrees.")
        .value("HorizontalCross", ibl::ProbeLayout::HorizontalCross,
               "Cube cross, 4:3; -X, -Z, +X, +Z along the middle row.")
        .value("CubeStrip", ibl::ProbeLayout::CubeStrip,
               "OpenEXR cube map, 1:6; faces +X, -X, +Y, -Y, +Z, -Z top to bottom.");

    m.def("layout_name", [](ibl::ProbeLayout l) { return std::string(ibl::layout_name(l)); }, "layout"_a,
          "The layout's name as the command line and JSON files spell it: \"latlong\", \"angular\", "
          "\"mirror-ball\", \"vertical-cross\", \"horizontal-cross\", \"cube-strip\".");
    m.def("parse_layout", [](const std::string& name) { return ibl::parse_layout(name); }, "name"_a,
          "The layout a name (as layout_name spells it) stands for. Raises ibl.Error listing the valid names.");
    m.def("all_layouts", &ibl::all_layouts, "Every layout, in declaration order.");
    m.def(
        "layout_aspect",
        [](ibl::ProbeLayout l) {
            const auto a = ibl::layout_aspect(l);
            return py::make_tuple(a.width, a.height);
        },
        "layout"_a, "Width:height the layout needs, as a tuple, e.g. (2, 1) for LatLong.");
    m.def("detect_layout", &ibl::detect_layout, "width"_a, "height"_a, "texture_format"_a = "",
          "what"_a = "image",
          "Picks a layout from an OpenEXR envmap attribute (texture_format) when there is one, otherwise "
          "from the aspect ratio. Raises ibl.Error naming `what` when no layout fits.");
    m.def("check_layout_size", &ibl::check_layout_size, "layout"_a, "width"_a, "height"_a, "what"_a = "image",
          "Raises ibl.Error naming `what` unless a width x height image can hold the layout.");

    py::class_<ibl::ProbeMapping>(m, "ProbeMapping", R"doc(
The exact maps between pixel positions and directions of one layout at one image size, in the
layout's own frame (a Probe adds its rotation). Positions are continuous: pixel (i, j) covers
[i, i+1) x [j, j+1), its centre is (i + 0.5, j + 0.5).)doc")
        .def(py::init<ibl::ProbeLayout, int, int>(), "layout"_a, "width"_a, "height"_a,
             "Raises ibl.Error when the size does not fit the layout.")
        .def_property_readonly("layout", &ibl::ProbeMapping::layout, "The layout.")
        .def_property_readonly("width", &ibl::ProbeMapping::width, "Image width in pixels.")
        .def_property_readonly("height", &ibl::ProbeMapping::height, "Image height in pixels.")
        .def("direction", &ibl::ProbeMapping::direction, "position"_a,
             "Unit direction seen at a pixel position (x, y), or None where the position holds no direction.")
        .def(
            "direction",
            [](const ibl::ProbeMapping& map, const py::array_t<double, py::array::c_style | py::array::forcecast>& p) {
                if (p.ndim() != 2 || p.shape(1) != 2)
                    throw ibl::Error("positions need shape (N, 2), got " + std::to_string(p.ndim()) + " dimensions");
                const py::ssize_t n = p.shape(0);
                py::array_t<double> out({n, py::ssize_t(3)});
                const double* in = p.data();
                double* dst = out.mutable_data();
                py::gil_scoped_release release;
                for (py::ssize_t i = 0; i < n; ++i) {
                    const auto d = map.direction({in[2 * i], in[2 * i + 1]});
                    for (int k = 0; k < 3; ++k) dst[3 * i + k] = d ? (*d)[k] : std::numeric_limits<double>::quiet_NaN();
                }
                return out;
            },
            "positions"_a, "Directions at an (N, 2) array of positions, as an (N, 3) array; NaN rows where a "
                           "position holds no direction.")
        .def("position", &ibl::ProbeMapping::position, "direction"_a,
             "The pixel position (x, y) that sees a direction (any non-zero length).")
        .def(
            "position",
            [](const ibl::ProbeMapping& map, const py::array_t<double, py::array::c_style | py::array::forcecast>& d) {
                if (d.ndim() != 2 || d.shape(1) != 3)
                    throw ibl::Error("directions need shape (N, 3), got " + std::to_string(d.ndim()) + " dimensions");
                const py::ssize_t n = d.shape(0);
                py::array_t<double> out({n, py::ssize_t(2)});
                const double* in = d.data();
                double* dst = out.mutable_data();
                py::gil_scoped_release release;
                for (py::ssize_t i = 0; i < n; ++i) {
                    const auto p = map.position({in[3 * i], in[3 * i + 1], in[3 * i + 2]});
                    dst[2 * i] = p.x;
                    dst[2 * i + 1] = p.y;
                }
                return out;
            },
            "directions"_a, "Positions seeing an (N, 3) array of directions, as an (N, 2) array.")
        .def(
            "solid_angles",
            [](const ibl::ProbeMapping& map) {
                std::vector<double> sa;
                {
                    py::gil_scoped_release release;
                    sa = map.solid_angles();
                }
                return to_array(std::move(sa), {map.height(), map.width()});
            },
            "The solid angle (sr) each pixel covers, as a (height, width) array; 0 where a pixel holds no "
            "direction. Sums to 4 pi.")
        .def("valid", &ibl::ProbeMapping::valid, "position"_a,
             "True when a position lies in the pixel grid and holds a direction.");

    py::class_<ibl::ProbeLoadOptions>(m, "ProbeLoadOptions", "How Probe.load reads a probe file (RenderJob.probe_options).")
        .def(py::init<>())
        .def_readwrite("layout", &ibl::ProbeLoadOptions::layout, "A ProbeLayout, or None to detect it.")
        .def_readwrite("rotation_degrees", &ibl::ProbeLoadOptions::rotation_degrees,
                       "Rotation about +Y, counter-clockwise seen from above.")
        .def_readwrite("flip_vertical", &ibl::ProbeLoadOptions::flip_vertical, "The file stores its bottom row first.")
        .def_readwrite("intensity", &ibl::ProbeLoadOptions::intensity, "Scales the radiance (positive).");

    py::class_<ibl::Probe>(m, "Probe", R"doc(
A light probe: linear RGB radiance over the sphere of directions, its layout, and where it sits
in the world (right-handed, +Y up): d_world = R_y(rotation) R_y(file convention) d_layout.
Every sum over a probe is weighted by the pixels' solid angles.)doc")
        .def(py::init([](const ibl::Image& radiance, const EnumOrName<ibl::ProbeLayout>& layout,
                         double rotation, std::string name) {
                 const auto l = to_layout(layout);
                 py::gil_scoped_release release;
                 return ibl::Probe(radiance, l, rotation, std::move(name));
             }),
             "radiance"_a, "layout"_a, "rotation"_a = 0.0, "name"_a = "probe",
             "A probe from a 3-channel linear RGB image. The checks of Probe.load apply; `name` is used in "
             "messages.")
        .def_static(
            "load",
            [](const std::filesystem::path& path, const std::optional<EnumOrName<ibl::ProbeLayout>>& layout,
               double rotation, bool flip_vertical, double intensity) {
                ibl::ProbeLoadOptions options;
                if (layout) options.layout = to_layout(*layout);
                options.rotation_degrees = rotation;
                options.flip_vertical = flip_vertical;
                options.intensity = intensity;
                py::gil_scoped_release release;
                return ibl::Probe::load(path, options);
            },
            "path"_a, "layout"_a = py::none(), "rotation"_a = 0.0, "flip_vertical"_a = false, "intensity"_a = 1.0, R"doc(
Loads a probe file. `layout` (a ProbeLayout or its name) overrides detection from the EXR envmap
attribute or the aspect ratio; `rotation` turns it about +Y (degrees, counter-clockwise seen from
above); `flip_vertical` reads a file stored bottom row first (pbrt-v2's grace_latlong.exr);
`intensity` scales the radiance. Raises ibl.Error naming the file for unreadable or truncated files, zero-sized images,
NaN or infinite pixels, a layout the size cannot hold, or a probe black everywhere. Negative
pixels are set to zero with a warning.)doc")
        .def_static(
            "from_array",
            [](const py::array_t<float, py::array::c_style | py::array::forcecast>& array,
               const std::optional<EnumOrName<ibl::ProbeLayout>>& layout, double rotation, std::string name) {
                ibl::Image image = image_from_array(array);
                const auto l =
                    layout ? to_layout(*layout) : ibl::detect_layout(image.width(), image.height(), "", name);
                py::gil_scoped_release release;
                return ibl::Probe(std::move(image), l, rotation, std::move(name));
            },
            "array"_a, "layout"_a = py::none(), "rotation"_a = 0.0, "name"_a = "probe",
            "A probe holding a copy of a (height, width, 3) array of linear RGB radiance. Without a layout it "
            "is chosen from the aspect ratio.")
        .def_property_readonly(
            "radiance",
            [](py::object self) { return image_view(self.cast<const ibl::Probe&>().radiance(), self, false); },
            "The radiance as a read-only (height, width, 3) float32 numpy view (no copy; it keeps the probe "
            "alive). Read-only because the probe has checked its pixels once; make a new probe to change them.")
        .def_property_readonly("mapping", &ibl::Probe::mapping, py::return_value_policy::reference_internal,
                               "The layout's pixel <-> direction maps (in the layout's frame).")
        .def_property_readonly("layout", &ibl::Probe::layout, "The layout.")
        .def_property_readonly("width", &ibl::Probe::width, "Width in pixels.")
        .def_property_readonly("height", &ibl::Probe::height, "Height in pixels.")
        .def_property_readonly(
            "path",
            [](const ibl::Probe& p) -> std::optional<std::filesystem::path> {
                if (p.path().empty()) return std::nullopt;
                return p.path();
            },
            "The file the probe was loaded from, or None for a probe made in memory.")
        .def_property_readonly("name", &ibl::Probe::name, "The name used in messages.")
        .def_property("rotation_degrees", &ibl::Probe::rotation_degrees, &ibl::Probe::set_rotation_degrees,
                      "Rotation about +Y in degrees, counter-clockwise seen from above.")
        .def_property_readonly("convention_degrees", &ibl::Probe::convention_degrees,
                               "The fixed turn about +Y from the file's orientation convention to ours (180 for "
                               "OpenEXR lat-long envmaps, 0 otherwise).")
        .def("to_world", [](const ibl::Probe& p) { return matrix_array(p.to_world()); },
             "Layout frame -> world frame as a (3, 3) numpy matrix M: d_world = M @ d_layout.")
        .def("from_world", [](const ibl::Probe& p) { return matrix_array(p.from_world()); },
             "World frame -> layout frame as a (3, 3) numpy matrix.")
        .def_property_readonly(
            "solid_angles",
            [](py::object self) {
                const auto& p = self.cast<const ibl::Probe&>();
                return readonly_view(p.solid_angles().data(), {p.height(), p.width()}, self);
            },
            "Solid angle (sr) of every pixel as a read-only (height, width) numpy view; 0 outside the "
            "layout's valid region.")
        .def("pixel_direction", &ibl::Probe::pixel_direction, "x"_a, "y"_a,
             "World direction through the centre of pixel (x, y), or None outside the valid region.")
        .def("pixel_position", &ibl::Probe::pixel_position, "direction"_a,
             "Continuous pixel position (x, y) that sees a world direction.")
        .def("radiance_at", &ibl::Probe::radiance_at, "direction"_a,
             "Radiance (RGB) arriving from a world direction, bilinearly interpolated.")
        .def(
            "resampled",
            [](const ibl::Probe& p, const EnumOrName<ibl::ProbeLayout>& layout, int width, int height,
               int oversampling) {
                const auto l = to_layout(layout);
                py::gil_scoped_release release;
                return p.resampled(l, width, height, oversampling);
            },
            "layout"_a, "width"_a, "height"_a, "oversampling"_a = 2,
            "The same environment in another layout and size; each target pixel averages oversampling^2 "
            "bilinear lookups. The world orientation is kept (the rotation carried over, the file convention "
            "baked in).")
        .def("total_power", &ibl::Probe::total_power, py::call_guard<py::gil_scoped_release>(),
             "Sum of L dw over the sphere (RGB); divide by 4 pi for the mean radiance.")
        .def("__repr__", [](const ibl::Probe& p) {
            return "<ibl.Probe '" + p.name() + "' " + std::string(ibl::layout_name(p.layout())) + " " +
                   std::to_string(p.width()) + "x" + std::to_string(p.height()) + ">";
        });

    py::class_<ibl::ProbeStatistics>(m, "ProbeStatistics", R"doc(
The figures a user asks of a probe before lighting with it. Every mean and sum is weighted by
solid angle and taken over the layout's valid pixels; luminance is Rec.709 Y.)doc")
        .def_readonly("width", &ibl::ProbeStatistics::width, "Width in pixels.")
        .def_readonly("height", &ibl::ProbeStatistics::height, "Height in pixels.")
        .def_readonly("layout", &ibl::ProbeStatistics::layout, "The layout.")
        .def_readonly("valid_pixels", &ibl::ProbeStatistics::valid_pixels, "Pixels that hold a direction.")
        .def_readonly("min_luminance", &ibl::ProbeStatistics::min_luminance, "Smallest luminance.")
        .def_readonly("min_positive_luminance", &ibl::ProbeStatistics::min_positive_luminance,
                      "Smallest luminance above zero.")
        .def_readonly("max_luminance", &ibl::ProbeStatistics::max_luminance, "Largest luminance.")
        .def_readonly("mean_luminance", &ibl::ProbeStatistics::mean_luminance,
                      "Luminance of the solid-angle-weighted mean radiance.")
        .def_readonly("dynamic_range_stops", &ibl::ProbeStatistics::dynamic_range_stops,
                      "log2(max / smallest positive luminance).")
        .def_readonly("robust_dynamic_range_stops", &ibl::ProbeStatistics::robust_dynamic_range_stops,
                      "log2(P99.9 / P0.1) of the positive luminances.")
        .def_readonly("total_power", &ibl::ProbeStatistics::total_power, "Sum of L dw, RGB.")
        .def_readonly("total_luminous_power", &ibl::ProbeStatistics::total_luminous_power, "Sum of Y dw.")
        .def_readonly("brightest_direction", &ibl::ProbeStatistics::brightest_direction,
                      "World direction of the brightest region's energy centroid (the sun, a window, a lamp).")
        .def_readonly("brightest_share", &ibl::ProbeStatistics::brightest_share,
                      "The brightest region's share of the total luminous power, in [0, 1].")
        .def_readonly("brightest_solid_angle", &ibl::ProbeStatistics::brightest_solid_angle,
                      "The brightest region's solid angle (sr).")
        .def("__repr__", [](const ibl::ProbeStatistics& s) {
            return "<ibl.ProbeStatistics " + std::to_string(s.width) + "x" + std::to_string(s.height) + " " +
                   std::string(ibl::layout_name(s.layout)) + ", max luminance " + std::to_string(s.max_luminance) +
                   ", brightest " + vec_repr(s.brightest_direction) + ">";
        });

    m.def("compute_statistics", &ibl::compute_statistics, "probe"_a, py::call_guard<py::gil_scoped_release>(),
          "The ProbeStatistics of a probe.");

    // --- the clear sky -----------------------------------------------------------------------

    py::class_<ibl::SkyOptions>(m, "SkyOptions", "The place and time of make_sky_probe's clear sky.")
        .def(py::init([](double latitude, double longitude, int year, int month, int day, double hour_utc,
                         double turbidity, double ground_albedo, int width) {
                 ibl::SkyOptions o;
                 o.latitude_degrees = latitude;
                 o.longitude_degrees = longitude;
                 o.year = year;
                 o.month = month;
                 o.day = day;
                 o.hour_utc = hour_utc;
                 o.turbidity = turbidity;
                 o.ground_albedo = ground_albedo;
                 o.width = width;
                 return o;
             }),
             "latitude_degrees"_a = ibl::SkyOptions{}.latitude_degrees,
             "longitude_degrees"_a = ibl::SkyOptions{}.longitude_degrees, "year"_a = ibl::SkyOptions{}.year,
             "month"_a = ibl::SkyOptions{}.month, "day"_a = ibl::SkyOptions{}.day,
             "hour_utc"_a = ibl::SkyOptions{}.hour_utc, "turbidity"_a = ibl::SkyOptions{}.turbidity,
             "ground_albedo"_a = ibl::SkyOptions{}.ground_albedo, "width"_a = ibl::SkyOptions{}.width)
        .def_readwrite("latitude_degrees", &ibl::SkyOptions::latitude_degrees, "North positive.")
        .def_readwrite("longitude_degrees", &ibl::SkyOptions::longitude_degrees, "East positive.")
        .def_readwrite("year", &ibl::SkyOptions::year)
        .def_readwrite("month", &ibl::SkyOptions::month)
        .def_readwrite("day", &ibl::SkyOptions::day)
        .def_readwrite("hour_utc", &ibl::SkyOptions::hour_utc, "Hours since midnight UTC.")
        .def_readwrite("turbidity", &ibl::SkyOptions::turbidity, "2 (very clear) to 10 (hazy).")
        .def_readwrite("ground_albedo", &ibl::SkyOptions::ground_albedo, "Albedo of the ground below the horizon.")
        .def_readwrite("width", &ibl::SkyOptions::width, "Width of the lat-long probe; its height is width / 2.")
        .def("__repr__", [](const ibl::SkyOptions& o) {
            return py::str("SkyOptions(latitude_degrees={}, longitude_degrees={}, date={:04d}-{:02d}-{:02d}, "
                           "hour_utc={}, turbidity={})")
                .format(o.latitude_degrees, o.longitude_degrees, o.year, o.month, o.day, o.hour_utc, o.turbidity)
                .cast<std::string>();
        });

    m.def("make_sky_probe", &ibl::make_sky_probe, "options"_a = ibl::SkyOptions{},
          py::call_guard<py::gil_scoped_release>(), R"doc(
A clear-sky lat-long Probe from the Preetham, Shirley & Smits analytic sky (SIGGRAPH 1999) with a
sun disc, for SkyOptions' place and time; north is -Z, east +X. Absolute units (radiance in
kcd/m^2-like units: a sunlit wall renders around 30), so tone map with auto exposure or a key.)doc");
    m.def("sun_direction", &ibl::sun_direction, "options"_a = ibl::SkyOptions{},
          "The sun's unit world direction (north -Z, east +X, up +Y) for SkyOptions' place and time.");
}
