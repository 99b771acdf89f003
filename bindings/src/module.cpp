// The Python module ibl._ibl: libibl's public API (include/ibl/*.hpp), bound as thinly as the
// API allows. Python sees glm vectors as tuples of floats (and accepts any sequence of numbers,
// numpy arrays included), images and per-pixel data as numpy arrays that share the library's
// memory, ibl::Error as ibl.Error and library warnings as Python warnings (ibl.IblWarning).
#include <cstring>
#include <limits>
#include <optional>
#include <string>
#include <type_traits>
#include <variant>
#include <vector>

#include <pybind11/numpy.h>
#include <pybind11/operators.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>
#include <pybind11/stl_bind.h>

#include "ibl/color.hpp"
#include "ibl/ibl.hpp"
#include "ibl/camera.hpp"
#include "ibl/demo_scene.hpp"
#include "ibl/gl_context.hpp"
#include "ibl/renderer.hpp"
#include "ibl/scene.hpp"
#include "ibl/gpu_tone_mapper.hpp"
#include "ibl/viewer.hpp"

namespace py = pybind11;
using namespace pybind11::literals;

// --- glm vectors <-> tuples of floats ----------------------------------------------------------

namespace pybind11::detail {

template <glm::length_t N>
struct glm_dvec_caster {
    using Vec = glm::vec<N, double, glm::defaultp>;
    PYBIND11_TYPE_CASTER(Vec, const_name<N == 2>("tuple[float, float]", "tuple[float, float, float]"));

    // Any sequence of N numbers: a tuple, a list, a 1-D numpy array.
    bool load(handle src, bool convert) {
        if (!isinstance<sequence>(src) || isinstance<str>(src) || isinstance<bytes>(src)) return false;
        if (isinstance<array>(src) && reinterpret_borrow<array>(src).ndim() != 1) return false;
        auto seq = reinterpret_borrow<sequence>(src);
        if (seq.size() != N) return false;
        for (glm::length_t i = 0; i < N; ++i) {
            make_caster<double> element;
            if (!element.load(seq[i], convert)) return false;
            value[i] = cast_op<double>(element);
        }
        return true;
    }

    static handle cast(const Vec& v, return_value_policy, handle) {
        tuple t(N);
        for (glm::length_t i = 0; i < N; ++i) t[i] = pybind11::float_(v[i]);
        return t.release();
    }

};

template <>
struct type_caster<glm::dvec2> : glm_dvec_caster<2> {};
template <>
struct type_caster<glm::dvec3> : glm_dvec_caster<3> {};

}  // namespace pybind11::detail

// A Scene's lists are bound as references into it (ibl.MeshList, ...), not copied on every read.
PYBIND11_MAKE_OPAQUE(std::vector<ibl::Mesh>)
PYBIND11_MAKE_OPAQUE(std::vector<ibl::Material>)
PYBIND11_MAKE_OPAQUE(std::vector<ibl::Texture>)
PYBIND11_MAKE_OPAQUE(std::vector<ibl::SceneNode>)
PYBIND11_MAKE_OPAQUE(std::vector<ibl::Camera>)

