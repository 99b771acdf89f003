#pragma once
// Internal: what a RadiosityModel shares between its copies and solutions.
#include <cstdint>
#include <vector>

#include "ibl/radiosity.hpp"
#include "patch_mesh.hpp"
#include "ray_caster.hpp"

namespace ibl::detail {

struct RadiosityModelData {
    /// Meshes the surfaces (checking them) and builds the BVH over the patches.
    RadiosityModelData(std::vector<RadiositySurface> surfaces, double patch_size);

    std::vector<RadiositySurface> surfaces;
    double patch_size = 0.0;
    PatchMesh mesh;
    TriangleBvh bvh;
    /// Free length at both ends of a visibility ray: enough to step off the surfaces it joins in
    /// single precision, far below a patch.
    double margin = 0.0;
};

/// Bit g set for every group g in the list.
std::uint32_t group_mask(const std::vector<SurfaceGroup>& groups) noexcept;

}  // namespace ibl::detail
