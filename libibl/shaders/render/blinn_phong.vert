#version 430 core
// Scene pass: meshes are already in world space, so the vertex stage only projects them and hands
// world-space attributes to the fragment stage, where all shading happens.

layout(location = 0) in vec3 position;
layout(location = 1) in vec3 normal;
layout(location = 2) in vec2 uv;
layout(location = 3) in vec4 tangent;  // xyz tangent, w handedness of the bitangent
layout(location = 4) in vec3 colour;   // Mesh::colors, white where the mesh has none
layout(location = 5) in vec3 indirect; // Mesh::indirect_irradiance, 0 where the mesh has none

uniform mat4 world_to_clip;
uniform mat3 uv_transform;  // Material::uv_transform, homogeneous 2D

out VertexData {
    vec3 position;
    vec3 normal;
    vec2 uv;
    vec4 tangent;
    vec3 colour;
    vec3 indirect;
} vertex;

// The depth pre-pass draws the same positions with shadow_depth.vert; invariance makes both
// produce bit-identical depths, so the shading pass's GL_EQUAL test keeps exactly the front surface.
invariant gl_Position;

void main() {
    vertex.position = position;
    vertex.normal = normal;
    vertex.uv = (uv_transform * vec3(uv, 1.0)).xy;
    vertex.tangent = tangent;
    vertex.colour = colour;
    vertex.indirect = indirect;
    gl_Position = world_to_clip * vec4(position, 1.0);
}
