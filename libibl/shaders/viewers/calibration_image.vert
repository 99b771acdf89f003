#version 430 core
// The calibration viewer's local image: one triangle over the viewport (vertices (-1, -1),
// (3, -1), (-1, 3) from gl_VertexID, no vertex buffer), with texture coordinates whose t = 0 is
// the viewport's top, because the image's row 0 (its top) went up first.
out vec2 uv;

void main() {
    vec2 ndc = vec2(float((gl_VertexID & 1) << 2) - 1.0, float((gl_VertexID & 2) << 1) - 1.0);
    uv = vec2(0.5 * ndc.x + 0.5, 0.5 - 0.5 * ndc.y);
    gl_Position = vec4(ndc, 0.0, 1.0);
}
