#include "ibl/probe_layout.hpp"

#include "ibl/error.hpp"

namespace ibl {

std::string_view layout_name(ProbeLayout layout) noexcept {
    switch (layout) {
        case ProbeLayout::LatLong: return "latlong";
        case ProbeLayout::Angular: return "angular";
        case ProbeLayout::MirrorBall: return "mirror-ball";
        case ProbeLayout::VerticalCross: return "vertical-cross";
        case ProbeLayout::HorizontalCross: return "horizontal-cross";
        case ProbeLayout::CubeStrip: return "cube-strip";
    }
    return "unknown";
}

const std::vector<ProbeLayout>& all_layouts() noexcept {
    static const std::vector<ProbeLayout> layouts = {
        ProbeLayout::LatLong,       ProbeLayout::Angular,         ProbeLayout::MirrorBall,
        ProbeLayout::VerticalCross, ProbeLayout::HorizontalCross, ProbeLayout::CubeStrip};
    return layouts;
}

namespace {

std::string layout_names() {
    std::string names;
    for (ProbeLayout l : all_layouts()) {
        if (!names.empty()) names += ", ";
        names += layout_name(l);
    }
    return names;
}

std::string size_text(int width, int height) { return std::to_string(width) + "x" + std::to_string(height); }

bool fits(ProbeLayout layout, int width, int height) {
    const AspectRatio a = layout_aspect(layout);
    return width > 0 && height > 0 && width % a.width == 0 && height % a.height == 0 &&
           width / a.width == height / a.height;
}

}  // namespace

ProbeLayout parse_layout(std::string_view name) {
    for (ProbeLayout l : all_layouts())
        if (layout_name(l) == name) return l;
    throw Error("unknown probe layout '" + std::string(name) + "' (layouts: " + layout_names() + ")");
}

AspectRatio layout_aspect(ProbeLayout layout) noexcept {
    switch (layout) {
        case ProbeLayout::LatLong: return {2, 1};
        case ProbeLayout::Angular:
        case ProbeLayout::MirrorBall: return {1, 1};
        case ProbeLayout::VerticalCross: return {3, 4};
        case ProbeLayout::HorizontalCross: return {4, 3};
        case ProbeLayout::CubeStrip: return {1, 6};
    }
    return {1, 1};
}

void check_layout_size(ProbeLayout layout, int width, int height, const std::string& what) {
    if (fits(layout, width, height)) return;
    const AspectRatio a = layout_aspect(layout);
    throw Error(what + ": " + std::string(layout_name(layout)) + " probes must be " +
                std::to_string(a.width) + ":" + std::to_string(a.height) + " (whole pixels a cell), but the image is " +
                size_text(width, height));
}

ProbeLayout detect_layout(int width, int height, std::string_view texture_format, const std::string& what) {
    // OpenImageIO reports OpenEXR's envmap attribute as the "textureformat" string.
    if (texture_format == "LatLong Environment") return ProbeLayout::LatLong;
    if (texture_format == "CubeFace Environment") return ProbeLayout::CubeStrip;
    // Angular and mirror-ball maps share 1:1; angular is the common form of published probes.
    for (ProbeLayout l : {ProbeLayout::LatLong, ProbeLayout::Angular, ProbeLayout::VerticalCross,
                          ProbeLayout::HorizontalCross, ProbeLayout::CubeStrip})
        if (fits(l, width, height)) return l;
    throw Error(what + ": " + size_text(width, height) +
                " fits no probe layout (latlong 2:1, angular or mirror-ball 1:1, vertical-cross 3:4, "
                "horizontal-cross 4:3, cube-strip 1:6); name the layout explicitly");
}

}  // namespace ibl
