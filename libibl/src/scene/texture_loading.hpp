#pragma once
// Internal: finding and decoding the texture files a model names.
#include <cstddef>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "ibl/image.hpp"
#include "ibl/scene.hpp"

namespace ibl::detail {

/// Resolves a texture name as a model file writes it (Windows separators, DOS 8.3 names, any
/// case) to a file on disk: the name relative to the model's folder as written, then the same
/// path matched ignoring case one component at a time (3DS files name IMAGE1.JPG for
/// image1.jpg), then the bare file name in the model's folder, exactly and ignoring case.
/// Empty when nothing matches.
std::optional<std::filesystem::path> find_texture_file(const std::filesystem::path& model_folder,
                                                       const std::string& name);

/// Decodes a texture file for its kind, unlike read_image, which linearises every 8-bit file:
/// Color: RGB or RGBA (grey is widened), colour channels linearised from sRGB when the file is
/// integer-valued, alpha kept as stored; Height: one channel, the raw values (the Rec.709
/// luminance of a colour file); Normal: RGB raw. Throws ibl::Error naming the file when it is
/// not an image OpenImageIO can decode.
Image decode_texture_file(const std::filesystem::path& path, TextureKind kind);

/// Pixels already decoded (`channels` raw values a pixel, 1 to 4, row 0 at the top) turned into
/// the layout and encoding of `kind` as above; `srgb_encoded` says the colour channels are sRGB.
Image texture_from_pixels(const float* pixels, int width, int height, int channels,
                          bool srgb_encoded, TextureKind kind);

/// The same for an image held in memory (a texture embedded in a glTF binary); `format_hint`
/// is its file extension ("png", "jpg") and `label` names it in errors.
Image decode_texture_memory(const void* data, std::size_t size, const std::string& format_hint,
                            TextureKind kind, const std::string& label);

}  // namespace ibl::detail
