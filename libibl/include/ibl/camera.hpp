#pragma once
#include <string>

#include <glm/mat4x4.hpp>
#include <glm/vec3.hpp>

#include "ibl/bounds.hpp"
#include "ibl/export.hpp"

namespace ibl {

/// A pinhole camera in world space (right-handed, +Y up, metres).
struct IBL_API Camera {
    std::string name;
    glm::dvec3 position{0.0, 0.0, 5.0};
    glm::dvec3 target{0.0};
    glm::dvec3 up{0.0, 1.0, 0.0};
    double vertical_fov_degrees = 45.0;
    /// Above 0, an orthographic (parallel) view this many metres tall, centred on the line from
    /// position to target, and vertical_fov_degrees is not used: a CAD program's orthographic
    /// views, VTK's parallel projection. 0: a perspective view.
    double orthographic_height = 0.0;
    /// Clip planes; 0 lets the renderer fit them to the scene's bounds.
    double near_plane = 0.0;
    double far_plane = 0.0;

    glm::dmat4 view_matrix() const;
    /// OpenGL projection (clip z in [-1,1]) for the given aspect ratio (width / height),
    /// perspective or orthographic (orthographic_height).
    glm::dmat4 projection_matrix(double aspect, double near_plane, double far_plane) const;

    /// A three-quarter view that frames the bounds: from the front-right, above, looking at the
    /// centre, far enough that the bounding sphere fills the vertical field of view.
    static Camera framing(const Bounds& bounds, double vertical_fov_degrees = 45.0);
};

}  // namespace ibl
