#version 430 core
// G-buffer pass, one sample a pixel: what the lighting pass needs of the surface seen through each
// pixel's centre (its depth comes with the depth attachment). Lighting is computed once a pixel
// from these, however many samples the material pass takes.

#include "render/material.glsl"

layout(location = 0) out vec4 normal_shininess;  // shading normal, Blinn-Phong exponent
layout(location = 1) out vec4 geometric_normal;  // on the shading normal's side

void main() {
    vec3 n, ng;
    surface_normals(n, ng);
    normal_shininess = vec4(n, shininess);
    geometric_normal = vec4(ng, 0.0);
}
