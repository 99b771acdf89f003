#pragma once
#include <string_view>
#include <vector>

#include <glm/vec3.hpp>

#include "ibl/bounds.hpp"
#include "ibl/export.hpp"
#include "ibl/light_set.hpp"

namespace ibl {

/// Where the first paper puts the probe's lights around a model.
enum class LightPlacement {
    Directional,  ///< Keep them infinitely far: directional lights.
    Sphere,       ///< Point lights on a sphere around the scene.
    Hemisphere,   ///< Point lights on the upper hemisphere; lights below the horizon are dropped
                  ///< and their irradiance folded into the residual ambient.
    Box,          ///< Point lights where their directions leave a box around the scene.
};

IBL_API std::string_view placement_name(LightPlacement placement) noexcept;  ///< "directional", "sphere", "hemisphere", "box"
IBL_API LightPlacement parse_placement(std::string_view name);

/// A light placed in the world, ready for a renderer.
struct PlacedLight {
    bool directional = true;
    glm::dvec3 direction{0.0, 1.0, 0.0};  ///< Towards the light (unit).
    glm::dvec3 position{0.0};             ///< Point lights only.
    /// Directional: irradiance at normal incidence (linear RGB). Point: radiant intensity, chosen
    /// so that the irradiance at the rig's centre equals the source light's: I = E * r^2.
    glm::dvec3 intensity{0.0};
};

/// Placed lights plus the ambient the renderer adds once.
struct LightRig {
    LightPlacement placement = LightPlacement::Directional;
    glm::dvec3 center{0.0};
    double radius = 0.0;
    std::vector<PlacedLight> lights;
    SphericalHarmonics9 ambient;
};

struct RigOptions {
    LightPlacement placement = LightPlacement::Directional;
    /// Distance of the lights from the bounds' centre, as a multiple of the bounds' half-diagonal.
    double radius_factor = 2.0;
    /// The residual ambient (the probe's light the lights leave, spherical harmonics) goes with the
    /// lights; off, the rig is the lights alone, to see what they give (the hemisphere placement's
    /// lights below the horizon, which it folds into the ambient, are then dropped).
    bool ambient = true;
};

/// Places a light set around bounds. Throws ibl::Error for a radius factor that does not put the
/// lights outside the bounds (below 1) or empty bounds.
IBL_API LightRig place_lights(const LightSet& set, const Bounds& bounds, const RigOptions& options = {});

}  // namespace ibl
