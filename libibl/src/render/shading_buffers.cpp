#include "shading_buffers.hpp"

#include <string>

#include <epoxy/gl.h>

#include "gl/gl_framebuffer.hpp"
#include "ibl/error.hpp"

namespace ibl::detail {

ShadingBuffers::ShadingBuffers(int width, int height)
    : width_(width), height_(height),
      depth_(texel_texture(GL_DEPTH_COMPONENT32F, width, height)),
      // Normals in half floats are exact to 1e-3; the exponent and the colours to 0.1%. Emission
      // and lighting in full floats: a lamp's radiance and a sun's highlight exceed the half-float
      // range.
      normal_shininess_(texel_texture(GL_RGBA16F, width, height)),
      geometric_normal_(texel_texture(GL_RGBA16F, width, height)),
      albedo_(texel_texture(GL_RGBA16F, width, height)),
      specular_colour_(texel_texture(GL_RGBA16F, width, height)),
      emission_(texel_texture(GL_RGBA32F, width, height)),
      diffuse_light_(texel_texture(GL_RGBA32F, width, height)),
      specular_light_(texel_texture(GL_RGBA32F, width, height)),
      radiance_(texel_texture(GL_RGBA32F, width, height)),
      gbuffer_(make_framebuffer()), lighting_(make_framebuffer()) {
    if (glGetError() == GL_OUT_OF_MEMORY)
        throw Error("out of GPU memory for the " + std::to_string(width) + "x" + std::to_string(height) + " shading buffers");
    const GLenum outputs[] = {GL_COLOR_ATTACHMENT0, GL_COLOR_ATTACHMENT1, GL_COLOR_ATTACHMENT2, GL_COLOR_ATTACHMENT3,
                              GL_COLOR_ATTACHMENT4};
    attach_texture(gbuffer_.id(), GL_DEPTH_ATTACHMENT, depth_.id());
    const GLuint gbuffer[] = {normal_shininess_.id(), geometric_normal_.id(), albedo_.id(), specular_colour_.id(), emission_.id()};
    for (int i = 0; i < 5; ++i) attach_texture(gbuffer_.id(), outputs[i], gbuffer[i]);
    glDrawBuffers(5, outputs);
    check_framebuffer("G-buffer");
    const GLuint lighting[] = {diffuse_light_.id(), specular_light_.id(), radiance_.id()};
    for (int i = 0; i < 3; ++i) attach_texture(lighting_.id(), outputs[i], lighting[i]);
    glDrawBuffers(3, outputs);
    check_framebuffer("lighting");
}

void ShadingBuffers::bind_gbuffer() const {
    glBindFramebuffer(GL_DRAW_FRAMEBUFFER, gbuffer_.id());
    glViewport(0, 0, width_, height_);
}

void ShadingBuffers::bind_lighting() const {
    glBindFramebuffer(GL_DRAW_FRAMEBUFFER, lighting_.id());
    glViewport(0, 0, width_, height_);
}

void ShadingBuffers::copy_lit_pixels() const {
    glBindFramebuffer(GL_READ_FRAMEBUFFER, lighting_.id());
    glReadBuffer(GL_COLOR_ATTACHMENT2);
    glBlitFramebuffer(0, 0, width_, height_, 0, 0, width_, height_, GL_COLOR_BUFFER_BIT, GL_NEAREST);
    glBindFramebuffer(GL_READ_FRAMEBUFFER, gbuffer_.id());
    glBlitFramebuffer(0, 0, width_, height_, 0, 0, width_, height_, GL_DEPTH_BUFFER_BIT, GL_NEAREST);
}

}  // namespace ibl::detail