namespace {

// --- helpers -----------------------------------------------------------------------------------

/// A read-only numpy view of `count` values owned by `owner` (which the view keeps alive).
/// Read-only because the owner (a Probe) has checked its data once and relies on it.
template <typename T>
py::array_t<T> readonly_view(const T* data, std::vector<py::ssize_t> shape, py::handle owner) {
    py::array_t<T> a(std::move(shape), data, owner);
    a.attr("setflags")("write"_a = false);
    return a;
}

/// An (h, w, c) float32 view of an image's pixels, keeping `owner` alive.
py::array_t<float> image_view(const ibl::Image& image, py::handle owner, bool writable) {
    const auto c = py::ssize_t(image.channels());
    const auto w = py::ssize_t(image.width());
    const auto h = py::ssize_t(image.height());
    if (!writable) return readonly_view(image.data(), {h, w, c}, owner);
    return py::array_t<float>({h, w, c}, const_cast<float*>(image.data()), owner);
}

/// A numpy array that takes over a vector's storage (no copy).
template <typename T>
py::array_t<T> to_array(std::vector<T>&& values, std::vector<py::ssize_t> shape) {
    auto* owned = new std::vector<T>(std::move(values));
    py::capsule free_when_done(owned, [](void* p) { delete static_cast<std::vector<T>*>(p); });
    return py::array_t<T>(std::move(shape), owned->data(), free_when_done);
}

/// A copy of a (h, w, c) or (h, w) array as an Image.
ibl::Image image_from_array(const py::array_t<float, py::array::c_style | py::array::forcecast>& a) {
    if (a.ndim() != 2 && a.ndim() != 3)
        throw ibl::Error("an image array needs shape (height, width, channels) or (height, width), got " +
                         std::to_string(a.ndim()) + " dimensions");
    const int channels = a.ndim() == 3 ? int(a.shape(2)) : 1;
    ibl::Image image(int(a.shape(1)), int(a.shape(0)), channels);
    std::memcpy(image.data(), a.data(), sizeof(float) * image.pixel_count() * std::size_t(channels));
    return image;
}

/// A dmat3 as a row-major numpy (3, 3) array M, so that numpy's M @ d is glm's m * d.
py::array_t<double> matrix_array(const glm::dmat3& m) {
    py::array_t<double> a({3, 3});
    auto r = a.mutable_unchecked<2>();
    for (int row = 0; row < 3; ++row)
        for (int col = 0; col < 3; ++col) r(row, col) = m[col][row];
    return a;
}

/// Enum arguments may be given as the enum or as its name ("median-cut", "latlong", ...), which
/// the library's parse_* functions check, listing the valid names in the ibl.Error they raise.
template <typename Enum>
using EnumOrName = std::variant<Enum, std::string>;

template <typename Enum, typename Parse>
Enum resolve(const EnumOrName<Enum>& value, Parse parse) {
    if (const auto* e = std::get_if<Enum>(&value)) return *e;
    return parse(std::get<std::string>(value));
}

ibl::ProbeLayout to_layout(const EnumOrName<ibl::ProbeLayout>& v) { return resolve(v, ibl::parse_layout); }
ibl::LightMethod to_method(const EnumOrName<ibl::LightMethod>& v) { return resolve(v, ibl::parse_method); }
ibl::LightPlacement to_placement(const EnumOrName<ibl::LightPlacement>& v) {
    return resolve(v, ibl::parse_placement);
}

std::string vec_repr(const glm::dvec3& v) {
    return py::repr(py::cast(v)).cast<std::string>();
}

// --- errors and warnings -----------------------------------------------------------------------

PyObject* g_warning_type = nullptr;

/// Library warnings become Python warnings of class ibl.IblWarning. The library may warn from a
/// worker thread while the calling thread waits with the GIL released, so the handler takes the
/// GIL itself. When a warnings filter turns the warning into an exception, the exception
/// propagates out of the library call (parallel loops rethrow it on the calling thread).
void python_warning_handler(const std::string& message) {
    py::gil_scoped_acquire gil;
    if (PyErr_WarnEx(g_warning_type, message.c_str(), 1) < 0) throw py::error_already_set();
}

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

void bind_errors(py::module_& m) {
    auto error = py::register_exception<ibl::Error>(m, "Error", PyExc_RuntimeError);
    error.doc() =
        "Raised for every failure in libibl. The message names the file or parameter and the problem, "
        "e.g. \"probe.hdr: 12 pixels are NaN (first at x=3, y=7)\".";

    g_warning_type = PyErr_NewExceptionWithDoc(
        "ibl.IblWarning",
        "Category of the warnings libibl emits (a clamped parameter, negative pixels set to zero, an LDR "
        "image linearised from sRGB). Filter them with the warnings module.",
        PyExc_UserWarning, nullptr);
    if (!g_warning_type) throw py::error_already_set();
    // The module borrows the class; g_warning_type keeps its own reference for the handler.
    m.attr("IblWarning") = py::reinterpret_borrow<py::object>(g_warning_type);

    ibl::set_warning_handler(python_warning_handler);
    // Restore the default (stderr) handler before the interpreter goes away, so a late warning
    // never reaches a finalised Python.
    py::module_::import("atexit").attr("register")(py::cpp_function([] { ibl::set_warning_handler({}); }));

    m.def("set_thread_count", &ibl::set_thread_count, "count"_a,
          "Sets the number of worker threads the library's loops use: 0 (the default) means all hardware "
          "threads, 1 runs everything on the calling thread.");
    m.def("thread_count", &ibl::thread_count, "Number of worker threads the library's loops use now.");
}

// --- colour, images, files ---------------------------------------------------------------------

void bind_images(py::module_& m) {
    m.def("luminance", py::overload_cast<const glm::dvec3&>(&ibl::luminance), "rgb"_a,
          "Luminance of linear Rec.709 RGB: 0.2126 R + 0.7152 G + 0.0722 B.");
    m.def("srgb_to_linear", &ibl::srgb_to_linear, "value"_a, "The inverse sRGB transfer function, on [0, 1].");
    m.def("linear_to_srgb", &ibl::linear_to_srgb, "value"_a, "The sRGB transfer function, on [0, 1].");

    py::class_<ibl::Image>(m, "Image", py::buffer_protocol(), R"doc(
A float image: ``channels`` interleaved values a pixel, row 0 at the top, linear Rec.709 RGB for
colour data. It exports the buffer protocol, so ``numpy.asarray(image)`` and ``image.array`` are
writable (height, width, channels) float32 views of its pixels, without a copy; a view keeps the
image alive.)doc")
        .def(py::init<int, int, int>(), "width"_a, "height"_a, "channels"_a = 3,
             "A zero-filled image. Raises ibl.Error when a size is not positive or channels is not 1 to 4.")
        .def_static("from_array", &image_from_array, "array"_a,
                    "An image holding a copy of a (height, width, channels) or (height, width) array "
                    "(converted to float32).")
        .def_property_readonly("width", &ibl::Image::width, "Width in pixels.")
        .def_property_readonly("height", &ibl::Image::height, "Height in pixels.")
        .def_property_readonly("channels", &ibl::Image::channels, "Values per pixel (1 to 4).")
        .def_property_readonly("pixel_count", &ibl::Image::pixel_count, "width * height.")
        .def_property_readonly(
            "array", [](py::object self) { return image_view(self.cast<const ibl::Image&>(), self, true); },
            "A writable (height, width, channels) float32 numpy view of the pixels (no copy).")
        .def_buffer([](ibl::Image& image) {
            const auto c = py::ssize_t(image.channels());
            const auto w = py::ssize_t(image.width());
            return py::buffer_info(image.data(), {py::ssize_t(image.height()), w, c},
                                   {py::ssize_t(sizeof(float)) * w * c, py::ssize_t(sizeof(float)) * c,
                                    py::ssize_t(sizeof(float))});
        })
        .def("__repr__", [](const ibl::Image& image) {
            return "<ibl.Image " + std::to_string(image.width()) + "x" + std::to_string(image.height()) + "x" +
                   std::to_string(image.channels()) + ">";
        });

    py::class_<ibl::ImageFile>(m, "ImageFile",
                               "An image read from a file, with the facts about the file later stages need.")
        .def_readwrite("image", &ibl::ImageFile::image, "The pixels, linear float.")
        .def_readwrite("texture_format", &ibl::ImageFile::texture_format,
                       "OpenImageIO's \"textureformat\" (from OpenEXR's envmap attribute), or empty.")
        .def_readwrite("linearised_from_srgb", &ibl::ImageFile::linearised_from_srgb,
                       "True when an integer (LDR) file was decoded from sRGB.");

    m.def("read_image", &ibl::read_image, "path"_a, py::call_guard<py::gil_scoped_release>(),
          "Reads any image OpenImageIO reads (.hdr, .exr, .pfm, .tif, .png, .jpg, ...) as linear float and "
          "returns an ImageFile. LDR files are linearised from sRGB with a warning; alpha is dropped. Raises "
          "ibl.Error naming the file for a missing, unreadable, truncated or zero-sized image.");

    py::enum_<ibl::ImageEncoding>(m, "ImageEncoding", "What the values handed to write_image are.")
        .value("Linear", ibl::ImageEncoding::Linear,
               "Scene-linear light, stored as floats (.exr, .hdr, .pfm, .tif) or clamped 8-bit (.png, .jpg).")
        .value("Srgb", ibl::ImageEncoding::Srgb,
               "Scene-linear light for a display: clamped, sRGB-encoded, 8-bit, tagged sRGB.")
        .value("Encoded", ibl::ImageEncoding::Encoded,
               "Values already display-encoded in [0, 1] (tonemap's output): 8-bit as they are, tagged sRGB.");

    constexpr const char* write_doc =
        "Writes an image, format chosen by the file's extension, atomically (a temporary file renamed over "
        "the target). Raises ibl.Error naming the file when writing fails.";
    m.def("write_image", &ibl::write_image, "image"_a, "path"_a, "encoding"_a = ibl::ImageEncoding::Linear,
          py::call_guard<py::gil_scoped_release>(), write_doc);
    m.def(
        "write_image",
        [](const py::array_t<float, py::array::c_style | py::array::forcecast>& array,
           const std::filesystem::path& path, ibl::ImageEncoding encoding) {
            const ibl::Image image = image_from_array(array);
            py::gil_scoped_release release;
            ibl::write_image(image, path, encoding);
        },
        "array"_a, "path"_a, "encoding"_a = ibl::ImageEncoding::Linear,
        "Writes a (height, width, channels) or (height, width) array (a probe's radiance, say) as an image.");

    m.def("sha256_file", &ibl::sha256_file, "path"_a, py::call_guard<py::gil_scoped_release>(),
          "SHA-256 of a file's bytes as 64 lower-case hex digits. Raises ibl.Error naming the file.");
}

// --- probes ------------------------------------------------------------------------------------

void bind_layouts(py::module_& m) {
    py::enum_<ibl::ProbeLayout>(m, "ProbeLayout",
                                "How a light probe image stores the sphere of directions (docs/probes.md).")
        .value("LatLong", ibl::ProbeLayout::LatLong,
               "Equirectangular, 2:1; centre -Z, three quarters across +X, row 0 up (+Y).")
        .value("Angular", ibl::ProbeLayout::Angular,
               "Debevec's angular map, 1:1; centre +Z, radius linear in angle from +Z.")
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
}

void bind_probe(py::module_& m) {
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
               double rotation, bool flip_vertical) {
                ibl::ProbeLoadOptions options;
                if (layout) options.layout = to_layout(*layout);
                options.rotation_degrees = rotation;
                options.flip_vertical = flip_vertical;
                py::gil_scoped_release release;
                return ibl::Probe::load(path, options);
            },
            "path"_a, "layout"_a = py::none(), "rotation"_a = 0.0, "flip_vertical"_a = false, R"doc(
Loads a probe file. `layout` (a ProbeLayout or its name) overrides detection from the EXR envmap
attribute or the aspect ratio; `rotation` turns it about +Y (degrees, counter-clockwise seen from
above); `flip_vertical` reads a file stored bottom row first (pbrt-v2's grace_latlong.exr). Raises ibl.Error naming the file for unreadable or truncated files, zero-sized images,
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
}

// --- lights ------------------------------------------------------------------------------------

void bind_lights(py::module_& m) {
    py::class_<ibl::SphericalHarmonics9>(m, "SphericalHarmonics9", R"doc(
Nine real spherical-harmonic coefficients (bands 0-2) of an RGB function on the sphere, in the
order (0,0), (1,-1), (1,0), (1,1), (2,-2), (2,-1), (2,0), (2,1), (2,2), with the basis of
Ramamoorthi & Hanrahan 2001.)doc")
        .def(py::init<>(), "All coefficients zero.")
        .def_readwrite("coefficients", &ibl::SphericalHarmonics9::coefficients,
                       "The nine RGB coefficients, a list of 9 (r, g, b) tuples (a copy; assign a new list to "
                       "change them).")
        .def_static("basis", &ibl::SphericalHarmonics9::basis, "n"_a, "The nine basis functions at unit direction n.")
        .def("add", &ibl::SphericalHarmonics9::add, "direction"_a, "radiance_times_solid_angle"_a,
             "Adds radiance arriving from a unit direction over a solid angle (their product, RGB).")
        .def("irradiance", &ibl::SphericalHarmonics9::irradiance, "n"_a,
             "Irradiance (RGB) at a surface with unit normal n from the radiance the coefficients project.")
        .def(py::self += py::self)
        .def(py::self -= py::self);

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
}

// --- light rigs and previews -------------------------------------------------------------------

void bind_rig(py::module_& m) {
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

    py::class_<ibl::RigOptions>(m, "RigOptions", "Options of place_lights.")
        .def(py::init<>())
        .def_property(
            "placement", [](const ibl::RigOptions& o) { return o.placement; },
            [](ibl::RigOptions& o, const EnumOrName<ibl::LightPlacement>& p) { o.placement = to_placement(p); },
            "Where the lights go (a LightPlacement, or its name when set).")
        .def_readwrite("radius_factor", &ibl::RigOptions::radius_factor,
                       "Distance of the lights from the bounds' centre, as a multiple of the half-diagonal.");

    m.def("place_lights", &ibl::place_lights, "lights"_a, "bounds"_a, "options"_a,
          "Places a light set around bounds, returning a LightRig.");
    m.def(
        "place_lights",
        [](const ibl::LightSet& set, const ibl::Bounds& bounds, const EnumOrName<ibl::LightPlacement>& placement,
           double radius_factor) {
            return ibl::place_lights(set, bounds, ibl::RigOptions{to_placement(placement), radius_factor});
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

}  // namespace

// --- tone mapping (issue 4) --------------------------------------------------------------------

namespace {

/// An image as a numpy (h, w, c) float32 array that owns it (no copy).
py::array_t<float> owning_array(ibl::Image&& image) {
    auto* owned = new ibl::Image(std::move(image));
    py::capsule free_when_done(owned, [](void* p) { delete static_cast<ibl::Image*>(p); });
    return py::array_t<float>({py::ssize_t(owned->height()), py::ssize_t(owned->width()), py::ssize_t(owned->channels())},
                              owned->data(), free_when_done);
}

using ImageOrArray = std::variant<ibl::Image, py::array_t<float, py::array::c_style | py::array::forcecast>>;

ibl::Image to_image(const ImageOrArray& value) {
    if (const auto* image = std::get_if<ibl::Image>(&value)) return *image;
    return image_from_array(std::get<1>(value));
}

struct PyGLContext;
/// tone_map's GLSL pass (GpuToneMapper) in a Python-owned context; defined with the contexts below.
ibl::Image gpu_tone_map(PyGLContext& context, const ibl::Image& hdr, const ibl::ToneMapOptions& options);

void bind_tone_mapping(py::module_& m) {
    py::enum_<ibl::ToneOperator>(m, "ToneOperator", "Tone mapping operators (docs/tone-mapping.md).")
        .value("Gamma", ibl::ToneOperator::Gamma, "The first paper's global operator: scale, gamma 1.8, clamp.")
        .value("Exposure", ibl::ToneOperator::Exposure, "Exposure in stops, clamp, sRGB.")
        .value("Reinhard", ibl::ToneOperator::Reinhard, "Reinhard et al. 2002 global operator (key, white).")
        .value("ReinhardLocal", ibl::ToneOperator::ReinhardLocal,
               "Reinhard et al. 2002 local dodging and burning (key, phi, epsilon, scales).")
        .value("Drago", ibl::ToneOperator::Drago, "Drago et al. 2003 adaptive logarithmic mapping (bias).")
        .value("Aces", ibl::ToneOperator::Aces, "Narkowicz's 2015 fit of the ACES filmic curve.")
        .value("Neutral", ibl::ToneOperator::Neutral, "Khronos PBR Neutral.");
    m.def("tone_operator_name", [](ibl::ToneOperator op) { return std::string(ibl::tone_operator_name(op)); }, "op"_a,
          "The operator's name as the command line spells it: \"gamma\", \"exposure\", \"reinhard\", "
          "\"reinhard-local\", \"drago\", \"aces\", \"neutral\".");
    m.def("parse_tone_operator", [](const std::string& name) { return ibl::parse_tone_operator(name); }, "name"_a,
          "The operator a name stands for. Raises ibl.Error listing the valid names.");
    m.def("all_tone_operators", &ibl::all_tone_operators, "Every operator, in declaration order.");

    py::class_<ibl::LuminanceStatistics>(m, "LuminanceStatistics",
                                         "Luminance figures the operators adapt to, over the pixels with Y > 0.")
        .def(py::init<>())
        .def_readwrite("log_average", &ibl::LuminanceStatistics::log_average, "exp(mean(ln Y)) over Y > 0.")
        .def_readwrite("minimum", &ibl::LuminanceStatistics::minimum, "Smallest Y > 0.")
        .def_readwrite("maximum", &ibl::LuminanceStatistics::maximum, "Largest Y.")
        .def_readwrite("low", &ibl::LuminanceStatistics::low, "1st percentile of Y > 0.")
        .def_readwrite("high", &ibl::LuminanceStatistics::high, "99th percentile of Y > 0.")
        .def_readwrite("black_pixels", &ibl::LuminanceStatistics::black_pixels, "Pixels with Y <= 0.");
    m.def(
        "luminance_statistics",
        [](const ImageOrArray& image) {
            const ibl::Image hdr = to_image(image);
            py::gil_scoped_release release;
            return ibl::luminance_statistics(hdr);
        },
        "image"_a, "Luminance statistics of an Image or a (h, w[, c]) array of linear values.");
    m.def("estimate_key", &ibl::estimate_key, "stats"_a,
          "Reinhard's (JGT 2002) key estimate from a LuminanceStatistics.");

    const ibl::ToneMapOptions d;
    m.def(
        "tonemap",
        [](const ImageOrArray& image, const EnumOrName<ibl::ToneOperator>& op, double exposure, bool auto_exposure,
           double key, bool auto_key, std::optional<double> white, double phi, double epsilon, int scales,
           double bias, double gamma, double saturation, const std::shared_ptr<PyGLContext>& gpu) {
            ibl::ToneMapOptions o;
            o.op = resolve(op, ibl::parse_tone_operator);
            o.exposure = exposure;
            o.auto_exposure = auto_exposure;
            o.key = key;
            o.auto_key = auto_key;
            o.white = white.value_or(0.0);
            o.phi = phi;
            o.epsilon = epsilon;
            o.scales = scales;
            o.bias = bias;
            o.gamma = gamma;
            o.saturation = saturation;
            const ibl::Image hdr = to_image(image);
            ibl::Image out;
            {
                py::gil_scoped_release release;
                out = gpu ? gpu_tone_map(*gpu, hdr, o) : ibl::tone_map(hdr, o);
            }
            return owning_array(std::move(out));
        },
        "image"_a, "op"_a = "reinhard", py::kw_only(), "exposure"_a = d.exposure, "auto_exposure"_a = d.auto_exposure,
        "key"_a = d.key, "auto_key"_a = d.auto_key, "white"_a = py::none(), "phi"_a = d.phi, "epsilon"_a = d.epsilon,
        "scales"_a = d.scales, "bias"_a = d.bias, "gamma"_a = d.gamma, "saturation"_a = d.saturation,
        "gpu"_a = py::none(), R"doc(
Tone maps a linear HDR Image or (h, w[, c]) array and returns a (h, w, 3) float32 array of display
values in [0, 1] (sRGB-encoded; encoded with `gamma` for op="gamma"). Write it to a PNG with
ibl.write_image(result, "out.png", ibl.ImageEncoding.Encoded) (8-bit as it is, sRGB-tagged).
gpu: a HeadlessGLContext to run the GLSL pass in instead of the CPU (the same 8-bit result within
one code value; docs/tone-mapping.md).

op: "gamma", "exposure", "reinhard", "reinhard-local", "drago", "aces", "neutral" (or a ToneOperator).
exposure: stops (gamma, exposure, aces, neutral, drago). auto_exposure: first scale the log-average
luminance to `key` (gamma, exposure, aces, neutral). key, auto_key: Reinhard's key a, or its estimate.
white: reinhard's L_white in key-scaled units; None takes the image's largest. phi, epsilon, scales:
reinhard-local. bias: drago. gamma: the gamma operator's display gamma. saturation: colour of the
luminance operators, C_out = L_out (C / L)^saturation. Out-of-range values, unknown operators, NaN or
infinite pixels and empty images raise ibl.Error; negative pixels read as zero with a warning.)doc");
}

}  // namespace

// --- scenes, cameras, GL contexts, the renderer, the demo (issue 3) -----------------------------

namespace {

/// A glm::vec3 (float) field as a property of tuples of floats.
template <typename C>
auto vec3f_getter(glm::vec3 C::*member) {
    return [member](const C& c) { return glm::dvec3(c.*member); };
}
template <typename C>
auto vec3f_setter(glm::vec3 C::*member) {
    return [member](C& c, const glm::dvec3& v) { c.*member = glm::vec3(v); };
}

/// A copy of per-vertex vectors as an (n, L) array of their scalar type.
template <typename V, typename T = typename V::value_type>
py::array_t<T> vectors_array(const std::vector<V>& values) {
    constexpr auto L = py::ssize_t(V::length());
    py::array_t<T> a({py::ssize_t(values.size()), L});
    if (!values.empty()) std::memcpy(a.mutable_data(), values.data(), values.size() * sizeof(V));
    return a;
}

/// Per-vertex vectors from an (n, L) array (an empty array clears them).
template <typename V, typename T = typename V::value_type>
std::vector<V> array_vectors(const py::array_t<T, py::array::c_style | py::array::forcecast>& a, const char* what) {
    constexpr auto L = py::ssize_t(V::length());
    if (a.size() == 0) return {};
    if (a.ndim() != 2 || a.shape(1) != L)
        throw ibl::Error(std::string(what) + " need shape (n, " + std::to_string(L) + "), got " +
                         std::to_string(a.ndim()) + " dimensions" +
                         (a.ndim() == 2 ? " of width " + std::to_string(a.shape(1)) : std::string()));
    std::vector<V> values(std::size_t(a.shape(0)));
    std::memcpy(values.data(), a.data(), values.size() * sizeof(V));
    return values;
}

/// Triangle indices as a (triangles, 3) uint32 array (a copy).
py::array_t<std::uint32_t> triangles_array(const std::vector<std::uint32_t>& indices) {
    py::array_t<std::uint32_t> a({py::ssize_t(indices.size() / 3), py::ssize_t(3)});
    if (!indices.empty()) std::memcpy(a.mutable_data(), indices.data(), indices.size() * sizeof(std::uint32_t));
    return a;
}

using IndexArray = py::array_t<std::int64_t, py::array::c_style | py::array::forcecast>;

/// Triangle indices from a (triangles, 3) or flat array of non-negative integers.
std::vector<std::uint32_t> array_triangles(const IndexArray& a) {
    if (a.size() % 3 != 0 || (a.ndim() == 2 && a.shape(1) != 3) || a.ndim() > 2)
        throw ibl::Error("indices need shape (triangles, 3) or (3 * triangles,)");
    std::vector<std::uint32_t> indices(std::size_t(a.size()));
    for (std::size_t i = 0; i < indices.size(); ++i) {
        const std::int64_t v = a.data()[i];
        if (v < 0 || v > std::int64_t(std::numeric_limits<std::uint32_t>::max()))
            throw ibl::Error("index " + std::to_string(v) + " is out of range");
        indices[i] = std::uint32_t(v);
    }
    return indices;
}

/// A dmat4 as a row-major numpy (4, 4) array M, so that numpy's M @ p is glm's m * p.
py::array_t<double> matrix4_array(const glm::dmat4& m) {
    py::array_t<double> a({4, 4});
    auto r = a.mutable_unchecked<2>();
    for (int row = 0; row < 4; ++row)
        for (int col = 0; col < 4; ++col) r(row, col) = m[col][row];
    return a;
}

glm::dmat4 array_matrix4(const py::array_t<double, py::array::c_style | py::array::forcecast>& a) {
    if (a.ndim() != 2 || a.shape(0) != 4 || a.shape(1) != 4) throw ibl::Error("a transform needs shape (4, 4)");
    glm::dmat4 m;
    auto r = a.unchecked<2>();
    for (int row = 0; row < 4; ++row)
        for (int col = 0; col < 4; ++col) m[col][row] = r(row, col);
    return m;
}

py::array_t<double> matrix3_from_float(const glm::mat3& m) { return matrix_array(glm::dmat3(m)); }

glm::mat3 array_matrix3(const py::array_t<double, py::array::c_style | py::array::forcecast>& a) {
    if (a.ndim() != 2 || a.shape(0) != 3 || a.shape(1) != 3) throw ibl::Error("a uv transform needs shape (3, 3)");
    glm::mat3 m;
    auto r = a.unchecked<2>();
    for (int row = 0; row < 3; ++row)
        for (int col = 0; col < 3; ++col) m[col][row] = float(r(row, col));
    return m;
}

std::string bounds_text(const ibl::Bounds& b) { return "Bounds(min=" + vec_repr(b.min) + ", max=" + vec_repr(b.max) + ")"; }

void bind_scene(py::module_& m) {
    py::enum_<ibl::TextureKind>(m, "TextureKind", "What a texture's values mean.")
        .value("Color", ibl::TextureKind::Color, "sRGB-encoded colour in the file, linearised on load.")
        .value("Height", ibl::TextureKind::Height, "Bump map: one channel of height, used through its gradient.")
        .value("Normal", ibl::TextureKind::Normal, "Tangent-space normal map, values as stored (0..1 to -1..1).");

    py::class_<ibl::Texture>(m, "Texture", "A texture of a scene: its file, what it holds and its pixels.")
        .def(py::init<>())
        .def_property(
            "path",
            [](const ibl::Texture& t) -> std::optional<std::filesystem::path> {
                if (t.path.empty()) return std::nullopt;
                return t.path;
            },
            [](ibl::Texture& t, const std::optional<std::filesystem::path>& path) { t.path = path.value_or(""); },
            "The file it came from, or None for a texture made in code.")
        .def_readwrite("kind", &ibl::Texture::kind, "A TextureKind.")
        .def_readwrite("image", &ibl::Texture::image,
                       "The pixels, row 0 at the top: linear RGB(A) for Color, one channel in [0, 1] for Height, "
                       "RGB as stored for Normal.")
        .def("__repr__", [](const ibl::Texture& t) {
            static constexpr const char* kinds[] = {"color", "height", "normal"};
            return std::string("<ibl.Texture ") + kinds[int(t.kind)] + " " + std::to_string(t.image.width()) + "x" +
                   std::to_string(t.image.height()) + "x" + std::to_string(t.image.channels()) +
                   (t.path.empty() ? std::string(" (made in code)") : " '" + t.path.filename().string() + "'") + ">";
        });

    py::class_<ibl::Material>(m, "Material", R"doc(
A Blinn-Phong material (the first paper's shading model). Colours are linear Rec.709 RGB tuples;
where a texture is set (an index into Scene.textures, -1 for none) the colour multiplies it.)doc")
        .def(py::init<>())
        .def_readwrite("name", &ibl::Material::name)
        .def_property("diffuse", vec3f_getter(&ibl::Material::diffuse), vec3f_setter(&ibl::Material::diffuse),
                      "Diffuse albedo (RGB).")
        .def_property("specular", vec3f_getter(&ibl::Material::specular), vec3f_setter(&ibl::Material::specular),
                      "Specular colour (RGB).")
        .def_readwrite("shininess", &ibl::Material::shininess, "Blinn-Phong exponent.")
        .def_readwrite("opacity", &ibl::Material::opacity, "1 for opaque.")
        .def_property("emission", vec3f_getter(&ibl::Material::emission), vec3f_setter(&ibl::Material::emission),
                      "Emitted radiance (RGB).")
        .def_readwrite("diffuse_texture", &ibl::Material::diffuse_texture, "Index into Scene.textures, -1 for none.")
        .def_readwrite("specular_texture", &ibl::Material::specular_texture, "Index into Scene.textures, -1 for none.")
        .def_readwrite("bump_texture", &ibl::Material::bump_texture, "A Height texture's index, -1 for none.")
        .def_readwrite("bump_scale", &ibl::Material::bump_scale, "Height units per texture unit of the bump map.")
        .def_readwrite("normal_texture", &ibl::Material::normal_texture, "A Normal texture's index, -1 for none.")
        .def_property(
            "uv_transform", [](const ibl::Material& mat) { return matrix3_from_float(mat.uv_transform); },
            [](ibl::Material& mat, const py::array_t<double, py::array::c_style | py::array::forcecast>& a) {
                mat.uv_transform = array_matrix3(a);
            },
            "Homogeneous 2D transform of the texture coordinates, a (3, 3) array (a copy; assign to change).")
        .def("__repr__", [](const ibl::Material& mat) {
            return "<ibl.Material '" + mat.name + "' diffuse " + vec_repr(glm::dvec3(mat.diffuse)) + ">";
        });

    py::class_<ibl::Mesh>(m, "Mesh", R"doc(
A triangle mesh in world space (+Y up, metres; its node's transform applied). The per-vertex
arrays read as numpy copies: positions and normals (n, 3), uvs (n, 2) (OpenGL convention: v = 0
is the texture's bottom row), tangents (n, 4) and indices (triangles, 3) uint32. Assign an array
to change one.)doc")
        .def(py::init<>())
        .def_readwrite("name", &ibl::Mesh::name)
        .def_property(
            "positions", [](const ibl::Mesh& mesh) { return vectors_array(mesh.positions); },
            [](ibl::Mesh& mesh, const py::array_t<float, py::array::c_style | py::array::forcecast>& a) {
                mesh.positions = array_vectors<glm::vec3>(a, "positions");
            },
            "Vertex positions, an (n, 3) float32 array (a copy).")
        .def_property(
            "normals", [](const ibl::Mesh& mesh) { return vectors_array(mesh.normals); },
            [](ibl::Mesh& mesh, const py::array_t<float, py::array::c_style | py::array::forcecast>& a) {
                mesh.normals = array_vectors<glm::vec3>(a, "normals");
            },
            "Unit vertex normals, an (n, 3) float32 array (a copy).")
        .def_property(
            "uvs", [](const ibl::Mesh& mesh) { return vectors_array(mesh.uvs); },
            [](ibl::Mesh& mesh, const py::array_t<float, py::array::c_style | py::array::forcecast>& a) {
                mesh.uvs = array_vectors<glm::vec2>(a, "uvs");
            },
            "Texture coordinates, an (n, 2) float32 array, or (0, 2) when the mesh has none (a copy).")
        .def_property(
            "tangents", [](const ibl::Mesh& mesh) { return vectors_array(mesh.tangents); },
            [](ibl::Mesh& mesh, const py::array_t<float, py::array::c_style | py::array::forcecast>& a) {
                mesh.tangents = array_vectors<glm::vec4>(a, "tangents");
            },
            "Tangents (xyz, w the handedness), an (n, 4) float32 array, or (0, 4) (a copy).")
        .def_property(
            "indices", [](const ibl::Mesh& mesh) { return triangles_array(mesh.indices); },
            [](ibl::Mesh& mesh, const IndexArray& a) { mesh.indices = array_triangles(a); },
            "Vertex indices, three a triangle, as a (triangles, 3) uint32 array (a copy).")
        .def_readwrite("material", &ibl::Mesh::material, "Index into Scene.materials.")
        .def_readwrite("node", &ibl::Mesh::node, "Index into Scene.nodes, -1 for none.")
        .def_property_readonly("vertex_count", [](const ibl::Mesh& mesh) { return mesh.positions.size(); })
        .def_property_readonly("triangle_count", [](const ibl::Mesh& mesh) { return mesh.indices.size() / 3; })
        .def("__repr__", [](const ibl::Mesh& mesh) {
            return "<ibl.Mesh '" + mesh.name + "' " + std::to_string(mesh.indices.size() / 3) + " triangles>";
        });

    py::class_<ibl::SceneNode>(m, "SceneNode", "One node of the file's hierarchy, kept so objects can be picked by name.")
        .def(py::init<>())
        .def_readwrite("name", &ibl::SceneNode::name)
        .def_readwrite("parent", &ibl::SceneNode::parent, "Index of the parent node, -1 for the root.")
        .def_property(
            "local", [](const ibl::SceneNode& n) { return matrix4_array(n.local); },
            [](ibl::SceneNode& n, const py::array_t<double, py::array::c_style | py::array::forcecast>& a) {
                n.local = array_matrix4(a);
            },
            "Transform to the parent's frame, a (4, 4) array M (M @ p; a copy).")
        .def_property(
            "world", [](const ibl::SceneNode& n) { return matrix4_array(n.world); },
            [](ibl::SceneNode& n, const py::array_t<double, py::array::c_style | py::array::forcecast>& a) {
                n.world = array_matrix4(a);
            },
            "Transform to the world (+Y up, metres), a (4, 4) array (a copy). The meshes have it applied.")
        .def_readwrite("meshes", &ibl::SceneNode::meshes, "Indices into Scene.meshes (a list; a copy).")
        .def("__repr__", [](const ibl::SceneNode& n) {
            return "<ibl.SceneNode '" + n.name + "' " + std::to_string(n.meshes.size()) + " meshes>";
        });

    py::class_<ibl::Camera>(m, "Camera", R"doc(
A pinhole camera in world space (right-handed, +Y up, metres). near_plane and far_plane 0 let the
renderer fit the clip planes to the scene's bounds.)doc")
        .def(py::init([](const glm::dvec3& position, const glm::dvec3& target, const glm::dvec3& up,
                         double vertical_fov_degrees, double near_plane, double far_plane, std::string name) {
                 ibl::Camera c;
                 c.position = position;
                 c.target = target;
                 c.up = up;
                 c.vertical_fov_degrees = vertical_fov_degrees;
                 c.near_plane = near_plane;
                 c.far_plane = far_plane;
                 c.name = std::move(name);
                 return c;
             }),
             "position"_a = glm::dvec3(0.0, 0.0, 5.0), "target"_a = glm::dvec3(0.0), "up"_a = glm::dvec3(0.0, 1.0, 0.0),
             "vertical_fov_degrees"_a = 45.0, "near_plane"_a = 0.0, "far_plane"_a = 0.0, "name"_a = "")
        .def_readwrite("name", &ibl::Camera::name)
        .def_readwrite("position", &ibl::Camera::position, "Eye position.")
        .def_readwrite("target", &ibl::Camera::target, "The point looked at.")
        .def_readwrite("up", &ibl::Camera::up, "Up direction.")
        .def_readwrite("vertical_fov_degrees", &ibl::Camera::vertical_fov_degrees, "Vertical field of view.")
        .def_readwrite("near_plane", &ibl::Camera::near_plane, "Near clip distance; 0 fits it to the scene.")
        .def_readwrite("far_plane", &ibl::Camera::far_plane, "Far clip distance; 0 fits it to the scene.")
        .def("view_matrix", [](const ibl::Camera& c) { return matrix4_array(c.view_matrix()); },
             "World -> eye as a (4, 4) numpy array M (M @ p). Raises ibl.Error when position and target coincide.")
        .def(
            "projection_matrix",
            [](const ibl::Camera& c, double aspect, double near_plane, double far_plane) {
                return matrix4_array(c.projection_matrix(aspect, near_plane, far_plane));
            },
            "aspect"_a, "near_plane"_a, "far_plane"_a,
            "OpenGL projection (clip z in [-1, 1]) for aspect = width / height, as a (4, 4) numpy array.")
        .def_static("framing", &ibl::Camera::framing, "bounds"_a, "vertical_fov_degrees"_a = 45.0,
                    "A three-quarter view that frames the bounds: from the front-right (+X, +Z), above, looking at "
                    "the centre, far enough that the bounding sphere fills the vertical field of view.")
        .def("__repr__", [](const ibl::Camera& c) {
            return "Camera(position=" + vec_repr(c.position) + ", target=" + vec_repr(c.target) +
                   ", vertical_fov_degrees=" + py::repr(py::float_(c.vertical_fov_degrees)).cast<std::string>() +
                   ", name=" + py::repr(py::str(c.name)).cast<std::string>() + ")";
        });

    // The scene's lists are bound as references (MeshList, ...), so scene.meshes[0].name = "x"
    // changes the scene. Like any reference into a list, an element read before the list is
    // appended to may be left dangling: read it again after changing the list.
    const auto list = [&m](auto tag, const char* name, const char* items) {
        using List = typename decltype(tag)::type;
        py::bind_vector<List>(m, name, (std::string("The ") + items + " of a Scene (a reference to its list).").c_str())
            .def("__repr__", [name, items](const List& l) {
                return std::string("<ibl.") + name + " of " + std::to_string(l.size()) + " " + items + ">";
            });
    };
    list(std::type_identity<std::vector<ibl::Mesh>>{}, "MeshList", "meshes");
    list(std::type_identity<std::vector<ibl::Material>>{}, "MaterialList", "materials");
    list(std::type_identity<std::vector<ibl::Texture>>{}, "TextureList", "textures");
    list(std::type_identity<std::vector<ibl::SceneNode>>{}, "SceneNodeList", "nodes");
    list(std::type_identity<std::vector<ibl::Camera>>{}, "CameraList", "cameras");
    // Plain Python lists (any iterable) convert: scene.meshes = [mesh] replaces the list.
    py::implicitly_convertible<py::iterable, std::vector<ibl::Mesh>>();
    py::implicitly_convertible<py::iterable, std::vector<ibl::Material>>();
    py::implicitly_convertible<py::iterable, std::vector<ibl::Texture>>();
    py::implicitly_convertible<py::iterable, std::vector<ibl::SceneNode>>();
    py::implicitly_convertible<py::iterable, std::vector<ibl::Camera>>();

    py::class_<ibl::Scene>(m, "Scene", R"doc(
A model ready to render: meshes in world space (+Y up, metres), materials, textures, the node
hierarchy and the file's cameras. Its lists (meshes, materials, textures, nodes, cameras) are
references into the scene: scene.meshes[0].material = 1 changes it.)doc")
        .def(py::init<>(), "An empty scene.")
        .def_readwrite("meshes", &ibl::Scene::meshes, "The meshes (a MeshList).")
        .def_readwrite("materials", &ibl::Scene::materials, "The materials (a MaterialList).")
        .def_readwrite("textures", &ibl::Scene::textures, "The textures (a TextureList).")
        .def_readwrite("nodes", &ibl::Scene::nodes, "The node hierarchy (a SceneNodeList).")
        .def_readwrite("cameras", &ibl::Scene::cameras, "The file's cameras (a CameraList).")
        .def_readwrite("name", &ibl::Scene::name)
        .def("bounds", &ibl::Scene::bounds, "Axis-aligned Bounds of all vertices. Raises ibl.Error for a scene with none.")
        .def("triangle_count", &ibl::Scene::triangle_count, "Triangles in all meshes.")
        .def("vertex_count", &ibl::Scene::vertex_count, "Vertices in all meshes.")
        .def("__repr__", [](const ibl::Scene& s) {
            return "<ibl.Scene '" + s.name + "' " + std::to_string(s.meshes.size()) + " meshes, " +
                   std::to_string(s.triangle_count()) + " triangles, " + std::to_string(s.materials.size()) +
                   " materials, " + std::to_string(s.textures.size()) + " textures>";
        });

    m.def(
        "load_scene",
        [](const std::filesystem::path& path, std::optional<std::string> up_axis, double scale, double crease_angle) {
            ibl::SceneLoadOptions options;
            if (up_axis) {
                if (up_axis->size() != 1)
                    throw ibl::Error(path.string() + ": up axis must be 'x', 'y' or 'z', not '" + *up_axis + "'");
                options.up_axis = (*up_axis)[0];
            }
            options.scale = scale;
            options.crease_angle_degrees = crease_angle;
            py::gil_scoped_release release;
            return ibl::load_scene(path, options);
        },
        "path"_a, "up_axis"_a = py::none(), "scale"_a = 0.0, "crease_angle"_a = 60.0, R"doc(
Imports a model: 3DS, OBJ/MTL, glTF 2.0, PLY, STL through Assimp; VRML 2.0 through VTK when the
build has it. Returns a Scene converted to +Y up. up_axis ("x", "y" or "z") overrides the format's
convention (+Z for 3DS, +Y for OBJ and glTF); scale multiplies every length (0.01 for
centimetres; 0 keeps the file's units); meshes without normals get smooth normals split at
crease_angle degrees. Raises ibl.Error naming the file for unreadable or truncated files, models
with no faces and textures that do not decode; a missing texture warns (ibl.IblWarning) and falls
back to the material's colour, and dropped degenerate faces are counted in a warning.)doc");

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
    m.def("make_demo_scene", &ibl::make_demo_scene, py::call_guard<py::gil_scoped_release>(), R"doc(
The built-in architectural demo: a cloister (a courtyard ringed by arcades of columns and arches
under pitched roofs), about 30 000 triangles, with procedural textures and bump maps, in metres,
+Y up, centred on the origin. Its cameras are "overview" and "courtyard".)doc");
}

// --- GL contexts and the renderer ---------------------------------------------------------------

struct PyRenderer;

/// ibl.HeadlessGLContext: the library's context plus what Python needs of it: close() (and a
/// context manager) to free it at a known time, the renderers made in it (freed before it), and
/// which one Python last made current on this thread (new renderers attach to it).
struct PyGLContext : std::enable_shared_from_this<PyGLContext> {
    std::unique_ptr<ibl::HeadlessGLContext> context;
    std::string description;
    std::vector<PyRenderer*> renderers;

    void check() const {
        if (!context) throw ibl::Error("HeadlessGLContext: the context is closed");
    }
    void make_current();
    void close() noexcept;
    ~PyGLContext() { close(); }
};

thread_local std::weak_ptr<PyGLContext> t_current_context;

struct PyRenderer {
    std::unique_ptr<ibl::Renderer> renderer;
    std::shared_ptr<PyGLContext> context;  // null when drawing into a context made elsewhere

    PyRenderer(const ibl::RenderOptions& options, std::shared_ptr<PyGLContext> c) : context(std::move(c)) {
        if (context) context->make_current();
        renderer = std::make_unique<ibl::Renderer>(options);
        if (context) context->renderers.push_back(this);
    }
    PyRenderer(const PyRenderer&) = delete;
    PyRenderer& operator=(const PyRenderer&) = delete;
    ~PyRenderer() {
        if (!context) return;  // renderer freed in whatever context is current
        std::erase(context->renderers, this);
        if (renderer) {
            try {
                context->make_current();  // its GL objects live there
            } catch (...) {
                (void)renderer.release();  // cannot reach them (current on another thread): leak, never free others'
            }
        }
        renderer.reset();
    }

    /// The renderer, its context made current on this thread.
    ibl::Renderer& use() {
        if (!renderer) throw ibl::Error("Renderer: its HeadlessGLContext was closed; make a new context and renderer");
        if (context) context->make_current();
        return *renderer;
    }
};

ibl::Image gpu_tone_map(PyGLContext& context, const ibl::Image& hdr, const ibl::ToneMapOptions& options) {
    context.make_current();
    ibl::GpuToneMapper mapper;
    return mapper.apply(hdr, options);
}

void PyGLContext::make_current() {
    check();
    try {
        context->make_current();
    } catch (const ibl::Error& e) {
        throw ibl::Error(std::string(e.what()) +
                         ": a context can be current on one thread at a time; use it (and its renderers) from "
                         "the thread that created it");
    }
    t_current_context = weak_from_this();
}

void PyGLContext::close() noexcept {
    if (!context) return;
    try {
        context->make_current();
        for (PyRenderer* r : renderers) r->renderer.reset();  // free their GL objects while it is current
    } catch (...) {
        for (PyRenderer* r : renderers) (void)r->renderer.release();  // unreachable: let the context take them
    }
    renderers.clear();
    context.reset();
    if (auto current = t_current_context.lock(); current.get() == this) t_current_context.reset();
}

void bind_rendering(py::module_& m) {
    py::class_<PyGLContext, std::shared_ptr<PyGLContext>>(m, "HeadlessGLContext", R"doc(
An OpenGL 4.x core context without a window, through EGL: Mesa's surfaceless platform (llvmpipe),
or the EGL device platform on NVIDIA. A Renderer draws with the context current on its thread;
a Renderer made while a HeadlessGLContext is current on the thread belongs to it (it keeps it
alive and makes it current for every call).

Contexts are thread-bound: EGL lets a context be current on one thread at a time, so create the
context, its renderers and call them from one thread (renders release the GIL, so other Python
threads run meanwhile). Use it as a context manager to free it at a known time:

    with ibl.HeadlessGLContext.create() as gl:
        print(gl.description)
        renderer = ibl.Renderer(ibl.RenderOptions(width=640, height=360))
        ...

close() (and leaving the with block) frees the context and the GL objects of its renderers;
they raise ibl.Error afterwards.)doc")
        .def_static(
            "create",
            []() {
                auto c = std::make_shared<PyGLContext>();
                {
                    py::gil_scoped_release release;
                    c->context = ibl::HeadlessGLContext::create();
                    c->description = c->context->description();
                }
                c->make_current();
                return c;
            },
            "Creates a context and makes it current on this thread. Raises ibl.Error saying which step failed (no "
            "EGL display, no OpenGL 4.x core config, ...) when no driver can give one.")
        .def("make_current", &PyGLContext::make_current,
             "Makes the context current on this thread (a renderer made next belongs to it). Raises ibl.Error when "
             "it is closed or current on another thread.")
        .def_property_readonly(
            "description",
            [](const PyGLContext& c) {
                c.check();
                return c.description;
            },
            "GL_RENDERER and GL_VERSION, e.g. \"llvmpipe (LLVM 15.0.6, 256 bits), 4.5 (Core Profile) Mesa 22.3.6\".")
        .def_property_readonly("closed", [](const PyGLContext& c) { return !c.context; }, "True once closed.")
        .def("close", &PyGLContext::close,
             "Frees the context and its renderers' GL objects now (otherwise that happens when the last reference "
             "to it, its renderers' included, goes). Closing twice does nothing.")
        .def("__enter__", [](std::shared_ptr<PyGLContext> c) {
            c->make_current();
            return c;
        })
        .def("__exit__", [](PyGLContext& c, py::args) { c.close(); })
        .def("__repr__", [](const PyGLContext& c) {
            return c.context ? "<ibl.HeadlessGLContext " + c.description + ">"
                             : std::string("<ibl.HeadlessGLContext closed>");
        });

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

// --- near-light compositing (compositor.hpp, issue 5) -----------------------------------------

// --- radiosity (radiosity.hpp, docs/radiosity.md) ------------------------------------------------

using DoubleArray = py::array_t<double, py::array::c_style | py::array::forcecast>;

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

    py::class_<ibl::RadiosityReport>(m, "RadiosityReport", "What a solve did.")
        .def_readonly("patches", &ibl::RadiosityReport::patches)
        .def_readonly("shooters", &ibl::RadiosityReport::shooters, "Shooting patches (groups of up to 8x8 patches).")
        .def_readonly("steps", &ibl::RadiosityReport::steps)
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
solve() runs progressive refinement to the steady radiosity (docs/radiosity.md); exclude leaves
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
               const py::object& progress) {
                ibl::RadiositySolveOptions options;
                options.exclude = std::move(exclude);
                options.threshold = threshold;
                options.max_steps = max_steps;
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
            "progress"_a = py::none(),
            "Shoots until the unshot power is at most `threshold` of the reference power; progress(fraction) is "
            "called as it goes. Raises ibl.Error for a threshold outside (0, 1) or max_steps < 1.")
        .def("occluded", &ibl::RadiosityModel::occluded, "start"_a, "end"_a,
             "exclude"_a = std::vector<ibl::SurfaceGroup>(), "Whether anything lies on the segment between two points.");
}

void bind_compositing(py::module_& m) {
    m.def(
        "composite_job",
        [](const std::filesystem::path& job_path, const std::optional<std::filesystem::path>& png,
           const std::optional<std::filesystem::path>& exr, const py::object& progress) {
            ibl::CompositeProgress report;
            if (!progress.is_none()) {
                if (!PyCallable_Check(progress.ptr()))
                    throw py::type_error("progress: expected a callable taking (stage, fraction)");
                // The composite runs without the GIL; the call takes it back. An exception the
                // callable raises leaves composite() as py::error_already_set (its Python error is
                // freed under the GIL) and is raised again once the GIL is back.
                report = [&progress](const std::string& stage, double fraction) {
                    py::gil_scoped_acquire gil;
                    progress(stage, fraction);
                };
            }
            ibl::CompositeResult r;
            std::optional<ibl::CameraFit> camera_fit;
            {
                py::gil_scoped_release release;
                const ibl::CompositeJob job = ibl::load_composite_job(job_path);
                camera_fit = job.camera_fit;
                r = ibl::composite(job, report);
                if (exr) ibl::write_composite_exr(r, *exr);
                if (png) ibl::write_image(ibl::tone_map(r.composite), *png, ibl::ImageEncoding::Encoded);
            }
            py::dict facts;
            facts["near_weight"] = r.near_weight;
            facts["distant_weight"] = r.distant_weight;
            facts["floor_albedo"] = py::make_tuple(r.floor_albedo.r, r.floor_albedo.g, r.floor_albedo.b);
            facts["floor_albedo_estimated"] = r.floor_albedo_estimated;
            py::list lamp_rgb;
            for (const auto& rgb : r.lamp_rgb) lamp_rgb.append(py::make_tuple(rgb.r, rgb.g, rgb.b));
            facts["lamp_rgb"] = lamp_rgb;
            if (camera_fit) facts["camera_fit"] = *camera_fit;
            for (const auto& [name, report] : {std::pair{"with", &r.with}, std::pair{"without", &r.without}}) {
                py::dict d;
                d["patches"] = report->patches;
                d["steps"] = report->steps;
                d["unshot_share"] = report->unshot_share;
                d["converged"] = report->converged;
                d["seconds"] = report->seconds;
                facts[name] = d;
            }
            py::dict layers;
            layers["composite"] = py::cast(std::move(r.composite));
            layers["mask"] = py::cast(std::move(r.mask));
            layers["e2_with"] = py::cast(std::move(r.e2_with));
            layers["e2_without"] = py::cast(std::move(r.e2_without));
            layers["object"] = py::cast(std::move(r.object));
            facts["layers"] = layers;
            return facts;
        },
        "job"_a, "png"_a = py::none(), "exr"_a = py::none(), "progress"_a = py::none(),
        R"doc(
Runs a compositing job file (docs/compositing.md): solves the near-light radiosity with and without
the virtual objects, composes, and writes the tone-mapped composite (png, Reinhard) and the layered
EXR (exr: composite, mask, e2_with, e2_without, object). Returns a dict: the weights and floor
albedo used, the lamps' colours taken from the photograph ("lamp_rgb"), the CameraFit when the
camera was solved from camera.points ("camera_fit"), both solves' reports
("with", "without") and the layers as ibl.Image ("layers"). progress, when given, is called as
progress(stage, fraction) while it runs: the stage's name and the share of the whole done, never
decreasing, last ("done", 1.0); an exception it raises stops the composite and is raised from here.
Raises ibl.Error naming the job file and field.)doc");
}

// --- camera calibration (camera_calibration.hpp, calibration_viewer.hpp, issue 5) ---------------

using PyPair = std::pair<glm::dvec2, glm::dvec3>;  // (pixel, world)

std::vector<ibl::PointPair> point_pairs(const std::vector<PyPair>& pairs) {
    std::vector<ibl::PointPair> out;
    for (const auto& [pixel, world] : pairs) out.push_back({pixel, world});
    return out;
}

glm::ivec2 image_size(const std::pair<int, int>& size) { return {size.first, size.second}; }

void bind_calibration(py::module_& m) {
    py::class_<ibl::CameraFit>(m, "CameraFit", "A camera solved from (or checked against) 2D-3D point pairs.")
        .def_readonly("camera", &ibl::CameraFit::camera)
        .def_property_readonly(
            "pairs",
            [](const ibl::CameraFit& f) {
                std::vector<PyPair> out;
                for (const auto& p : f.pairs) out.push_back({p.pixel, p.world});
                return out;
            },
            "The (pixel, world) pairs, pixels row 0 at the top.")
        .def_readonly("errors_px", &ibl::CameraFit::errors_px, "Per pair: pixels from the click to the projection.")
        .def_readonly("rms_px", &ibl::CameraFit::rms_px, "Root mean square reprojection error, pixels.")
        .def_readonly("worst_px", &ibl::CameraFit::worst_px, "The largest reprojection error, pixels.")
        .def_readonly("worst", &ibl::CameraFit::worst, "Index of the pair with the largest error.")
        .def("__repr__", [](const ibl::CameraFit& f) {
            return "<ibl.CameraFit " + std::to_string(f.pairs.size()) + " points, RMS " + std::to_string(f.rms_px) + " px>";
        });
    m.def(
        "project_to_pixel",
        [](const ibl::Camera& camera, const std::pair<int, int>& size, const glm::dvec3& world) {
            return ibl::project_to_pixel(camera, image_size(size), world);
        },
        "camera"_a, "image_size"_a, "world"_a,
        "The continuous pixel (x, y), row 0 at the top, a world point projects to through the compositor's pinhole "
        "camera for an image of image_size (width, height); None behind the camera.");
    m.def(
        "solve_camera",
        [](const std::vector<PyPair>& pairs, const std::pair<int, int>& size, std::optional<ibl::Camera> start) {
            return ibl::solve_camera(point_pairs(pairs), image_size(size), start);
        },
        "pairs"_a, "image_size"_a, "start"_a = py::none(), R"doc(
The camera (pose, roll, vertical field of view; square pixels, principal point at the centre) that
minimises the reprojection error of six or more (pixel, world) pairs, pixels row 0 at the top:
DLT and plane-homography starts refined by Levenberg-Marquardt (docs/compositing.md,
"Calibration"). Returns a CameraFit; raises ibl.Error "points[i]...: ..." for bad pairs.)doc");
    m.def(
        "evaluate_camera",
        [](const ibl::Camera& camera, const std::vector<PyPair>& pairs, const std::pair<int, int>& size) {
            return ibl::evaluate_camera(camera, point_pairs(pairs), image_size(size));
        },
        "camera"_a, "pairs"_a, "image_size"_a, "The reprojection errors of a given camera on (pixel, world) pairs (a CameraFit).");
    m.def(
        "load_job_camera",
        [](const std::filesystem::path& job) {
            py::gil_scoped_release release;
            ibl::CompositeJob loaded = ibl::load_composite_job(job);
            return std::pair(loaded.camera, loaded.camera_fit);
        },
        "job"_a,
        "Loads a compositing job file and returns (camera, fit): its camera, solved from camera.points when it has "
        "them, and the CameraFit (None without points). Raises ibl.Error naming the file and field.");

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
}

}  // namespace

PYBIND11_MODULE(_ibl, m) {
    m.doc() = "libibl's C++ API: light probes, light extraction, light rigs, scenes, the renderer, tone mapping (use it through the package ibl).";
    m.attr("__version__") = IBL_VERSION;
    bind_errors(m);
    bind_images(m);
    bind_layouts(m);
    bind_probe(m);
    bind_lights(m);
    bind_rig(m);
    bind_tone_mapping(m);
    bind_scene(m);
    bind_rendering(m);
    bind_radiosity(m);
    bind_compositing(m);
    bind_calibration(m);

    // --- the GLFW viewer (viewer.hpp) ---------------------------------------------------------
    py::class_<ibl::ViewerSummary>(m, "ViewerSummary", "What a viewer session did (ibl.run_viewer's result).")
        .def_readonly("frames", &ibl::ViewerSummary::frames, "Frames rendered.")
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
           bool shadows, int shadowed_lights, bool background, int msaa_samples, double exposure, double gamma,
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
            o.msaa_samples = msaa_samples;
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
        "background"_a = vd.background, "msaa_samples"_a = vd.msaa_samples, "exposure"_a = vd.exposure,
        "gamma"_a = vd.gamma, "camera"_a = py::none(), "frames"_a = 0, "screenshot"_a = py::none(), "keys"_a = "",
        R"doc(
Opens a GLFW window on the scene lit by lights extracted from probes[0] and returns a ViewerSummary
when it closes (Esc, Q, the close button, Ctrl-C, or after `frames` frames when that is above 0).
Mouse: left drag orbits, middle or shift-left drag pans, the wheel zooms. Keys: P next probe,
M next light method, + / - double or halve the light count, S shadows, B background, [ / ] exposure
-/+ half a stop, R reset the camera. The title reads e.g. "libibl — 64 median-cut lights, shadows
on — 1830 ms/frame". Frames are shown with the gamma operator (gamma 1.8, clamp) after auto exposure.
screenshot: write the last frame as the window showed it (PNG). keys: typed one after each frame,
to drive the viewer without a person. Raises ibl.Error when no window can be opened (no display:
set DISPLAY or run under Xvfb). docs/viewer.md has the details.)doc");
}
