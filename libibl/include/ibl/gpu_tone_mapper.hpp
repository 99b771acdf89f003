#pragma once
// Tone mapping on the GPU: the operators of ibl/tone_mapping.hpp as GLSL passes in the current
// OpenGL context. They follow the CPU's curves line for line and compute the same statistics
// (log average, maximum, percentiles) and the local operator's Gaussian scales on the GPU, so
// both give the same 8-bit picture within one code value (docs/tone-mapping.md gives the
// measured agreement).
#include <memory>

#include "ibl/export.hpp"
#include "ibl/image.hpp"
#include "ibl/tone_mapping.hpp"

namespace ibl {

/// Where GpuToneMapper::apply(texture, ...) draws.
struct ToneMapTarget {
    unsigned framebuffer = 0;  ///< Its colour buffer 0 receives the picture; 0: the default framebuffer.
    /// The lower-left corner of the picture in the framebuffer (a host's viewport origin).
    int x = 0, y = 0;
    /// The size it fills there; 0: the picture's own. A smaller picture is stretched over it,
    /// nearest texel, depths too (a host's quick frames while its camera moves).
    int width = 0, height = 0;
    /// A depth texture the size of the picture (GpuFrame::depth_texture): when set, its depths go
    /// into the framebuffer's depth buffer with the colours, so that what the host draws after
    /// (translucent objects, overlays) is hidden behind the rendered surfaces as behind its own.
    unsigned depth_texture = 0;
    /// Composites the picture over what the framebuffer holds by the texture's alpha, taken as
    /// coverage that multiplies the colour (a GpuFrame's), instead of replacing it: the host's
    /// own background shows where the picture has none, and antialiased edges blend into it.
    bool over = false;
};

/// The GPU tone mapping passes, compiled once for a context. Create, use and destroy it while
/// the context it was made in (or one sharing with it) is current. Calls leave the context's
/// state (bindings, viewport, program, enables) as they found it.
///
/// Errors and warnings are the CPU's (tone_map): options out of range, empty images and NaN or
/// infinite pixels throw ibl::Error with the same words; negative values are read as zero and
/// an image black everywhere gives black, each with the same warning.
class IBL_API GpuToneMapper {
public:
    /// Compiles the passes. Throws ibl::Error when no OpenGL 4.3 context (compute shaders) is
    /// current or a shader does not compile.
    GpuToneMapper();
    ~GpuToneMapper();
    GpuToneMapper(const GpuToneMapper&) = delete;
    GpuToneMapper& operator=(const GpuToneMapper&) = delete;

    /// tone_map on the GPU: uploads `hdr` (1, 2 (grey + alpha), 3 or 4 channels), tone maps it,
    /// reads the 3-channel display image back. Row 0 at the top, as in `hdr`.
    Image apply(const Image& hdr, const ToneMapOptions& options = {});

    /// Tone maps the corner (0, 0)-(width, height) of a 2D texture already on the GPU (a
    /// renderer's float HDR colour, RGBA32F or RGB(A)16F; alpha is ignored) into the rectangle at
    /// (target.x, target.y) of target.framebuffer, of the same size or target's, without a read-back. Writes
    /// display-encoded values with alpha 1; into an 8-bit (RGBA8) target they round as the CPU
    /// result written to PNG does. GL_FRAMEBUFFER_SRGB is off while it draws, so an sRGB target
    /// is not encoded twice. Error positions count rows as the texture stores them (GL: the
    /// bottom row is 0).
    void apply(unsigned texture, int width, int height, const ToneMapOptions& options, const ToneMapTarget& target = {});

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

}  // namespace ibl
