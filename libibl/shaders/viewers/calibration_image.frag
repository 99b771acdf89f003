#version 430 core
// The tone-mapped local image, display values as they are (tone_map encoded them already).
in vec2 uv;
uniform sampler2D image;
out vec4 colour;

void main() {
    colour = vec4(texture(image, uv).rgb, 1.0);
}
