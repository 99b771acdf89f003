#pragma once
#include <epoxy/gl.h>

namespace ibl::detail {

/// Saves the OpenGL state the renderer changes and puts it back when it goes out of scope, so the
/// renderer can draw inside a context someone else owns (a GLFW viewer, a VTK window, a FreeCAD
/// view) without disturbing it. Also unbinds pixel buffers the host may have bound, which would
/// otherwise capture the renderer's uploads and read-backs.
class GLStateGuard {
public:
    GLStateGuard() {
        glGetIntegerv(GL_DRAW_FRAMEBUFFER_BINDING, &draw_framebuffer_);
        glGetIntegerv(GL_READ_FRAMEBUFFER_BINDING, &read_framebuffer_);
        glGetIntegerv(GL_VIEWPORT, viewport_);
        glGetIntegerv(GL_CURRENT_PROGRAM, &program_);
        glGetIntegerv(GL_VERTEX_ARRAY_BINDING, &vertex_array_);
        glGetIntegerv(GL_ACTIVE_TEXTURE, &active_texture_);
        glGetIntegerv(GL_PIXEL_PACK_BUFFER_BINDING, &pack_buffer_);
        glGetIntegerv(GL_PIXEL_UNPACK_BUFFER_BINDING, &unpack_buffer_);
        glGetIntegerv(GL_DEPTH_FUNC, &depth_func_);
        glGetBooleanv(GL_DEPTH_WRITEMASK, &depth_mask_);
        glGetBooleanv(GL_COLOR_WRITEMASK, colour_mask_);
        glGetFloatv(GL_COLOR_CLEAR_VALUE, clear_colour_);
        glGetDoublev(GL_DEPTH_CLEAR_VALUE, &clear_depth_);
        depth_test_ = glIsEnabled(GL_DEPTH_TEST);
        cull_face_ = glIsEnabled(GL_CULL_FACE);
        blend_ = glIsEnabled(GL_BLEND);
        for (int i = 0; i < 4; ++i) glGetIntegerv(blend_names[i], &blend_function_[i]);
        polygon_offset_ = glIsEnabled(GL_POLYGON_OFFSET_FILL);
        multisample_ = glIsEnabled(GL_MULTISAMPLE);
        scissor_ = glIsEnabled(GL_SCISSOR_TEST);
        stencil_test_ = glIsEnabled(GL_STENCIL_TEST);
        for (int i = 0; i < 7; ++i) glGetIntegerv(stencil_names[i], &stencil_[i]);
        glBindBuffer(GL_PIXEL_PACK_BUFFER, 0);
        glBindBuffer(GL_PIXEL_UNPACK_BUFFER, 0);
    }
    ~GLStateGuard() {
        glBindFramebuffer(GL_DRAW_FRAMEBUFFER, GLuint(draw_framebuffer_));
        glBindFramebuffer(GL_READ_FRAMEBUFFER, GLuint(read_framebuffer_));
        glViewport(viewport_[0], viewport_[1], viewport_[2], viewport_[3]);
        glUseProgram(GLuint(program_));
        glBindVertexArray(GLuint(vertex_array_));
        glActiveTexture(GLenum(active_texture_));
        glBindBuffer(GL_PIXEL_PACK_BUFFER, GLuint(pack_buffer_));
        glBindBuffer(GL_PIXEL_UNPACK_BUFFER, GLuint(unpack_buffer_));
        glDepthFunc(GLenum(depth_func_));
        glDepthMask(depth_mask_);
        glColorMask(colour_mask_[0], colour_mask_[1], colour_mask_[2], colour_mask_[3]);
        glClearColor(clear_colour_[0], clear_colour_[1], clear_colour_[2], clear_colour_[3]);
        glClearDepth(clear_depth_);
        set(GL_DEPTH_TEST, depth_test_);
        set(GL_CULL_FACE, cull_face_);
        set(GL_BLEND, blend_);
        glBlendFuncSeparate(GLenum(blend_function_[0]), GLenum(blend_function_[1]), GLenum(blend_function_[2]),
                            GLenum(blend_function_[3]));
        set(GL_POLYGON_OFFSET_FILL, polygon_offset_);
        set(GL_MULTISAMPLE, multisample_);
        set(GL_SCISSOR_TEST, scissor_);
        set(GL_STENCIL_TEST, stencil_test_);
        glStencilFunc(GLenum(stencil_[0]), stencil_[1], GLuint(stencil_[2]));
        glStencilOp(GLenum(stencil_[3]), GLenum(stencil_[4]), GLenum(stencil_[5]));
        glStencilMask(GLuint(stencil_[6]));
    }
    GLStateGuard(const GLStateGuard&) = delete;
    GLStateGuard& operator=(const GLStateGuard&) = delete;

private:
    static void set(GLenum cap, GLboolean on) { on ? glEnable(cap) : glDisable(cap); }
    // The front faces' stencil state (the renderer sets both faces alike): function, reference,
    // mask; the three operations; the write mask.
    static constexpr GLenum stencil_names[7] = {GL_STENCIL_FUNC, GL_STENCIL_REF, GL_STENCIL_VALUE_MASK, GL_STENCIL_FAIL,
                                                GL_STENCIL_PASS_DEPTH_FAIL, GL_STENCIL_PASS_DEPTH_PASS,
                                                GL_STENCIL_WRITEMASK};

    static constexpr GLenum blend_names[4] = {GL_BLEND_SRC_RGB, GL_BLEND_DST_RGB, GL_BLEND_SRC_ALPHA, GL_BLEND_DST_ALPHA};
    GLint blend_function_[4] = {GL_ONE, GL_ZERO, GL_ONE, GL_ZERO};
    GLint draw_framebuffer_ = 0, read_framebuffer_ = 0, viewport_[4] = {}, program_ = 0, vertex_array_ = 0;
    GLint active_texture_ = GL_TEXTURE0, pack_buffer_ = 0, unpack_buffer_ = 0, depth_func_ = GL_LESS;
    GLboolean depth_mask_ = GL_TRUE, colour_mask_[4] = {GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE};
    GLfloat clear_colour_[4] = {};
    GLdouble clear_depth_ = 1.0;
    GLboolean depth_test_ = GL_FALSE, cull_face_ = GL_FALSE, blend_ = GL_FALSE, polygon_offset_ = GL_FALSE;
    GLboolean multisample_ = GL_TRUE, scissor_ = GL_FALSE, stencil_test_ = GL_FALSE;
    GLint stencil_[7] = {GL_ALWAYS, 0, -1, GL_KEEP, GL_KEEP, GL_KEEP, -1};
};

}  // namespace ibl::detail
