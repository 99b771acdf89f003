// Light mapping of the first paper: the probe's distant lights become lights at finite positions
// around the model (or stay directional), each scaled so that the model's centre receives the
// irradiance the probe gave.
#include "ibl/light_rig.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <string>

#include <glm/geometric.hpp>

#include "ibl/error.hpp"

namespace ibl {

namespace {

constexpr std::array<LightPlacement, 4> placements = {LightPlacement::Directional, LightPlacement::Sphere,
                                                      LightPlacement::Hemisphere, LightPlacement::Box};

bool finite(const glm::dvec3& v) noexcept { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }

void check_inputs(const Bounds& bounds, const RigOptions& options) {
    // Written so that NaN fails every test.
    if (!(options.radius_factor >= 1.0) || !std::isfinite(options.radius_factor))
        throw Error("light rig: radius factor must be at least 1 (lights outside the scene bounds), got " +
                    std::to_string(options.radius_factor));
    if (!finite(bounds.min) || !finite(bounds.max))
        throw Error("light rig: scene bounds are not finite");
    if (!(bounds.min.x <= bounds.max.x && bounds.min.y <= bounds.max.y && bounds.min.z <= bounds.max.z))
        throw Error("light rig: scene bounds are empty (min > max on some axis)");
    const bool positioned = options.placement != LightPlacement::Directional;
    if (positioned && glm::length(bounds.max - bounds.min) == 0.0)
        throw Error("light rig: scene bounds are a single point; " + std::string(placement_name(options.placement)) +
                    " placement needs a size");
    if (options.placement == LightPlacement::Box &&
        !(bounds.min.x < bounds.max.x && bounds.min.y < bounds.max.y && bounds.min.z < bounds.max.z))
        throw Error("light rig: box placement needs bounds of positive size along every axis (use sphere for a flat scene)");
}

glm::dvec3 unit_direction(const Light& light, std::size_t index) {
    const double length = glm::length(light.direction);
    if (!(length > 0.0) || !std::isfinite(length))
        throw Error("light rig: light " + std::to_string(index) + " has no direction");
    return light.direction / length;
}

// Distance along unit d from the centre of a box of half-extents h to its surface.
double distance_to_box(const glm::dvec3& half_extent, const glm::dvec3& d) noexcept {
    double t = std::numeric_limits<double>::infinity();
    for (int axis = 0; axis < 3; ++axis)
        if (d[axis] != 0.0) t = std::min(t, half_extent[axis] / std::abs(d[axis]));
    return t;
}

}  // namespace

std::string_view placement_name(LightPlacement placement) noexcept {
    switch (placement) {
        case LightPlacement::Directional: return "directional";
        case LightPlacement::Sphere: return "sphere";
        case LightPlacement::Hemisphere: return "hemisphere";
        case LightPlacement::Box: return "box";
    }
    return "unknown";
}

LightPlacement parse_placement(std::string_view name) {
    for (LightPlacement placement : placements)
        if (placement_name(placement) == name) return placement;
    throw Error("unknown light placement \"" + std::string(name) + "\" (expected directional, sphere, hemisphere or box)");
}

LightRig place_lights(const LightSet& set, const Bounds& bounds, const RigOptions& options) {
    check_inputs(bounds, options);

    LightRig rig;
    rig.placement = options.placement;
    rig.center = bounds.center();
    rig.radius = options.radius_factor * 0.5 * glm::length(bounds.max - bounds.min);
    if (options.ambient) rig.ambient = set.residual;
    const glm::dvec3 box_half_extent = options.radius_factor * 0.5 * (bounds.max - bounds.min);

    rig.lights.reserve(set.lights.size());
    for (std::size_t i = 0; i < set.lights.size(); ++i) {
        const glm::dvec3 d = unit_direction(set.lights[i], i);
        const glm::dvec3& irradiance = set.lights[i].irradiance;
        PlacedLight placed;
        placed.direction = d;
        switch (options.placement) {
            case LightPlacement::Directional:
                placed.intensity = irradiance;
                break;
            case LightPlacement::Hemisphere:
                if (d.y < 0.0) {
                    // A light below the horizon would shine up through the floor; its light is
                    // kept as ambient, projected exactly as the residual treats every light.
                    if (options.ambient) rig.ambient.add(d, irradiance);
                    continue;
                }
                [[fallthrough]];
            case LightPlacement::Sphere:
                placed.directional = false;
                placed.position = rig.center + rig.radius * d;
                placed.intensity = irradiance * (rig.radius * rig.radius);
                break;
            case LightPlacement::Box: {
                const double distance = distance_to_box(box_half_extent, d);
                placed.directional = false;
                placed.position = rig.center + distance * d;
                placed.intensity = irradiance * (distance * distance);
                break;
            }
        }
        rig.lights.push_back(placed);
    }
    return rig;
}

}  // namespace ibl
