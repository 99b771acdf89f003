#pragma once
// Internal: the local adaptation of Reinhard et al. 2002's dodging-and-burning operator.
#include <vector>

namespace ibl::detail {

/// Reinhard 2002's scale ratio: centre and surround differ by 1.6 (alpha_2 = 1.6 alpha_1), and
/// consecutive scales by the same factor, so the surround at s is the centre at 1.6 s.
inline constexpr double kReinhardScaleRatio = 1.6;

/// For each pixel of the key-scaled luminance L (width x height, row-major), the centre average
/// V1(x, y, s_max) of Reinhard et al. 2002, eq. 8: the largest scale s_i = 1.6^i (i < scales)
/// whose activity |V(x, y, s_i)| (eq. 7) stays below epsilon. `key` is the a of eq. 7.
std::vector<float> reinhard_local_adaptation(const std::vector<float>& L, int width, int height, float key,
                                             float phi, float epsilon, int scales);

/// L convolved with the centre Gaussian of Reinhard et al. 2002, eq. 5, at scale s:
/// R(x, y, s) = exp(-(x^2 + y^2) / (alpha s)^2) / (pi (alpha s)^2), alpha = 1 / (2 sqrt 2), a
/// Gaussian of standard deviation s / 4. Separable and exact: each 1-D tap is the Gaussian
/// integrated over its pixel (erf differences), cut at 3 standard deviations and renormalised;
/// borders repeat the edge pixel.
std::vector<float> reinhard_centre_blur(const std::vector<float>& L, int width, int height, double s);

/// The 1-D taps of reinhard_centre_blur at scale s, centre first: taps[k] weighs the pixels k to
/// either side (the GPU pass, gpu_tone_mapper.cpp, convolves with the same floats).
std::vector<float> reinhard_centre_taps(double s);

}  // namespace ibl::detail
