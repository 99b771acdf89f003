#version 430 core
// Lighting pass, one sample a pixel: the surface the G-buffer holds, lit by the light groups and
// the rig's ambient and shaded with its material, into the radiance the MSAA samples take
// (lit_samples.frag); and the groups' diffuse irradiance and specular sum on their own, for the
// samples of surfaces the G-buffer missed (lit_samples.frag). The diffuse target's alpha is the
// share of the groups' light that is not shadowed (it darkens reflections of the probe where the
// scene hides it). Pixels the scene does not cover (depth 1) get none.
//
// Variants: IBL_REFLECTIONS takes the highlight from the prefiltered probe (glossy.glsl); with the
// shadow cache (src/render/visibility_cache.hpp), IBL_KEEP_VISIBILITY also writes each group's
// visibility and the point it was computed at, for the next frame; IBL_CACHED_VISIBILITY reads
// them, kept from the last frame at this pixel, instead of the shadow maps.

#include "render/blinn_phong_lights.glsl"
#include "render/ambient.glsl"
#include "render/latlong.glsl"
#include "render/glossy.glsl"

in vec2 ndc;
layout(location = 0) out vec4 diffuse_light;
layout(location = 1) out vec4 specular_light;
layout(location = 2) out vec4 radiance;
#ifdef IBL_KEEP_VISIBILITY
layout(location = 3) out uvec4 visibility_low;
layout(location = 4) out uvec4 visibility_high;
layout(location = 5) out vec4 lit_surface;  // the point, its mesh id
layout(location = 6) out vec4 lit_normal;   // its geometric normal n, as n / 2 + 1/2
#endif
#ifdef IBL_CACHED_VISIBILITY
uniform usampler2D kept_low;
uniform usampler2D kept_high;
#endif

uniform mat4 clip_to_world;
uniform vec4 viewer;  // the camera's position (w 1), or its direction from the scene (w 0: orthographic)
uniform sampler2D scene_depth;       // the G-buffer's, window-space
uniform sampler2D normal_shininess;  // gbuffer.frag's outputs
uniform sampler2D geometric_normal;
uniform sampler2D albedo_colour;
uniform sampler2D specular_colour;
uniform sampler2D emitted;

void main() {
    ivec2 pixel = ivec2(gl_FragCoord.xy);
    float depth = texelFetch(scene_depth, pixel, 0).r;
    // Not covered: no light; the kept targets keep their clear value (mesh id 0: no mesh). A
    // return, not a discard: a discard would make a CPU driver shade before its stencil test.
    if (depth >= 1.0) {
        diffuse_light = specular_light = radiance = vec4(0.0);
        return;
    }
    vec4 world = clip_to_world * vec4(ndc, depth * 2.0 - 1.0, 1.0);
    vec3 p = world.xyz / world.w;
    vec4 ns = texelFetch(normal_shininess, pixel, 0);
    vec3 n = normalize(ns.xyz), ng = normalize(texelFetch(geometric_normal, pixel, 0).xyz);
    vec3 v = normalize(viewer.xyz - p * viewer.w);
    vec3 diffuse, specular, open_diffuse;
#ifdef IBL_KEEP_VISIBILITY
    visibility_words[0] = visibility_words[1] = uvec4(0u);
#endif
#ifdef IBL_CACHED_VISIBILITY
    visibility_words[0] = texelFetch(kept_low, pixel, 0);
    visibility_words[1] = texelFetch(kept_high, pixel, 0);
#endif
    // With reflections the highlight comes from the probe instead of the groups.
#ifdef IBL_REFLECTIONS
    const bool highlights = false;
#else
    const bool highlights = true;
#endif
    blinn_phong_lights(p, n, ng, v, ns.w, highlights, diffuse, specular, open_diffuse);
    const vec3 y = vec3(0.2126, 0.7152, 0.0722);
    float open = dot(open_diffuse, y);
    diffuse_light = vec4(diffuse, open > 0.0 ? dot(diffuse, y) / open : 1.0);
    specular_light = vec4(specular, 1.0);
#ifdef IBL_REFLECTIONS
    specular = probe_highlight(n, v, ns.w, diffuse_light.a);
#endif
    vec3 albedo = texelFetch(albedo_colour, pixel, 0).rgb, ks = texelFetch(specular_colour, pixel, 0).rgb;
    vec4 emission_id = texelFetch(emitted, pixel, 0);
    radiance = vec4(emission_id.rgb + albedo / pi * (ambient_irradiance(n) + diffuse) + ks * specular, 1.0);
#ifdef IBL_KEEP_VISIBILITY
    visibility_low = visibility_words[0];
    visibility_high = visibility_words[1];
    lit_surface = vec4(p, emission_id.a);
    lit_normal = vec4(ng * 0.5 + 0.5, 0.0);
#endif
}
