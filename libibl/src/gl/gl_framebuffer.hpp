#pragma once
#include "gl_name.hpp"
#include "ibl/image.hpp"

namespace ibl::detail {

/// Throws ibl::Error naming `what` and the status when the bound draw framebuffer is incomplete.
void check_framebuffer(const char* what);

/// A renderbuffer of `format`, multisampled when samples > 1.
GLName renderbuffer(GLenum format, int width, int height, int samples);
/// A one-level 2D texture read with texelFetch (nearest, no mipmaps): a pass's target that a
/// later pass reads pixel by pixel.
GLName texel_texture(GLenum format, int width, int height);
/// Attaches `texture` (level 0) to `framebuffer` at `attachment`; leaves `framebuffer` bound for
/// drawing.
void attach_texture(GLuint framebuffer, GLenum attachment, GLuint texture);

/// Where the scene pass draws: RGBA32F colour and 32-bit float depth, multisampled when
/// samples > 1, and a single-sample RGBA32F texture the samples are resolved into. 32-bit floats
/// rather than halves because specular highlights of a sun can exceed 65504.
class HdrTarget {
public:
    HdrTarget(int width, int height, int samples);

    int width() const noexcept { return width_; }
    int height() const noexcept { return height_; }
    int samples() const noexcept { return samples_; }

    /// Binds the drawing framebuffer and sets the viewport to cover it.
    void bind() const;
    /// Resolves the samples (box filter over each pixel's samples, in linear radiance) into
    /// resolved_colour().
    void resolve() const;
    /// The resolved texture (after resolve()), GL's rows: the bottom row first.
    GLuint resolved_colour() const noexcept { return resolved_colour_.id(); }
    /// Reads the resolved texture back as RGB, row 0 at the top.
    Image read() const;

private:
    int width_, height_, samples_;
    GLName colour_, depth_, framebuffer_;
    GLName resolved_colour_, resolved_;
};

}  // namespace ibl::detail
