#version 430 core
// Lighting pass, one sample a pixel: the light groups' diffuse irradiance and specular sums at
// the surface the G-buffer holds, into two float targets the material pass reads; the diffuse
// target's alpha is the share of the groups' light that is not shadowed (it darkens reflections
// of the probe where the scene hides it). Pixels the scene does not cover (depth 1) get none.

#include "render/blinn_phong_lights.glsl"

in vec2 ndc;
layout(location = 0) out vec4 diffuse_light;
layout(location = 1) out vec4 specular_light;

uniform mat4 clip_to_world;
uniform vec3 camera_position;
uniform sampler2D scene_depth;       // the G-buffer's, window-space
uniform sampler2D normal_shininess;  // gbuffer.frag's outputs
uniform sampler2D geometric_normal;
uniform bool reflections;  // the highlights come from the probe in the material pass, not from here

void main() {
    ivec2 pixel = ivec2(gl_FragCoord.xy);
    float depth = texelFetch(scene_depth, pixel, 0).r;
    if (depth >= 1.0) {
        diffuse_light = specular_light = vec4(0.0);
        return;
    }
    vec4 world = clip_to_world * vec4(ndc, depth * 2.0 - 1.0, 1.0);
    vec3 p = world.xyz / world.w;
    vec4 ns = texelFetch(normal_shininess, pixel, 0);
    vec3 n = normalize(ns.xyz), ng = normalize(texelFetch(geometric_normal, pixel, 0).xyz);
    vec3 diffuse, specular, open_diffuse;
    blinn_phong_lights(p, n, ng, normalize(camera_position - p), ns.w, !reflections, diffuse, specular, open_diffuse);
    const vec3 y = vec3(0.2126, 0.7152, 0.0722);
    float open = dot(open_diffuse, y);
    diffuse_light = vec4(diffuse, open > 0.0 ? dot(diffuse, y) / open : 1.0);
    specular_light = vec4(specular, 1.0);
}
