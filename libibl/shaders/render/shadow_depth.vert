#version 430 core
// Depth only: the shadow maps (from each light) and the depth pre-pass (from the camera).

layout(location = 0) in vec3 position;

uniform mat4 world_to_clip;

// Bit-identical to blinn_phong.vert's positions, for the pre-pass's GL_EQUAL test.
invariant gl_Position;

void main() {
    gl_Position = world_to_clip * vec4(position, 1.0);
}
