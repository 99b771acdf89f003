#pragma once
#include <vector>

#include "ibl/image.hpp"
#include "ibl/probe.hpp"

namespace ibl::detail {

/// A probe's lat-long radiance prefiltered for glossy reflections, as the levels of a mipmap:
/// level 0 is the probe itself (1024 x 512), level k is half the size of level k - 1 and
/// averages the radiance around each direction r under a lobe ≈ exp(-θ²/2σ²) whose spread is two
/// of its texels, σ_k = 4π / width_k, down to 8 x 4. Each level is filtered from the one above
/// with the lobe that widens σ_{k-1} to σ_k. Rows and directions
/// follow DESIGN.md's lat-long convention in the probe's own frame.
std::vector<Image> glossy_levels(const Probe& probe);

}  // namespace ibl::detail
