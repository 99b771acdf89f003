// The first paper's light selection: the pixels of largest luminance, each a light.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <string>

#include <glm/geometric.hpp>

#include "ibl/color.hpp"
#include "ibl/log.hpp"
#include "light_methods.hpp"

namespace ibl::detail {

namespace {

struct Candidate {
    float luminance;
    std::uint32_t pixel;  // y * width + x
};

// Brightest first; ties by pixel index so that the choice never depends on the sort.
bool brighter(const Candidate& a, const Candidate& b) noexcept {
    return a.luminance != b.luminance ? a.luminance > b.luminance : a.pixel < b.pixel;
}

Light pixel_light(const Probe& probe, std::uint32_t pixel) {
    const int x = int(pixel % std::uint32_t(probe.width())), y = int(pixel / std::uint32_t(probe.width()));
    const float* l = probe.radiance().pixel(x, y);
    Light light;
    light.direction = *probe.pixel_direction(x, y);
    light.solid_angle = probe.solid_angles()[pixel];
    light.irradiance = light.solid_angle * glm::dvec3(l[0], l[1], l[2]);
    return light;
}

}  // namespace

MethodLights brightest_pixel_lights(const Probe& probe, int count, double separation_degrees) {
    const std::vector<double>& omega = probe.solid_angles();
    const float* radiance = probe.radiance().data();

    // Only pixels that hold a direction can be lights (a cross's empty cells, the corners of an
    // angular map and any watermark there have zero solid angle).
    std::vector<Candidate> candidates;
    candidates.reserve(omega.size());
    for (std::size_t i = 0; i < omega.size(); ++i)
        if (omega[i] > 0.0) {
            const float* l = radiance + 3 * i;
            candidates.push_back({float(luminance(l[0], l[1], l[2])), std::uint32_t(i)});
        }
    count = clamp_light_count(count, (long long)candidates.size(), "brightest", probe);

    MethodLights result;
    if (separation_degrees <= 0.0) {
        // Only the top `count` need ordering, not millions of pixels.
        const auto top = candidates.begin() + count;
        std::nth_element(candidates.begin(), top - 1, candidates.end(), brighter);
        std::sort(candidates.begin(), top, brighter);
        for (auto c = candidates.begin(); c != top; ++c) result.lights.push_back(pixel_light(probe, c->pixel));
        return result;
    }

    // Greedy suppression: walk pixels in decreasing luminance and skip any within the angle of
    // a light already chosen. Pixels are ordered in growing batches, since near a sun most of
    // the brightest ones are suppressed and how deep the walk goes is not known in advance.
    const double min_cos = std::cos(separation_degrees * std::numbers::pi / 180.0);
    std::size_t ordered = 0;
    std::size_t batch = std::max<std::size_t>(1024, 16 * std::size_t(count));
    while (int(result.lights.size()) < count && ordered < candidates.size()) {
        const std::size_t end = std::min(candidates.size(), ordered + batch);
        std::nth_element(candidates.begin() + ordered, candidates.begin() + (end - 1), candidates.end(), brighter);
        std::sort(candidates.begin() + ordered, candidates.begin() + end, brighter);
        for (std::size_t k = ordered; k < end && int(result.lights.size()) < count; ++k) {
            const std::uint32_t p = candidates[k].pixel;
            const glm::dvec3 d = *probe.pixel_direction(int(p % std::uint32_t(probe.width())),
                                                        int(p / std::uint32_t(probe.width())));
            const bool near_chosen = std::any_of(result.lights.begin(), result.lights.end(),
                                                 [&](const Light& l) { return glm::dot(l.direction, d) > min_cos; });
            if (!near_chosen) result.lights.push_back(pixel_light(probe, p));
        }
        ordered = end;
        batch *= 4;
    }
    if (int(result.lights.size()) < count)
        warn("brightest: only " + std::to_string(result.lights.size()) + " of " + std::to_string(count) +
             " lights fit " + std::to_string(separation_degrees) + " degrees apart in probe '" + probe.name() + "'");
    return result;
}

}  // namespace ibl::detail
