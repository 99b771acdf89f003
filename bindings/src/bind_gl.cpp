// ibl.HeadlessGLContext.
#include <memory>
#include <string>

#include "bind.hpp"
#include "ibl/gl_context.hpp"

thread_local std::weak_ptr<PyGLContext> t_current_context;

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

void bind_gl(py::module_& m) {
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
        .def(
            "release",
            [](PyGLContext& c) {
                c.check();
                c.context->release();
                if (auto current = t_current_context.lock(); current.get() == &c) t_current_context.reset();
            },
            "Makes no context current on this thread if this one is, so that another API's context (GLX: a VTK or "
            "FreeCAD window) can be current on it: EGL and GLX contexts cannot both be. Renderers made current it "
            "again when used.")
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
}
