#version 430 core
// One triangle that covers the screen (no vertex buffer), on the far plane: the background draws
// it behind everything the scene passes drew, the lighting pass over every pixel.

out vec2 ndc;

void main() {
    vec2 corner = vec2(float((gl_VertexID & 1) << 2) - 1.0, float((gl_VertexID & 2) << 1) - 1.0);
    ndc = corner;
    gl_Position = vec4(corner, 1.0, 1.0);
}
