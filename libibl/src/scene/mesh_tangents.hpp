#pragma once
#include <vector>

#include <glm/mat3x3.hpp>
#include <glm/vec4.hpp>

#include "ibl/scene.hpp"

namespace ibl::detail {

/// Per-vertex tangents (xyz, unit, orthogonal to the normal; w = ±1, the handedness of the
/// bitangent cross(n, t) * w) along increasing u of the transformed texture coordinates
/// uv_transform * (u, v, 1), for meshes that have uvs but no tangents. Lengyel, "Computing Tangent
/// Space Basis Vectors for an Arbitrary Mesh", 2001: per-triangle ∂p/∂u and ∂p/∂v summed at the
/// vertices, then Gram-Schmidt against the normal.
std::vector<glm::vec4> compute_tangents(const Mesh& mesh, const glm::mat3& uv_transform);

}  // namespace ibl::detail
