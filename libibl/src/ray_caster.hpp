#pragma once
// Internal: a bounding volume hierarchy over triangles, for the radiosity solver's visibility
// rays and for finding the patch a ray meets.
#include <cstdint>
#include <optional>
#include <vector>

#include <glm/vec3.hpp>

namespace ibl::detail {

/// Binned-SAH BVH (Wald 2007, "On fast Construction of SAH-based Bounding Volume Hierarchies",
/// IEEE Symposium on Interactive Ray Tracing) over triangles stored in single precision: visibility
/// needs no more, and half the memory keeps more of the tree in cache. Each triangle carries the
/// index it was given and a group (0..31); queries skip the groups set in a mask.
class TriangleBvh {
public:
    struct Hit {
        std::uint32_t triangle;  ///< Index in the input.
        float t;                 ///< Distance along the (unit) direction.
        float u, v;              ///< Barycentric weights of corners b and c.
    };

    /// corners: three a triangle; groups: one a triangle.
    TriangleBvh(const std::vector<glm::dvec3>& corners, const std::vector<std::uint8_t>& groups);

    /// Is anything (outside the excluded groups, other than triangles skip_a and skip_b) on the
    /// segment from `from` to `to`, leaving `margin` metres free at either end?
    bool occluded(const glm::dvec3& from, const glm::dvec3& to, std::uint32_t skip_a, std::uint32_t skip_b,
                  std::uint32_t excluded_groups, double margin) const;

    /// The nearest triangle along a ray (unit direction) with t in (t_min, t_max): from either
    /// side, or with front_only only triangles whose front faces the origin.
    std::optional<Hit> intersect(const glm::dvec3& origin, const glm::dvec3& direction, double t_min, double t_max,
                                 std::uint32_t excluded_groups, bool front_only) const;

    std::size_t size() const noexcept { return triangles_.size(); }

private:
    struct Node {
        glm::vec3 lo;
        std::uint32_t offset;  ///< Leaf: first triangle; interior: first child (the second follows it).
        glm::vec3 hi;
        std::uint16_t count;   ///< Triangles in a leaf; 0 for an interior node.
        std::uint16_t axis;    ///< Split axis, to visit the nearer child first.
    };
    /// Möller & Trumbore 1997's precomputed form: a corner and the two edges from it.
    struct Triangle {
        glm::vec3 a, e1, e2;
        std::uint32_t id;
        std::uint32_t group_bit;
    };

    template <bool AnyHit>
    std::optional<Hit> traverse(const glm::vec3& origin, const glm::vec3& direction, float t_min, float t_max,
                                std::uint32_t skip_a, std::uint32_t skip_b, std::uint32_t excluded_groups,
                                bool front_only) const;

    std::vector<Node> nodes_;
    std::vector<Triangle> triangles_;
};

}  // namespace ibl::detail
