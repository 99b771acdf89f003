#pragma once
// The real floor as the local image shows it: the pixels that see it, and the weights and floor
// albedo that make the computed floor light match those pixels when the job leaves them "auto".
#include <vector>

#include <glm/vec3.hpp>

#include "composite_scene.hpp"
#include "composite_solve.hpp"
#include "ibl/composite_job.hpp"
#include "ibl/radiosity.hpp"
#include "pixel_camera.hpp"

namespace ibl::detail {

/// A pixel whose centre ray, with the objects left out, meets the floor.
struct FloorPixel {
    int x, y;
    PatchHit hit;
};

/// Every pixel whose centre ray meets the floor, the objects left out. Throws ibl::Error naming
/// camera when there is none.
std::vector<FloorPixel> floor_pixels(const CompositeJob& job, const PixelCamera& camera, const RadiosityModel& model);

/// Chosen weights and floor albedo (the paper sets its weight by trial and error and asks for an
/// automatic method). The unoccluded floor's pixels obey π L = ρ (w_near E_near + w_distant
/// E_distant), E the floor irradiance of unit-weight solves (linear in the emitters, and on a flat
/// floor nearly free of the floor's own albedo); least squares over the floor pixels gives the
/// unknowns. ρ and both weights together are not separable (only their products are).
struct FloorFit {
    double near_weight, distant_weight;
    glm::dvec3 albedo;
    /// How far the floor pixels' luminance departs from the fitted light, ρ (w_near E_near +
    /// w_distant E_distant), as a share: √(Σ r²) / √(Σ (πL)²) over the floor pixels. 0 when
    /// nothing was fitted.
    double residual = 0.0;
};

/// The weights and albedo the job fixes, the others fitted: one or two solves without the
/// objects (stages "calibration solve" and "calibration (near light) solve"). Throws ibl::Error
/// naming the weights or floor.albedo when they cannot be told apart or found; warns when the
/// fit explains the floor poorly (residual above 0.5) or an estimated albedo is implausible
/// (below 0.02 or at the 0.95 bound).
FloorFit fit_floor(const CompositeJob& job, const PixelCamera& camera, const PreparedScene& scene, StageProgress& progress);

}  // namespace ibl::detail
