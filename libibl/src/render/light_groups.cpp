#include "light_groups.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <numeric>

#include <glm/geometric.hpp>

#include "ibl/color.hpp"

namespace ibl::detail {
namespace {

/// A light as seen from the scene's centre: where it is and what irradiance it gives there.
struct Seen {
    glm::dvec3 direction;   ///< Towards the light.
    glm::dvec3 irradiance;  ///< At normal incidence, at the centre.
    double distance;        ///< 0 for a directional light.
    double weight;          ///< Luminance of `irradiance`.
};

/// Strong directional lights closer than this to a stronger one join its group (1°: the sun's
/// disc is 0.53° across).
constexpr double coincident_radians = 1.0 * std::numbers::pi / 180.0;

/// What a light counts for in the means of its group and in the clustering: its strength, or a
/// share too small to matter where it has no luminance (a pure blue), so such lights still count
/// evenly among themselves.
double weight_of(const Seen& s) { return std::max(s.weight, 1e-30); }

Seen seen_from(const PlacedLight& light, const glm::dvec3& centre) {
    if (light.directional) {
        const glm::dvec3 e = light.intensity;
        return {glm::normalize(light.direction), e, 0.0, luminance(e)};
    }
    const glm::dvec3 d = light.position - centre;
    const double r = std::max(glm::length(d), 1e-9);
    const glm::dvec3 e = light.intensity / (r * r);
    return {d / r, e, r, luminance(e)};
}

LightGroup make_group(const LightRig& rig, const std::vector<Seen>& seen, std::vector<std::size_t> members,
                      const glm::dvec3& centre) {
    LightGroup g;
    if (members.size() == 1) {
        const PlacedLight& light = rig.lights[members[0]];
        g.directional = light.directional;
        g.direction = seen[members[0]].direction;
        g.position = light.position;
        g.specular_intensity = g.diffuse_intensity = light.intensity;
        g.strength = seen[members[0]].weight;
        g.members = std::move(members);
        return g;
    }
    glm::dvec3 sum_direction(0.0), e_sum(0.0);
    double weight = 0.0, distance = 0.0;
    bool directional = true;
    for (std::size_t i : members) {
        const double w = weight_of(seen[i]);
        sum_direction += w * seen[i].direction;
        e_sum += seen[i].irradiance;
        weight += w;
        distance += w * seen[i].distance;
        directional = directional && rig.lights[i].directional;
    }
    const double length = glm::length(sum_direction);
    const glm::dvec3 l = length > 0.0 ? sum_direction / length : seen[members[0]].direction;
    glm::dvec3 e_diffuse(0.0);
    double variance = 0.0, radius = 0.0;
    for (std::size_t i : members) {
        const double c = std::clamp(glm::dot(seen[i].direction, l), -1.0, 1.0);
        e_diffuse += seen[i].irradiance * std::max(c, 0.0);
        const double angle = std::acos(c);
        variance += weight_of(seen[i]) * angle * angle;
        radius = std::max(radius, angle);
    }
    g.directional = directional;
    g.direction = l;
    g.angle_variance = variance / weight;
    // The cone the members fill: for lights spread evenly over a cap of radius α the mean squared
    // angle is α²/2, so √2 times the RMS angle, never beyond the farthest member.
    g.angular_radius = std::min(radius, std::sqrt(2.0 * g.angle_variance));
    g.strength = luminance(e_sum);
    if (directional) {
        g.specular_intensity = e_sum;
        g.diffuse_intensity = e_diffuse;
    } else {
        // A point light at the members' mean distance that gives the centre the same irradiance.
        const double r = distance / weight;
        g.position = centre + l * r;
        g.specular_intensity = e_sum * (r * r);
        g.diffuse_intensity = e_diffuse * (r * r);
    }
    g.members = std::move(members);
    return g;
}

/// Spherical k-means of `lights` (indices into `seen`) into at most k clusters.
std::vector<std::vector<std::size_t>> cluster_by_direction(const std::vector<Seen>& seen,
                                                           const std::vector<std::size_t>& lights, std::size_t k) {
    // Seeds: the strongest light, then each time the light whose weighted distance to its nearest
    // seed is largest (k-means++'s choice without its randomness).
    std::vector<glm::dvec3> centres;
    std::vector<double> nearest(lights.size(), 2.0);  // 1 - cos to the nearest seed
    std::size_t next = *std::max_element(lights.begin(), lights.end(), [&](std::size_t a, std::size_t b) {
        return weight_of(seen[a]) < weight_of(seen[b]);
    });
    while (centres.size() < k) {
        centres.push_back(seen[next].direction);
        double best = 0.0;
        for (std::size_t j = 0; j < lights.size(); ++j) {
            nearest[j] = std::min(nearest[j], 1.0 - glm::dot(seen[lights[j]].direction, centres.back()));
            const double score = weight_of(seen[lights[j]]) * nearest[j];
            if (score > best) best = score, next = lights[j];
        }
        if (best <= 0.0) break;  // every light sits on a seed
    }

    std::vector<std::size_t> assignment(lights.size(), 0);
    for (int iteration = 0; iteration < 16; ++iteration) {
        bool changed = false;
        for (std::size_t j = 0; j < lights.size(); ++j) {
            std::size_t best = 0;
            double best_cos = -2.0;
            for (std::size_t c = 0; c < centres.size(); ++c) {
                const double cos = glm::dot(seen[lights[j]].direction, centres[c]);
                if (cos > best_cos) best_cos = cos, best = c;
            }
            changed = changed || assignment[j] != best;
            assignment[j] = best;
        }
        if (!changed && iteration > 0) break;
        std::vector<glm::dvec3> sums(centres.size(), glm::dvec3(0.0));
        for (std::size_t j = 0; j < lights.size(); ++j)
            sums[assignment[j]] += weight_of(seen[lights[j]]) * seen[lights[j]].direction;
        for (std::size_t c = 0; c < centres.size(); ++c)
            if (glm::length(sums[c]) > 0.0) centres[c] = glm::normalize(sums[c]);
    }
    std::vector<std::vector<std::size_t>> clusters(centres.size());
    for (std::size_t j = 0; j < lights.size(); ++j) clusters[assignment[j]].push_back(lights[j]);
    clusters.erase(std::remove_if(clusters.begin(), clusters.end(), [](const auto& c) { return c.empty(); }), clusters.end());
    return clusters;
}

}  // namespace

std::vector<LightGroup> group_lights(const LightRig& rig, const Bounds& bounds, int max_groups) {
    const glm::dvec3 centre = bounds.center();
    const std::size_t n = rig.lights.size();
    std::vector<Seen> seen;
    seen.reserve(n);
    for (const PlacedLight& light : rig.lights) seen.push_back(seen_from(light, centre));

    std::vector<LightGroup> groups;
    if (max_groups <= 0 || n <= std::size_t(max_groups)) {
        for (std::size_t i = 0; i < n; ++i) groups.push_back(make_group(rig, seen, {i}, centre));
        return groups;
    }

    const double radius = std::max(glm::length(bounds.max - bounds.min) * 0.5, 1e-6);
    std::vector<std::size_t> order(n);
    std::iota(order.begin(), order.end(), std::size_t{0});
    std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return seen[a].weight > seen[b].weight; });
    double remaining = 0.0;
    for (const Seen& s : seen) remaining += s.weight;
    std::vector<std::vector<std::size_t>> alone;
    std::vector<std::size_t> rest;
    std::size_t budget = std::size_t(max_groups);
    for (std::size_t i : order) {
        const bool inside = !rig.lights[i].directional && seen[i].distance < radius * 1.05;
        // Alone while it carries a group's share of what is left; always at least one group is
        // kept for the rest (where point lights inside the bounds beyond the budget go too).
        const bool strong = seen[i].weight > 0.0 && seen[i].weight >= remaining / double(budget);
        if (budget > 1 && (inside || strong)) {
            remaining -= seen[i].weight;
            // A probe's sun covers several texels, which a median cut splits into pieces a
            // fraction of a degree apart: one light, whose shadow is as soft as its spread.
            const auto same_sun = std::find_if(alone.begin(), alone.end(), [&](const std::vector<std::size_t>& g) {
                return rig.lights[i].directional && rig.lights[g.front()].directional &&
                       glm::dot(seen[i].direction, seen[g.front()].direction) >= std::cos(coincident_radians);
            });
            if (same_sun != alone.end()) {
                same_sun->push_back(i);
                continue;
            }
            alone.push_back({i});
            --budget;
        } else {
            rest.push_back(i);
        }
    }
    for (std::vector<std::size_t>& members : alone) groups.push_back(make_group(rig, seen, std::move(members), centre));
    // Sky and ground are clustered apart, while there are two groups to share by strength: a
    // cluster across the horizon would light the ground from below it, and the horizon is where
    // most probes change the most.
    std::vector<std::size_t> sky, below;
    double sky_weight = 0.0, below_weight = 0.0;
    for (std::size_t i : rest) {
        (seen[i].direction.y >= 0.0 ? sky : below).push_back(i);
        (seen[i].direction.y >= 0.0 ? sky_weight : below_weight) += seen[i].weight;
    }
    if (budget == 1) {
        sky.insert(sky.end(), below.begin(), below.end());
        below.clear();
    }
    std::size_t sky_groups = budget;
    if (sky.empty()) sky_groups = 0;
    else if (!below.empty()) {
        const double share = sky_weight + below_weight > 0.0 ? sky_weight / (sky_weight + below_weight) : 0.5;
        sky_groups = std::clamp<std::size_t>(std::size_t(std::lround(share * double(budget))), 1, budget - 1);
    }
    for (const auto& [lights, k] : {std::pair{sky, sky_groups}, std::pair{below, budget - sky_groups}})
        if (!lights.empty())
            for (std::vector<std::size_t>& cluster : cluster_by_direction(seen, lights, std::max<std::size_t>(k, 1)))
                groups.push_back(make_group(rig, seen, std::move(cluster), centre));
    return groups;
}

}  // namespace ibl::detail
