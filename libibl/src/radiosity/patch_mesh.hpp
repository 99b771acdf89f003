#pragma once
// Internal: splitting radiosity surfaces into patches.
#include <cstdint>
#include <vector>

#include <glm/vec3.hpp>

#include "ibl/radiosity.hpp"

namespace ibl::detail {

/// A triangle of the patch hierarchy: a shooting patch, one of its quarters, ... down to one patch.
/// A node's patches are contiguous in PatchMesh::patches, so a subtree is an index range.
struct PatchTreeNode {
    static constexpr std::uint32_t no_children = ~std::uint32_t(0);

    glm::dvec3 corners[3];
    glm::dvec3 normal{0.0, 1.0, 0.0};  ///< Unit, front side.
    double area = 0.0;
    std::uint32_t first_patch = 0, patch_count = 0;
    /// The four quarters (split at the edge midpoints) are nodes first_child .. first_child + 3.
    std::uint32_t first_child = no_children;

    bool leaf() const noexcept { return first_child == no_children; }
};

/// The patches (the public RadiosityPatch, Cohen et al. 1986's "elements": where radiosity is
/// received and stored) and above them the shooting patches, each a tree of quarters.
struct PatchMesh {
    std::vector<RadiosityPatch> patches;
    std::vector<glm::dvec3> vertices;
    std::vector<PatchTreeNode> nodes;
    std::vector<std::uint32_t> shooters;       ///< Root nodes: the shooting patches.
    std::vector<std::uint32_t> patch_shooter;  ///< For each patch, its index in `shooters`.
};

/// Up to 2^max_shooter_levels patches along each edge of a shooting patch (64 patches in one).
inline constexpr int max_shooter_levels = 3;
/// The most patches a mesh may have: past it mesh_patches refuses before meshing (a patch size
/// typed in millimetres would otherwise take tens of gigabytes; 77 504 patches already take
/// minutes to solve, docs/radiosity.md).
inline constexpr double max_patches = 1e6;

/// Checks the surfaces (ibl::Error naming the parameter or surface) and splits every triangle of a
/// subdivided surface into n² patches, n = ceil(longest edge / patch_size) rounded up by at most a
/// quarter to a multiple of 2^levels, so that shooting patches of (2^levels)² patches tile it,
/// sharing corners between patches of one surface whose normals differ by less than 30°.
PatchMesh mesh_patches(const std::vector<RadiositySurface>& surfaces, double patch_size);

}  // namespace ibl::detail
