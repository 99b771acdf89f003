#include "gl_texture.hpp"

#include <cstring>
#include <string>
#include <vector>

#include "ibl/error.hpp"

namespace ibl::detail {
namespace {

GLint max_texture_size() {
    GLint size = 0;
    glGetIntegerv(GL_MAX_TEXTURE_SIZE, &size);
    return size;
}

void check_size(const Image& image, const std::string& what) {
    if (image.empty()) throw Error(what + ": the image is empty");
    const GLint limit = max_texture_size();
    if (image.width() > limit || image.height() > limit)
        throw Error(what + ": " + std::to_string(image.width()) + "x" + std::to_string(image.height()) +
                    " is larger than this GPU's GL_MAX_TEXTURE_SIZE of " + std::to_string(limit));
}

GLenum pixel_format(int channels) {
    constexpr GLenum formats[] = {GL_RED, GL_RG, GL_RGB, GL_RGBA};
    return formats[channels - 1];
}

/// Uploads rows given bottom row first as a mipmapped, repeating texture of `internal_format`,
/// filtered trilinearly and anisotropically; `as_grey`: one or two channels read as grey (and alpha).
GLName upload_mipmapped(GLenum internal_format, int width, int height, int channels, const float* rows, bool as_grey) {
    GLName name = make_texture();
    glBindTexture(GL_TEXTURE_2D, name.id());
    glPixelStorei(GL_UNPACK_ALIGNMENT, 4);
    glPixelStorei(GL_UNPACK_ROW_LENGTH, 0);
    glTexImage2D(GL_TEXTURE_2D, 0, static_cast<GLint>(internal_format), width, height, 0, pixel_format(channels), GL_FLOAT,
                 rows);
    if (as_grey && channels == 1) {
        const GLint grey[] = {GL_RED, GL_RED, GL_RED, GL_ONE};
        glTexParameteriv(GL_TEXTURE_2D, GL_TEXTURE_SWIZZLE_RGBA, grey);
    } else if (as_grey && channels == 2) {
        const GLint grey_alpha[] = {GL_RED, GL_RED, GL_RED, GL_GREEN};
        glTexParameteriv(GL_TEXTURE_2D, GL_TEXTURE_SWIZZLE_RGBA, grey_alpha);
    }
    glGenerateMipmap(GL_TEXTURE_2D);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR_MIPMAP_LINEAR);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_REPEAT);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_REPEAT);
    // Floors and walls are mostly seen at grazing angles, where isotropic mipmaps blur.
    if (epoxy_has_gl_extension("GL_ARB_texture_filter_anisotropic") ||
        epoxy_has_gl_extension("GL_EXT_texture_filter_anisotropic"))
        glTexParameterf(GL_TEXTURE_2D, GL_TEXTURE_MAX_ANISOTROPY, 8.0f);
    glBindTexture(GL_TEXTURE_2D, 0);
    return name;
}

}  // namespace

GLName upload_texture(const Texture& texture) {
    const Image& image = texture.image;
    check_size(image, "texture '" + texture.path.string() + "'");
    const int w = image.width(), h = image.height(), c = image.channels();
    // Bottom row first: GL's first row is t = 0.
    std::vector<float> flipped(image.pixel_count() * std::size_t(c));
    const std::size_t row = std::size_t(w) * std::size_t(c);
    for (int y = 0; y < h; ++y)
        std::memcpy(flipped.data() + std::size_t(h - 1 - y) * row, image.pixel(0, y), row * sizeof(float));
    constexpr GLenum internal_formats[] = {GL_R16F, GL_RG16F, GL_RGB16F, GL_RGBA16F};
    return upload_mipmapped(internal_formats[c - 1], w, h, c, flipped.data(), true);
}

GLName upload_height_gradient(const Texture& texture) {
    const Image& image = texture.image;
    check_size(image, "bump map '" + texture.path.string() + "'");
    const int w = image.width(), h = image.height();
    // Central differences, wrapping as the map repeats; GL's row t (bottom first) is the image's
    // row h - 1 - t, so the height grows with t where it grows up the image.
    const auto height = [&](int x, int t) { return image.pixel((x + w) % w, h - 1 - (t + h) % h)[0]; };
    std::vector<float> gradient(std::size_t(w) * std::size_t(h) * 2);
    for (int t = 0; t < h; ++t)
        for (int x = 0; x < w; ++x) {
            float* g = gradient.data() + (std::size_t(t) * std::size_t(w) + std::size_t(x)) * 2;
            g[0] = (height(x + 1, t) - height(x - 1, t)) * 0.5f * float(w);
            g[1] = (height(x, t + 1) - height(x, t - 1)) * 0.5f * float(h);
        }
    return upload_mipmapped(GL_RG16F, w, h, 2, gradient.data(), false);
}

GLName upload_environment(const Image& latlong) {
    check_size(latlong, "background probe");
    GLName name = make_texture();
    glBindTexture(GL_TEXTURE_2D, name.id());
    glPixelStorei(GL_UNPACK_ALIGNMENT, 4);
    glPixelStorei(GL_UNPACK_ROW_LENGTH, 0);
    glTexImage2D(GL_TEXTURE_2D, 0, GL_RGB32F, latlong.width(), latlong.height(), 0, pixel_format(latlong.channels()),
                 GL_FLOAT, latlong.data());
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_REPEAT);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAX_LEVEL, 0);
    glBindTexture(GL_TEXTURE_2D, 0);
    return name;
}

GLName upload_environment_levels(const std::vector<Image>& levels) {
    for (const Image& level : levels) check_size(level, "reflection probe");
    GLName name = make_texture();
    glBindTexture(GL_TEXTURE_2D, name.id());
    glPixelStorei(GL_UNPACK_ALIGNMENT, 4);
    glPixelStorei(GL_UNPACK_ROW_LENGTH, 0);
    for (std::size_t k = 0; k < levels.size(); ++k)
        glTexImage2D(GL_TEXTURE_2D, GLint(k), GL_RGB32F, levels[k].width(), levels[k].height(), 0,
                     pixel_format(levels[k].channels()), GL_FLOAT, levels[k].data());
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR_MIPMAP_LINEAR);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_REPEAT);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAX_LEVEL, GLint(levels.size()) - 1);
    glBindTexture(GL_TEXTURE_2D, 0);
    return name;
}

}  // namespace ibl::detail
