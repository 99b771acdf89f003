#include "shading_buffers.hpp"

#include <string>

#include <epoxy/gl.h>

#include "gl/gl_framebuffer.hpp"
#include "ibl/error.hpp"

namespace ibl::detail {
namespace {

/// A one-level texture read with texelFetch (so no filtering or mipmaps).
GLName texture_2d(GLenum format, int width, int height) {
    GLName name = make_texture();
    glBindTexture(GL_TEXTURE_2D, name.id());
    glTexStorage2D(GL_TEXTURE_2D, 1, format, width, height);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
    glBindTexture(GL_TEXTURE_2D, 0);
    return name;
}

void attach(GLuint framebuffer, GLenum attachment, GLuint texture) {
    glBindFramebuffer(GL_DRAW_FRAMEBUFFER, framebuffer);
    glFramebufferTexture2D(GL_DRAW_FRAMEBUFFER, attachment, GL_TEXTURE_2D, texture, 0);
}

}  // namespace

ShadingBuffers::ShadingBuffers(int width, int height)
    : width_(width), height_(height),
      depth_(texture_2d(GL_DEPTH_COMPONENT32F, width, height)),
      // Normals in half floats are exact to 1e-3; the exponent to 0.1%. Lighting in full floats:
      // a sun's highlight exceeds the half-float range.
      normal_shininess_(texture_2d(GL_RGBA16F, width, height)),
      geometric_normal_(texture_2d(GL_RGBA16F, width, height)),
      diffuse_light_(texture_2d(GL_RGBA32F, width, height)),
      specular_light_(texture_2d(GL_RGBA32F, width, height)),
      gbuffer_(make_framebuffer()), lighting_(make_framebuffer()) {
    if (glGetError() == GL_OUT_OF_MEMORY)
        throw Error("out of GPU memory for the " + std::to_string(width) + "x" + std::to_string(height) + " shading buffers");
    const GLenum two[] = {GL_COLOR_ATTACHMENT0, GL_COLOR_ATTACHMENT1};
    attach(gbuffer_.id(), GL_DEPTH_ATTACHMENT, depth_.id());
    attach(gbuffer_.id(), GL_COLOR_ATTACHMENT0, normal_shininess_.id());
    attach(gbuffer_.id(), GL_COLOR_ATTACHMENT1, geometric_normal_.id());
    glDrawBuffers(2, two);
    check_framebuffer("G-buffer");
    attach(lighting_.id(), GL_COLOR_ATTACHMENT0, diffuse_light_.id());
    attach(lighting_.id(), GL_COLOR_ATTACHMENT1, specular_light_.id());
    glDrawBuffers(2, two);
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

}  // namespace ibl::detail
