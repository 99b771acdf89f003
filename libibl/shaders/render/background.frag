#version 430 core
// The probe behind the model: each pixel looks up the radiance arriving along its view ray in a
// lat-long image.

#include "render/latlong.glsl"

in vec2 ndc;
out vec4 colour;

uniform mat4 clip_to_world;
uniform mat3 world_to_probe;  // Probe::from_world(): world direction -> the probe's own frame
uniform sampler2D environment;

void main() {
    // The pixel's ray from its near point to its far one: from the eye in perspective, parallel
    // to the view in an orthographic view.
    vec4 far_point = clip_to_world * vec4(ndc, 1.0, 1.0), near_point = clip_to_world * vec4(ndc, -1.0, 1.0);
    vec3 d = normalize(world_to_probe * (far_point.xyz / far_point.w - near_point.xyz / near_point.w));
    vec2 uv = latlong_uv(d);
    // Level 0 explicitly: atan's jump where u wraps would otherwise pick a tiny mip along a seam.
    colour = vec4(textureLod(environment, uv, 0.0).rgb, 1.0);
}
