#pragma once
#include <memory>

#include "ibl/camera.hpp"
#include "ibl/export.hpp"
#include "ibl/image.hpp"
#include "ibl/light_rig.hpp"
#include "ibl/probe.hpp"
#include "ibl/scene.hpp"

namespace ibl {

/// The largest width or height the renderer accepts, even where the GPU allows more: a 16384²
/// RGBA32F target with 4 samples already needs 16 GiB. The GPU's own limit may be lower.
inline constexpr int max_render_size = 16384;

struct RenderOptions {
    int width = 1280;
    int height = 720;
    /// Shadow maps are drawn for the strongest this many light groups (by irradiance); -1 for all.
    int shadowed_lights = -1;
    int shadow_map_size = 2048;
    int msaa_samples = 4;          ///< 1 turns antialiasing off.
    bool background = false;       ///< Draw the probe behind the model (needs set_probe).
    /// Glossy reflections of the probe on specular materials (needs set_probe): the highlight is
    /// the probe along the reflected ray, prefiltered by the material's lobe and darkened as the
    /// point's diffuse light is shadowed, in place of the lights' highlights.
    bool reflections = false;
    /// Lights are shaded and shadowed in at most this many groups, so that the cost of a frame
    /// does not grow with the number of lights: a light that gives at least a group's share of
    /// the irradiance stays on its own (a sun), the rest are clustered by direction (regions of
    /// the probe), each cluster shaded as one light whose highlight is widened by its spread and
    /// whose shadow is as soft as its angular size, from one shadow map. 0: every light on its
    /// own, as the first paper shades them (the cost grows with the lights).
    int light_groups = 32;
};

/// What the renderer used for its last render, after fitting the request to the GPU: a front end
/// reports these, not the options it asked for.
struct RenderReport {
    int msaa_samples = 0;        ///< The framebuffer's samples: the request, or the GPU's maximum.
    int light_groups = 0;        ///< Groups the lights were shaded in (RenderOptions::light_groups).
    int shadowed_lights = 0;     ///< Lights in groups with a shadow map.
    int shadow_maps = 0;         ///< Shadow-map layers (a point group's cube takes six).
    int shadow_map_size = 0;     ///< Their side in texels: the request, or less to fit the memory budget.
    /// How often the shadow maps have been drawn since the renderer was made. They depend on the
    /// scene, the lights and the shadow options only: a render from a new camera draws none.
    int shadow_map_updates = 0;
    /// Pixels of the last frame whose shadows were looked up in the shadow maps. From the second
    /// frame with the same scene and lights on, most pixels take their shadows from the frame
    /// before instead, with at most 32 light groups and up to 1920x1080 (docs/renderer.md); only
    /// the newly seen ones and those the old frame saw too far off look them up. In a first
    /// frame: a quarter of the pixels the scene covers (one in four, the others take theirs; a
    /// sun's sharp shadow is looked up at every pixel besides) and the pixels near none of them;
    /// without the cache (more groups, a larger frame): every pixel; with no shadowed group: 0.
    int shadow_lookup_pixels = 0;
};

/// A frame render_on_gpu left on the GPU, in the renderer's own textures: valid until the next
/// render or until the renderer is destroyed, in the context it was rendered in.
struct GpuFrame {
    /// Linear HDR radiance, RGBA32F, MSAA resolved; GL's rows (the bottom row first). Alpha is
    /// the share of the pixel covered (surfaces, glass by its opacity, the background): 0 where
    /// nothing was drawn, fractions at antialiased edges, whose colour it multiplies.
    unsigned colour_texture = 0;
    /// The opaque surfaces' depth at each pixel centre, DEPTH_COMPONENT32F in [0, 1] of the
    /// camera's projection with the clip planes the render used (Camera::near_plane and
    /// far_plane where given); 1 where no surface is.
    unsigned depth_texture = 0;
    int width = 0, height = 0;
};

/// The GLSL Blinn-Phong renderer (first paper): material and texture first, the rig's ambient
/// (spherical-harmonic irradiance) once, then diffuse and energy-normalised Blinn-Phong specular
/// for every light group, each shadowed, into a float HDR framebuffer. Each pixel is lit and shaded
/// once (a G-buffer and a lighting pass) and its MSAA samples take its radiance; docs/renderer.md.
/// Draws with whatever OpenGL 4.x core context is
/// current when it is created and used (a HeadlessGLContext, a GLFW window, a VTK window).
class IBL_API Renderer {
public:
    /// Throws ibl::Error for sizes out of range or when no suitable GL context is current.
    explicit Renderer(const RenderOptions& options = {});
    ~Renderer();
    Renderer(const Renderer&) = delete;
    Renderer& operator=(const Renderer&) = delete;

    const RenderOptions& options() const noexcept;
    void set_options(const RenderOptions& options);

    /// Uploads a scene (meshes, textures with mipmaps). Replaces the previous one.
    void set_scene(const Scene& scene);
    void set_lights(const LightRig& rig);
    /// The probe for the background and reflections (optional).
    void set_probe(const Probe& probe);

    /// Renders the scene and returns linear HDR RGB, row 0 at the top. An MSAA count above the
    /// GPU's maximum is lowered to it with a warning.
    Image render(const Camera& camera);
    /// Renders as render() does and leaves the frame on the GPU instead of reading it back: for
    /// a host that draws it into its own framebuffer (GpuToneMapper::apply with a ToneMapTarget).
    GpuFrame render_on_gpu(const Camera& camera);

    /// What the last render used (all zero before the first).
    const RenderReport& report() const noexcept;

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

}  // namespace ibl
