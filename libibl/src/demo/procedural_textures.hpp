#pragma once
// Internal: the demo scene's textures, made in code. Each surface is a colour map (linear Rec.709)
// and a height map (0 = deepest, 1 = highest) that tile seamlessly over `period` metres.
#include "ibl/image.hpp"

namespace ibl::demo {

struct SurfaceTextures {
    Image color;          ///< 3 channels, linear.
    Image height;         ///< 1 channel, 0..1.
    float period = 1.0f;  ///< Metres of surface one repeat of the texture covers.
    float relief = 0.0f;  ///< Metres between height 0 and height 1.
};

SurfaceTextures limestone(int size);   ///< Fine-grained dressed stone (columns, piers, the well).
SurfaceTextures ashlar(int size);      ///< Coursed stone blocks with mortar joints (arcade walls).
SurfaceTextures plaster(int size);     ///< Lime plaster with weathered blotches (outer walls).
SurfaceTextures roof_tiles(int size);  ///< Terracotta barrel tiles in courses running down the slope (+v up it).
SurfaceTextures paving(int size);      ///< Flagstones in courses with staggered joints.
SurfaceTextures grass(int size);       ///< A lawn.
SurfaceTextures timber(int size);      ///< Boards along u with grain (ceilings, posts).

}  // namespace ibl::demo
