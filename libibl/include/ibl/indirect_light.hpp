#pragma once
#include <cstddef>
#include <functional>

#include <glm/vec3.hpp>

#include "ibl/export.hpp"
#include "ibl/light_rig.hpp"
#include "ibl/scene.hpp"

namespace ibl {

/// How bake_indirect_light works (docs/indirect-light.md).
struct IndirectLightOptions {
    /// The refined mesh's longest edge in metres: the indirect light is carried at vertices, so
    /// this is the finest detail it can show. 0: the scene's bounding-box diagonal / 64.
    double spacing = 0.0;
    /// Gather rays a vertex (16..4096); fewer where the vertices times the rays would pass
    /// max_rays, which bounds the time and the memory (12 bytes a ray that meets a surface).
    int rays = 128;
    std::size_t max_rays = 8'000'000;
    /// Refinement stops before the scene passes this many triangles (a warning says so).
    std::size_t max_triangles = 1'000'000;
    /// Bounces are added until those still to come (estimated from the last one and the mean
    /// albedo) would change the indirect light by at most this share of it; in (0, 1).
    double threshold = 0.005;
    /// Called on the calling thread with a never decreasing fraction done, last with 1.
    std::function<void(double fraction_done)> progress;
};

/// Throws ibl::Error naming the option that is out of range.
IBL_API void validate(const IndirectLightOptions& options);

/// What a bake did.
struct IndirectLightReport {
    std::size_t vertices = 0;      ///< Vertices that gathered (the opaque meshes' of the refined scene).
    std::size_t triangles = 0;     ///< Triangles of the refined scene.
    int rays = 0;                  ///< Gather rays a vertex.
    int bounces = 0;               ///< Bounces of light between surfaces that were summed.
    double seconds = 0.0;
    /// Area-weighted means over the opaque surfaces: the lights' irradiance (shadowed) and the
    /// indirect irradiance the bake adds (luminance, W/m²).
    double mean_direct = 0.0, mean_indirect = 0.0;
};

/// The light the scene's surfaces reflect onto each other under `rig` (diffuse interreflection,
/// every bounce), which the renderer does not compute: returns a copy of `scene` whose opaque
/// meshes are refined until no edge is longer than options.spacing (longest-edge bisection: no
/// T-junctions, attributes interpolated) and carry Mesh::indirect_irradiance, which the renderer
/// adds to its lights' light (albedo / π times it). Each vertex gathers by cosine-distributed
/// rays: what they meet sends its radiosity B = E1 + ρ (E_direct + E_indirect), the lights'
/// direct irradiance taken with a shadow ray to each light and the rig's ambient by the rays that
/// leave the scene; the bounces are summed by Jacobi iteration over the rays' hits (Monte Carlo
/// form factors, Sillion & Puech 1994, "Radiosity and Global Illumination", ch. 4). Albedo ρ: the
/// material's diffuse colour times its map's mean and the vertex colour; E1: π times its emission.
/// Surfaces are one-sided to the bake (the side their normals face); transparent meshes
/// (opacity < 1) neither block nor reflect and get none. Throws ibl::Error for options out of
/// range or a scene without opaque triangles.
IBL_API Scene bake_indirect_light(const Scene& scene, const LightRig& rig, const IndirectLightOptions& options = {},
                                  IndirectLightReport* report = nullptr);

}  // namespace ibl
