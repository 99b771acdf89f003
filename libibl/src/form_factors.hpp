#pragma once
// Internal: the form factor from a point to a patch, with visibility.
#include <cstdint>

#include <glm/vec3.hpp>

#include "patch_mesh.hpp"
#include "ray_caster.hpp"

namespace ibl::detail {

/// What the estimator needs besides the two patches.
struct FormFactorScene {
    const PatchMesh& mesh;
    const TriangleBvh& bvh;
    std::uint32_t excluded_groups;  ///< Bit g set: group g neither occludes nor takes part.
    double margin;                  ///< Metres left free at both ends of a visibility ray.
};

/// Unoccluded form factor from the differential area at point x (unit normal n) to a planar polygon,
/// exact (Lambert's contour formula): the polygon is clipped to the half-space in front of x first.
/// `corners` must be the polygon's corners in order; count ≤ 3.
double point_polygon_form_factor(const glm::dvec3& x, const glm::dvec3& n, const glm::dvec3* corners, int count);

/// F from the centroid of patch `receiver` to patch `shooter`: exact unoccluded factor times the
/// visible share of the shooter, estimated with rays to sample points on it.
double patch_form_factor(const FormFactorScene& scene, std::uint32_t receiver, std::uint32_t shooter);

}  // namespace ibl::detail
