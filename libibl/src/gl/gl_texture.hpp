#pragma once
#include <vector>

#include "gl_name.hpp"
#include "ibl/image.hpp"
#include "ibl/scene.hpp"

namespace ibl::detail {

/// A material texture as a mipmapped, repeating 2D texture. Values go up as half floats
/// (R16F..RGBA16F) exactly as Texture::image holds them: colour textures are already linear there,
/// so no sRGB decoding happens on the GPU, and heights keep 11 bits of gradient precision that an
/// 8-bit format would lose. Rows are flipped so that texture coordinate (0, 0) is the image's
/// bottom-left corner: OpenGL's convention and that of 3DS, OBJ and Assimp's output. One-channel
/// images read as grey (r, r, r, 1). Throws ibl::Error naming the texture when it is empty or
/// larger than GL_MAX_TEXTURE_SIZE.
GLName upload_texture(const Texture& texture);

/// A bump map (TextureKind::Height) as the gradient of its height per unit of texture coordinate,
/// (∂h/∂u, ∂h/∂v) in RG16F, by central differences one texel apart, mipmapped and repeating like
/// upload_texture's: material.glsl reads one filtered gradient where four height taps cost four
/// anisotropic lookups. Mipmaps average the gradient, which is the gradient of the averaged height.
/// Throws ibl::Error as upload_texture does.
GLName upload_height_gradient(const Texture& texture);

/// A lat-long environment for the background as RGB32F (the sun may exceed the half-float
/// range), row 0 at t = 0 so the shader's v = acos(d.y)/π addresses rows
/// directly, wrapping in s, bilinear without mipmaps.
GLName upload_environment(const Image& latlong);

/// Lat-long environment levels (each half the size of the one before, as a mipmap's) as one
/// RGB32F texture with those mip levels, filtered trilinearly, wrapping in s.
GLName upload_environment_levels(const std::vector<Image>& levels);

}  // namespace ibl::detail
