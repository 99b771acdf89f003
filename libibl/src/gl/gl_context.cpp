#include "ibl/gl_context.hpp"

#include <string_view>
#include <vector>

#include <epoxy/egl.h>
#include <epoxy/gl.h>

#include "ibl/error.hpp"

namespace ibl {
namespace {

// The GPU tone mapper runs compute shaders on storage buffers, which need OpenGL 4.3.
constexpr EGLint required_major = 4, required_minor = 3;

std::string egl_error_name(EGLint code) {
    switch (code) {
        case EGL_SUCCESS: return "EGL_SUCCESS";
        case EGL_NOT_INITIALIZED: return "EGL_NOT_INITIALIZED";
        case EGL_BAD_ACCESS: return "EGL_BAD_ACCESS";
        case EGL_BAD_ALLOC: return "EGL_BAD_ALLOC";
        case EGL_BAD_ATTRIBUTE: return "EGL_BAD_ATTRIBUTE";
        case EGL_BAD_CONFIG: return "EGL_BAD_CONFIG";
        case EGL_BAD_CONTEXT: return "EGL_BAD_CONTEXT";
        case EGL_BAD_CURRENT_SURFACE: return "EGL_BAD_CURRENT_SURFACE";
        case EGL_BAD_DISPLAY: return "EGL_BAD_DISPLAY";
        case EGL_BAD_MATCH: return "EGL_BAD_MATCH";
        case EGL_BAD_NATIVE_PIXMAP: return "EGL_BAD_NATIVE_PIXMAP";
        case EGL_BAD_NATIVE_WINDOW: return "EGL_BAD_NATIVE_WINDOW";
        case EGL_BAD_PARAMETER: return "EGL_BAD_PARAMETER";
        case EGL_BAD_SURFACE: return "EGL_BAD_SURFACE";
        case EGL_CONTEXT_LOST: return "EGL_CONTEXT_LOST";
        default: return "EGL error " + std::to_string(code);
    }
}

/// "a; b; " -> "a; b": the failure lists are built with a separator after every entry.
std::string trimmed(std::string list) {
    while (!list.empty() && (list.back() == ' ' || list.back() == ';')) list.pop_back();
    return list;
}

bool has_extension(const char* list, std::string_view name) {
    if (list == nullptr) return false;
    std::string_view all(list);
    for (std::size_t start = 0; start < all.size();) {
        std::size_t end = all.find(' ', start);
        if (end == std::string_view::npos) end = all.size();
        if (all.substr(start, end - start) == name) return true;
        start = end + 1;
    }
    return false;
}

/// A display that initialised, with the platform it came from (for messages).
struct OpenedDisplay {
    EGLDisplay display = EGL_NO_DISPLAY;
    std::string platform;
};

/// The displays to try, best first: EGL devices (NVIDIA's headless path, and Mesa's software
/// device), then Mesa's surfaceless platform. `tried` collects why each one failed.
std::vector<OpenedDisplay> candidate_displays(std::string& tried) {
    std::vector<OpenedDisplay> displays;
    const char* client = eglQueryString(EGL_NO_DISPLAY, EGL_EXTENSIONS);
    if (client == nullptr) {
        tried = "libEGL has no client extensions (" + egl_error_name(eglGetError()) + ")";
        return displays;
    }
    const auto open = [&](EGLenum platform, void* native, const std::string& name) {
        EGLDisplay display = eglGetPlatformDisplayEXT(platform, native, nullptr);
        if (display == EGL_NO_DISPLAY) {
            tried += name + ": " + egl_error_name(eglGetError()) + "; ";
            return;
        }
        EGLint major = 0, minor = 0;
        if (!eglInitialize(display, &major, &minor)) {
            tried += name + ": eglInitialize failed (" + egl_error_name(eglGetError()) + "); ";
            return;
        }
        displays.push_back({display, name});
    };
    if (has_extension(client, "EGL_EXT_device_enumeration") && has_extension(client, "EGL_EXT_platform_device")) {
        EGLint count = 0;
        eglQueryDevicesEXT(0, nullptr, &count);
        std::vector<EGLDeviceEXT> devices(static_cast<std::size_t>(count));
        if (count > 0 && eglQueryDevicesEXT(count, devices.data(), &count)) {
            for (EGLint i = 0; i < count; ++i)
                open(EGL_PLATFORM_DEVICE_EXT, devices[static_cast<std::size_t>(i)], "EGL device " + std::to_string(i));
        } else {
            tried += "EGL_EXT_platform_device: no devices; ";
        }
    } else {
        tried += "EGL_EXT_platform_device: not supported; ";
    }
    if (has_extension(client, "EGL_MESA_platform_surfaceless"))
        open(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, "Mesa surfaceless");
    else
        tried += "EGL_MESA_platform_surfaceless: not supported; ";
    return displays;
}

/// An OpenGL 4.3+ core context on `display` with no surface, or EGL_NO_CONTEXT and a reason.
EGLContext create_core_context(EGLDisplay display, std::string& why) {
    const char* extensions = eglQueryString(display, EGL_EXTENSIONS);
    if (!has_extension(extensions, "EGL_KHR_surfaceless_context")) {
        why = "EGL_KHR_surfaceless_context not supported";
        return EGL_NO_CONTEXT;
    }
    if (!eglBindAPI(EGL_OPENGL_API)) {
        why = "eglBindAPI(EGL_OPENGL_API) failed (" + egl_error_name(eglGetError()) + ")";
        return EGL_NO_CONTEXT;
    }
    // Without a surface the config only has to allow desktop OpenGL; with EGL_KHR_no_config_context
    // none is needed at all.
    EGLConfig config = EGL_NO_CONFIG_KHR;
    if (!has_extension(extensions, "EGL_KHR_no_config_context")) {
        const EGLint attributes[] = {EGL_RENDERABLE_TYPE, EGL_OPENGL_BIT, EGL_SURFACE_TYPE, EGL_PBUFFER_BIT, EGL_NONE};
        EGLint found = 0;
        if (!eglChooseConfig(display, attributes, &config, 1, &found) || found == 0) {
            why = "no EGL config renders desktop OpenGL (" + egl_error_name(eglGetError()) + ")";
            return EGL_NO_CONTEXT;
        }
    }
    const EGLint attributes[] = {EGL_CONTEXT_MAJOR_VERSION, required_major,
                                 EGL_CONTEXT_MINOR_VERSION, required_minor,
                                 EGL_CONTEXT_OPENGL_PROFILE_MASK, EGL_CONTEXT_OPENGL_CORE_PROFILE_BIT,
                                 EGL_NONE};
    EGLContext context = eglCreateContext(display, config, EGL_NO_CONTEXT, attributes);
    if (context == EGL_NO_CONTEXT) why = "eglCreateContext failed (" + egl_error_name(eglGetError()) + ")";
    return context;
}

}  // namespace

struct HeadlessGLContext::State {
    EGLDisplay display = EGL_NO_DISPLAY;
    EGLContext context = EGL_NO_CONTEXT;
};

HeadlessGLContext::HeadlessGLContext() : state_(std::make_unique<State>()) {}

std::unique_ptr<HeadlessGLContext> HeadlessGLContext::create() {
    std::string tried;
    const std::vector<OpenedDisplay> displays = candidate_displays(tried);
    if (displays.empty()) throw Error("no EGL display: " + trimmed(tried));
    std::string failures;
    for (const OpenedDisplay& candidate : displays) {
        std::string why;
        EGLContext context = create_core_context(candidate.display, why);
        if (context == EGL_NO_CONTEXT) {
            failures += candidate.platform + ": " + why + "; ";
            continue;
        }
        std::unique_ptr<HeadlessGLContext> result(new HeadlessGLContext());
        result->state_->display = candidate.display;
        result->state_->context = context;
        result->make_current();
        return result;
    }
    throw Error("no OpenGL " + std::to_string(required_major) + "." + std::to_string(required_minor) +
                " core context: " + trimmed(failures));
}

HeadlessGLContext::~HeadlessGLContext() {
    if (eglGetCurrentContext() == state_->context)
        eglMakeCurrent(state_->display, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
    eglDestroyContext(state_->display, state_->context);
    // No eglTerminate: an EGL display is one per platform and device in the whole process, so
    // terminating it would pull the display from under every other context on it.
}

void HeadlessGLContext::make_current() {
    if (!eglMakeCurrent(state_->display, EGL_NO_SURFACE, EGL_NO_SURFACE, state_->context))
        throw Error("eglMakeCurrent failed (" + egl_error_name(eglGetError()) + ")");
}

void HeadlessGLContext::release() {
    if (eglGetCurrentContext() != state_->context) return;
    if (!eglMakeCurrent(state_->display, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT))
        throw Error("eglMakeCurrent(no context) failed (" + egl_error_name(eglGetError()) + ")");
}

std::string HeadlessGLContext::description() const {
    const auto text = [](GLenum name) {
        const GLubyte* s = glGetString(name);
        return s ? std::string(reinterpret_cast<const char*>(s)) : std::string("?");
    };
    return text(GL_RENDERER) + ", " + text(GL_VERSION);
}

}  // namespace ibl
