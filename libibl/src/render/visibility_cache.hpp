#pragma once
#include <glm/mat4x4.hpp>

#include "gl/gl_name.hpp"
#include "shading_buffers.hpp"

namespace ibl::detail {

/// Shadows kept across camera moves. A group's visibility at a surface point depends on the
/// scene and the lights only, so the lighting pass keeps every pixel's visibilities (8 bits a
/// group, at most `max_groups`) with the point they were computed at (world position, mesh id).
/// The next frame, if only the camera moved, reprojects each pixel's point into the last frame
/// and takes the visibilities kept nearest to it of the four texels around it where that frame
/// saw the same mesh, facing the same way, within a pixel and a half of it (the kept point
/// travels with them, so errors never add up over frames); those pixels are marked in a stencil
/// and lit without reading a shadow map, the others look their shadows up as in a first frame
/// (Nehab, Sander, Lawrence, Tatarchuk & Isidoro, "Accelerating Real-Time Shading with Reverse
/// Reprojection Caching", Graphics Hardware 2007, applied to visibility alone, which is
/// view-independent, rather than to the shaded colour).
///
/// A first frame has no last frame to take them from: it looks them up at half the resolution
/// (coarse_visibility.frag, into the coarse set) and reprojects those to its own pixels the same
/// way, with the same camera, so that only the pixels no coarse point is near (edges, thin parts)
/// read the shadow maps at full resolution.
///
/// Two sets of targets, the last frame's and this one's, swapped after each frame, and the
/// coarse set.
class VisibilityCache {
public:
    static constexpr int max_groups = 32;
    /// Past this many pixels (1920x1080) the 120 bytes a pixel of the three sets are not spent.
    static constexpr long long max_pixels = 1920LL * 1080LL;

    /// For the lighting targets of `buffers` (which must outlive it). Throws ibl::Error when the
    /// GPU has no memory for it or cannot draw into it.
    explicit VisibilityCache(const ShadingBuffers& buffers);

    /// Clears this frame's set and the stencil and binds them for the reprojection pass
    /// (reproject_visibility.frag's three outputs).
    void begin_frame() const;
    /// Clears the coarse set's points (mesh id 0) and binds it for coarse_visibility.frag's four
    /// outputs, with the viewport of its half resolution.
    void bind_coarse() const;
    /// Binds this frame's set again for a reprojection pass after bind_coarse.
    void bind_reprojecting() const;
    /// The lighting pass that looks shadows up and keeps them: the three lighting targets and
    /// this frame's set (lighting.frag with IBL_KEEP_VISIBILITY).
    void bind_keeping() const;
    /// The lighting pass that reads them (IBL_CACHED_VISIBILITY): the three lighting targets.
    void bind_reading() const;
    /// After the frame: this frame's set becomes the last frame's.
    void end_frame(const glm::mat4& world_to_clip);

    /// Whether the last frame's set holds a frame of the current scene and lights.
    bool has_previous() const noexcept { return has_previous_; }
    void invalidate() noexcept { has_previous_ = false; }
    const glm::mat4& previous_world_to_clip() const noexcept { return previous_world_to_clip_; }

    GLuint previous_low() const noexcept { return low_[1 - current_].id(); }
    GLuint previous_high() const noexcept { return high_[1 - current_].id(); }
    GLuint previous_surface() const noexcept { return surface_[1 - current_].id(); }
    GLuint previous_normal() const noexcept { return normal_[1 - current_].id(); }
    GLuint coarse_low() const noexcept { return coarse_low_.id(); }
    GLuint coarse_high() const noexcept { return coarse_high_.id(); }
    GLuint coarse_surface() const noexcept { return coarse_surface_.id(); }
    GLuint coarse_normal() const noexcept { return coarse_normal_.id(); }
    GLuint current_low() const noexcept { return low_[current_].id(); }
    GLuint current_high() const noexcept { return high_[current_].id(); }

private:
    int width_, height_;
    /// RGBA32UI groups 0-15 and 16-31; RGBA32F the point and its mesh id; RGBA8 its geometric
    /// normal n as n / 2 + 1/2.
    GLName low_[2], high_[2], surface_[2], normal_[2];
    GLName stencil_;
    GLName reprojecting_[2], keeping_[2], reading_;
    int coarse_width_, coarse_height_;
    GLName coarse_low_, coarse_high_, coarse_surface_, coarse_normal_, coarse_;
    int current_ = 0;
    bool has_previous_ = false;
    glm::mat4 previous_world_to_clip_{1.0f};
};

}  // namespace ibl::detail
