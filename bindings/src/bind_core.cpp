// Errors and warnings, threads, colour, images and their files, hashing, spherical harmonics.
#include <string>

#include <pybind11/operators.h>

#include "bind.hpp"
#include "ibl/color.hpp"
#include "ibl/file_hash.hpp"
#include "ibl/same_file.hpp"
#include "ibl/image_io.hpp"
#include "ibl/log.hpp"
#include "ibl/parallel.hpp"
#include "ibl/spherical_harmonics.hpp"

namespace {

PyObject* g_warning_type = nullptr;

/// Library warnings become Python warnings of class ibl.IblWarning. The library may warn from a
/// worker thread while the calling thread waits with the GIL released, so the handler takes the
/// GIL itself. When a warnings filter turns the warning into an exception, the exception
/// propagates out of the library call (parallel loops rethrow it on the calling thread).
void python_warning_handler(const std::string& message) {
    py::gil_scoped_acquire gil;
    if (PyErr_WarnEx(g_warning_type, message.c_str(), 1) < 0) throw py::error_already_set();
}

}  // namespace

void bind_core(py::module_& m) {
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

    // --- colour, images, files ---------------------------------------------------------------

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
    m.def("same_file", &ibl::same_file, "a"_a, "b"_a,
          "Whether two paths name one file (a link or another spelling of it; for a file not written yet, "
          "the same absolute path). The command line refuses an output that is one of its inputs with it.");

    // --- spherical harmonics -----------------------------------------------------------------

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
}
