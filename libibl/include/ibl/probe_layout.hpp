#pragma once
#include <string>
#include <string_view>
#include <vector>

#include "ibl/export.hpp"

namespace ibl {

/// How a light probe image stores the sphere of directions. Each layout's exact convention is
/// written beside its map in src/probe/probe_mapping.cpp and in docs/probes.md.
enum class ProbeLayout {
    LatLong,          ///< Equirectangular, 2:1; centre -Z, three quarters across +X, row 0 up (+Y).
    Angular,          ///< Debevec's angular map, 1:1; centre -Z, radius linear in angle from -Z.
    MirrorBall,       ///< Mirror-sphere image, 1:1; centre -Z, radius sin(θ/2) of the angle θ from -Z.
    VerticalCross,    ///< HDRShop cube cross, 3:4; front (-Z) in the middle, back cell rotated 180°.
    HorizontalCross,  ///< Cube cross, 4:3; -X, -Z, +X, +Z along the middle row.
    CubeStrip,        ///< OpenEXR cube map, 1:6; faces +X, -X, +Y, -Y, +Z, -Z top to bottom.
};

/// The layout's name as the command line and JSON files spell it: "latlong", "angular",
/// "mirror-ball", "vertical-cross", "horizontal-cross", "cube-strip".
IBL_API std::string_view layout_name(ProbeLayout layout) noexcept;

/// Parses a layout name (as layout_name spells it). Throws ibl::Error listing the valid names.
IBL_API ProbeLayout parse_layout(std::string_view name);

IBL_API const std::vector<ProbeLayout>& all_layouts() noexcept;

/// Width:height the layout needs, e.g. 2:1 for LatLong.
struct AspectRatio {
    int width;
    int height;
};
IBL_API AspectRatio layout_aspect(ProbeLayout layout) noexcept;

/// Picks a layout from an OpenEXR envmap attribute (as OpenImageIO's "textureformat": "LatLong
/// Environment", "CubeFace Environment") when there is one, otherwise from the aspect ratio:
/// 2:1 lat-long, 1:1 angular, 3:4 vertical cross, 4:3 horizontal cross, 1:6 cube strip. Throws
/// ibl::Error (naming `what`, usually the file) when no layout fits.
IBL_API ProbeLayout detect_layout(int width, int height, std::string_view texture_format,
                                  const std::string& what);

/// Throws ibl::Error (naming `what`) unless a width x height image can hold `layout`.
IBL_API void check_layout_size(ProbeLayout layout, int width, int height, const std::string& what);

}  // namespace ibl
