// The first paper's lighting, for the lighting pass (lighting.frag) that includes it: diffuse and
// energy-normalised Blinn-Phong specular for every light group, shadowed where the group has a
// shadow map. It declares what the Renderer binds for it: the light-group and shadow-view uniform
// blocks (bindings 0 and 1) and the uniforms light_count, shadow_maps, shadow_depths.

// A light group (src/render/light_groups.hpp): one light of the rig, or a cluster of lights from
// neighbouring directions shaded as one. position.w = 0 for a directional group (xyz towards it,
// intensities = irradiance at normal incidence), 1 for a point group (xyz its position,
// intensities = radiant intensity I, so E = I / d²). specular.rgb: Σ E of the members, for the
// highlight; diffuse.rgb: Σ E (lᵢ·l), for the diffuse term. shape.x: sin α, shape.y: tan α, for
// the group's angular radius α (0 for a single light); shape.z: the members' mean squared angle
// from xyz over 8 (the lobe's widening). shadow.x: first shadow-map layer (-1: unshadowed),
// shadow.y: layers (1: one view of the whole scene, 6: cube faces +X, -X, +Y, -Y, +Z, -Z),
// shadow.z: the shadow filter's taps, shadow.w: the blocker search's gathers (0 for a single
// light). The counts come with the group, not as constants, because a CPU driver (llvmpipe)
// runs both sides of every branch for all the pixels it shades together and skips only a loop
// that none of them still needs: a constant count would be unrolled into code that always runs.
struct Light {
    vec4 position;
    vec4 specular;
    vec4 diffuse;
    vec4 shape;
    ivec4 shadow;
};
// Uniform blocks, not storage buffers: llvmpipe reads a storage buffer lane by lane, which made
// the light loop twice as slow. 256 is the renderer's max_light_groups and max_shadow_views.
layout(std140, binding = 0) uniform Lights { Light lights[256]; };

// One shadow-map layer: world -> the light's clip space; the world size of one texel, which is
// texel.x + texel.y * (distance to the light) (orthographic maps: y = 0; perspective: x = 0); and
// how a stored depth becomes a distance from the light: orthographic (depth.w = 0) spans depth.z
// world units from depth.x, perspective (depth.w = 1) has near and far planes depth.x and depth.y.
struct ShadowView {
    mat4 world_to_clip;
    vec4 texel;
    vec4 depth;
};
layout(std140, binding = 1) uniform ShadowViews { ShadowView shadow_views[256]; };

uniform int light_count;
// Groups 0 to shadowed_count - 1 have shadow maps, the others none: two loops, so that the
// unshadowed groups do not run the shadow lookup masked off (a CPU driver would).
uniform int shadowed_count;
uniform sampler2DArrayShadow shadow_maps;
uniform sampler2DArray shadow_depths;  // the same maps read as depths, for the blocker search

#ifndef IBL_PI  // ambient.glsl, blinn_phong_lights.glsl and latlong.glsl declare it
#define IBL_PI
const float pi = 3.14159265358979;
#endif

float distance_from_light(ShadowView view, float depth) {
    if (view.depth.w == 0.0) return view.depth.x + depth * view.depth.z;
    float n = view.depth.x, f = view.depth.y;
    return 2.0 * n * f / (f + n - (depth * 2.0 - 1.0) * (f - n));
}

