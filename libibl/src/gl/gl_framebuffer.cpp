#include "gl_framebuffer.hpp"

#include <cstring>
#include <string>
#include <vector>

#include "ibl/error.hpp"

namespace ibl::detail {
namespace {

std::string status_name(GLenum status) {
    switch (status) {
        case GL_FRAMEBUFFER_UNDEFINED: return "GL_FRAMEBUFFER_UNDEFINED";
        case GL_FRAMEBUFFER_INCOMPLETE_ATTACHMENT: return "GL_FRAMEBUFFER_INCOMPLETE_ATTACHMENT";
        case GL_FRAMEBUFFER_INCOMPLETE_MISSING_ATTACHMENT: return "GL_FRAMEBUFFER_INCOMPLETE_MISSING_ATTACHMENT";
        case GL_FRAMEBUFFER_INCOMPLETE_DRAW_BUFFER: return "GL_FRAMEBUFFER_INCOMPLETE_DRAW_BUFFER";
        case GL_FRAMEBUFFER_INCOMPLETE_READ_BUFFER: return "GL_FRAMEBUFFER_INCOMPLETE_READ_BUFFER";
        case GL_FRAMEBUFFER_UNSUPPORTED: return "GL_FRAMEBUFFER_UNSUPPORTED";
        case GL_FRAMEBUFFER_INCOMPLETE_MULTISAMPLE: return "GL_FRAMEBUFFER_INCOMPLETE_MULTISAMPLE";
        case GL_FRAMEBUFFER_INCOMPLETE_LAYER_TARGETS: return "GL_FRAMEBUFFER_INCOMPLETE_LAYER_TARGETS";
        default: return "status " + std::to_string(status);
    }
}


}  // namespace

GLName renderbuffer(GLenum format, int width, int height, int samples) {
    GLName name = make_renderbuffer();
    glBindRenderbuffer(GL_RENDERBUFFER, name.id());
    if (samples > 1)
        glRenderbufferStorageMultisample(GL_RENDERBUFFER, samples, format, width, height);
    else
        glRenderbufferStorage(GL_RENDERBUFFER, format, width, height);
    glBindRenderbuffer(GL_RENDERBUFFER, 0);
    return name;
}

GLName texel_texture(GLenum format, int width, int height) {
    GLName name = make_texture();
    glBindTexture(GL_TEXTURE_2D, name.id());
    glTexStorage2D(GL_TEXTURE_2D, 1, format, width, height);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
    glBindTexture(GL_TEXTURE_2D, 0);
    return name;
}

void attach_texture(GLuint framebuffer, GLenum attachment, GLuint texture) {
    glBindFramebuffer(GL_DRAW_FRAMEBUFFER, framebuffer);
    glFramebufferTexture2D(GL_DRAW_FRAMEBUFFER, attachment, GL_TEXTURE_2D, texture, 0);
}

void check_framebuffer(const char* what) {
    const GLenum status = glCheckFramebufferStatus(GL_DRAW_FRAMEBUFFER);
    if (status != GL_FRAMEBUFFER_COMPLETE) throw Error(std::string(what) + " framebuffer is incomplete: " + status_name(status));
}

HdrTarget::HdrTarget(int width, int height, int samples)
    : width_(width), height_(height), samples_(samples),
      colour_(renderbuffer(GL_RGBA32F, width, height, samples)),
      depth_(renderbuffer(GL_DEPTH_COMPONENT32F, width, height, samples)),
      framebuffer_(make_framebuffer()) {
    if (glGetError() == GL_OUT_OF_MEMORY)
        throw Error("out of GPU memory for a " + std::to_string(width) + "x" + std::to_string(height) + " render target with " +
                    std::to_string(samples) + " samples");
    glBindFramebuffer(GL_DRAW_FRAMEBUFFER, framebuffer_.id());
    glFramebufferRenderbuffer(GL_DRAW_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, colour_.id());
    glFramebufferRenderbuffer(GL_DRAW_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, depth_.id());
    check_framebuffer("HDR colour");
    resolved_colour_ = texel_texture(GL_RGBA32F, width, height);
    resolved_ = make_framebuffer();
    attach_texture(resolved_.id(), GL_COLOR_ATTACHMENT0, resolved_colour_.id());
    check_framebuffer("MSAA resolve");
}

void HdrTarget::bind() const {
    glBindFramebuffer(GL_DRAW_FRAMEBUFFER, framebuffer_.id());
    glViewport(0, 0, width_, height_);
}

void HdrTarget::resolve() const {
    glBindFramebuffer(GL_READ_FRAMEBUFFER, framebuffer_.id());
    glBindFramebuffer(GL_DRAW_FRAMEBUFFER, resolved_.id());
    glBlitFramebuffer(0, 0, width_, height_, 0, 0, width_, height_, GL_COLOR_BUFFER_BIT, GL_NEAREST);
}

Image HdrTarget::read() const {
    glBindFramebuffer(GL_READ_FRAMEBUFFER, resolved_.id());
    glReadBuffer(GL_COLOR_ATTACHMENT0);
    glPixelStorei(GL_PACK_ALIGNMENT, 4);
    glPixelStorei(GL_PACK_ROW_LENGTH, 0);
    std::vector<float> rows(std::size_t(width_) * std::size_t(height_) * 3);
    glReadPixels(0, 0, width_, height_, GL_RGB, GL_FLOAT, rows.data());
    Image image(width_, height_, 3);
    const std::size_t row = std::size_t(width_) * 3;
    for (int y = 0; y < height_; ++y)
        std::memcpy(image.pixel(0, height_ - 1 - y), rows.data() + std::size_t(y) * row, row * sizeof(float));
    return image;
}

}  // namespace ibl::detail
