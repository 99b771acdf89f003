#pragma once
#include <vector>

#include <glm/mat4x4.hpp>
#include <glm/vec4.hpp>

#include "ibl/light_rig.hpp"

namespace ibl::detail {

/// One layer of the shadow-map array: a view from a light that sees all of the scene's bounds.
/// Matches blinn_phong.frag's ShadowView (std430).
struct ShadowView {
    glm::mat4 world_to_clip;
    /// World size of one texel: texel.x + texel.y * distance to the light.
    glm::vec4 texel;
};

/// Which lights get shadow maps and the views they are drawn from.
struct ShadowPlan {
    /// Per light of the rig: first layer, -1 for an unshadowed light.
    std::vector<int> first_layer;
    /// Per light: 0, 1 (one view holds the whole scene) or 6 (cube faces +X, -X, +Y, -Y, +Z, -Z).
    std::vector<int> layer_count;
    std::vector<ShadowView> views;
};

/// Picks the `count` strongest lights (-1: all) by the luminance of the irradiance they give the
/// scene's centre, and fits each a view to the bounding sphere of `bounds`: orthographic for
/// directional lights, one perspective frustum for point lights outside the sphere, a cube of six
/// 90° frusta for point lights inside it. `map_size` is the texels along a map's side.
ShadowPlan plan_shadows(const LightRig& rig, const Bounds& bounds, int count, int map_size);

}  // namespace ibl::detail
