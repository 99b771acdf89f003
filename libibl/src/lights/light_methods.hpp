#pragma once
// Internal: the light extraction methods behind ibl::extract_lights (light_extraction.cpp),
// which validates the options and adds the residual and provenance.
#include <optional>
#include <vector>

#include "ibl/light_set.hpp"
#include "ibl/probe.hpp"
#include "ibl/spherical_harmonics.hpp"

namespace ibl::detail {

/// The lights a method found and, where the method's own pass over the probe's pixels gave it
/// for free, the SH projection of the whole probe (equal to project_probe(probe)); it spares
/// extract_lights another pass over a large image.
struct MethodLights {
    std::vector<Light> lights;
    std::optional<SphericalHarmonics9> probe_projection;
};

/// The `count` valid pixels of largest luminance in the probe's own layout, brightest first; with
/// separation_degrees > 0, greedily no two closer than that angle. brightest_pixels.cpp.
MethodLights brightest_pixel_lights(const Probe& probe, int count, double separation_degrees);

/// Debevec's median cut into `count` (a power of two) regions of equal energy on a lat-long image.
/// median_cut.cpp.
MethodLights median_cut_lights(const Probe& probe, int count, int working_width);

/// Kollig & Keller's Lloyd relaxation of `count` sites. lloyd_relaxation.cpp.
MethodLights lloyd_lights(const Probe& probe, int count, int iterations, int working_width);

/// The width of the lat-long image a method works on: `requested` when non-zero, otherwise one
/// with about as many pixels as the probe holds valid ones, at least `minimum`; always even.
int working_latlong_width(const Probe& probe, int requested, int minimum);

/// `count`, or the largest count the probe can hold, with a warning naming both.
int clamp_light_count(int count, long long capacity, const char* method, const Probe& probe);

}  // namespace ibl::detail
