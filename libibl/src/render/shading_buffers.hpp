#pragma once
#include "gl/gl_name.hpp"

namespace ibl::detail {

/// The one-sample-a-pixel buffers between the renderer's passes: the G-buffer (depth, shading
/// normal and Blinn-Phong exponent, geometric normal) that gbuffer.frag writes, and the lighting
/// (diffuse irradiance, specular sum) that lighting.frag computes from it once a pixel and the
/// material pass reads for every sample.
class ShadingBuffers {
public:
    /// Throws ibl::Error when the GPU has no memory for them or cannot draw into them.
    ShadingBuffers(int width, int height);

    int width() const noexcept { return width_; }
    int height() const noexcept { return height_; }

    /// Bind for drawing (with the viewport set to cover them).
    void bind_gbuffer() const;
    void bind_lighting() const;

    GLuint depth() const noexcept { return depth_.id(); }
    GLuint normal_shininess() const noexcept { return normal_shininess_.id(); }
    GLuint geometric_normal() const noexcept { return geometric_normal_.id(); }
    GLuint diffuse_light() const noexcept { return diffuse_light_.id(); }
    GLuint specular_light() const noexcept { return specular_light_.id(); }

private:
    int width_, height_;
    GLName depth_, normal_shininess_, geometric_normal_, diffuse_light_, specular_light_;
    GLName gbuffer_, lighting_;
};

}  // namespace ibl::detail