// Fraction of a light group's light that reaches p (1: lit), from its shadow map.
//
// The receiver moves along its geometric normal by a texel-sized step (Holbert, "Normal Offset
// Shadows", GDC 2011), more the more it slants away from the light; the maps are drawn with a
// constant depth bias only (src/render/renderer.cpp says why). Taps away from the lookup compare
// against the receiver's plane rather than its one depth (receiver plane depth bias: Isidoro,
// "Shadow Mapping: GPU-based Tips and Techniques", GDC 2006), so a wide kernel does not shadow
// the surface with itself.
//
// A single light gets 3x3 bilinear percentage-closer taps (Reeves, Salesin & Cook, "Rendering
// Antialiased Shadows with Depth Maps", SIGGRAPH 1987), a tent about four texels wide. A cluster
// of angular radius α casts a penumbra (Fernando, "Percentage-Closer Soft Shadows", SIGGRAPH 2005
// sketch): the depth of the occluders on p's own ray towards the group (the search's central
// gather), or where that ray is free the mean depth of those found within the cone, gives the
// penumbra's radius tan α (d_receiver - d_blocker), filtered with 16 taps on a Vogel spiral
// turned per pixel and group by interleaved gradient noise (Jimenez, "Next Generation Post
// Processing in Call of Duty: Advanced Warfare", SIGGRAPH 2014), so soft shadows are grain, not
// bands.
//
// A cluster's tap at offset o stands for the ray from p that passes o at the blockers' depth.
// Where the receiver's plane at o is nearer the light than the occluders found in front of p,
// that ray runs below p's own horizon: the surface itself hides that part of the cone, which the
// diffuse term's smooth cut-off has already taken away, and the plane there is extrapolated past
// where the surface really ends (a ceiling into the wall it meets, a wall into the floor). Such
// taps are left out rather than read as lit; counted, they leaked a grazing cluster's light into
// enclosed spaces (the demo's arcades: their walls 1.9 times and ceilings many times a path
// tracer's direct light, bench/compare_with_mitsuba.py --scene cloister).
float visibility(Light light, int index, vec3 p, vec3 ng, vec3 l) {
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
    vec3 offset_p = p + ng * texel * (0.5 + 2.0 * sin_theta);
    vec4 clip = view.world_to_clip * vec4(offset_p, 1.0);
    vec3 q = clip.xyz / clip.w * 0.5 + 0.5;
    if (any(lessThan(q, vec3(0.0))) || any(greaterThan(q, vec3(1.0)))) return 1.0;
    vec2 size = vec2(textureSize(shadow_maps, 0).xy);
    vec2 step = 1.0 / size;

    // The receiver's plane in map space: depth = q.z + dot(gradient, uv - q.xy), from two tangent
    // points a texel away.
    vec3 t1 = normalize(cross(ng, abs(ng.y) < 0.9 ? vec3(0.0, 1.0, 0.0) : vec3(1.0, 0.0, 0.0)));
    vec3 t2 = cross(ng, t1);
    vec4 c1 = view.world_to_clip * vec4(offset_p + t1 * texel, 1.0);
    vec4 c2 = view.world_to_clip * vec4(offset_p + t2 * texel, 1.0);
    vec3 q1 = c1.xyz / c1.w * 0.5 + 0.5 - q, q2 = c2.xyz / c2.w * 0.5 + 0.5 - q;
    float det = q1.x * q2.y - q1.y * q2.x;
    vec2 gradient = abs(det) > 1e-12 ? vec2(q1.z * q2.y - q2.z * q1.y, q2.z * q1.x - q1.z * q2.x) / det : vec2(0.0);

    // Blocker search (clusters): occluders between p and the light within the group's cone, at
    // most 32 texels away; gathers of 2x2 depths (five: at the centre and at the corners of half
    // the search square), turned per pixel and group like the filter's taps so that what falls
    // between them is found by the neighbours. Where none of the depths found is a blocker the
    // point is lit, where all are it is in the umbra, and the filter is skipped (Fernando's own
    // shortcut). The blockers' distance is that of their mean depth: exact for the orthographic
    // maps of directional groups, close enough for a penumbra's width in perspective ones. The
    // central gather's own blockers come first: the whole search's mean mixes in blockers of
    // other rays, and a receiver standing on a floor seen at a grazing angle (a column's foot)
    // took the far parts of the floor's depth and a penumbra of 32 texels, and was lit (0.28
    // of radiance where a path tracer finds 0.007: bench/compare_with_mitsuba.py --scene cloister).
    float tan_alpha = light.shape.y;
    bool single = tan_alpha <= 0.0;
    const float golden_angle = 2.39996323;
    float turn = 2.0 * pi * fract(52.9829189 * fract(dot(gl_FragCoord.xy, vec2(0.06711056, 0.00583715))) +
                                  0.618034 * float(index));
    mat2 rotation = mat2(cos(turn), sin(turn), -sin(turn), cos(turn));
    float receiver = distance_from_light(view, q.z);
    float reach = clamp(tan_alpha * (receiver - view.depth.x) / texel, 1.0, 32.0);
    float blocker_depths = 0.0, found = 0.0, front_depths = 0.0, front_found = 0.0, centre_depth = -1.0;
    int gathers = light.shadow.w;
    for (int k = 0; k < gathers; ++k) {
        vec2 o = k == 4 ? vec2(0.0) : rotation * (vec2(k & 1, k >> 1) - 0.5) * reach * step;
        vec4 d = textureGather(shadow_depths, vec3(q.xy + o, float(layer)));
        vec4 blocked = vec4(lessThan(d, vec4(q.z + dot(gradient, o))));
        float here = dot(blocked, vec4(1.0));
        found += here;
        blocker_depths += dot(blocked, d);
        if (k == 4 && here > 0.0) centre_depth = dot(blocked, d) / here;
        vec4 front = blocked * vec4(lessThan(d, vec4(q.z)));
        front_found += dot(front, vec4(1.0));
        front_depths += dot(front, d);
    }
    if (!single && found == 0.0) return 1.0;
    if (!single && found == float(4 * gathers)) return 0.0;

    // The filter: a single light's 3x3 grid, a cluster's penumbra on the turned Vogel spiral;
    // `horizon`, the mean depth of the blockers in front of p (none: -1, every tap counts).
    float blocker = centre_depth >= 0.0 ? centre_depth : blocker_depths / found;
    float penumbra = single ? 1.0 : clamp(tan_alpha * (receiver - distance_from_light(view, blocker)) / texel, 1.0, 32.0);
    float horizon = front_found > 0.0 ? front_depths / front_found : -1.0;
    int taps = light.shadow.z;
    float lit = 0.0, counted = 0.0;
    for (int k = 0; k < taps; ++k) {
        float angle = float(k) * golden_angle + turn;
        vec2 o = single ? vec2(k % 3 - 1, k / 3 - 1) * step
                        : sqrt((float(k) + 0.5) / float(taps)) * penumbra * vec2(cos(angle), sin(angle)) * step;
        float plane = q.z + dot(gradient, o);
        if (plane < horizon) continue;
        lit += texture(shadow_maps, vec4(q.xy + o, float(layer), plane));
        counted += 1.0;
    }
    return counted > 0.0 ? lit / counted : 0.0;
}

