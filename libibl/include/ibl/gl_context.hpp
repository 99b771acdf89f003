#pragma once
#include <memory>
#include <string>

#include "ibl/export.hpp"

namespace ibl {

/// An OpenGL 4.x core context without a window, through EGL: Mesa's surfaceless platform (llvmpipe
/// here), or the EGL device platform on NVIDIA. The Renderer draws into whatever context is
/// current; this is the one it uses when nobody else provides one.
class IBL_API HeadlessGLContext {
public:
    /// Creates the context and makes it current on this thread. Throws ibl::Error saying which
    /// step failed (no EGL display, no OpenGL 4.x core config, ...) when no driver can give one.
    static std::unique_ptr<HeadlessGLContext> create();
    ~HeadlessGLContext();
    HeadlessGLContext(const HeadlessGLContext&) = delete;
    HeadlessGLContext& operator=(const HeadlessGLContext&) = delete;

    void make_current();
    /// Makes no context current on this thread if this one is, so that another API's context
    /// (GLX: a VTK or FreeCAD window) can be made current on it; EGL and GLX contexts cannot
    /// both be current on one thread. make_current() takes it up again.
    void release();
    /// GL_RENDERER and GL_VERSION, e.g. "llvmpipe (LLVM 15.0.6, 256 bits), 4.5 (Core Profile) Mesa 22.3.6".
    std::string description() const;

private:
    HeadlessGLContext();
    struct State;
    std::unique_ptr<State> state_;
};

}  // namespace ibl
