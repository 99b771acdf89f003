#pragma once
// Tone mapping: linear HDR images (a render, a probe, a composite) to display images.
// docs/tone-mapping.md gives every operator's formula, the defaults and the comparison with
// Debian's pfstmo.
#include <cstddef>
#include <string_view>
#include <vector>

#include "ibl/export.hpp"
#include "ibl/image.hpp"

namespace ibl {

/// The tone mapping operators. Each maps linear Rec.709 RGB to display values in [0, 1].
enum class ToneOperator {
    /// The first paper's global operator: scale, gamma (1.8 by default), clamp.
    Gamma,
    /// Exposure in stops, clamp, the sRGB transfer function.
    Exposure,
    /// Reinhard, Stark, Shirley & Ferwerda, "Photographic Tone Reproduction for Digital Images",
    /// SIGGRAPH 2002, global operator (their eq. 4) with key a and white point L_white.
    Reinhard,
    /// The same paper's local dodging and burning (their eqs. 5-9): each pixel is divided by the
    /// average of the largest centre-surround scale around it that shows no strong contrast.
    ReinhardLocal,
    /// Drago, Myszkowski, Annen & Chiba, "Adaptive Logarithmic Mapping for Displaying High
    /// Contrast Scenes", Eurographics 2003 (their eq. 4), with bias b.
    Drago,
    /// Narkowicz's 2015 rational fit to the ACES filmic reference (RRT + sRGB ODT), per channel.
    Aces,
    /// Khronos PBR Neutral tone mapper (Khronos 3D Commerce, 2024), per colour.
    Neutral,
};

IBL_API std::string_view tone_operator_name(ToneOperator op) noexcept;  ///< "gamma", ..., "reinhard-local", ...
IBL_API ToneOperator parse_tone_operator(std::string_view name);          ///< Throws ibl::Error listing the names.
IBL_API std::vector<ToneOperator> all_tone_operators();                   ///< In declaration order.

/// Parameters of tone_map. Each is read only by the operators its comment names; a value out of
/// its range makes tone_map throw ibl::Error naming the parameter and the range.
struct ToneMapOptions {
    ToneOperator op = ToneOperator::Reinhard;
    /// All but reinhard and reinhard-local: the image is multiplied by 2^exposure first (for drago,
    /// its luminance relative to the log average). [-40, 40] stops.
    double exposure = 0.0;
    /// gamma, exposure, aces, neutral: multiply the image so its log-average luminance becomes
    /// `key` (before `exposure`, which then acts as exposure compensation).
    bool auto_exposure = false;
    /// reinhard, reinhard-local (and auto_exposure): the key a, the display value the log-average
    /// luminance maps to before compression (Reinhard 2002: 0.18 for a normal-key scene). (0, 1].
    double key = 0.18;
    /// reinhard, reinhard-local: estimate the key from the image instead (Reinhard, "Parameter
    /// Estimation for Photographic Tone Reproduction", JGT 7(1), 2002).
    bool auto_key = false;
    /// reinhard: L_white, the smallest key-scaled luminance that maps to 1 (white), in the units of
    /// the key-scaled luminance L = a Y / Y_avg. 0 (the default) takes the image's largest L, as the
    /// paper suggests and pfstmo_reinhard02 does; infinity gives L / (1 + L). 0 or > 0.
    double white = 0.0;
    /// reinhard-local: sharpening phi of the activity measure (Reinhard 2002 use 8). (0, 100].
    double phi = 8.0;
    /// reinhard-local: activity threshold epsilon that stops the scale search. (0, 1].
    double epsilon = 0.05;
    /// reinhard-local: number of scales s = 1.6^i, i = 0 .. scales-1 (8: 1 to 27 pixels, the
    /// surround of the last one 43, Reinhard 2002's range). [1, 12].
    int scales = 8;
    /// drago: bias b of the adaptive logarithmic base (Drago 2003 recommend 0.7 to 0.9). (0, 1].
    double bias = 0.85;
    /// gamma: display gamma the output is encoded with (the first paper's 1.8). [0.2, 5].
    double gamma = 1.8;
    /// reinhard, reinhard-local, drago (the luminance operators): colour out = L_out (C / L_in)^s
    /// (Schlick 1994; Mantiuk et al. 2009, "Color Correction for Tone Mapping"). 1 keeps the
    /// chromaticity, 0 gives grey. [0, 2].
    double saturation = 1.0;
};

/// The luminance figures the operators adapt to, over the pixels whose luminance is above zero.
struct LuminanceStatistics {
    double log_average = 0.0;   ///< exp(mean(ln Y)) over Y > 0 (0 when none).
    double minimum = 0.0;       ///< Smallest Y > 0.
    double maximum = 0.0;       ///< Largest Y.
    double low = 0.0;           ///< 1st percentile of Y > 0 (auto key's L_min).
    double high = 0.0;          ///< 99th percentile of Y > 0 (auto key's L_max).
    std::size_t black_pixels = 0;  ///< Pixels with Y <= 0, left out of the figures above.
};

/// Luminance statistics of a 1-, 3- or 4-channel linear image (negative values count as 0).
/// Throws ibl::Error for an empty image or NaN/infinite pixels.
IBL_API LuminanceStatistics luminance_statistics(const Image& image);

/// Reinhard's key estimate (JGT 2002): a = 0.18 * 4^((2 log2 Y_avg - log2 L_min - log2 L_max) /
/// (log2 L_max - log2 L_min)), with L_min, L_max the statistics' `low` and `high`; 0.18 when they
/// are equal.
IBL_API double estimate_key(const LuminanceStatistics& stats) noexcept;

/// Checks the options (throws ibl::Error naming the first parameter out of range).
IBL_API void validate(const ToneMapOptions& options);

/// Tone maps a linear image (1 channel: grey; 3: RGB; 4: RGB and an alpha that is ignored) and
/// returns a 3-channel image of display-encoded values in [0, 1]: sRGB-encoded, or encoded with
/// `options.gamma` for the gamma operator. Write it with write_image(..., ImageEncoding::Encoded),
/// which stores it 8-bit as it is (PNG, JPEG, TIFF), tagged sRGB.
///
/// The log-average luminance leaves out black pixels (Y = 0), so a render's empty background
/// does not darken the key. Bad input: an empty image or NaN/infinite pixels throw ibl::Error
/// (naming the count and the first one); negative values are set to zero with a warning; an
/// image black everywhere gives a black image with a warning. Threaded (ibl::set_thread_count).
IBL_API Image tone_map(const Image& hdr, const ToneMapOptions& options = {});

}  // namespace ibl
