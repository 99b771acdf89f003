// The first paper's lighting, for every fragment shader that includes it
// (`#include "render/blinn_phong_lights.glsl"`): the rig's ambient (spherical-harmonic irradiance)
// once, then diffuse and energy-normalised Blinn-Phong specular for every placed light, shadowed
// where the light has a shadow map. It declares what the Renderer binds for it: the light and
// shadow-view buffers (bindings 0 and 1) and the uniforms light_count, shadow_maps, ambient_sh.

// A placed light: position.w = 0 for a directional light (xyz towards the light, intensity =
// irradiance at normal incidence), 1 for a point light (xyz its position, intensity = radiant
// intensity I, so E = I / d²). shadow.x: first shadow-map layer (-1: unshadowed), shadow.y: layers
// (1: one view of the whole scene, 6: cube faces +X, -X, +Y, -Y, +Z, -Z around a point light).
struct Light {
    vec4 position;
    vec4 intensity;
    ivec4 shadow;
};
layout(std430, binding = 0) readonly buffer Lights { Light lights[]; };

// One shadow-map layer: world -> the light's clip space, and the world size of one texel, which is
// texel.x + texel.y * (distance to the light) (orthographic maps: y = 0; perspective: x = 0).
struct ShadowView {
    mat4 world_to_clip;
    vec4 texel;
};
layout(std430, binding = 1) readonly buffer ShadowViews { ShadowView shadow_views[]; };

uniform int light_count;
uniform sampler2DArrayShadow shadow_maps;
uniform vec3 ambient_sh[9];  // LightRig::ambient, spherical_harmonics.hpp's order and basis

const float pi = 3.14159265358979;

// E(n) = Σ Â_l L_lm Y_lm(n), Â = (π, 2π/3, π/4): Ramamoorthi & Hanrahan, "An Efficient
// Representation for Irradiance Environment Maps", SIGGRAPH 2001, eq. 3, 8, 9.
vec3 ambient_irradiance(vec3 n) {
    const float a0 = pi, a1 = 2.0 * pi / 3.0, a2 = pi / 4.0;
    vec3 e = a0 * 0.282095 * ambient_sh[0];
    e += a1 * 0.488603 * (n.y * ambient_sh[1] + n.z * ambient_sh[2] + n.x * ambient_sh[3]);
    e += a2 * (1.092548 * (n.x * n.y * ambient_sh[4] + n.y * n.z * ambient_sh[5] + n.x * n.z * ambient_sh[7]) +
               0.315392 * (3.0 * n.z * n.z - 1.0) * ambient_sh[6] + 0.546274 * (n.x * n.x - n.y * n.y) * ambient_sh[8]);
    // Nine coefficients can ring below zero opposite a strong residual; light is never negative.
    return max(e, vec3(0.0));
}

// Fraction of the light that reaches p (1: lit), from the light's shadow map with 3x3 bilinear
// percentage-closer taps (Reeves, Salesin & Cook, "Rendering Antialiased Shadows with Depth Maps",
// SIGGRAPH 1987), a tent about four texels wide. The receiver moves along its geometric normal by
// a texel-sized step (Holbert, "Normal Offset Shadows", GDC 2011), more the more it slants away
// from the light, so the kernel's taps stay in front of the surface's own depth; the slope-scaled
// depth bias is applied when the map is drawn.
float visibility(Light light, vec3 p, vec3 ng, vec3 l) {
    int layer = light.shadow.x;
    if (light.shadow.y == 6) {
        vec3 d = p - light.position.xyz, a = abs(d);
        layer += a.x >= a.y && a.x >= a.z ? (d.x > 0.0 ? 0 : 1)
               : a.y >= a.z               ? (d.y > 0.0 ? 2 : 3)
                                          : (d.z > 0.0 ? 4 : 5);
    }
    ShadowView view = shadow_views[layer];
    float texel = view.texel.x + view.texel.y * distance(p, light.position.xyz);
    float cos_theta = clamp(dot(ng, l), 0.0, 1.0);
    float sin_theta = sqrt(1.0 - cos_theta * cos_theta);
    vec4 clip = view.world_to_clip * vec4(p + ng * texel * (0.5 + 2.0 * sin_theta), 1.0);
    vec3 q = clip.xyz / clip.w * 0.5 + 0.5;
    if (any(lessThan(q, vec3(0.0))) || any(greaterThan(q, vec3(1.0)))) return 1.0;
    vec2 step = 1.0 / vec2(textureSize(shadow_maps, 0).xy);
    float lit = 0.0;
    for (int y = -1; y <= 1; ++y)
        for (int x = -1; x <= 1; ++x)
            lit += texture(shadow_maps, vec4(q.xy + vec2(x, y) * step, float(layer), q.z));
    return lit / 9.0;
}

// Radiance towards v from a surface point p with shading normal n, geometric normal ng (on the
// side of n), diffuse albedo, specular colour ks and Blinn-Phong exponent s.
vec3 blinn_phong_radiance(vec3 p, vec3 n, vec3 ng, vec3 v, vec3 albedo, vec3 ks, float s) {
    vec3 radiance = albedo / pi * ambient_irradiance(n);
    // Energy-normalised Blinn-Phong lobe, (s + 8) / (8π) (Akenine-Möller, Haines & Hoffman,
    // "Real-Time Rendering", 3rd ed., eq. 7.49), so a shinier highlight is smaller, not brighter.
    // The compositor's highlights use the same lobe (src/composite/blinn_phong.hpp; a test holds
    // the two equal).
    float specular_norm = (s + 8.0) / (8.0 * pi);
    for (int i = 0; i < light_count; ++i) {
        Light light = lights[i];
        vec3 l = light.position.xyz;
        vec3 e = light.intensity.rgb;
        if (light.position.w != 0.0) {
            vec3 to_light = light.position.xyz - p;
            float d2 = dot(to_light, to_light);
            l = to_light * inversesqrt(d2);
            e /= d2;
        }
        float n_dot_l = dot(n, l);
        if (n_dot_l <= 0.0) continue;
        float lit = light.shadow.x >= 0 ? visibility(light, p, ng, l) : 1.0;
        if (lit <= 0.0) continue;
        vec3 h = normalize(l + v);
        vec3 brdf = albedo / pi + ks * (specular_norm * pow(max(dot(n, h), 0.0), s));
        radiance += brdf * e * (n_dot_l * lit);
    }
    return radiance;
}
