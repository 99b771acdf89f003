#pragma once
#include <vector>

#include <glm/mat4x4.hpp>
#include <glm/vec4.hpp>

#include "light_groups.hpp"

namespace ibl::detail {

/// One layer of the shadow-map array: a view from a light group that sees all of the scene's
/// bounds. Matches blinn_phong_lights.glsl's ShadowView (std140).
struct ShadowView {
    glm::mat4 world_to_clip;
    /// World size of one texel: texel.x + texel.y * distance to the light.
    glm::vec4 texel;
    /// Depth to distance from the light: orthographic views (w = 0) span depth.z world units from
    /// near (depth.x) to far (depth.y); perspective ones (w = 1) have near and far planes x and y.
    glm::vec4 depth;
};

/// Which light groups get shadow maps and the views they are drawn from.
struct ShadowPlan {
    /// Per group: first layer, -1 for an unshadowed group.
    std::vector<int> first_layer;
    /// Per group: 0, 1 (one view holds the whole scene) or 6 (cube faces +X, -X, +Y, -Y, +Z, -Z).
    std::vector<int> layer_count;
    std::vector<ShadowView> views;
};

/// Picks the `count` strongest groups (-1: all) by LightGroup::strength and fits each a view to
/// the bounding sphere of `bounds`: orthographic for directional groups, one perspective frustum
/// for point groups outside the sphere, a cube of six 90° frusta for point groups inside it.
/// `map_size` is the texels along a map's side.
ShadowPlan plan_shadows(const std::vector<LightGroup>& groups, const Bounds& bounds, int count, int map_size);

}  // namespace ibl::detail
