// Tone mapping: options, image statistics, and the per-pixel pass that applies each operator's
// curve (tone_curves.hpp) with the image-wide figures it needs.
#include "ibl/tone_mapping.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <mutex>
#include <string>
#include <utility>

#include "ibl/error.hpp"
#include "ibl/log.hpp"
#include "core/parallel_for.hpp"
#include "tone_curves.hpp"
#include "tone_parameters.hpp"
#include "tonemap_local.hpp"

namespace ibl {

namespace {

constexpr std::array<std::pair<ToneOperator, std::string_view>, 7> kOperators{{
    {ToneOperator::Gamma, "gamma"},
    {ToneOperator::Exposure, "exposure"},
    {ToneOperator::Reinhard, "reinhard"},
    {ToneOperator::ReinhardLocal, "reinhard-local"},
    {ToneOperator::Drago, "drago"},
    {ToneOperator::Aces, "aces"},
    {ToneOperator::Neutral, "neutral"},
}};

constexpr std::int64_t kPixelGrain = 1 << 14;

std::string format_number(double v) {
    if (std::isnan(v)) return "nan";
    if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
    std::string s = std::to_string(v);
    s.erase(s.find_last_not_of('0') + 1);
    if (s.back() == '.') s.pop_back();
    return s;
}

/// Throws unless lo <= v <= hi (lo < v when open_low): "tone mapping: key must be in (0, 1], got 2".
void check_range(std::string_view name, double v, double lo, double hi, bool open_low = false) {
    const bool ok = std::isfinite(v) && (open_low ? v > lo : v >= lo) && v <= hi;
    if (!ok)
        throw Error("tone mapping: " + std::string(name) + " must be in " + (open_low ? "(" : "[") +
                    format_number(lo) + ", " + format_number(hi) + "], got " + format_number(v));
}

/// A pixel's colour as linear RGB, grey images repeated over three channels, negatives at zero
/// (scan_pixels has warned about them).
glm::vec3 read_rgb(const float* p, int channels) {
    const glm::vec3 c = channels >= 3 ? glm::vec3(p[0], p[1], p[2]) : glm::vec3(p[0]);
    return glm::max(c, glm::vec3(0.0f));
}

/// The colour channels (alpha aside) that tone mapping reads.
int colour_channels(const Image& image) { return image.channels() >= 3 ? 3 : 1; }

/// Rejects empty images and NaN/infinite pixels; warns about negative ones (which read_rgb zeroes).
void scan_pixels(const Image& image) {
    if (image.empty()) throw Error(detail::empty_image_message(image.width(), image.height()));
    const int channels = image.channels();
    const int used = colour_channels(image);
    std::mutex m;
    std::size_t nonfinite = 0, negative = 0;
    std::size_t first_bad = std::numeric_limits<std::size_t>::max();
    detail::parallel_for(std::int64_t(image.pixel_count()), [&](std::int64_t b, std::int64_t e) {
        std::size_t bad = 0, neg = 0, first = std::numeric_limits<std::size_t>::max();
        for (std::int64_t i = b; i < e; ++i) {
            const float* p = image.data() + std::size_t(i) * std::size_t(channels);
            bool is_bad = false, is_neg = false;
            for (int c = 0; c < used; ++c) {
                is_bad |= !std::isfinite(p[c]);
                is_neg |= p[c] < 0.0f;
            }
            if (is_bad && first == std::numeric_limits<std::size_t>::max()) first = std::size_t(i);
            bad += is_bad;
            neg += is_neg && !is_bad;
        }
        std::lock_guard lock(m);
        nonfinite += bad;
        negative += neg;
        first_bad = std::min(first_bad, first);
    }, kPixelGrain);
    if (nonfinite > 0) throw Error(detail::nonfinite_pixels_message(nonfinite, first_bad, image.width()));
    if (negative > 0) warn(detail::negative_pixels_message(negative));
}

/// Luminance of every pixel (negatives at zero).
std::vector<float> luminance_plane(const Image& image) {
    std::vector<float> Y(image.pixel_count());
    const int channels = image.channels();
    detail::parallel_for(std::int64_t(Y.size()), [&](std::int64_t b, std::int64_t e) {
        for (std::int64_t i = b; i < e; ++i)
            Y[std::size_t(i)] = detail::luminance709(read_rgb(image.data() + std::size_t(i) * std::size_t(channels), channels));
    }, kPixelGrain);
    return Y;
}

/// Statistics of a luminance plane; the percentiles (a partial sort of a copy) only when asked.
/// Partial sums are kept per fixed block and added in order, so the figures (and every image
/// made from them) are the same whatever the thread count.
LuminanceStatistics statistics_of(const std::vector<float>& Y, bool percentiles) {
    struct Partial {
        double log_sum = 0.0, lo = std::numeric_limits<double>::infinity(), hi = 0.0;
        std::size_t positive = 0;
    };
    constexpr std::size_t kBlock = 1 << 16;
    std::vector<Partial> partials((Y.size() + kBlock - 1) / kBlock);
    detail::parallel_for(std::int64_t(partials.size()), [&](std::int64_t b, std::int64_t e) {
        for (std::int64_t k = b; k < e; ++k) {
            Partial& p = partials[std::size_t(k)];
            const std::size_t end = std::min(Y.size(), (std::size_t(k) + 1) * kBlock);
            for (std::size_t i = std::size_t(k) * kBlock; i < end; ++i) {
                const double y = Y[i];
                if (y <= 0.0) continue;
                p.log_sum += std::log(y);
                p.lo = std::min(p.lo, y);
                p.hi = std::max(p.hi, y);
                ++p.positive;
            }
        }
    }, 1);
    Partial total;
    for (const Partial& p : partials) {
        total.log_sum += p.log_sum;
        total.lo = std::min(total.lo, p.lo);
        total.hi = std::max(total.hi, p.hi);
        total.positive += p.positive;
    }
    LuminanceStatistics stats;
    stats.black_pixels = Y.size() - total.positive;
    if (total.positive == 0) return stats;
    stats.log_average = std::exp(total.log_sum / double(total.positive));
    stats.minimum = stats.low = total.lo;
    stats.maximum = stats.high = total.hi;
    if (percentiles) {
        std::vector<float> values;
        values.reserve(total.positive);
        for (float y : Y)
            if (y > 0.0f) values.push_back(y);
        auto at = [&](double q) {
            const auto k = std::size_t(q * double(values.size() - 1));
            std::nth_element(values.begin(), values.begin() + std::ptrdiff_t(k), values.end());
            return double(values[k]);
        };
        stats.low = at(0.01);
        stats.high = at(0.99);
    }
    return stats;
}

/// Applies `curve(rgb, Y, i) -> encoded rgb` to every pixel into a 3-channel image.
template <typename Curve>
Image map_pixels(const Image& hdr, const Curve& curve) {
    Image out(hdr.width(), hdr.height(), 3);
    const int channels = hdr.channels();
    detail::parallel_for(std::int64_t(hdr.pixel_count()), [&](std::int64_t b, std::int64_t e) {
        for (std::int64_t i = b; i < e; ++i) {
            const glm::vec3 c = read_rgb(hdr.data() + std::size_t(i) * std::size_t(channels), channels);
            const glm::vec3 d = curve(c, std::size_t(i));
            float* o = out.data() + std::size_t(i) * 3;
            o[0] = d.r, o[1] = d.g, o[2] = d.b;
        }
    }, kPixelGrain);
    return out;
}

glm::vec3 srgb(const glm::vec3& c) {
    return {detail::srgb_encode(c.r), detail::srgb_encode(c.g), detail::srgb_encode(c.b)};
}

/// Operators that map luminance: Y_out = f(Y, i) per pixel, colour by the saturation rule, sRGB.
template <typename LuminanceCurve>
Image map_luminance(const Image& hdr, const ToneMapOptions& options, const LuminanceCurve& f) {
    const float s = float(options.saturation);
    return map_pixels(hdr, [&](const glm::vec3& c, std::size_t i) {
        const float Y = detail::luminance709(c);
        return srgb(detail::apply_luminance(c, Y, f(Y, i), s));
    });
}

}  // namespace

namespace detail {

bool uses_statistics(const ToneMapOptions& o) {
    switch (o.op) {
        case ToneOperator::Reinhard:
        case ToneOperator::ReinhardLocal:
        case ToneOperator::Drago: return true;
        default: return o.auto_exposure;
    }
}

bool uses_percentiles(const ToneMapOptions& o) {
    return o.auto_key && (o.op == ToneOperator::Reinhard || o.op == ToneOperator::ReinhardLocal);
}

ToneConstants tone_constants(const ToneMapOptions& options, const LuminanceStatistics& stats) {
    ToneConstants k;
    // The exposure-type operators' linear scale: 2^exposure, after auto exposure to the key.
    k.scale = float(std::exp2(options.exposure));
    if (options.auto_exposure) k.scale *= float(options.key / stats.log_average);
    // Reinhard 2002, eq. 2: L = a Y / Y_avg, the key given or Reinhard's estimate.
    k.key = float(options.auto_key ? estimate_key(stats) : options.key);
    k.to_L = k.key / float(stats.log_average);
    k.white = options.white > 0.0 ? float(options.white) : k.to_L * float(stats.maximum);
    // Drago 2003: world luminance relative to the world adaptation luminance (the log average),
    // times the exposure.
    k.to_Lw = float(std::exp2(options.exposure) / stats.log_average);
    k.Lw_max = k.to_Lw * float(stats.maximum);
    k.bias_exponent = drago_bias_exponent(float(options.bias));
    return k;
}

std::string empty_image_message(int width, int height) {
    return "tone mapping: the image is empty (" + std::to_string(width) + " x " + std::to_string(height) + ")";
}

std::string nonfinite_pixels_message(std::size_t count, std::size_t first, int width) {
    const std::size_t w = std::size_t(width);
    return "tone mapping: " + std::to_string(count) + " pixel" + (count == 1 ? " is" : "s are") +
           " NaN or infinite (first at x=" + std::to_string(first % w) + ", y=" + std::to_string(first / w) + ")";
}

std::string negative_pixels_message(std::size_t count) {
    return "tone mapping: " + std::to_string(count) + " pixel" + (count == 1 ? " has" : "s have") +
           " negative values; they are read as zero";
}

}  // namespace detail

std::string_view tone_operator_name(ToneOperator op) noexcept {
    for (const auto& [o, name] : kOperators)
        if (o == op) return name;
    return "unknown";
}

ToneOperator parse_tone_operator(std::string_view name) {
    std::string valid;
    for (const auto& [op, n] : kOperators) {
        if (n == name) return op;
        valid += (valid.empty() ? "" : ", ") + std::string(n);
    }
    throw Error("unknown tone mapping operator \"" + std::string(name) + "\"; valid operators: " + valid);
}

std::vector<ToneOperator> all_tone_operators() {
    std::vector<ToneOperator> ops;
    for (const auto& [op, name] : kOperators) ops.push_back(op);
    return ops;
}

LuminanceStatistics luminance_statistics(const Image& image) {
    scan_pixels(image);
    return statistics_of(luminance_plane(image), true);
}

double estimate_key(const LuminanceStatistics& stats) noexcept {
    // Reinhard, "Parameter Estimation for Photographic Tone Reproduction", JGT 7(1), 2002, eq. 1:
    // the key grows with how far the log average sits above the middle of the image's range.
    if (stats.log_average <= 0.0 || !(stats.high > stats.low) || stats.low <= 0.0) return 0.18;
    const double l_min = std::log2(stats.low), l_max = std::log2(stats.high);
    const double l_avg = std::log2(stats.log_average);
    return 0.18 * std::pow(4.0, (2.0 * l_avg - l_min - l_max) / (l_max - l_min));
}

void validate(const ToneMapOptions& o) {
    if (tone_operator_name(o.op) == "unknown")
        throw Error("tone mapping: operator value " + std::to_string(int(o.op)) + " is not a ToneOperator");
    check_range("exposure", o.exposure, -40.0, 40.0);
    check_range("key", o.key, 0.0, 1.0, true);
    if (!(o.white >= 0.0))
        throw Error("tone mapping: white must be 0 (the image's largest luminance) or positive, got " +
                    format_number(o.white));
    check_range("phi", o.phi, 0.0, 100.0, true);
    check_range("epsilon", o.epsilon, 0.0, 1.0, true);
    if (o.scales < 1 || o.scales > 12)
        throw Error("tone mapping: scales must be in [1, 12], got " + std::to_string(o.scales));
    check_range("bias", o.bias, 0.0, 1.0, true);
    check_range("gamma", o.gamma, 0.2, 5.0);
    check_range("saturation", o.saturation, 0.0, 2.0);
}

Image tone_map(const Image& hdr, const ToneMapOptions& options) {
    validate(options);
    scan_pixels(hdr);

    std::vector<float> Y;
    LuminanceStatistics stats;
    if (detail::uses_statistics(options)) {
        Y = luminance_plane(hdr);
        stats = statistics_of(Y, detail::uses_percentiles(options));
        if (stats.black_pixels == hdr.pixel_count()) {
            warn(detail::kBlackImageMessage);
            return Image(hdr.width(), hdr.height(), 3);
        }
    }
    const detail::ToneConstants k = detail::tone_constants(options, stats);
    const float scale = k.scale;

    switch (options.op) {
        case ToneOperator::Gamma: {
            const float gamma = float(options.gamma);
            return map_pixels(hdr, [&](const glm::vec3& c, std::size_t) {
                const glm::vec3 v = scale * c;
                return glm::vec3(detail::gamma_encode(v.r, gamma), detail::gamma_encode(v.g, gamma),
                                 detail::gamma_encode(v.b, gamma));
            });
        }
        case ToneOperator::Exposure:
            return map_pixels(hdr, [&](const glm::vec3& c, std::size_t) { return srgb(scale * c); });
        case ToneOperator::Aces:
            return map_pixels(hdr, [&](const glm::vec3& c, std::size_t) { return srgb(detail::aces_narkowicz(scale * c)); });
        case ToneOperator::Neutral:
            return map_pixels(hdr, [&](const glm::vec3& c, std::size_t) { return srgb(detail::pbr_neutral(scale * c)); });
        case ToneOperator::Reinhard:
            return map_luminance(hdr, options, [&](float y, std::size_t) { return detail::reinhard_global(k.to_L * y, k.white); });
        case ToneOperator::ReinhardLocal: {
            std::vector<float> L(Y.size());
            std::transform(Y.begin(), Y.end(), L.begin(), [&](float y) { return k.to_L * y; });
            const std::vector<float> adaptation = detail::reinhard_local_adaptation(
                L, hdr.width(), hdr.height(), k.key, float(options.phi), float(options.epsilon), options.scales);
            return map_luminance(hdr, options, [&](float, std::size_t i) {
                return detail::reinhard_local(L[i], adaptation[i]);
            });
        }
        case ToneOperator::Drago:
            return map_luminance(hdr, options, [&](float y, std::size_t) { return detail::drago(k.to_Lw * y, k.Lw_max, k.bias_exponent); });
    }
    throw Error("tone mapping: unhandled operator");
}

}  // namespace ibl
