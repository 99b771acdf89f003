#pragma once
#include <memory>

#include "ibl/camera.hpp"
#include "ibl/export.hpp"
#include "ibl/image.hpp"
#include "ibl/light_rig.hpp"
#include "ibl/probe.hpp"
#include "ibl/scene.hpp"

namespace ibl {

struct RenderOptions {
    int width = 1280;
    int height = 720;
    /// Shadow maps are drawn for the strongest this many lights (by irradiance); -1 for all.
    int shadowed_lights = 16;
    int shadow_map_size = 2048;
    int msaa_samples = 4;          ///< 1 turns antialiasing off.
    bool background = false;       ///< Draw the probe behind the model (needs set_probe).
    bool reflections = false;      ///< Glossy reflections of the probe on specular materials.
};

/// The GLSL Blinn-Phong renderer (first paper): material and texture first, the rig's ambient
/// (spherical-harmonic irradiance) once, then diffuse and energy-normalised Blinn-Phong specular
/// for every light, into a float HDR framebuffer. Draws with whatever OpenGL 4.x core context is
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

    /// Renders the scene and returns linear HDR RGB, row 0 at the top.
    Image render(const Camera& camera);

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

}  // namespace ibl
