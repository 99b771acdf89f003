#include "ibl/light_set.hpp"

#include <algorithm>

#include <glm/geometric.hpp>

namespace ibl {

glm::dvec3 LightSet::light_power() const noexcept {
    glm::dvec3 sum(0.0);
    for (const Light& l : lights) sum += l.irradiance;
    return sum;
}

glm::dvec3 LightSet::irradiance(const glm::dvec3& n) const noexcept {
    glm::dvec3 e = residual.irradiance(n);
    for (const Light& l : lights) e += std::max(0.0, glm::dot(n, l.direction)) * l.irradiance;
    return e;
}

}  // namespace ibl
