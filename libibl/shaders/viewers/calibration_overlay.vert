#version 430 core
// The calibration viewer's overlay: world geometry through the local camera's view-projection
// (the compositor's pinhole, camera.hpp's projection_matrix), or 2D marks already in
// normalised device coordinates with `to_clip` the identity.
layout(location = 0) in vec3 position;
uniform mat4 to_clip;

void main() {
    gl_Position = to_clip * vec4(position, 1.0);
}
