#include "diffuse_albedo.hpp"

#include <cstddef>

namespace ibl::detail {

const Texture* diffuse_texture(const Scene& scene, const Material& material) {
    const int t = material.diffuse_texture;
    if (t < 0 || std::size_t(t) >= scene.textures.size()) return nullptr;
    const Texture& texture = scene.textures[std::size_t(t)];
    return texture.kind == TextureKind::Color && !texture.image.empty() ? &texture : nullptr;
}

glm::dvec3 mean_diffuse(const Scene& scene, const Material& material) {
    glm::dvec3 diffuse(material.diffuse);
    const Texture* texture = diffuse_texture(scene, material);
    if (!texture) return diffuse;
    const Image& image = texture->image;
    glm::dvec3 sum(0.0);
    for (std::size_t i = 0; i < image.pixel_count(); ++i) {
        const float* p = image.data() + i * std::size_t(image.channels());
        sum += image.channels() >= 3 ? glm::dvec3(p[0], p[1], p[2]) : glm::dvec3(p[0]);
    }
    return diffuse * sum / double(image.pixel_count());
}

}  // namespace ibl::detail