// The visibility of every shadowed group at the pixel, 8 bits a group, for at most 32 groups: words[0]
// holds groups 0 to 15, words[1] 16 to 31, four to a component, lowest byte first. The lighting
// pass keeps them (IBL_KEEP_VISIBILITY) so that a later frame from another camera takes them
// back where it sees the same surface point (IBL_CACHED_VISIBILITY): shadows depend on the
// scene and the lights, not on the camera (src/render/shading_buffers.hpp).
#if defined(IBL_KEEP_VISIBILITY) || defined(IBL_CACHED_VISIBILITY)
uvec4 visibility_words[2];
#endif

float group_visibility(Light light, int i, vec3 p, vec3 ng, vec3 l) {
#ifdef IBL_CACHED_VISIBILITY
    uint word = visibility_words[i >> 4][(i >> 2) & 3];
    return float((word >> (8u * uint(i & 3))) & 255u) / 255.0;
#else
    float lit = visibility(light, i, p, ng, l);
#ifdef IBL_KEEP_VISIBILITY
    visibility_words[i >> 4][(i >> 2) & 3] |= uint(lit * 255.0 + 0.5) << (8u * uint(i & 3));
#endif
    return lit;
#endif
}

#ifdef IBL_KEEP_VISIBILITY
// Keeps the visibilities of groups first to end - 1 at p, without the lighting (the shadow
// cache's coarse points and its first frame's sharp groups). A group wholly below the surface's
// own horizon is hidden by the surface: 0, and no lookup (the lighting pass skips such groups by
// the shading normal, which a bump or normal map may turn a little towards it).
void keep_visibilities(int first, int end, vec3 p, vec3 ng) {
    for (int i = first; i < end; ++i) {
        Light light = lights[i];
        vec3 l = light.position.w != 0.0 ? normalize(light.position.xyz - p) : light.position.xyz;
        if (dot(ng, l) > -light.shape.x) group_visibility(light, i, p, ng, l);
    }
}
#endif

