#pragma once
#include <filesystem>
#include <string>

#include "ibl/export.hpp"
#include "ibl/image.hpp"

namespace ibl {

/// An image read from a file, with the facts about the file that later stages need.
struct ImageFile {
    Image image;               ///< Linear float RGB (or the file's channel count when not 3/4).
    std::string texture_format;  ///< OpenImageIO's "textureformat" (from OpenEXR's envmap attribute), or empty.
    bool linearised_from_srgb = false;  ///< True when an integer (LDR) file was decoded from sRGB.
};

/// Reads any image OpenImageIO reads (.hdr, .exr, .pfm, .tif, .png, .jpg, ...) as linear float.
/// For EXR files the data window is read (OpenEXR cube maps keep all six faces there). Integer
/// (LDR) files are linearised from sRGB and a warning says so. An alpha channel is dropped.
/// Throws ibl::Error naming the file for a missing, unreadable, truncated or zero-sized image.
IBL_API ImageFile read_image(const std::filesystem::path& path);

/// What the values handed to write_image are, which decides how they are stored.
enum class ImageEncoding {
    /// Scene-linear light: float formats (.exr, .hdr, .pfm, .tif) store it as it is; 8-bit-only
    /// formats (.png, .jpg, ...) store it clamped to [0,1], tagged linear.
    Linear,
    /// Scene-linear light for a display: clamped to [0,1], sRGB-encoded, stored 8-bit (any
    /// format but .exr, .hdr and .pfm, which hold floats only) and tagged sRGB.
    Srgb,
    /// Values already display-encoded in [0,1] (a tone mapper's or a preview's output): stored
    /// 8-bit as they are where the format allows, tagged sRGB.
    Encoded,
};

/// Writes an image, format chosen by the file's extension. The file is written to a temporary
/// name beside the target and renamed over it, so it appears whole or not at all. Throws
/// ibl::Error naming the file when writing fails.
IBL_API void write_image(const Image& image, const std::filesystem::path& path,
                         ImageEncoding encoding = ImageEncoding::Linear);

}  // namespace ibl
