#pragma once
#include <string>
#include <string_view>

#include "ibl/export.hpp"
#include "ibl/light_set.hpp"
#include "ibl/probe.hpp"

namespace ibl {

/// How lights are chosen from a probe.
enum class LightMethod {
    /// The first paper's method: the N pixels of largest luminance, each a light of its radiance
    /// times its solid angle; optionally no two lights closer than a radius (so they do not all
    /// huddle in the sun).
    Brightest,
    /// Debevec, "A Median Cut Algorithm for Light Probe Sampling", SIGGRAPH 2005 poster: split the
    /// lat-long image into 2^k regions of equal energy, a light at each region's energy centroid.
    MedianCut,
    /// Kollig & Keller, "Efficient Illumination by High Dynamic Range Images", EGSR 2003: sites
    /// placed by importance, then Lloyd relaxation of their energy-weighted Voronoi cells on the
    /// sphere; each light carries its cell's energy.
    Lloyd,
};

IBL_API std::string_view method_name(LightMethod method) noexcept;  ///< "brightest", "median-cut", "lloyd"
IBL_API LightMethod parse_method(std::string_view name);              ///< Throws ibl::Error listing names.

struct ExtractionOptions {
    LightMethod method = LightMethod::MedianCut;
    /// Number of lights; 0 picks the method's default (49 brightest — the first paper's figure —
    /// 64 for median cut and Lloyd). Median cut needs a power of two.
    int count = 0;
    /// Brightest only: minimum angle (degrees) between two lights; 0 keeps raw brightest pixels.
    double separation_degrees = 0.0;
    /// Lloyd only: relaxation iterations.
    int iterations = 20;
    /// Median cut and Lloyd work on a lat-long image; probes in other layouts, or larger than
    /// this width, are resampled to one this wide (0: the probe's own resolution, at least 256).
    /// Lloyd relaxes its sites on a grid at most 512 wide whatever this says; its cells keep the
    /// exact energy of the pixels they gather, so the lights' total is the probe's.
    int working_width = 0;
};

IBL_API int default_light_count(LightMethod method) noexcept;

/// The number of lights the options ask for: their count, or the method's default for 0.
IBL_API int requested_light_count(const ExtractionOptions& options) noexcept;

/// Throws ibl::Error for options extract_lights refuses (a count below 0, a median cut count
/// that is not a power of two, a separation outside [0, 180), ...), before any probe is read.
IBL_API void validate(const ExtractionOptions& options);

/// Finds lights in a probe and the residual ambient they leave. Throws ibl::Error for invalid
/// options (a count below 1, a non-power-of-two median cut). A count above the number of pixels
/// that can hold a light is clamped with a warning.
IBL_API LightSet extract_lights(const Probe& probe, const ExtractionOptions& options = {});

}  // namespace ibl
