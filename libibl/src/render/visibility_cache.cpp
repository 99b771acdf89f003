#include "visibility_cache.hpp"

#include <string>

#include <epoxy/gl.h>

#include "gl/gl_framebuffer.hpp"
#include "ibl/error.hpp"

namespace ibl::detail {
namespace {

constexpr GLenum outputs[] = {GL_COLOR_ATTACHMENT0, GL_COLOR_ATTACHMENT1, GL_COLOR_ATTACHMENT2,
                              GL_COLOR_ATTACHMENT3, GL_COLOR_ATTACHMENT4, GL_COLOR_ATTACHMENT5,
                              GL_COLOR_ATTACHMENT6};

/// A framebuffer of `textures` (colour attachments in order) and the stencil.
GLName framebuffer(std::initializer_list<GLuint> textures, GLuint stencil, const char* what) {
    GLName name = make_framebuffer();
    int i = 0;
    for (GLuint t : textures) attach_texture(name.id(), outputs[i++], t);
    glFramebufferRenderbuffer(GL_DRAW_FRAMEBUFFER, GL_STENCIL_ATTACHMENT, GL_RENDERBUFFER, stencil);
    glDrawBuffers(i, outputs);
    check_framebuffer(what);
    return name;
}

void bind(const GLName& framebuffer, int width, int height) {
    glBindFramebuffer(GL_DRAW_FRAMEBUFFER, framebuffer.id());
    glViewport(0, 0, width, height);
}

}  // namespace

VisibilityCache::VisibilityCache(const ShadingBuffers& buffers)
    : width_(buffers.width()), height_(buffers.height()), coarse_width_((width_ + 1) / 2), coarse_height_((height_ + 1) / 2) {
    for (int set = 0; set < 2; ++set) {
        low_[set] = texel_texture(GL_RGBA32UI, width_, height_);
        high_[set] = texel_texture(GL_RGBA32UI, width_, height_);
        surface_[set] = texel_texture(GL_RGBA32F, width_, height_);
        normal_[set] = texel_texture(GL_RGBA8, width_, height_);  // n / 2 + 1/2: RGBA8 is renderable everywhere
    }
    coarse_low_ = texel_texture(GL_RGBA32UI, coarse_width_, coarse_height_);
    coarse_high_ = texel_texture(GL_RGBA32UI, coarse_width_, coarse_height_);
    coarse_surface_ = texel_texture(GL_RGBA32F, coarse_width_, coarse_height_);
    coarse_normal_ = texel_texture(GL_RGBA8, coarse_width_, coarse_height_);
    stencil_ = renderbuffer(GL_STENCIL_INDEX8, width_, height_, 1);
    if (glGetError() == GL_OUT_OF_MEMORY)
        throw Error("out of GPU memory for the " + std::to_string(width_) + "x" + std::to_string(height_) +
                    " shadow cache");
    const GLuint s = stencil_.id();
    for (int set = 0; set < 2; ++set) {
        reprojecting_[set] =
            framebuffer({low_[set].id(), high_[set].id(), surface_[set].id(), normal_[set].id()}, s, "shadow cache");
        keeping_[set] = framebuffer({buffers.diffuse_light(), buffers.specular_light(), buffers.radiance(),
                                     low_[set].id(), high_[set].id(), surface_[set].id(), normal_[set].id()},
                                    s, "lighting keeping its shadows");
    }
    coarse_ = framebuffer({coarse_low_.id(), coarse_high_.id(), coarse_surface_.id(), coarse_normal_.id()}, 0,
                          "coarse shadow cache");
    reading_ = framebuffer({buffers.diffuse_light(), buffers.specular_light(), buffers.radiance()}, s,
                           "lighting from kept shadows");
}

void VisibilityCache::begin_frame() const {
    bind(reprojecting_[current_], width_, height_);
    const GLuint none[4] = {0, 0, 0, 0};
    const GLfloat nowhere[4] = {0.0f, 0.0f, 0.0f, 0.0f};  // mesh id 0: no mesh, never matches
    glClearBufferuiv(GL_COLOR, 0, none);
    glClearBufferuiv(GL_COLOR, 1, none);
    glClearBufferfv(GL_COLOR, 2, nowhere);
    glClearBufferfv(GL_COLOR, 3, nowhere);
    glClearStencil(0);
    glClear(GL_STENCIL_BUFFER_BIT);
}

void VisibilityCache::bind_coarse() const {
    bind(coarse_, coarse_width_, coarse_height_);
    const GLfloat nowhere[4] = {0.0f, 0.0f, 0.0f, 0.0f};  // mesh id 0 where the scene covers nothing
    glClearBufferfv(GL_COLOR, 2, nowhere);
}

void VisibilityCache::bind_reprojecting() const { bind(reprojecting_[current_], width_, height_); }

void VisibilityCache::bind_keeping() const { bind(keeping_[current_], width_, height_); }

void VisibilityCache::bind_reading() const { bind(reading_, width_, height_); }

void VisibilityCache::end_frame(const glm::mat4& world_to_clip) {
    previous_world_to_clip_ = world_to_clip;
    has_previous_ = true;
    current_ = 1 - current_;
}

}  // namespace ibl::detail
