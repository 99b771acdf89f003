// Where a direction in the probe's own frame falls in a lat-long texture (DESIGN.md:
// u = 0.5 + atan2(d.x, -d.z) / 2π, v = acos(d.y) / π, row 0 at the top, uploaded so that v = 0 is
// texture row 0): for the background (background.frag) and glossy reflections (glossy.glsl).

#ifndef IBL_PI  // ambient.glsl and blinn_phong_lights.glsl declare it too
#define IBL_PI
const float pi = 3.14159265358979;
#endif

vec2 latlong_uv(vec3 d) {
    return vec2(0.5 + atan(d.x, -d.z) / (2.0 * pi), acos(clamp(d.y, -1.0, 1.0)) / pi);
}
