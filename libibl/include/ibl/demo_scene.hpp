#pragma once
#include "ibl/export.hpp"
#include "ibl/scene.hpp"

namespace ibl {

/// The built-in architectural demo: a cloister (a square courtyard ringed by arcades of columns
/// and arches under pitched roofs), built in code, about 30 000 triangles, with procedural
/// textures (stone, roof tiles, paving) and bump maps. Metres, +Y up, centred on the origin.
IBL_API Scene make_demo_scene();

}  // namespace ibl
