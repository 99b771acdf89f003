#pragma once
// Internal: opening an image with OpenImageIO for libibl's readers (probes, photographs, textures),
// so that every one of them picks its decoder the same careful way and refuses an absurd size
// before a pixel is read.
#include <memory>
#include <string>

#include <OpenImageIO/imageio.h>

namespace ibl::detail {

/// OpenImageIO's message without its trailing newlines; `otherwise` where it gave none.
std::string oiio_message(std::string message, const std::string& otherwise = "unknown OpenImageIO error");

/// Throws ibl::Error "image of WxHxC floats is too large" where an image of that size would
/// exceed what an ibl::Image holds (2^31 - 1 floats).
void check_image_size(long long width, long long height, int channels);

/// A reader with `name` open: the decoder its extension names, or where that one refuses the
/// file, the first of the common formats (OpenEXR, Radiance HDR, PNG, JPEG, TIFF, PFM and PNM,
/// Targa, BMP) that takes it. Not every decoder OpenImageIO has, as ImageInput::open tries:
/// LibRaw's (camera raw) took a 2 kB file with an Apple QuickTake signature for a picture of
/// gigabytes and filled 5 GB before it failed (fuzz_probe; fuzz/regressions/). A camera raw
/// file is still read under its own extension. Bytes in memory come through `proxy`, whose
/// `name` only gives the extension. Throws ibl::Error "<label>: cannot read <what>: <why>" where
/// no decoder opens it, "<label>: <what> has no pixels" and "<label>: image of WxHxC floats is
/// too large" (for its first `max_channels` channels) from its header.
std::unique_ptr<OIIO::ImageInput> open_image_input(const std::string& name, const std::string& label,
                                                   const std::string& what, int max_channels,
                                                   OIIO::Filesystem::IOProxy* proxy = nullptr);

/// Decodes the first `channels` channels of `input`'s image as floats into `pixels` (width x
/// height x channels, rows from the top). Throws ibl::Error "<label>: cannot decode <what>
/// (truncated or corrupt?): <why>", or "<label>: cannot decode <what>: out of memory for the WxH
/// pixels its header gives" where the decoder's own buffers, sized by the header, cannot be had
/// (std::bad_alloc from inside OpenImageIO: fuzz_probe's PFM of width 8888888).
void decode_pixels(OIIO::ImageInput& input, int channels, float* pixels, const std::string& label, const std::string& what);

}  // namespace ibl::detail
