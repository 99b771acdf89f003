#pragma once
// The local image's camera solved from 2D–3D point pairs (issue 5, "Calibration"): a user clicks
// six or more points of the photograph whose world positions are known (floor tile corners, a
// table's corners) and gets the pinhole camera the compositor uses. The second paper aligns the
// radiosity result with the photograph by hand; this replaces the guesswork with a fit whose
// reprojection error says how good it is (docs/compositing.md, "Calibration").
#include <cstddef>
#include <optional>
#include <vector>

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

#include "ibl/camera.hpp"
#include "ibl/export.hpp"

namespace ibl {

/// A pixel of the local image and the world point it shows.
struct PointPair {
    /// Continuous pixel position, row 0 at the top: pixel (i, j) covers [i, i+1) x [j, j+1), so
    /// the centre of the top-left pixel is (0.5, 0.5).
    glm::dvec2 pixel{0.0};
    glm::dvec3 world{0.0};  ///< Metres, +Y up.
};

/// A solved (or checked) camera and how well it fits its pairs.
struct CameraFit {
    Camera camera;
    std::vector<PointPair> pairs;
    std::vector<double> errors_px;  ///< Per pair: distance from the clicked pixel to the world point's projection.
    double rms_px = 0.0;            ///< Root mean square of errors_px.
    double worst_px = 0.0;
    std::size_t worst = 0;          ///< Index of the pair with the worst error.
};

/// The pixel a world point projects to through the compositor's pinhole camera (square pixels,
/// principal point at the image centre, vertical field of view over `image_size.y` rows, roll
/// from camera.up), continuous coordinates with row 0 at the top; empty when the point is not in
/// front of the camera. The same projection as the compositor's rays.
IBL_API std::optional<glm::dvec2> project_to_pixel(const Camera& camera, glm::ivec2 image_size, const glm::dvec3& world);

/// How well `camera` fits the pairs (errors measured with project_to_pixel). Throws ibl::Error
/// "points[i]: ..." for a world point behind the camera.
IBL_API CameraFit evaluate_camera(const Camera& camera, const std::vector<PointPair>& pairs, glm::ivec2 image_size);

/// Solves the camera (position, orientation including roll, vertical field of view; square
/// pixels, principal point at the centre) that minimises the reprojection error in pixels over
/// six or more pairs. Linear starts: the normalised DLT (Hartley & Zisserman, "Multiple View
/// Geometry", 2nd ed., Alg. 7.1) when the world points span space, and a plane-induced
/// homography (H&Z Alg. 4.2; focal length from the image of the absolute conic, Zhang 2000) for
/// the largest coplanar subset, so floor markers alone or with a few points off the floor work;
/// `start` (for instance the job's own camera) is a further start. Each is refined by
/// Levenberg–Marquardt (Marquardt 1963) on pose and focal length; the best is returned, with
/// camera.target on the view axis at the points' mean depth.
///
/// Throws ibl::Error whose message starts with the list's field name, "points: ..." or
/// "points[i].pixel: ...", for: fewer than 6 pairs, a non-finite value, a pixel outside the
/// image, world points on one line, coplanar points seen face-on (the focal length cannot be
/// told from the distance), and a world point that lies behind the camera the others fit.
IBL_API CameraFit solve_camera(const std::vector<PointPair>& pairs, glm::ivec2 image_size,
                               const std::optional<Camera>& start = std::nullopt);

}  // namespace ibl
