#version 430 core
// The tone mapping pass's one triangle, which covers the viewport: vertices (-1, -1), (3, -1),
// (-1, 3) from gl_VertexID, so no vertex buffer is needed.
void main() {
    gl_Position = vec4(float((gl_VertexID & 1) << 2) - 1.0, float((gl_VertexID & 2) << 1) - 1.0, 0.0, 1.0);
}
