#version 430 core
// Scene pass, per fragment (first paper): material and texture first, the rig's ambient once,
// then diffuse and energy-normalised Blinn-Phong specular for every light (the light loop lives
// in blinn_phong_lights.glsl, for front ends' shaders to share). Output is linear radiance into a
// float framebuffer; tone mapping happens later, elsewhere.

#include "render/blinn_phong_lights.glsl"

in VertexData {
    vec3 position;
    vec3 normal;
    vec2 uv;
    vec4 tangent;
} vertex;

out vec4 colour;

uniform vec3 camera_position;
uniform vec3 diffuse_colour;
uniform vec3 specular_colour;
uniform float shininess;
uniform vec3 emission;
uniform float bump_scale;
uniform bool has_diffuse_map;
uniform bool has_specular_map;
uniform bool has_bump_map;
uniform bool has_normal_map;
uniform sampler2D diffuse_map;
uniform sampler2D specular_map;
uniform sampler2D bump_map;
uniform sampler2D normal_map;

// The shading normal: the interpolated normal, turned by the normal map and the bump map's height
// gradient in tangent space. Tangent-space normal from the height h(u, v) (Blinn, "Simulation of
// Wrinkled Surfaces", SIGGRAPH 1978): (-s ∂h/∂u, -s ∂h/∂v, 1), s = bump_scale; a normal map and a
// bump map combine by adding their surface gradients (Mikkelsen, "Surface Gradient-Based Bump
// Mapping Framework", JCGT 2020).
vec3 shading_normal(vec3 n, bool front) {
    if (!has_bump_map && !has_normal_map) return front ? n : -n;
    vec3 t = normalize(vertex.tangent.xyz - n * dot(n, vertex.tangent.xyz));
    vec3 b = cross(n, t) * vertex.tangent.w;
    vec3 nt = vec3(0.0, 0.0, 1.0);
    if (has_normal_map) {
        nt = texture(normal_map, vertex.uv).xyz * 2.0 - 1.0;
        nt.z = max(nt.z, 1e-3);
        nt = vec3(nt.xy / nt.z, 1.0);
    }
    if (has_bump_map) {
        // Central differences one texel apart, in height per unit of texture coordinate.
        vec2 size = vec2(textureSize(bump_map, 0));
        vec2 du = vec2(1.0 / size.x, 0.0), dv = vec2(0.0, 1.0 / size.y);
        float dh_du = (texture(bump_map, vertex.uv + du).r - texture(bump_map, vertex.uv - du).r) * 0.5 * size.x;
        float dh_dv = (texture(bump_map, vertex.uv + dv).r - texture(bump_map, vertex.uv - dv).r) * 0.5 * size.y;
        nt.xy -= bump_scale * vec2(dh_du, dh_dv);
    }
    vec3 perturbed = normalize(t * nt.x + b * nt.y + n * nt.z);
    return front ? perturbed : -perturbed;
}

void main() {
    vec3 albedo = diffuse_colour;
    if (has_diffuse_map) albedo *= texture(diffuse_map, vertex.uv).rgb;
    vec3 ks = specular_colour;
    if (has_specular_map) ks *= texture(specular_map, vertex.uv).rgb;

    // Meshes are lit on both faces: CAD models are often open or wound inconsistently.
    vec3 n = shading_normal(normalize(vertex.normal), gl_FrontFacing);
    vec3 p = vertex.position;
    vec3 ng = normalize(cross(dFdx(p), dFdy(p)));
    if (dot(ng, n) < 0.0) ng = -ng;
    vec3 v = normalize(camera_position - p);
    colour = vec4(emission + blinn_phong_radiance(p, n, ng, v, albedo, ks, shininess), 1.0);
}
