#pragma once
// Internal: barycentric weights in a triangle.
#include <glm/geometric.hpp>
#include <glm/vec3.hpp>

namespace ibl::detail {

/// Weights of corners a, b, c at the projection of p onto the triangle's plane (they sum to 1;
/// all in [0, 1] inside it).
inline glm::dvec3 barycentric(const glm::dvec3& p, const glm::dvec3& a, const glm::dvec3& b, const glm::dvec3& c) {
    const glm::dvec3 e1 = b - a, e2 = c - a, d = p - a;
    const double d11 = glm::dot(e1, e1), d12 = glm::dot(e1, e2), d22 = glm::dot(e2, e2);
    const double p1 = glm::dot(d, e1), p2 = glm::dot(d, e2);
    const double det = d11 * d22 - d12 * d12;
    const double v = (d22 * p1 - d12 * p2) / det, w = (d11 * p2 - d12 * p1) / det;
    return {1.0 - v - w, v, w};
}

}  // namespace ibl::detail
