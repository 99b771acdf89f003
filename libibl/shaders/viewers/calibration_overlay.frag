#version 430 core
// One flat colour per batch; alpha below 1 lets the photograph show through (blended).
uniform vec4 tint;
out vec4 colour;

void main() {
    colour = tint;
}
