#pragma once
#include <glm/vec3.hpp>

#include "ibl/export.hpp"
#include "ibl/probe.hpp"

namespace ibl {

/// The figures a user asks of a probe before lighting with it. Luminance as in color.hpp; every
/// mean and sum is weighted by solid angle and taken over the layout's valid pixels only.
struct ProbeStatistics {
    int width = 0;
    int height = 0;
    ProbeLayout layout = ProbeLayout::LatLong;
    long long valid_pixels = 0;       ///< Pixels that hold a direction.
    double min_luminance = 0.0;       ///< Smallest luminance over valid pixels.
    double min_positive_luminance = 0.0;  ///< Smallest luminance above zero.
    double max_luminance = 0.0;
    double mean_luminance = 0.0;      ///< Solid-angle-weighted mean radiance's luminance.
    double dynamic_range_stops = 0.0;  ///< log2(max / smallest positive) luminance.
    double robust_dynamic_range_stops = 0.0;  ///< log2(P99.9 / P0.1) of positive luminances.
    glm::dvec3 total_power{0.0};      ///< Sum of L dω, RGB.
    double total_luminous_power = 0.0;  ///< Sum of Y dω.
    /// The brightest region (the sun, a window, a lamp): pixels connected to the brightest point
    /// of a lightly blurred luminance whose luminance is at least a quarter of its peak.
    glm::dvec3 brightest_direction{0.0, 1.0, 0.0};  ///< Energy centroid of that region (world).
    double brightest_share = 0.0;      ///< Its share of total luminous power, in [0,1].
    double brightest_solid_angle = 0.0;  ///< Its solid angle (sr).
};

IBL_API ProbeStatistics compute_statistics(const Probe& probe);

}  // namespace ibl
