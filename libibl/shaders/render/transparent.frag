#version 430 core
// Transparent meshes (Material::opacity below 1, architectural glass), drawn last, back to front,
// blended over what is behind them: their own radiance, shaded forward with the light groups
// (they are not in the G-buffer), weighted by the opacity. They cast no shadow.

#include "render/material.glsl"
#include "render/ambient.glsl"
#include "render/blinn_phong_lights.glsl"

out vec4 colour;

uniform vec4 viewer;  // the camera's position (w 1), or its direction from the scene (w 0: orthographic)

void main() {
    vec3 albedo = surface_albedo(), ks = surface_specular();
    vec3 n, ng;
    surface_normals(n, ng);
    vec3 p = vertex.position;
    vec3 diffuse, specular, open_diffuse;
    blinn_phong_lights(p, n, ng, normalize(viewer.xyz - p * viewer.w), shininess, true, diffuse, specular, open_diffuse);
    colour = vec4(emission + albedo / pi * (ambient_irradiance(n) + diffuse + vertex.indirect) + ks * specular, opacity);
}
