#pragma once
#include "gl/gl_name.hpp"

namespace ibl::detail {

/// The one-sample-a-pixel buffers between the renderer's passes: the G-buffer (depth, shading
/// normal and Blinn-Phong exponent, geometric normal, albedo, specular colour, emission) that
/// gbuffer.frag writes, and what lighting.frag computes from it once a pixel: the shaded
/// radiance, which every MSAA sample of the surface takes (lit_samples.frag), and the diffuse
/// irradiance and specular sum, for the samples of surfaces the G-buffer missed.
class ShadingBuffers {
public:
    /// Throws ibl::Error when the GPU has no memory for them or cannot draw into them.
    ShadingBuffers(int width, int height);

    int width() const noexcept { return width_; }
    int height() const noexcept { return height_; }

    /// Bind for drawing (with the viewport set to cover them).
    void bind_gbuffer() const;
    void bind_lighting() const;
    /// Copies the lit radiance (alpha 1 where the scene covers the pixel, 0 elsewhere) and the
    /// depth into the bound draw framebuffer, which must be single-sample, of their size, with
    /// RGBA32F colour and 32-bit float depth: a picture of one sample a pixel is the G-buffer's.
    void copy_lit_pixels() const;

    GLuint depth() const noexcept { return depth_.id(); }
    GLuint normal_shininess() const noexcept { return normal_shininess_.id(); }
    GLuint geometric_normal() const noexcept { return geometric_normal_.id(); }
    GLuint albedo() const noexcept { return albedo_.id(); }
    GLuint specular_colour() const noexcept { return specular_colour_.id(); }
    GLuint emission() const noexcept { return emission_.id(); }
    GLuint diffuse_light() const noexcept { return diffuse_light_.id(); }
    GLuint specular_light() const noexcept { return specular_light_.id(); }
    GLuint radiance() const noexcept { return radiance_.id(); }

private:
    int width_, height_;
    GLName depth_, normal_shininess_, geometric_normal_, albedo_, specular_colour_, emission_;
    GLName diffuse_light_, specular_light_, radiance_;
    GLName gbuffer_, lighting_;
};

}  // namespace ibl::detail
