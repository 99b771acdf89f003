#include "ibl/renderer.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include <epoxy/gl.h>
#include <glm/geometric.hpp>
#include <glm/gtc/type_ptr.hpp>
#include <glm/mat3x3.hpp>

#include "gl/gl_framebuffer.hpp"
#include "gl/gl_mesh.hpp"
#include "gl/gl_name.hpp"
#include "gl/gl_program.hpp"
#include "gl/gl_state_guard.hpp"
#include "gl/gl_texture.hpp"
#include "ibl/error.hpp"
#include "ibl/log.hpp"
#include "glossy_environment.hpp"
#include "shader_variants.hpp"
#include "shading_buffers.hpp"
#include "visibility_cache.hpp"
#include "shadow_plan.hpp"

namespace ibl {
namespace {

using detail::GLName;

// Shadow maps may use at most this much memory; beyond it their size is halved.
constexpr double shadow_budget_bytes = 1024.0 * 1024.0 * 1024.0;

// Light groups narrower than this (radians) cast shadows a first frame looks up at every pixel:
// their penumbra may be narrower than the coarse points' spacing (a sun's 0.27°; the sky's
// clusters span 5° and more).
constexpr double sharp_radius = 2.0 * 3.14159265358979 / 180.0;

// Texture units, one per sampler: GL refuses to draw when samplers of different types share one.
constexpr GLint unit_diffuse = 0, unit_specular = 1, unit_bump = 2, unit_normal = 3, unit_shadows = 4, unit_environment = 5,
                unit_shadow_depths = 6, unit_scene_depth = 7, unit_normal_shininess = 8, unit_geometric_normal = 9,
                unit_diffuse_light = 10, unit_specular_light = 11, unit_glossy = 12, unit_albedo = 13,
                unit_specular_colour = 14, unit_emission = 15, unit_radiance = 16, unit_kept_low = 17,
                unit_kept_high = 18, unit_kept_surface = 19, unit_kept_normal = 20;

// Uniform-block bindings and sizes, as blinn_phong_lights.glsl declares them.
constexpr GLuint binding_lights = 0, binding_shadow_views = 1;
constexpr int max_light_groups = 256, max_shadow_views = 256;

/// blinn_phong_lights.glsl's Light (std140): one light group.
struct GpuLight {
    glm::vec4 position;
    glm::vec4 specular;
    glm::vec4 diffuse;
    glm::vec4 shape;
    glm::ivec4 shadow;
};

/// A group as blinn_phong_lights.glsl reads it. Its shadow is filtered by visibility() there: a
/// single light (tan α = 0) with 3x3 taps, a cluster with a blocker search of five gathers and
/// 16 filter taps.
GpuLight gpu_light(const detail::LightGroup& g, int first_layer, int layers) {
    GpuLight light;
    light.position = g.directional ? glm::vec4(glm::vec3(g.direction), 0.0f) : glm::vec4(glm::vec3(g.position), 1.0f);
    light.specular = glm::vec4(glm::vec3(g.specular_intensity), 0.0f);
    light.diffuse = glm::vec4(glm::vec3(g.diffuse_intensity), 0.0f);
    light.shape = glm::vec4(float(std::sin(g.angular_radius)), float(std::tan(std::min(g.angular_radius, 1.4))),
                            float(g.angle_variance / 8.0), 0.0f);
    const bool cluster = light.shape.y > 0.0f;
    light.shadow = first_layer < 0 ? glm::ivec4(-1, 0, 0, 0)
                 : cluster         ? glm::ivec4(first_layer, layers, 16, 5)
                                   : glm::ivec4(first_layer, layers, 9, 0);
    return light;
}

GLint gl_integer(GLenum name) {
    GLint value = 0;
    glGetIntegerv(name, &value);
    return value;
}

void check_context() {
    // With no context current, glGetString returns null (GLVND's no-op dispatch).
    if (glGetString(GL_VERSION) == nullptr)
        throw Error("Renderer: no OpenGL context is current (create one with HeadlessGLContext::create())");
    const GLint major = gl_integer(GL_MAJOR_VERSION), minor = gl_integer(GL_MINOR_VERSION);
    if (major < 4 || (major == 4 && minor < 3))
        throw Error("Renderer: needs OpenGL 4.3; the current context is " +
                    std::string(reinterpret_cast<const char*>(glGetString(GL_VERSION))));
    const GLint block = gl_integer(GL_MAX_UNIFORM_BLOCK_SIZE);
    const GLint needed = GLint(std::max(max_light_groups * sizeof(GpuLight), max_shadow_views * sizeof(detail::ShadowView)));
    if (block < needed)
        throw Error("Renderer: needs uniform blocks of " + std::to_string(needed) + " bytes; this GPU allows " +
                    std::to_string(block));
}

void check_options(const RenderOptions& o) {
    const int limit = std::min({max_render_size, gl_integer(GL_MAX_RENDERBUFFER_SIZE), gl_integer(GL_MAX_TEXTURE_SIZE)});
    if (o.width < 1 || o.height < 1 || o.width > limit || o.height > limit)
        throw Error("render size " + std::to_string(o.width) + "x" + std::to_string(o.height) +
                    " is out of range: width and height must be 1 to " + std::to_string(limit));
    if (o.msaa_samples < 1) throw Error("msaa_samples must be at least 1 (1 turns antialiasing off), not " + std::to_string(o.msaa_samples));
    if (o.shadowed_lights < -1) throw Error("shadowed_lights must be -1 (all), 0 (none) or a count, not " + std::to_string(o.shadowed_lights));
    if (o.light_groups < 0 || o.light_groups > max_light_groups)
        throw Error("light_groups must be 0 (every light on its own) or a count up to " + std::to_string(max_light_groups) +
                    ", not " + std::to_string(o.light_groups));
    if (o.shadow_map_size < 16 || o.shadow_map_size > limit)
        throw Error("shadow_map_size " + std::to_string(o.shadow_map_size) + " is out of range: it must be 16 to " + std::to_string(limit));
}

double bounding_radius(const Bounds& b) { return std::max(glm::length(b.max - b.min) * 0.5, 1e-6); }

/// Clip planes: the camera's own, or fitted to the bounding sphere (a little larger), the near
/// plane kept within a factor of 10⁴ of the far one so depth precision holds when the camera is
/// inside the model.
std::pair<double, double> clip_planes(const Camera& camera, const Bounds& bounds) {
    if (camera.near_plane > 0.0 && camera.far_plane > 0.0) return {camera.near_plane, camera.far_plane};
    const double r = bounding_radius(bounds) * 1.01;
    const double d = glm::length(camera.position - bounds.center());
    const double far_plane = d + r;
    return {std::max(d - r, far_plane * 1e-4), far_plane};
}

/// Where shading looks from: the camera's position (w 1), or for an orthographic view the
/// direction towards the camera (w 0), the same for every point (the shaders' `viewer`).
glm::vec4 viewer_of(const Camera& camera) {
    if (camera.orthographic_height > 0.0) return glm::vec4(glm::normalize(glm::vec3(camera.position - camera.target)), 0.0f);
    return glm::vec4(glm::vec3(camera.position), 1.0f);
}

void bind_texture(GLint unit, GLenum target, GLuint texture) {
    glActiveTexture(GLenum(GL_TEXTURE0 + unit));
    glBindTexture(target, texture);
}

/// Points the program's sampler `name` at `unit` and binds `texture` there.
void bind_sampler(const detail::GLProgram& program, const char* name, GLint unit, GLuint texture,
                  GLenum target = GL_TEXTURE_2D) {
    glUniform1i(program.uniform(name), unit);
    bind_texture(unit, target, texture);
}

/// Reads a depth texture's stored depths, where the texture itself compares (the blocker search
/// of soft shadows reads the shadow maps both ways).
GLName make_depth_sampler() {
    GLName sampler = detail::make_sampler();
    glSamplerParameteri(sampler.id(), GL_TEXTURE_COMPARE_MODE, GL_NONE);
    glSamplerParameteri(sampler.id(), GL_TEXTURE_MIN_FILTER, GL_NEAREST);
    glSamplerParameteri(sampler.id(), GL_TEXTURE_MAG_FILTER, GL_NEAREST);
    glSamplerParameteri(sampler.id(), GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
    glSamplerParameteri(sampler.id(), GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
    return sampler;
}

// The scene passes' variants by the maps a material has (material.glsl), bit k for flag k.
const std::vector<std::string> material_flags = {"IBL_DIFFUSE_MAP", "IBL_SPECULAR_MAP", "IBL_BUMP_MAP", "IBL_NORMAL_MAP"};

unsigned material_variant(const Material& m, std::size_t texture_count) {
    const auto present = [&](int index) { return index >= 0 && std::size_t(index) < texture_count; };
    return (present(m.diffuse_texture) ? 1u : 0u) | (present(m.specular_texture) ? 2u : 0u) |
           (present(m.bump_texture) ? 4u : 0u) | (present(m.normal_texture) ? 8u : 0u);
}

// The lighting pass's variants (lighting.frag).
constexpr unsigned lighting_keeping = 1, lighting_from_kept = 2, lighting_reflections = 4;

}  // namespace

struct Renderer::Impl {
    RenderOptions options;
    // The passes of a frame, in order (docs/renderer.md): shadow maps when the lights change,
    // G-buffer and lighting once a pixel, then every sample: the lit pixels' radiance, the
    // background, and transparent meshes last.
    detail::GLProgram depth{"render/shadow_depth.vert", "render/shadow_depth.frag"};
    detail::ShaderVariants gbuffer{"render/blinn_phong.vert", "render/gbuffer.frag", material_flags};
    // Bits: lighting_keeping, lighting_from_kept (the shadow cache) and lighting_reflections.
    detail::ShaderVariants lighting{"render/fullscreen.vert", "render/lighting.frag",
                                    {"IBL_KEEP_VISIBILITY", "IBL_CACHED_VISIBILITY", "IBL_REFLECTIONS"}};
    // With the shadow cache (visibility_cache.hpp): the pixels the last frame's shadows cannot be
    // reused for look them up and keep them; the rest read them.
    detail::GLProgram uncovered_pixels{"render/fullscreen.vert", "render/uncovered_pixels.frag"};
    detail::GLProgram reproject_visibility{"render/fullscreen.vert", "render/reproject_visibility.frag"};
    detail::GLProgram coarse_visibility{"render/fullscreen.vert", "render/coarse_visibility.frag"};
    detail::ShaderVariants lit_samples{"render/blinn_phong.vert", "render/lit_samples.frag"};
    detail::GLProgram background{"render/fullscreen.vert", "render/background.frag"};
    detail::ShaderVariants transparent_shading{"render/blinn_phong.vert", "render/transparent.frag", material_flags};
    GLName empty_vertex_array = detail::make_vertex_array();  // the full-screen triangle has no attributes

    // The scene. Meshes whose material has an opacity below 1 are drawn last, blended over the
    // rest, and cast no shadow; `opaque` and `transparent` index `meshes`.
    std::vector<detail::GLMesh> meshes;
    std::vector<std::size_t> opaque, transparent;
    std::vector<glm::vec3> centres;  // of each mesh's bounds, to sort the transparent ones
    std::vector<Material> materials;
    std::vector<GLName> textures;
    // For each texture a material uses as its bump map, its height's gradient (empty for others).
    std::vector<GLName> bump_gradients;
    std::optional<Bounds> bounds;

    // The lights.
    LightRig rig;
    int light_count = 0;     // light groups in light_buffer
    int shadowed_count = 0;  // of them, those with shadow maps, which come first
    int sharp_count = 0;     // of those, the ones narrower than sharp_radius, first again
    GLName light_buffer = detail::make_buffer();
    GLName shadow_view_buffer = detail::make_buffer();

    // Light buffer and shadow maps depend on scene, lights and options, not on the camera: kept
    // until one of those changes.
    bool lights_dirty = true;
    GLName shadow_maps;
    GLName shadow_framebuffer;
    GLName depth_sampler = make_depth_sampler();
    int shadow_layers = 0;
    int shadow_size = 0;
    GLenum shadow_format = 0;

    GLName environment;
    glm::mat3 world_to_probe{1.0f};
    // The probe prefiltered for glossy reflections, made on the first render that needs it.
    std::optional<Probe> probe;
    GLName glossy;

    std::optional<detail::HdrTarget> target;
    std::optional<detail::ShadingBuffers> buffers;
    std::optional<detail::VisibilityCache> visibility;  // for buffers, made with them when it fits
    GLName samples_query = detail::make_query();
    GLName coarse_query = detail::make_query();  // a first frame's coarse points
    RenderReport report;

    /// Groups and uploads the lights and draws the shadow maps of the strongest groups.
    void update_lights();
    /// Draws the meshes `which` (indices into `meshes`), in that order, with the variant of
    /// `programs` each material needs, their material's uniforms and textures set per mesh;
    /// `prepare` sets the pass's own uniforms on each variant as it comes into use.
    void draw_meshes(const detail::ShaderVariants& programs, const glm::mat4& world_to_clip,
                     const std::vector<std::size_t>& which,
                     const std::function<void(const detail::GLProgram&)>& prepare = {}) const;
    /// Binds what blinn_phong_lights.glsl reads: light groups, shadow views and maps (the depth
    /// sampler on its unit stays bound until render() ends).
    void bind_lights(const detail::GLProgram& program) const;
    /// Sets what ambient.glsl reads: the rig's residual ambient.
    void set_ambient(const detail::GLProgram& program) const;
    /// Sets what glossy.glsl reads with reflections on: the prefiltered probe.
    void bind_glossy(const detail::GLProgram& program) const;
    /// The opaque meshes' depth alone, then `shade` with the depth test GL_EQUAL: a fragment is
    /// shaded only where its surface is the one seen, and a CPU driver skips the hidden ones only
    /// where the depth is already there.
    void draw_depth_then(const glm::mat4& world_to_clip, const std::function<void()>& shade) const;
    void draw_transparent(const Camera& camera, const glm::mat4& world_to_clip) const;
    /// The lighting pass's variant for `cache` (0, lighting_keeping or lighting_from_kept) and the
    /// options' reflections.
    const detail::GLProgram& lighting_program(unsigned cache) const {
        return lighting.program(cache | (options.reflections ? lighting_reflections : 0u));
    }
    void draw_lighting(const detail::GLProgram& program, const Camera& camera, const glm::mat4& world_to_clip) const;
    /// The shadow cache's reprojection pass: stencil 1 where a pixel takes the visibilities of
    /// `from` (the last frame's set, or this frame's `coarse` one), seen through
    /// `from_world_to_clip`.
    void reproject(const Camera& camera, const glm::mat4& world_to_clip, const glm::mat4& from_world_to_clip,
                   const std::array<GLuint, 4>& from, bool coarse) const;
    /// The lighting pass, with the shadow cache where it is kept; sets report.shadow_lookup_pixels.
    void light_pixels(const Camera& camera, const glm::mat4& world_to_clip);
    void draw_background(const glm::mat4& world_to_clip) const;
};

void Renderer::Impl::update_lights() {
    const int max_layers = std::min(gl_integer(GL_MAX_ARRAY_TEXTURE_LAYERS), max_shadow_views);
    int group_limit = options.light_groups;
    if (group_limit == 0 && rig.lights.size() > std::size_t(max_light_groups)) {
        warn("shading the " + std::to_string(rig.lights.size()) + " lights in " + std::to_string(max_light_groups) +
             " groups: one light a group (light_groups 0) holds at most " + std::to_string(max_light_groups) + " lights");
        group_limit = max_light_groups;
    }
    const std::vector<detail::LightGroup> groups = detail::group_lights(rig, *bounds, group_limit);
    int count = options.shadowed_lights;
    int size = options.shadow_map_size;
    detail::ShadowPlan plan = detail::plan_shadows(groups, *bounds, count, size);
    while (int(plan.views.size()) > max_layers) {
        count = std::max(0, std::min(count < 0 ? int(groups.size()) : count, int(groups.size())) - 1);
        plan = detail::plan_shadows(groups, *bounds, count, size);
    }
    if (count != options.shadowed_lights)
        warn("shadow maps for only the " + std::to_string(count) + " strongest light groups: the GPU holds at most " +
             std::to_string(max_layers) + " shadow-map layers");
    // Depths in 16 bits where every view is orthographic (directional groups): linear in the
    // distance from the light, their step is 1/65536 of a view's depth range, far finer than a
    // texel across it (1/2048 of about the same span), and a first frame clears, draws and reads
    // half the bytes of 32-bit floats (the demo's 32 maps: 0.65 -> 0.45 s). A perspective view's
    // depth (a point group's cube) crowds its precision near the light: floats.
    const bool orthographic = std::all_of(plan.views.begin(), plan.views.end(),
                                          [](const detail::ShadowView& v) { return v.depth.w == 0.0f; });
    const GLenum depth_format = orthographic ? GL_DEPTH_COMPONENT16 : GL_DEPTH_COMPONENT32F;
    const double texel_bytes = orthographic ? 2.0 : 4.0;
    const double layers = double(plan.views.size());
    while (size > 256 && layers * double(size) * double(size) * texel_bytes > shadow_budget_bytes) size /= 2;
    if (size != options.shadow_map_size) {
        warn("shadow maps reduced to " + std::to_string(size) + "x" + std::to_string(size) + " so " +
             std::to_string(plan.views.size()) + " of them fit in 1 GiB");
        plan = detail::plan_shadows(groups, *bounds, count, size);
    }

    if (groups.size() > std::size_t(max_light_groups))  // group_lights keeps to group_limit; the shader's array is this big
        throw Error("Renderer: " + std::to_string(groups.size()) + " light groups, more than the " +
                    std::to_string(max_light_groups) + " the shader holds");
    // Shadowed groups first: the shader loops over them, then over the others
    // (blinn_phong_lights.glsl's shadowed_count); and of them the sharp ones first, which a
    // first frame looks up at every pixel rather than at its coarse points (sharp_count).
    std::vector<GpuLight> gpu_lights;
    gpu_lights.reserve(max_light_groups);
    enum Kind { sharp, soft, unshadowed };
    const auto kind = [&](std::size_t i) {
        return plan.first_layer[i] < 0 ? unshadowed : groups[i].angular_radius < sharp_radius ? sharp : soft;
    };
    for (Kind k : {sharp, soft, unshadowed}) {
        for (std::size_t i = 0; i < groups.size(); ++i)
            if (kind(i) == k) gpu_lights.push_back(gpu_light(groups[i], plan.first_layer[i], plan.layer_count[i]));
        if (k == sharp) sharp_count = int(gpu_lights.size());
        if (k == soft) shadowed_count = int(gpu_lights.size());
    }
    light_count = int(groups.size());
    gpu_lights.resize(max_light_groups);
    glBindBuffer(GL_UNIFORM_BUFFER, light_buffer.id());
    glBufferData(GL_UNIFORM_BUFFER, GLsizeiptr(gpu_lights.size() * sizeof(GpuLight)), gpu_lights.data(), GL_STATIC_DRAW);
    glBindBuffer(GL_UNIFORM_BUFFER, 0);
    std::vector<detail::ShadowView> views = plan.views;
    views.resize(max_shadow_views);
    glBindBuffer(GL_UNIFORM_BUFFER, shadow_view_buffer.id());
    glBufferData(GL_UNIFORM_BUFFER, GLsizeiptr(views.size() * sizeof(detail::ShadowView)), views.data(), GL_STATIC_DRAW);
    glBindBuffer(GL_UNIFORM_BUFFER, 0);

    report.light_groups = int(groups.size());
    report.shadowed_lights = 0;
    for (std::size_t i = 0; i < groups.size(); ++i)
        if (plan.first_layer[i] >= 0) report.shadowed_lights += int(groups[i].members.size());
    report.shadow_maps = int(plan.views.size());
    report.shadow_map_size = plan.views.empty() ? 0 : size;
    if (plan.views.empty()) {
        shadow_maps.reset();
        shadow_framebuffer.reset();
        shadow_layers = 0;
        return;
    }
    if (shadow_layers != int(plan.views.size()) || shadow_size != size || shadow_format != depth_format) {
        shadow_maps = detail::make_texture();
        glBindTexture(GL_TEXTURE_2D_ARRAY, shadow_maps.id());
        glTexImage3D(GL_TEXTURE_2D_ARRAY, 0, GLint(depth_format), size, size, GLsizei(plan.views.size()), 0,
                     GL_DEPTH_COMPONENT, GL_FLOAT, nullptr);
        // Hardware comparison with bilinear filtering: each tap is already a 2x2 PCF.
        glTexParameteri(GL_TEXTURE_2D_ARRAY, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
        glTexParameteri(GL_TEXTURE_2D_ARRAY, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
        glTexParameteri(GL_TEXTURE_2D_ARRAY, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
        glTexParameteri(GL_TEXTURE_2D_ARRAY, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
        glTexParameteri(GL_TEXTURE_2D_ARRAY, GL_TEXTURE_COMPARE_MODE, GL_COMPARE_REF_TO_TEXTURE);
        glTexParameteri(GL_TEXTURE_2D_ARRAY, GL_TEXTURE_COMPARE_FUNC, GL_LEQUAL);
        glBindTexture(GL_TEXTURE_2D_ARRAY, 0);
        shadow_framebuffer = detail::make_framebuffer();
        shadow_layers = int(plan.views.size());
        shadow_size = size;
        shadow_format = depth_format;
    }

    glBindFramebuffer(GL_DRAW_FRAMEBUFFER, shadow_framebuffer.id());
    glDrawBuffer(GL_NONE);
    glViewport(0, 0, size, size);
    glEnable(GL_DEPTH_TEST);
    glDepthFunc(GL_LESS);
    glDepthMask(GL_TRUE);
    // A few units of depth resolution of bias, and no slope-scaled bias: that grows as the
    // cotangent of the angle a surface is seen at, and pushed a floor seen at a grazing angle
    // back under the walls and columns standing on it, so light from below the horizon passed
    // under it onto their feet (the demo's west arcade against Mitsuba 3's direct lighting:
    // relMSE 0.69 with a factor of 2, 0.32 with 0.5, 0.27 with none; the bright line at its outer
    // wall's foot 0.075 -> 0.032 for the cluster that makes it). A lit surface does
    // not shadow itself without it: blinn_phong_lights.glsl moves the receiver along its normal
    // by (0.5 + 2 sin θ) texels, δ / cos θ of depth from its own surface, more than the surface's
    // depth changes across the texel it is read from, and filters against its plane.
    glEnable(GL_POLYGON_OFFSET_FILL);
    glPolygonOffset(0.0f, 4.0f);
    glUseProgram(depth.id());
    const GLint world_to_clip = depth.uniform("world_to_clip");
    for (std::size_t layer = 0; layer < plan.views.size(); ++layer) {
        glFramebufferTextureLayer(GL_DRAW_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, shadow_maps.id(), 0, GLint(layer));
        if (layer == 0) detail::check_framebuffer("shadow map");
        glClear(GL_DEPTH_BUFFER_BIT);
        glUniformMatrix4fv(world_to_clip, 1, GL_FALSE, glm::value_ptr(plan.views[layer].world_to_clip));
        for (std::size_t i : opaque) meshes[i].draw();
    }
    glDisable(GL_POLYGON_OFFSET_FILL);
    ++report.shadow_map_updates;
}

void Renderer::Impl::draw_meshes(const detail::ShaderVariants& programs, const glm::mat4& world_to_clip,
                                 const std::vector<std::size_t>& which,
                                 const std::function<void(const detail::GLProgram&)>& prepare) const {
    const detail::GLProgram* p = nullptr;
    GLint u_uv = -1, u_diffuse = -1, u_specular = -1, u_shininess = -1, u_emission = -1, u_bump_scale = -1, u_opacity = -1,
          u_mesh_id = -1;
    const auto use = [&](const detail::GLProgram& program) {
        p = &program;
        glUseProgram(p->id());
        if (prepare) prepare(*p);
        glUniformMatrix4fv(p->uniform("world_to_clip"), 1, GL_FALSE, glm::value_ptr(world_to_clip));
        glUniform1i(p->uniform("diffuse_map"), unit_diffuse);
        glUniform1i(p->uniform("specular_map"), unit_specular);
        glUniform1i(p->uniform("bump_map"), unit_bump);
        glUniform1i(p->uniform("normal_map"), unit_normal);
        u_uv = p->uniform("uv_transform"), u_diffuse = p->uniform("diffuse_colour"), u_specular = p->uniform("specular_colour"),
        u_shininess = p->uniform("shininess"), u_emission = p->uniform("emission"), u_bump_scale = p->uniform("bump_scale"),
        u_opacity = p->uniform("opacity"), u_mesh_id = p->uniform("mesh_id");
    };
    const auto texture = [&](GLint unit, int index, const std::vector<GLName>& from) {
        const bool present = index >= 0 && std::size_t(index) < from.size();
        bind_texture(unit, GL_TEXTURE_2D, present ? from[std::size_t(index)].id() : 0);
    };
    for (std::size_t i : which) {
        const detail::GLMesh& mesh = meshes[i];
        const Material& m = materials[std::size_t(mesh.material)];
        const detail::GLProgram& program = programs.program(material_variant(m, textures.size()));
        if (&program != p) use(program);
        glUniformMatrix3fv(u_uv, 1, GL_FALSE, glm::value_ptr(m.uv_transform));
        glUniform3fv(u_diffuse, 1, glm::value_ptr(m.diffuse));
        glUniform3fv(u_specular, 1, glm::value_ptr(m.specular));
        glUniform1f(u_shininess, m.shininess);
        glUniform3fv(u_emission, 1, glm::value_ptr(m.emission));
        glUniform1f(u_bump_scale, m.bump_scale);
        texture(unit_diffuse, m.diffuse_texture, textures);
        texture(unit_specular, m.specular_texture, textures);
        texture(unit_bump, m.bump_texture, bump_gradients);
        texture(unit_normal, m.normal_texture, textures);
        glUniform1f(u_opacity, m.opacity);
        glUniform1i(u_mesh_id, int(i) + 1);
        mesh.draw();
    }
}

void Renderer::Impl::bind_lights(const detail::GLProgram& p) const {
    glUniform1i(p.uniform("light_count"), light_count);
    glUniform1i(p.uniform("shadowed_count"), shadowed_count);
    glBindBufferBase(GL_UNIFORM_BUFFER, binding_lights, light_buffer.id());
    glBindBufferBase(GL_UNIFORM_BUFFER, binding_shadow_views, shadow_view_buffer.id());
    bind_sampler(p, "shadow_maps", unit_shadows, shadow_maps.id(), GL_TEXTURE_2D_ARRAY);
    bind_sampler(p, "shadow_depths", unit_shadow_depths, shadow_maps.id(), GL_TEXTURE_2D_ARRAY);
    glBindSampler(GLuint(unit_shadow_depths), depth_sampler.id());
}

void Renderer::Impl::bind_glossy(const detail::GLProgram& p) const {
    if (!options.reflections) return;
    glUniformMatrix3fv(p.uniform("world_to_probe"), 1, GL_FALSE, glm::value_ptr(world_to_probe));
    bind_sampler(p, "glossy_environment", unit_glossy, glossy.id());
}

void Renderer::Impl::set_ambient(const detail::GLProgram& p) const {
    std::array<glm::vec3, 9> sh;
    for (int k = 0; k < 9; ++k) sh[k] = glm::vec3(rig.ambient.coefficients[k]);
    glUniform3fv(p.uniform("ambient_sh"), 9, glm::value_ptr(sh[0]));
}

void Renderer::Impl::draw_depth_then(const glm::mat4& world_to_clip, const std::function<void()>& shade) const {
    glUseProgram(depth.id());
    glUniformMatrix4fv(depth.uniform("world_to_clip"), 1, GL_FALSE, glm::value_ptr(world_to_clip));
    glColorMask(GL_FALSE, GL_FALSE, GL_FALSE, GL_FALSE);
    for (std::size_t i : opaque) meshes[i].draw();
    glColorMask(GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE);
    glDepthFunc(GL_EQUAL);
    glDepthMask(GL_FALSE);
    shade();
    glDepthMask(GL_TRUE);
    glDepthFunc(GL_LESS);
}

void Renderer::Impl::draw_transparent(const Camera& camera, const glm::mat4& world_to_clip) const {
    if (transparent.empty()) return;
    // Back to front by their centres, blended over what is behind; they test the opaque depth but
    // write none, so one glass pane never hides another.
    std::vector<std::size_t> order = transparent;
    // Farthest first along the view, which serves perspective and orthographic views alike.
    const glm::vec3 eye(camera.position), forward = glm::normalize(glm::vec3(camera.target - camera.position));
    std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
        return glm::dot(centres[a] - eye, forward) > glm::dot(centres[b] - eye, forward);
    });
    glEnable(GL_BLEND);
    // Alpha composites "over" too: glass in front of nothing covers its opacity's share.
    glBlendFuncSeparate(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA, GL_ONE, GL_ONE_MINUS_SRC_ALPHA);
    glDepthFunc(GL_LESS);
    glDepthMask(GL_FALSE);
    draw_meshes(transparent_shading, world_to_clip, order, [&](const detail::GLProgram& p) {
        glUniform4fv(p.uniform("viewer"), 1, glm::value_ptr(viewer_of(camera)));
        set_ambient(p);
        bind_lights(p);
    });
    glDepthMask(GL_TRUE);
    glDisable(GL_BLEND);
}

void Renderer::Impl::draw_lighting(const detail::GLProgram& p, const Camera& camera, const glm::mat4& world_to_clip) const {
    glUseProgram(p.id());
    glUniformMatrix4fv(p.uniform("clip_to_world"), 1, GL_FALSE, glm::value_ptr(glm::inverse(world_to_clip)));
    glUniform4fv(p.uniform("viewer"), 1, glm::value_ptr(viewer_of(camera)));
    bind_lights(p);
    bind_sampler(p, "scene_depth", unit_scene_depth, buffers->depth());
    bind_sampler(p, "normal_shininess", unit_normal_shininess, buffers->normal_shininess());
    bind_sampler(p, "geometric_normal", unit_geometric_normal, buffers->geometric_normal());
    bind_sampler(p, "albedo_colour", unit_albedo, buffers->albedo());
    bind_sampler(p, "specular_colour", unit_specular_colour, buffers->specular_colour());
    bind_sampler(p, "emitted", unit_emission, buffers->emission());
    set_ambient(p);
    bind_glossy(p);
    glDisable(GL_DEPTH_TEST);
    glBindVertexArray(empty_vertex_array.id());
    glDrawArrays(GL_TRIANGLES, 0, 3);
    glEnable(GL_DEPTH_TEST);
}

void Renderer::Impl::reproject(const Camera& camera, const glm::mat4& world_to_clip, const glm::mat4& from_world_to_clip,
                               const std::array<GLuint, 4>& from, bool coarse) const {
    const detail::GLProgram& p = reproject_visibility;
    glUseProgram(p.id());
    glUniformMatrix4fv(p.uniform("clip_to_world"), 1, GL_FALSE, glm::value_ptr(glm::inverse(world_to_clip)));
    glUniformMatrix4fv(p.uniform("previous_world_to_clip"), 1, GL_FALSE, glm::value_ptr(from_world_to_clip));
    glUniform4fv(p.uniform("viewer"), 1, glm::value_ptr(viewer_of(camera)));
    const double pixel = camera.orthographic_height > 0.0 ? camera.orthographic_height
                                                          : 2.0 * std::tan(glm::radians(camera.vertical_fov_degrees) / 2.0);
    glUniform1f(p.uniform("pixel_angle"), float(pixel / double(options.height)));
    // Shadows from a point within a pixel and a half: an edge moves by less than the sun's 3x3
    // filter spans on the screen at the demo's scale, and a coarse point is at most √2 pixels
    // from the pixels that take its shadows. With 0.75, points drifted out of reach one by one,
    // and the few scattered pixels left to look up (12 % of a 5° orbit's frame) made most of
    // llvmpipe's pixel blocks run the whole lookup: frames cost twice as much, for a picture
    // 0.45 % instead of 0.59 % (mean) from a fresh frame's.
    glUniform1f(p.uniform("reach"), 1.5f);
    glUniform1i(p.uniform("coarse"), coarse);
    bind_lights(p);
    glUniform1i(p.uniform("sharp_count"), coarse ? sharp_count : 0);
    bind_sampler(p, "scene_depth", unit_scene_depth, buffers->depth());
    bind_sampler(p, "emitted", unit_emission, buffers->emission());
    bind_sampler(p, "geometric_normal", unit_geometric_normal, buffers->geometric_normal());
    bind_sampler(p, "previous_low", unit_kept_low, from[0]);
    bind_sampler(p, "previous_high", unit_kept_high, from[1]);
    bind_sampler(p, "previous_surface", unit_kept_surface, from[2]);
    bind_sampler(p, "previous_normal", unit_kept_normal, from[3]);
    glStencilFunc(GL_ALWAYS, 1, 0xFF);
    glStencilOp(GL_KEEP, GL_KEEP, GL_REPLACE);
    glDisable(GL_DEPTH_TEST);
    glBindVertexArray(empty_vertex_array.id());
    glDrawArrays(GL_TRIANGLES, 0, 3);
    glEnable(GL_DEPTH_TEST);
}

void Renderer::Impl::light_pixels(const Camera& camera, const glm::mat4& world_to_clip) {
    buffers->bind_lighting();
    glClear(GL_COLOR_BUFFER_BIT);
    // Every frame keeps its shadows, the first of new lights too: a render job's only frame
    // pays nothing for it (the stencil leaves out the pixels the scene does not cover), and an
    // orbit's second frame reprojects them.
    // Without shadow maps there is nothing to keep (the reprojection alone cost a fifth of a
    // plain frame: docs/renderer.md, "Limits").
    if (shadowed_count == 0 || !visibility || shadowed_count > detail::VisibilityCache::max_groups) {
        draw_lighting(lighting_program(0), camera, world_to_clip);
        report.shadow_lookup_pixels = shadowed_count == 0 ? 0 : options.width * options.height;
        return;
    }
    detail::VisibilityCache& cache = *visibility;
    cache.begin_frame();
    const bool coarse = !cache.has_previous();
    glEnable(GL_STENCIL_TEST);
    glStencilMask(0xFF);
    glDisable(GL_DEPTH_TEST);
    glBindVertexArray(empty_vertex_array.id());
    // Stencil: 2 where the scene covers nothing, 1 where the last frame's (or the coarse points')
    // shadows are taken, 0 where they are looked up.
    glUseProgram(uncovered_pixels.id());
    bind_sampler(uncovered_pixels, "scene_depth", unit_scene_depth, buffers->depth());
    glStencilFunc(GL_ALWAYS, 2, 0xFF);
    glStencilOp(GL_KEEP, GL_KEEP, GL_REPLACE);
    glColorMask(GL_FALSE, GL_FALSE, GL_FALSE, GL_FALSE);
    glDrawArrays(GL_TRIANGLES, 0, 3);
    glColorMask(GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE);
    glEnable(GL_DEPTH_TEST);
    if (!coarse) {
        // Pixels whose point the last frame lit take its shadows.
        reproject(camera, world_to_clip, cache.previous_world_to_clip(),
                  {cache.previous_low(), cache.previous_high(), cache.previous_surface(), cache.previous_normal()},
                  false);
    } else {
        // A first frame: shadows looked up for one pixel in four, then taken by the pixels
        // around it that see the same surface.
        cache.bind_coarse();
        const detail::GLProgram& p = coarse_visibility;
        glUseProgram(p.id());
        glUniformMatrix4fv(p.uniform("clip_to_world"), 1, GL_FALSE, glm::value_ptr(glm::inverse(world_to_clip)));
        bind_lights(p);
        glUniform1i(p.uniform("sharp_count"), sharp_count);
        bind_sampler(p, "scene_depth", unit_scene_depth, buffers->depth());
        bind_sampler(p, "geometric_normal", unit_geometric_normal, buffers->geometric_normal());
        bind_sampler(p, "emitted", unit_emission, buffers->emission());
        glDisable(GL_STENCIL_TEST);
        glDisable(GL_DEPTH_TEST);
        glBindVertexArray(empty_vertex_array.id());
        glBeginQuery(GL_SAMPLES_PASSED, coarse_query.id());
        glDrawArrays(GL_TRIANGLES, 0, 3);
        glEndQuery(GL_SAMPLES_PASSED);
        glEnable(GL_DEPTH_TEST);
        glEnable(GL_STENCIL_TEST);
        cache.bind_reprojecting();
        reproject(camera, world_to_clip, world_to_clip,
                  {cache.coarse_low(), cache.coarse_high(), cache.coarse_surface(), cache.coarse_normal()}, true);
    }
    // The others look their shadows up and keep them.
    cache.bind_keeping();
    glStencilFunc(GL_EQUAL, 0, 0xFF);
    glStencilOp(GL_KEEP, GL_KEEP, GL_KEEP);
    glBeginQuery(GL_SAMPLES_PASSED, samples_query.id());
    draw_lighting(lighting_program(lighting_keeping), camera, world_to_clip);
    glEndQuery(GL_SAMPLES_PASSED);
    cache.bind_reading();
    glStencilFunc(GL_EQUAL, 1, 0xFF);
    const detail::GLProgram& p = lighting_program(lighting_from_kept);
    glUseProgram(p.id());
    bind_sampler(p, "kept_low", unit_kept_low, cache.current_low());
    bind_sampler(p, "kept_high", unit_kept_high, cache.current_high());
    draw_lighting(p, camera, world_to_clip);
    glDisable(GL_STENCIL_TEST);
    // Read at the end: a result asked for right after its draw makes the CPU wait for the GPU.
    GLuint looked_up = 0, coarse_points = 0;
    glGetQueryObjectuiv(samples_query.id(), GL_QUERY_RESULT, &looked_up);
    if (coarse) glGetQueryObjectuiv(coarse_query.id(), GL_QUERY_RESULT, &coarse_points);
    report.shadow_lookup_pixels = int(looked_up + coarse_points);
    cache.end_frame(world_to_clip);
}

void Renderer::Impl::draw_background(const glm::mat4& world_to_clip) const {
    const detail::GLProgram& p = background;
    glUseProgram(p.id());
    glUniformMatrix4fv(p.uniform("clip_to_world"), 1, GL_FALSE, glm::value_ptr(glm::inverse(world_to_clip)));
    glUniformMatrix3fv(p.uniform("world_to_probe"), 1, GL_FALSE, glm::value_ptr(world_to_probe));
    bind_sampler(p, "environment", unit_environment, environment.id());
    // On the far plane, behind whatever the scene pass left in the depth buffer.
    glDepthFunc(GL_LEQUAL);
    glDepthMask(GL_FALSE);
    glBindVertexArray(empty_vertex_array.id());
    glDrawArrays(GL_TRIANGLES, 0, 3);
    glDepthMask(GL_TRUE);
    glDepthFunc(GL_LESS);
}

Renderer::Renderer(const RenderOptions& options) {
    check_context();
    check_options(options);
    detail::GLStateGuard guard;
    impl_ = std::make_unique<Impl>();
    set_options(options);
}

Renderer::~Renderer() = default;

const RenderOptions& Renderer::options() const noexcept { return impl_->options; }

const RenderReport& Renderer::report() const noexcept { return impl_->report; }

void Renderer::set_options(const RenderOptions& options) {
    check_options(options);
    const RenderOptions& old = impl_->options;
    if (old.shadowed_lights != options.shadowed_lights || old.shadow_map_size != options.shadow_map_size ||
        old.light_groups != options.light_groups)
        impl_->lights_dirty = true;
    impl_->options = options;
}

void Renderer::set_scene(const Scene& scene) {
    const Bounds bounds = scene.bounds();
    for (const Mesh& mesh : scene.meshes)
        if (mesh.material < 0 || std::size_t(mesh.material) >= scene.materials.size())
            throw Error("mesh '" + mesh.name + "' names material " + std::to_string(mesh.material) + " of " +
                        std::to_string(scene.materials.size()));
    detail::GLStateGuard guard;
    // Built aside and swapped in, so a failing upload leaves the previous scene whole.
    std::vector<GLName> textures;
    textures.reserve(scene.textures.size());
    for (const Texture& t : scene.textures) textures.push_back(detail::upload_texture(t));
    std::vector<GLName> bump_gradients(scene.textures.size());
    for (const Material& m : scene.materials)
        if (m.bump_texture >= 0 && std::size_t(m.bump_texture) < scene.textures.size() && !bump_gradients[std::size_t(m.bump_texture)])
            bump_gradients[std::size_t(m.bump_texture)] = detail::upload_height_gradient(scene.textures[std::size_t(m.bump_texture)]);
    std::vector<detail::GLMesh> meshes;
    meshes.reserve(scene.meshes.size());
    for (const Mesh& mesh : scene.meshes) meshes.push_back(detail::upload_mesh(mesh, scene.materials[std::size_t(mesh.material)]));
    impl_->textures = std::move(textures);
    impl_->bump_gradients = std::move(bump_gradients);
    impl_->meshes = std::move(meshes);
    impl_->opaque.clear();
    impl_->transparent.clear();
    impl_->centres.clear();
    for (std::size_t i = 0; i < scene.meshes.size(); ++i) {
        const Mesh& mesh = scene.meshes[i];
        (scene.materials[std::size_t(mesh.material)].opacity < 1.0f ? impl_->transparent : impl_->opaque).push_back(i);
        glm::vec3 lo(std::numeric_limits<float>::max()), hi(-std::numeric_limits<float>::max());
        for (const glm::vec3& p : mesh.positions) lo = glm::min(lo, p), hi = glm::max(hi, p);
        impl_->centres.push_back(mesh.positions.empty() ? glm::vec3(0.0f) : (lo + hi) * 0.5f);
    }
    impl_->materials = scene.materials;
    impl_->bounds = bounds;
    impl_->lights_dirty = true;
}

void Renderer::set_lights(const LightRig& rig) {
    impl_->rig = rig;
    impl_->lights_dirty = true;
}

void Renderer::set_probe(const Probe& probe) {
    detail::GLStateGuard guard;
    const int limit = std::min(gl_integer(GL_MAX_TEXTURE_SIZE), max_render_size);
    if (probe.layout() == ProbeLayout::LatLong && probe.width() <= limit) {
        impl_->environment = detail::upload_environment(probe.radiance());
    } else {
        const int width = std::min(limit, 4096);
        impl_->environment = detail::upload_environment(probe.resampled(ProbeLayout::LatLong, width, width / 2).radiance());
    }
    impl_->world_to_probe = glm::mat3(probe.from_world());
    impl_->probe = probe;
    impl_->glossy.reset();
}

Image Renderer::render(const Camera& camera) {
    render_on_gpu(camera);
    detail::GLStateGuard guard;
    return impl_->target->read();
}

GpuFrame Renderer::render_on_gpu(const Camera& camera) {
    Impl& r = *impl_;
    if (!r.bounds) throw Error("Renderer::render: no scene (call set_scene first)");
    if (r.options.background && !r.environment) throw Error("Renderer::render: background needs a probe (call set_probe first)");
    if (r.options.reflections && !r.probe) throw Error("Renderer::render: reflections need a probe (call set_probe first)");
    const RenderOptions& o = r.options;
    detail::GLStateGuard guard;
    // A host's state (a VTK pass's scissor box, its colour or depth masks) must not reach the
    // shadow maps drawn below either.
    glDisable(GL_CULL_FACE);
    glDisable(GL_BLEND);
    glDisable(GL_SCISSOR_TEST);
    glDisable(GL_POLYGON_OFFSET_FILL);
    glEnable(GL_DEPTH_TEST);
    glDepthFunc(GL_LESS);
    glDepthMask(GL_TRUE);
    glColorMask(GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE);
    glClearColor(0.0f, 0.0f, 0.0f, 0.0f);
    glClearDepth(1.0);
    const int samples = std::min(o.msaa_samples, gl_integer(GL_MAX_SAMPLES));
    if (!r.target || r.target->width() != o.width || r.target->height() != o.height || r.target->samples() != samples) {
        r.target.reset();
        while (glGetError() != GL_NO_ERROR) {}  // earlier errors (the host's) are not the target's
        r.target.emplace(o.width, o.height, samples);
        if (samples < o.msaa_samples)
            warn(std::to_string(o.msaa_samples) + "x MSAA asked for; the GPU allows at most " + std::to_string(samples) +
                 "x, rendering with that");
    }
    if (!r.buffers || r.buffers->width() != o.width || r.buffers->height() != o.height) {
        r.visibility.reset();
        r.buffers.reset();
        r.buffers.emplace(o.width, o.height);
        if ((long long)o.width * o.height <= detail::VisibilityCache::max_pixels) r.visibility.emplace(*r.buffers);
    }
    r.report.msaa_samples = samples;
    if (o.reflections && !r.glossy) r.glossy = detail::upload_environment_levels(detail::glossy_levels(*r.probe));
    if (r.lights_dirty) {
        r.update_lights();
        if (r.visibility) r.visibility->invalidate();  // its shadows were the old lights'
        r.lights_dirty = false;  // only once it all worked, so a failure is retried
    }

    const auto [near_plane, far_plane] = clip_planes(camera, *r.bounds);
    const glm::mat4 world_to_clip(camera.projection_matrix(double(o.width) / double(o.height), near_plane, far_plane) *
                                  camera.view_matrix());

    // Once a pixel: the surface through its centre, then the light groups on it. The light loop
    // is the cost of a frame; here it runs once a pixel whatever the MSAA samples.
    r.buffers->bind_gbuffer();
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
    r.draw_depth_then(world_to_clip, [&] { r.draw_meshes(r.gbuffer, world_to_clip, r.opaque); });
    r.light_pixels(camera, world_to_clip);

    // Every sample: the radiance of the pixel that saw its surface, or for a surface no pixel
    // centre saw (thinner than a pixel), its material's colours lit by its nearest pixel. One
    // sample a pixel is at its centre, which the G-buffer saw: the lit pixels as they are, without
    // drawing the scene again.
    r.target->bind();
    if (samples == 1) {
        r.buffers->copy_lit_pixels();
    } else {
        glEnable(GL_MULTISAMPLE);
        // Alpha 0 where nothing is drawn: resolved, alpha is the coverage a host composites by.
        glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
        r.draw_depth_then(world_to_clip, [&] {
            r.draw_meshes(r.lit_samples, world_to_clip, r.opaque, [&](const detail::GLProgram& p) {
                r.set_ambient(p);
                bind_sampler(p, "scene_depth", unit_scene_depth, r.buffers->depth());
                bind_sampler(p, "emitted", unit_emission, r.buffers->emission());
                bind_sampler(p, "radiance", unit_radiance, r.buffers->radiance());
                bind_sampler(p, "diffuse_light", unit_diffuse_light, r.buffers->diffuse_light());
                bind_sampler(p, "specular_light", unit_specular_light, r.buffers->specular_light());
            });
        });
    }
    if (o.background) r.draw_background(world_to_clip);
    r.draw_transparent(camera, world_to_clip);
    glBindSampler(GLuint(unit_shadow_depths), 0);  // a host's later use of the unit gets its texture's own sampling
    r.target->resolve();
    return {r.target->resolved_colour(), r.buffers->depth(), o.width, o.height};
}

}  // namespace ibl
