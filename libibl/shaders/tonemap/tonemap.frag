#version 430 core
// The last tone mapping pass: each operator's curve (tonemap_curves.glsl) on each pixel, with the
// image-wide constants the host derived from the statistics passes (tone_parameters.hpp), as
// tone_map applies them on the CPU (tone_mapping.cpp). Writes display-encoded values.
#include "tonemap/tonemap_curves.glsl"

out vec4 colour;

uniform sampler2D hdr;
uniform sampler2D depth;  // the picture's depth, written when write_depth (ToneMapTarget)
uniform bool write_depth;
uniform ivec2 origin;  // of the picture in the target framebuffer
uniform vec2 stretch;  // the picture's size over the rectangle's it fills (1: the same)
uniform bool over;  // alpha is coverage: un-premultiply, write it for blending (ToneMapTarget::over)
uniform int op;  // ToneOperator's declaration order
uniform float scale;
uniform float gamma;
uniform float to_L;
uniform float inverse_white_squared;
uniform float to_Lw;
uniform float Lw_max;
uniform float bias_exponent;
uniform float saturation;
uniform int width;  // of the image, which may be a corner of the texture

// reinhard-local: V1 at each pixel's s_max, from tonemap_activity.comp.
layout(std430, binding = 0) readonly buffer Adaptation { float adaptation[]; };

const int GAMMA = 0, EXPOSURE = 1, REINHARD = 2, REINHARD_LOCAL = 3, DRAGO = 4, ACES = 5, NEUTRAL = 6;

// The luminance operators: Y_out from Y, colour by the saturation rule.
float map_luminance(float Y, ivec2 p) {
    if (op == REINHARD) return reinhard_global(to_L * Y, inverse_white_squared);
    if (op == REINHARD_LOCAL) return reinhard_local(to_L * Y, adaptation[p.y * width + p.x]);
    return drago(to_Lw * Y, Lw_max, bias_exponent);
}

void main() {
    ivec2 p = ivec2((gl_FragCoord.xy - vec2(origin)) * stretch);
    // Negatives read as zero (the statistics pass has counted them for the warning).
    vec4 texel = texelFetch(hdr, p, 0);
    vec3 c = max(texel.rgb, vec3(0.0));
    float alpha = over ? clamp(texel.a, 0.0, 1.0) : 1.0;
    if (over && alpha > 0.0) c /= alpha;
    vec3 d;
    if (op == GAMMA) {
        vec3 v = scale * c;
        d = vec3(gamma_encode(v.r, gamma), gamma_encode(v.g, gamma), gamma_encode(v.b, gamma));
    } else if (op == EXPOSURE) {
        d = srgb_encode(scale * c);
    } else if (op == ACES) {
        d = srgb_encode(aces_narkowicz(scale * c));
    } else if (op == NEUTRAL) {
        d = srgb_encode(pbr_neutral(scale * c));
    } else {
        float Y = luminance709(c);
        d = srgb_encode(apply_luminance(c, Y, map_luminance(Y, p), saturation));
    }
    colour = vec4(d, alpha);
    gl_FragDepth = write_depth ? texelFetch(depth, p, 0).r : gl_FragCoord.z;
}
