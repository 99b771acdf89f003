#pragma once
#include <filesystem>

#include "ibl/export.hpp"
#include "ibl/image.hpp"
#include "ibl/light_set.hpp"
#include "ibl/probe.hpp"

namespace ibl {

/// Draws a light set over its probe: the probe as a lat-long image in world orientation, tone
/// mapped (exposure from its median luminance, sRGB), each light's region outlined and each
/// light marked with a cross sized by its share of the energy. Returns sRGB-encoded values in [0,1].
IBL_API Image draw_light_preview(const Probe& probe, const LightSet& lights, int width = 1024);

/// draw_light_preview written to a PNG (or any display format), atomically.
IBL_API void write_light_preview(const Probe& probe, const LightSet& lights,
                                 const std::filesystem::path& path, int width = 1024);

}  // namespace ibl
