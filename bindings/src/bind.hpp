// Private to the module's sources: the bind_<stage> functions module.cpp calls, and what several
// stages share. Every source includes it so that all see the same type casters (glm vectors, the
// opaque Scene lists): a type converted one way in one file and another way in the next would
// break the one-definition rule.
#pragma once

#include <cstdint>
#include <cstring>
#include <limits>
#include <memory>
#include <string>
#include <variant>
#include <vector>

#include <glm/mat3x3.hpp>
#include <glm/vec2.hpp>
#include <glm/vec3.hpp>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include "ibl/camera.hpp"
#include "ibl/error.hpp"
#include "ibl/gl_context.hpp"
#include "ibl/image.hpp"
#include "ibl/light_extraction.hpp"
#include "ibl/light_rig.hpp"
#include "ibl/renderer.hpp"
#include "ibl/scene.hpp"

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

// --- the stages (bind_<stage>.cpp), in the order module.cpp calls them -------------------------

void bind_core(py::module_& m);
void bind_probe(py::module_& m);
void bind_lights(py::module_& m);
void bind_scene(py::module_& m);
void bind_indirect(py::module_& m);
void bind_gl(py::module_& m);
void bind_render(py::module_& m);
void bind_tonemap(py::module_& m);
void bind_radiosity(py::module_& m);
void bind_composite(py::module_& m);
void bind_viewers(py::module_& m);
void bind_demo(py::module_& m);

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
inline py::array_t<float> image_view(const ibl::Image& image, py::handle owner, bool writable) {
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
inline ibl::Image image_from_array(const py::array_t<float, py::array::c_style | py::array::forcecast>& a) {
    if (a.ndim() != 2 && a.ndim() != 3)
        throw ibl::Error("an image array needs shape (height, width, channels) or (height, width), got " +
                         std::to_string(a.ndim()) + " dimensions");
    const int channels = a.ndim() == 3 ? int(a.shape(2)) : 1;
    ibl::Image image(int(a.shape(1)), int(a.shape(0)), channels);
    std::memcpy(image.data(), a.data(), sizeof(float) * image.pixel_count() * std::size_t(channels));
    return image;
}

/// A dmat3 as a row-major numpy (3, 3) array M, so that numpy's M @ d is glm's m * d.
inline py::array_t<double> matrix_array(const glm::dmat3& m) {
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

inline ibl::LightMethod to_method(const EnumOrName<ibl::LightMethod>& v) { return resolve(v, ibl::parse_method); }
inline ibl::LightPlacement to_placement(const EnumOrName<ibl::LightPlacement>& v) {
    return resolve(v, ibl::parse_placement);
}

inline std::string vec_repr(const glm::dvec3& v) {
    return py::repr(py::cast(v)).cast<std::string>();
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
inline py::array_t<std::uint32_t> triangles_array(const std::vector<std::uint32_t>& indices) {
    py::array_t<std::uint32_t> a({py::ssize_t(indices.size() / 3), py::ssize_t(3)});
    if (!indices.empty()) std::memcpy(a.mutable_data(), indices.data(), indices.size() * sizeof(std::uint32_t));
    return a;
}

using IndexArray = py::array_t<std::int64_t, py::array::c_style | py::array::forcecast>;

/// Triangle indices from a (triangles, 3) or flat array of non-negative integers.
inline std::vector<std::uint32_t> array_triangles(const IndexArray& a) {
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

// --- GL contexts and the renderers made in them (bind_gl, bind_render, bind_tonemap) -----------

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

extern thread_local std::weak_ptr<PyGLContext> t_current_context;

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
