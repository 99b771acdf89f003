#include "shadow_plan.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

#include <glm/geometric.hpp>
#include <glm/gtc/matrix_transform.hpp>

namespace ibl::detail {
namespace {

/// An up vector not parallel to the viewing direction.
glm::dvec3 up_for(const glm::dvec3& forward) {
    return std::abs(forward.y) < 0.99 ? glm::dvec3(0, 1, 0) : glm::dvec3(1, 0, 0);
}

}  // namespace

ShadowPlan plan_shadows(const std::vector<LightGroup>& groups, const Bounds& bounds, int count, int map_size) {
    const std::size_t n = groups.size();
    ShadowPlan plan{std::vector<int>(n, -1), std::vector<int>(n, 0), {}};
    std::vector<std::size_t> order(n);
    std::iota(order.begin(), order.end(), std::size_t{0});
    const glm::dvec3 centre = bounds.center();
    std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return groups[a].strength > groups[b].strength; });
    const std::size_t shadowed = count < 0 ? n : std::min(n, std::size_t(count));
    // The bounding sphere, a little larger so geometry on it is not clipped by the far plane.
    const double radius = std::max(glm::length(bounds.max - bounds.min) * 0.5, 1e-6) * 1.01;
    const double texels = double(map_size);

    const auto add = [&](const glm::dmat4& projection, const glm::dmat4& view, glm::dvec4 texel, glm::dvec4 depth) {
        plan.views.push_back({glm::mat4(projection * view), glm::vec4(texel), glm::vec4(depth)});
    };
    for (std::size_t k = 0; k < shadowed; ++k) {
        const std::size_t i = order[k];
        const LightGroup& group = groups[i];
        if (group.strength <= 0.0) continue;
        plan.first_layer[i] = int(plan.views.size());
        if (group.directional) {
            const glm::dvec3 l = glm::normalize(group.direction);
            const glm::dvec3 eye = centre + l * (2.0 * radius);
            add(glm::ortho(-radius, radius, -radius, radius, radius, 3.0 * radius), glm::lookAt(eye, centre, up_for(l)),
                {2.0 * radius / texels, 0.0, 0.0, 0.0}, {radius, 3.0 * radius, 2.0 * radius, 0.0});
            plan.layer_count[i] = 1;
            continue;
        }
        const glm::dvec3 to_centre = centre - group.position;
        const double distance = glm::length(to_centre);
        if (distance > radius * 1.05) {
            // A cone from the light that just holds the sphere: half-angle asin(r / d).
            const double half_angle = std::asin(radius / distance);
            const glm::dvec3 forward = to_centre / distance;
            add(glm::perspective(2.0 * half_angle, 1.0, distance - radius, distance + radius),
                glm::lookAt(group.position, centre, up_for(forward)), {0.0, 2.0 * std::tan(half_angle) / texels, 0.0, 0.0},
                {distance - radius, distance + radius, 0.0, 1.0});
            plan.layer_count[i] = 1;
            continue;
        }
        // Inside the sphere: six faces, as OpenGL orders cube faces.
        const glm::dvec3 axes[6] = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
        const double far_plane = distance + radius, near_plane = far_plane * 1e-4;
        for (const glm::dvec3& axis : axes)
            add(glm::perspective(std::acos(-1.0) / 2.0, 1.0, near_plane, far_plane),
                glm::lookAt(group.position, group.position + axis, up_for(axis)), {0.0, 2.0 / texels, 0.0, 0.0},
                {near_plane, far_plane, 0.0, 1.0});
        plan.layer_count[i] = 6;
    }
    return plan;
}

}  // namespace ibl::detail
