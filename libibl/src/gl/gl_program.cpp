#include "gl_program.hpp"

#include <vector>

#include "ibl/error.hpp"
#include "shader_source.hpp"

namespace ibl::detail {
namespace {

std::string shader_log(GLuint shader) {
    GLint length = 0;
    glGetShaderiv(shader, GL_INFO_LOG_LENGTH, &length);
    std::vector<char> log(static_cast<std::size_t>(length > 0 ? length : 1), '\0');
    glGetShaderInfoLog(shader, static_cast<GLsizei>(log.size()), nullptr, log.data());
    return log.data();
}

std::string program_log(GLuint program) {
    GLint length = 0;
    glGetProgramiv(program, GL_INFO_LOG_LENGTH, &length);
    std::vector<char> log(static_cast<std::size_t>(length > 0 ? length : 1), '\0');
    glGetProgramInfoLog(program, static_cast<GLsizei>(log.size()), nullptr, log.data());
    return log.data();
}

/// The shader's text with each `#include "x.glsl"` line replaced by x.glsl (one level deep).
std::string expand_includes(std::string_view text) {
    constexpr std::string_view directive = "#include \"";
    std::string out;
    int line = 1;
    while (!text.empty()) {
        const std::size_t end = text.find('\n');
        const std::string_view current = text.substr(0, end == std::string_view::npos ? text.size() : end + 1);
        text.remove_prefix(current.size());
        if (current.starts_with(directive)) {
            const std::size_t close = current.find('"', directive.size());
            if (close == std::string_view::npos) throw Error("shader line " + std::to_string(line) + ": unterminated #include");
            out += "#line 1 1\n";
            out += shader_source(current.substr(directive.size(), close - directive.size()));
            out += "\n#line " + std::to_string(line + 1) + " 0\n";
        } else {
            out += current;
        }
        ++line;
    }
    return out;
}

GLName compile(GLenum stage, std::string_view file, std::string_view defines = {}) {
    std::string text = expand_includes(shader_source(file));
    if (!defines.empty()) {
        const std::size_t version_end = text.find('\n') + 1;  // every shader starts with #version
        text.insert(version_end, std::string(defines) + "#line 2 0\n");
    }
    GLName shader(GLKind::Shader, glCreateShader(stage));
    const GLchar* source = text.data();
    const GLint length = static_cast<GLint>(text.size());
    glShaderSource(shader.id(), 1, &source, &length);
    glCompileShader(shader.id());
    GLint ok = GL_FALSE;
    glGetShaderiv(shader.id(), GL_COMPILE_STATUS, &ok);
    if (ok != GL_TRUE) throw Error("shaders/" + std::string(file) + " does not compile: " + shader_log(shader.id()));
    return shader;
}

}  // namespace

GLProgram::GLProgram(std::string_view vertex_file, std::string_view fragment_file, std::string_view defines)
    : program_(GLKind::Program, glCreateProgram()) {
    const GLName vertex = compile(GL_VERTEX_SHADER, vertex_file);
    const GLName fragment = compile(GL_FRAGMENT_SHADER, fragment_file, defines);
    glAttachShader(program_.id(), vertex.id());
    glAttachShader(program_.id(), fragment.id());
    glLinkProgram(program_.id());
    // Detached so the shader objects die with `vertex` and `fragment` and only the program stays.
    glDetachShader(program_.id(), vertex.id());
    glDetachShader(program_.id(), fragment.id());
    GLint ok = GL_FALSE;
    glGetProgramiv(program_.id(), GL_LINK_STATUS, &ok);
    if (ok != GL_TRUE)
        throw Error("shaders/" + std::string(vertex_file) + " + shaders/" + std::string(fragment_file) +
                    " do not link: " + program_log(program_.id()));
}

GLProgram::GLProgram(std::string_view compute_file) : program_(GLKind::Program, glCreateProgram()) {
    const GLName compute = compile(GL_COMPUTE_SHADER, compute_file);
    glAttachShader(program_.id(), compute.id());
    glLinkProgram(program_.id());
    glDetachShader(program_.id(), compute.id());
    GLint ok = GL_FALSE;
    glGetProgramiv(program_.id(), GL_LINK_STATUS, &ok);
    if (ok != GL_TRUE) throw Error("shaders/" + std::string(compute_file) + " does not link: " + program_log(program_.id()));
}

}  // namespace ibl::detail
