#pragma once
#include <glm/vec3.hpp>

#include "ibl/export.hpp"
#include "ibl/probe.hpp"

namespace ibl {

/// A clear-sky probe from the Preetham, Shirley & Smits analytic sky model ("A Practical Analytic
/// Model for Daylight", SIGGRAPH 1999), with a sun disc, for a place and a time.
struct SkyOptions {
    double latitude_degrees = 43.5;   ///< North positive.
    double longitude_degrees = 16.4;  ///< East positive.
    int year = 2026, month = 6, day = 21;
    double hour_utc = 15.0;           ///< Hours since midnight UTC.
    double turbidity = 3.0;           ///< 2 (very clear) to 10 (hazy).
    double ground_albedo = 0.3;
    int width = 1024;                 ///< Of the lat-long probe; height is width / 2.
};

/// The sky as a lat-long probe; north is -Z, east is +X.
IBL_API Probe make_sky_probe(const SkyOptions& options = {});

/// The sun's direction (world, unit) for the options' place and time.
IBL_API glm::dvec3 sun_direction(const SkyOptions& options);

}  // namespace ibl
