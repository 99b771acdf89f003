#version 430 core
// G-buffer pass, one sample a pixel: what the lighting pass needs of the surface seen through each
// pixel's centre (its depth comes with the depth attachment). The pixel is lit and shaded once
// from these, however many samples the picture takes.

#include "render/material.glsl"

layout(location = 0) out vec4 normal_shininess;  // shading normal, Blinn-Phong exponent
layout(location = 1) out vec4 geometric_normal;  // on the shading normal's side
layout(location = 2) out vec4 albedo;            // diffuse albedo (rgb)
layout(location = 3) out vec4 specular;          // specular colour ks (rgb)
// The radiance the surface sends without the light groups (rgb): its emission and the baked
// indirect light it reflects, which no shadow or light group changes; mesh_id (a).
layout(location = 4) out vec4 emitted;

void main() {
    vec3 n, ng;
    surface_normals(n, ng);
    normal_shininess = vec4(n, shininess);
    geometric_normal = vec4(ng, 0.0);
    vec3 diffuse = surface_albedo();
    albedo = vec4(diffuse, 1.0);
    specular = vec4(surface_specular(), 1.0);
    emitted = vec4(emission + diffuse * 0.318309886183791 * vertex.indirect, float(mesh_id));  // ρ/π E
}
