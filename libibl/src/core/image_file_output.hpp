#pragma once
// Internal: the one way libibl writes an image file (write_image, write_composite_exr), so every
// writer replaces its target whole or not at all.
#include <filesystem>
#include <string>
#include <vector>

#include <OpenImageIO/imageio.h>

#include "ibl/image.hpp"

namespace ibl::detail {

/// Writes float pixels laid out as `spec` says (interleaved channels, row 0 at the top) with the
/// writer for `path`'s extension to a temporary name beside `path`, then renames it over the
/// target: a reader sees the old file or the whole new one, never a partial one, and a failure
/// removes the temporary. Throws ibl::Error "<path>: <what>: <reason>".
void write_image_file(const std::filesystem::path& path, const OIIO::ImageSpec& spec, const float* pixels,
                      const std::string& what);

/// One layer of a layered EXR: its name and an image of one channel (written as "<name>.Y") or
/// three ("<name>.R", "<name>.G", "<name>.B").
struct ImageLayer {
    const char* name;
    const Image& image;
};

/// Writes images of one size (one or more) as the layers of one float EXR, their channels in the order given,
/// through write_image_file. Throws ibl::Error "<path>: <what>: ..." also for a layer of another
/// size or channel count.
void write_layered_exr(const std::filesystem::path& path, const std::vector<ImageLayer>& layers, const std::string& what);

}  // namespace ibl::detail
