#pragma once
// Internal: a bounding volume hierarchy over triangles, for the radiosity solver's visibility
// rays and for finding the patch a ray meets.
#include <cstdint>
#include <optional>
#include <vector>

#include <glm/vec3.hpp>

namespace ibl::detail {

/// Triangle indices begin .. end - 1 (empty when end ≤ begin).
struct IndexRange {
    std::uint32_t begin = 0, end = 0;
    bool contains(std::uint32_t i) const noexcept { return i >= begin && i < end; }
};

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

    /// Is anything (outside the excluded groups and the two skipped ranges) on the segment from
    /// `from` to `to`, leaving `margin` metres free at either end?
    bool occluded(const glm::dvec3& from, const glm::dvec3& to, IndexRange skip_a, IndexRange skip_b,
                  std::uint32_t excluded_groups, double margin) const;

    /// Could anything (outside the excluded groups and the two skipped ranges) block a segment
    /// that leaves triangle a on the side of its unit normal a_front and reaches triangle b on the
    /// side of b_front? That is, does a triangle reach into the convex hull of their six corners
    /// (the exact shaft between them: Haines & Wallace 1991, "Shaft Culling for Efficient
    /// Ray-Traced Radiosity") in front of both planes? Conservative: true may mean only "comes
    /// near"; false means every such segment is free, except within `tolerance` metres of the
    /// hull's faces and the two planes (where the surfaces beside a and b touch them).
    bool shaft_occupied(const glm::dvec3 (&a)[3], const glm::dvec3& a_front, const glm::dvec3 (&b)[3],
                        const glm::dvec3& b_front, IndexRange skip_a, IndexRange skip_b, std::uint32_t excluded_groups,
                        double tolerance) const;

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
                                IndexRange skip_a, IndexRange skip_b, std::uint32_t excluded_groups,
                                bool front_only) const;

    std::vector<Node> nodes_;
    std::vector<Triangle> triangles_;
};

}  // namespace ibl::detail
