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
    /// Bit g set: group g does not occlude (visibility_mask() of the solve's excluded groups).
    std::uint32_t excluded_groups;
    double margin;                  ///< Metres left free at both ends of a visibility ray.
};

/// The groups that do not occlude, given those a solve leaves out: those, and the distant
/// hemisphere, whose triangles all lie on one far sphere, so that no segment from the scene to one
/// of them (or between the scene and any) passes through another.
std::uint32_t visibility_mask(std::uint32_t excluded_groups) noexcept;

/// Unoccluded form factor from the differential area at point x (unit normal n) to a planar polygon,
/// exact (Lambert's contour formula): the polygon is clipped to the half-space in front of x first.
/// `corners` must be the polygon's corners in order; count ≤ 3.
double point_polygon_form_factor(const glm::dvec3& x, const glm::dvec3& n, const glm::dvec3* corners, int count);

/// Visibility samples on a shooter are the centroids of its split² sub-triangles, split at most
/// this: one at each patch centroid of the largest shooting patch.
inline constexpr int max_visibility_split = 1 << max_shooter_levels;

/// A triangle that shoots: a patch, or a shooting patch made of the patches in `patches`.
struct ShooterTriangle {
    glm::dvec3 corners[3];
    glm::dvec3 normal;    ///< Unit, front side.
    glm::dvec3 centroid;
    double area;
    IndexRange patches;   ///< Skipped by its visibility rays.
    int min_split;        ///< At least min_split² visibility samples on it.
};

/// A shooting patch as a shooter; `emits`: it has E1 > 0 (a lamp's light part).
ShooterTriangle shooter_of(const PatchTreeNode& node, bool emits);

/// F from the differential area at x (unit normal n) to the shooter, ignoring occluders; 0 when x
/// is behind the shooter's plane.
double unoccluded_form_factor(const glm::dvec3& x, const glm::dvec3& n, const ShooterTriangle& shooter);

/// How finely visibility samples the shooter from x: split² samples (1 ≤ split ≤ max_visibility_split).
int visibility_split(const glm::dvec3& x, const ShooterTriangle& shooter);

/// The share of the shooter the point x (unit normal n) sees, from rays to the centroids of the
/// shooter's split² sub-triangles, each weighted by its disc form factor (Wallace et al. 1989).
/// The rays ignore the patches in `own` (those x lies on) besides the shooter's.
double visible_share(const FormFactorScene& scene, const glm::dvec3& x, const glm::dvec3& n, IndexRange own,
                     const ShooterTriangle& shooter, int split);
/// The same from patch `receiver`'s centroid.
double visible_share(const FormFactorScene& scene, std::uint32_t receiver, const ShooterTriangle& shooter, int split);

/// Could something block a visibility ray from the node's patches to the shooter's sample points?
/// Rays run from patch centroids to sample points inside the shooter (form_factor), so the shaft
/// (TriangleBvh::shaft_occupied) joins the triangles that hold just those: the node shrunk about
/// its centroid until its corners are its corner patches' centroids, and the shooter until they
/// are its corner samples' at the finest split. The surfaces that meet either along an edge (the
/// floor around a patch, the wall on it) then lie outside the shaft instead of touching it.
bool shaft_occupied(const FormFactorScene& scene, const PatchTreeNode& node, const ShooterTriangle& shooter);

/// Where a node and a shooter lie for each other: Away when either is wholly behind (or in) the
/// other's plane, so no light passes; Ahead when each is wholly in front of the other; else Partly.
enum class Facing { Away, Partly, Ahead };
Facing facing(const PatchTreeNode& node, const ShooterTriangle& shooter);

/// The exact unoccluded factors to the shooter from a node's corners and centroid (each with the
/// node's normal).
struct CornerFactors {
    double at_corner[3];
    double at_centroid;
    double mean() const noexcept { return (at_corner[0] + at_corner[1] + at_corner[2]) / 3.0; }
    /// How far the factor departs from linear over the node: |centroid - mean of corners| / centroid.
    double departure() const noexcept;
};
CornerFactors corner_form_factors(const PatchTreeNode& node, const ShooterTriangle& shooter);

/// F from the centroid of patch `receiver` to a shooter: exact unoccluded factor times the visible
/// share of the shooter.
double form_factor(const FormFactorScene& scene, std::uint32_t receiver, const ShooterTriangle& shooter);

/// The same for a shooter that is one patch.
double patch_form_factor(const FormFactorScene& scene, std::uint32_t receiver, std::uint32_t shooter);

}  // namespace ibl::detail
