#pragma once
// Internal: what the CPU pass (tone_mapping.cpp) and the GPU pass (gpu_tone_mapper.cpp) share
// besides the per-pixel curves of tone_curves.hpp: which image statistics an operator reads, the
// constants its curve takes from them, and the words of the errors and warnings about the input.
// Both passes derive their constants here, in the same arithmetic, so they differ only where
// the per-pixel arithmetic of a CPU and a GPU does.
#include <cstddef>
#include <string>

#include "ibl/tone_mapping.hpp"

namespace ibl::detail {

/// Whether the operator reads the log average and the maximum (the luminance operators, and
/// every operator with auto exposure).
bool uses_statistics(const ToneMapOptions& options);
/// Whether it also reads the 1st and 99th percentiles (the Reinhard operators' auto key).
bool uses_percentiles(const ToneMapOptions& options);

/// The image-wide constants of each operator's curve.
struct ToneConstants {
    float scale = 1.0f;          ///< gamma, exposure, aces, neutral: 2^exposure (times key / Y_avg with auto exposure).
    float key = 0.18f;           ///< reinhard, reinhard-local: the key a (given or estimated).
    float to_L = 1.0f;           ///< reinhard, reinhard-local: a / Y_avg (Reinhard 2002, eq. 2).
    float white = 1.0f;          ///< reinhard: L_white in the units of L.
    float to_Lw = 1.0f;          ///< drago: 2^exposure / Y_avg.
    float Lw_max = 1.0f;         ///< drago: the largest L_w.
    float bias_exponent = 1.0f;  ///< drago: ln b / ln 0.5.
};

/// The constants for `options` from the statistics (those uses_statistics asks for; the rest
/// are not read).
ToneConstants tone_constants(const ToneMapOptions& options, const LuminanceStatistics& stats);

/// "tone mapping: the image is empty (0 x 0)".
std::string empty_image_message(int width, int height);
/// "tone mapping: 2 pixels are NaN or infinite (first at x=3, y=1)"; `first` is a pixel index.
std::string nonfinite_pixels_message(std::size_t count, std::size_t first, int width);
/// "tone mapping: 4 pixels have negative values; they are read as zero".
std::string negative_pixels_message(std::size_t count);
/// The warning for an image with no pixel above zero, whose result is black.
inline constexpr const char* kBlackImageMessage = "tone mapping: the image is black everywhere; the result is black";

}  // namespace ibl::detail
