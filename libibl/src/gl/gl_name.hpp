#pragma once
#include <utility>

#include <epoxy/gl.h>

namespace ibl::detail {

/// What kind of OpenGL object a GLName owns, which decides how it is deleted.
enum class GLKind { Buffer, Texture, Renderbuffer, Framebuffer, VertexArray, Program, Shader, Sampler, Query };

/// Sole owner of one OpenGL object name: deleted when the owner goes, on every path, so a
/// renderer that throws half-way through an upload leaks nothing. Must be destroyed while the
/// context that made it (or one sharing with it) is current.
class GLName {
public:
    GLName() = default;
    GLName(GLKind kind, GLuint id) noexcept : kind_(kind), id_(id) {}
    ~GLName() { reset(); }
    GLName(GLName&& o) noexcept : kind_(o.kind_), id_(std::exchange(o.id_, 0)) {}
    GLName& operator=(GLName&& o) noexcept {
        if (this != &o) {
            reset();
            kind_ = o.kind_;
            id_ = std::exchange(o.id_, 0);
        }
        return *this;
    }
    GLName(const GLName&) = delete;
    GLName& operator=(const GLName&) = delete;

    GLuint id() const noexcept { return id_; }
    explicit operator bool() const noexcept { return id_ != 0; }
    void reset() noexcept;

private:
    GLKind kind_ = GLKind::Buffer;
    GLuint id_ = 0;
};

/// New, empty objects of each kind.
GLName make_buffer();
GLName make_texture();
GLName make_renderbuffer();
GLName make_framebuffer();
GLName make_vertex_array();
GLName make_sampler();
GLName make_query();

}  // namespace ibl::detail
