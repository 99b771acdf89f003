#include "gl_name.hpp"

namespace ibl::detail {

void GLName::reset() noexcept {
    if (id_ == 0) return;
    switch (kind_) {
        case GLKind::Buffer: glDeleteBuffers(1, &id_); break;
        case GLKind::Texture: glDeleteTextures(1, &id_); break;
        case GLKind::Renderbuffer: glDeleteRenderbuffers(1, &id_); break;
        case GLKind::Framebuffer: glDeleteFramebuffers(1, &id_); break;
        case GLKind::VertexArray: glDeleteVertexArrays(1, &id_); break;
        case GLKind::Program: glDeleteProgram(id_); break;
        case GLKind::Shader: glDeleteShader(id_); break;
        case GLKind::Sampler: glDeleteSamplers(1, &id_); break;
        case GLKind::Query: glDeleteQueries(1, &id_); break;
    }
    id_ = 0;
}

// The glCreate* (direct state access, OpenGL 4.5) forms would make objects without binding, but
// the renderer asks only for 4.3, so objects are generated and bound where they are filled.
GLName make_buffer() {
    GLuint id = 0;
    glGenBuffers(1, &id);
    return {GLKind::Buffer, id};
}

GLName make_texture() {
    GLuint id = 0;
    glGenTextures(1, &id);
    return {GLKind::Texture, id};
}

GLName make_renderbuffer() {
    GLuint id = 0;
    glGenRenderbuffers(1, &id);
    return {GLKind::Renderbuffer, id};
}

GLName make_framebuffer() {
    GLuint id = 0;
    glGenFramebuffers(1, &id);
    return {GLKind::Framebuffer, id};
}

GLName make_vertex_array() {
    GLuint id = 0;
    glGenVertexArrays(1, &id);
    return {GLKind::VertexArray, id};
}

GLName make_sampler() {
    GLuint id = 0;
    glGenSamplers(1, &id);
    return {GLKind::Sampler, id};
}

GLName make_query() {
    GLuint id = 0;
    glGenQueries(1, &id);
    return {GLKind::Query, id};
}

}  // namespace ibl::detail
