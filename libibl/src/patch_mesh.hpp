#pragma once
// Internal: splitting radiosity surfaces into patches.
#include <vector>

#include <glm/vec3.hpp>

#include "ibl/radiosity.hpp"

namespace ibl::detail {

struct PatchMesh {
    std::vector<RadiosityPatch> patches;
    std::vector<glm::dvec3> vertices;
};

/// Checks the surfaces (ibl::Error naming the parameter or surface) and splits every triangle of a
/// subdivided surface into n² patches, n = ceil(longest edge / patch_size), sharing corners between
/// patches of one surface whose normals differ by less than 30°.
PatchMesh mesh_patches(const std::vector<RadiositySurface>& surfaces, double patch_size);

}  // namespace ibl::detail
