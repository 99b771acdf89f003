#pragma once
#include <optional>
#include <vector>

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

#include "ibl/export.hpp"
#include "ibl/probe_layout.hpp"

namespace ibl {

/// The exact maps between pixel positions and directions of one layout at one image size, in the
/// layout's own frame (a Probe adds its rotation). Pixel positions are continuous: pixel (i, j)
/// covers [i, i+1) x [j, j+1) and its centre is (i + 0.5, j + 0.5).
class IBL_API ProbeMapping {
public:
    /// Throws ibl::Error when the size does not fit the layout.
    ProbeMapping(ProbeLayout layout, int width, int height);

    ProbeLayout layout() const noexcept { return layout_; }
    int width() const noexcept { return width_; }
    int height() const noexcept { return height_; }

    /// Unit direction seen at a pixel position; empty where the position holds no direction
    /// (outside the disc of an angular or mirror-ball map, the empty cells of a cross).
    std::optional<glm::dvec3> direction(glm::dvec2 position) const noexcept;

    /// The pixel position that sees direction d (any non-zero length). For every layout,
    /// direction(position(d)) == normalize(d).
    glm::dvec2 position(const glm::dvec3& d) const noexcept;

    /// The solid angle (steradians) each pixel covers, row by row; 0 for pixels that hold no
    /// direction, fractional coverage for pixels cut by a disc's rim. Exact for lat-long and
    /// cube faces, integrated numerically for the angular and mirror-ball maps. Sums to 4π.
    std::vector<double> solid_angles() const;

    /// True when position p lies in the pixel grid and holds a direction.
    bool valid(glm::dvec2 p) const noexcept { return direction(p).has_value(); }

private:
    ProbeLayout layout_;
    int width_;
    int height_;
};

}  // namespace ibl
