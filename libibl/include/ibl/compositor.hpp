#pragma once
// Near-light compositing (the second paper, step 3; docs/compositing.md): a virtual object put
// into a real HDR photograph, lit by the distant probe and by the lamps that stand near it, with
// its shadows and reflected light on the real floor by differential rendering (Debevec 1998,
// "Rendering Synthetic Objects into Real Scenes": the photograph times the ratio of the light
// with and without the object).
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include <glm/vec3.hpp>

#include "ibl/composite_job.hpp"
#include "ibl/export.hpp"
#include "ibl/image.hpp"
#include "ibl/radiosity.hpp"

namespace ibl {

/// The layers of a composite, all linear RGB (mask: one channel) of the local image's size.
struct CompositeResult {
    Image composite;   ///< object + (1 - mask) × local × e2_with / e2_without.
    Image mask;        ///< Share of each pixel the objects cover, in [0, 1].
    Image e2_with;     ///< Floor radiosity (W/m²) each pixel sees, with the objects; 0 off the floor.
    Image e2_without;  ///< The same without them.
    Image object;      ///< The objects' radiance, premultiplied by the mask.
    double near_weight = 0.0;     ///< The weights used (chosen ones when "auto").
    double distant_weight = 0.0;
    glm::dvec3 floor_albedo{0.0}; ///< The floor albedo used.
    bool floor_albedo_estimated = false;
    /// With a weight or the albedo "auto": the share of the floor pixels' light the fit leaves
    /// unexplained (FloorFit::residual; a warning above 0.5); 0 when nothing was fitted.
    double fit_residual = 0.0;
    /// Per lamp: its light parts' radiance, the local image's mean RGB where the camera sees
    /// them, or as the job gives it (CompositeLamp::radiance, ::power); E1 is near_weight × π ×
    /// this.
    std::vector<glm::dvec3> lamp_rgb;
    /// Where the distant image is taken to have been taken (the distant hemisphere's centre):
    /// distant.position, or when the job leaves it out, the floor's centre on the floor; empty
    /// without a distant image.
    std::optional<glm::dvec3> distant_position;
    RadiosityReport with, without;
};

/// Receives a composite's progress on the calling thread: the stage under way ("calibration
/// solve" and "calibration (near light) solve" when a weight or the albedo is "auto",
/// "with-objects solve", "without-objects solve", "shading", last "done") and the share of the
/// whole composite done, which never decreases and ends at 1. An exception it throws stops the
/// composite and leaves composite() with it (a way to cancel).
using CompositeProgress = std::function<void(const std::string& stage, double fraction)>;

/// Builds the radiosity scene (floor, lamps, objects, distant hemisphere), solves it with and
/// without the objects and composes. Objects are shaded from the solved light: diffuse radiance
/// B / π where the pixel's rays meet them (their colour texture times E / π where they have one),
/// plus Blinn-Phong specular from the lamps' light parts
/// and the distant probe's lights, with shadow rays. Throws ibl::Error naming the job field for a
/// local image whose size is not image_size, a camera that sees no floor, an object that reaches
/// below the floor, a lamp without a light part or whose light part is outside the image, and
/// weights that cannot be chosen; warns naming lamps[i] when the camera sees none of a lamp's
/// light part.
IBL_API CompositeResult composite(const CompositeJob& job, const CompositeProgress& progress = {});

/// Writes the layers as one EXR of channels composite.R/G/B, mask.Y, e2_with.R/G/B,
/// e2_without.R/G/B, object.R/G/B (float), to a temporary name beside the target renamed over it,
/// so the file appears whole or not at all. Throws ibl::Error naming the file.
IBL_API void write_composite_exr(const CompositeResult& result, const std::filesystem::path& path);

}  // namespace ibl
