#pragma once
// Internal: a material's diffuse reflectance as one colour, for the light a surface reflects on
// the whole (the compositor's radiosity surfaces, the indirect-light bake).
#include <glm/vec3.hpp>

#include "ibl/scene.hpp"

namespace ibl::detail {

/// The material's diffuse colour texture, or null (no map, an index out of range, an empty image
/// or a texture that is not a colour map).
const Texture* diffuse_texture(const Scene& scene, const Material& material);

/// The material's diffuse colour times its colour map's mean (its RGB, or its one channel).
glm::dvec3 mean_diffuse(const Scene& scene, const Material& material);

}  // namespace ibl::detail
