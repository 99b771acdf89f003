#pragma once
#include <string>
#include <string_view>

#include <epoxy/gl.h>

#include "gl_name.hpp"

namespace ibl::detail {

/// A linked GLSL program made from shader files embedded from libibl/shaders/. A line
/// `#include "name.glsl"` in a shader is replaced by that embedded file (GLSL itself has no
/// include), with #line directives so the driver's log names the right lines: source string 0
/// is the shader, 1 the included file.
class GLProgram {
public:
    /// Compiles and links; throws ibl::Error naming the shader file and quoting the driver's log.
    /// `defines` (lines such as "#define NAME\n") go after the fragment shader's #version line:
    /// one shader file, variants without branches (a CPU driver runs every branch).
    GLProgram(std::string_view vertex_file, std::string_view fragment_file, std::string_view defines = {});
    /// A compute program (OpenGL 4.3), same errors.
    explicit GLProgram(std::string_view compute_file);

    GLuint id() const noexcept { return program_.id(); }
    /// Location of a uniform, -1 when the linker dropped it (unused), which glUniform ignores.
    GLint uniform(const char* name) const { return glGetUniformLocation(program_.id(), name); }

private:
    GLName program_;
};

}  // namespace ibl::detail
