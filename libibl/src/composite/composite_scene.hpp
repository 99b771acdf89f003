#pragma once
// The composite's geometry before the weights and the floor albedo are known (the second paper's
// step 1): the objects and lamps placed in the world, each lamp split into its light parts, which
// glow with the local image's colour where they project, and its body; the distant hemisphere.
// assemble() turns it into the surfaces of one radiosity solve.
#include <optional>
#include <vector>

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

#include "ibl/composite_job.hpp"
#include "ibl/image.hpp"
#include "ibl/radiosity.hpp"
#include "ibl/scene.hpp"
#include "pixel_camera.hpp"

namespace ibl::detail {

/// The colour of pixel (x, y) of an image of three channels or more.
inline glm::dvec3 pixel_rgb(const Image& image, int x, int y) {
    const float* p = image.pixel(x, y);
    return {p[0], p[1], p[2]};
}

/// The mesh an object surface was made from: its material (for the highlights), its vertex
/// normals in the world (for the shading normal; empty when the mesh has none), and its diffuse
/// texture with the texture coordinates (uv_transform applied; empty without a texture).
struct ObjectMesh {
    Material material;
    std::vector<glm::dvec3> normals;
    const Texture* texture = nullptr;
    std::vector<glm::dvec2> uvs;
};

/// What the job's geometry turns into before weights and albedo are known: lamps split into
/// light and body surfaces, each light part with the local image's mean RGB where it projects.
struct PreparedScene {
    std::vector<RadiositySurface> objects;
    std::vector<ObjectMesh> object_meshes;  ///< One an object surface, in the same order.
    std::vector<RadiositySurface> lamp_bodies;
    std::vector<RadiositySurface> lamp_lights;   ///< emission = local RGB × π (radiance to exitance).
    std::vector<glm::dvec3> lamp_rgb;            ///< One a lamp: the local RGB its light parts show.
    std::optional<RadiositySurface> hemisphere;  ///< At distant weight 1.
};

/// The job's objects, lamps and distant hemisphere (centred on `probe_center`). Throws ibl::Error
/// naming the field for an object that reaches below the floor, a lamp light part name that is
/// not in its model, a lamp without a light part or whose light part projects outside the local
/// image; warns when the camera sees none of a lamp's light part.
PreparedScene prepare(const CompositeJob& job, const PixelCamera& camera, const glm::dvec3& probe_center);

/// The surfaces of one solve: the floor of the albedo given, the objects when asked for, the
/// lamps with their light parts' E1 times near_weight, the hemisphere's times distant_weight.
std::vector<RadiositySurface> assemble(const CompositeJob& job, const PreparedScene& scene, const glm::dvec3& floor_albedo,
                                       double near_weight, double distant_weight, bool with_objects);

}  // namespace ibl::detail