// Group i's contribution at surface point p with shading normal n, geometric normal ng (on the
// side of n), view direction v and Blinn-Phong exponent s, added to the sums blinn_phong_lights
// returns; `shadowed`, a constant where it is called, says whether the group has a shadow map.
void add_group(int i, bool shadowed, vec3 p, vec3 n, vec3 ng, vec3 v, float s, bool highlights, inout vec3 diffuse,
               inout vec3 specular, inout vec3 open_diffuse) {
    Light light = lights[i];
    vec3 l = light.position.xyz;
    float falloff = 1.0;
    if (light.position.w != 0.0) {
        vec3 to_light = light.position.xyz - p;
        float d2 = dot(to_light, to_light);
        l = to_light * inversesqrt(d2);
        falloff = 1.0 / d2;
    }
    // A cluster's diffuse term is n·l times its intensity while the whole cone (radius α) is
    // above the horizon; from there down to the cone's last member leaving it, the smallest
    // C¹ curve that joins the cosine to zero, (n·l + sin α)² / (4 sin α).
    float n_dot_l = dot(n, l);
    float sin_alpha = light.shape.x;
    if (n_dot_l <= -sin_alpha || (sin_alpha == 0.0 && n_dot_l <= 0.0)) return;
    float cosine = n_dot_l >= sin_alpha ? n_dot_l : (n_dot_l + sin_alpha) * (n_dot_l + sin_alpha) / (4.0 * sin_alpha);
    open_diffuse += light.diffuse.rgb * (falloff * cosine);
    float lit = shadowed ? group_visibility(light, i, p, ng, l) : 1.0;
    if (lit <= 0.0) return;
    diffuse += light.diffuse.rgb * (falloff * cosine * lit);
    if (!highlights || n_dot_l <= 0.0) return;
    // Energy-normalised Blinn-Phong lobe, (s + 8) / (8π) (Akenine-Möller, Haines & Hoffman,
    // "Real-Time Rendering", 3rd ed., eq. 7.49), so a shinier highlight is smaller, not
    // brighter. The compositor's highlights use the same lobe (src/composite/blinn_phong.hpp;
    // a test holds the two equal). A cluster spreads its light over angles of variance σ²
    // about l, which moves the half vector by half as much: the lobe, a Gaussian of variance
    // 1/s in the half vector's angle, widens to variance 1/s + σ²/8 per axis.
    float widened = s / (1.0 + s * light.shape.z);
    vec3 h = normalize(l + v);
    float lobe = (widened + 8.0) / (8.0 * pi) * pow(max(dot(n, h), 0.0), widened);
    specular += light.specular.rgb * (lobe * falloff * n_dot_l * lit);
}

// The light groups' contribution at p, as two sums the caller multiplies by the material:
// diffuse irradiance Σ E cos θ (times albedo / π) and specular Σ E f(h) cos θ with the
// normalised lobe f (times the specular colour ks; left at zero unless `highlights`), and the
// diffuse irradiance the groups would give without shadows (what share of the sky p sees).
void blinn_phong_lights(vec3 p, vec3 n, vec3 ng, vec3 v, float s, bool highlights, out vec3 diffuse,
                        out vec3 specular, out vec3 open_diffuse) {
    diffuse = specular = open_diffuse = vec3(0.0);
    for (int i = 0; i < shadowed_count; ++i) add_group(i, true, p, n, ng, v, s, highlights, diffuse, specular, open_diffuse);
    for (int i = shadowed_count; i < light_count; ++i)
        add_group(i, false, p, n, ng, v, s, highlights, diffuse, specular, open_diffuse);
}
