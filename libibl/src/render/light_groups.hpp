#pragma once
#include <cstddef>
#include <vector>

#include <glm/vec3.hpp>

#include "ibl/bounds.hpp"
#include "ibl/light_rig.hpp"

namespace ibl::detail {

/// Lights the renderer shades and shadows as one: a light of the rig on its own, or a cluster of
/// lights from neighbouring directions (a region of the probe). A cluster is shaded as one light
/// from its mean direction whose diffuse term is exact while all of it is above a surface's
/// horizon, whose highlight is widened by its spread, and whose shadow is as soft as its size;
/// its members share one shadow map. Diffuse Σᵢ Eᵢ max(0, n·lᵢ) equals n·Σᵢ Eᵢ lᵢ whenever every
/// lᵢ is above the horizon of n, so the cluster's diffuse intensity is the length of that sum
/// along its direction.
struct LightGroup {
    bool directional = true;
    glm::dvec3 direction{0.0, 1.0, 0.0};  ///< Towards the group (unit).
    glm::dvec3 position{0.0};             ///< Point groups: where the group's light comes from.
    /// As PlacedLight::intensity (irradiance at normal incidence, or radiant intensity of a point
    /// group): Σᵢ Eᵢ, for the highlight.
    glm::dvec3 specular_intensity{0.0};
    /// Σᵢ Eᵢ (lᵢ·l): what a surface facing the group receives, for the diffuse term.
    glm::dvec3 diffuse_intensity{0.0};
    /// Angular radius of the cone the members lie in, in radians (0 for a single light): the
    /// horizon's smooth cut-off and the shadow's penumbra.
    double angular_radius = 0.0;
    /// Mean squared angle of the members from `direction` (radians²), weighted by strength: it
    /// widens the Blinn-Phong lobe.
    double angle_variance = 0.0;
    /// Luminance of the irradiance the group gives the scene's centre (shadow maps go to the
    /// strongest groups first).
    double strength = 0.0;
    std::vector<std::size_t> members;  ///< Indices into the rig's lights.
};

/// Groups the rig's lights into at most `max_groups` groups (0: every light its own group, the
/// first paper's shading). With more lights than groups, a light that gives at least a group's
/// share of the total irradiance stands alone (with any others as strong less than a degree from
/// it: the pieces of a sun), point lights inside the bounds' sphere stand alone
/// (their direction changes across the scene) while groups are left for them, and the rest are
/// clustered by direction, above and below the horizon apart, with
/// spherical k-means weighted by strength (Lloyd's iteration, seeded deterministically with the
/// strongest light and then the light farthest, by weight, from every seed). Deterministic.
std::vector<LightGroup> group_lights(const LightRig& rig, const Bounds& bounds, int max_groups);

}  // namespace ibl::detail
