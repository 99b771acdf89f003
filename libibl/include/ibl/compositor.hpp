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

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>
#include <glm/mat4x4.hpp>

#include "ibl/camera.hpp"
#include "ibl/camera_calibration.hpp"
#include "ibl/export.hpp"
#include "ibl/image.hpp"
#include "ibl/probe.hpp"
#include "ibl/radiosity.hpp"
#include "ibl/scene.hpp"

namespace ibl {

/// Where a model goes: p_world = translation + R_y(rotation) (scale p_model), the rotation
/// counter-clockwise seen from above.
struct Placement {
    glm::dvec3 translation{0.0};
    double rotation_y_degrees = 0.0;
    double scale = 1.0;

    glm::dmat4 matrix() const;
};

/// A virtual object: its model (as load_scene gives it) and placement.
struct CompositeObject {
    std::string source;  ///< The model file, used in messages.
    Scene model;
    Placement placement;
};

/// A near lamp: a model whose light parts (meshes with one of the named materials, or meshes
/// or nodes of one of the named objects) emit E1 = weight × π × the local image's mean RGB where
/// the light part projects; its other parts only reflect.
struct CompositeLamp {
    std::string source;
    Scene model;
    Placement placement;
    std::vector<std::string> light_materials;
    std::vector<std::string> light_objects;

    /// Is the mesh (one of model.meshes) a light part: its material is named in light_materials,
    /// or it or a node above it in light_objects?
    IBL_API bool is_light_part(const Mesh& mesh) const;
};

/// The real floor: a horizontal square, front side up, split into patches of the patch size.
struct CompositeFloor {
    double height = 0.0;
    glm::dvec2 center{0.0};  ///< x, z.
    glm::dvec2 size{3.0};    ///< Along x and z, metres.
    /// Diffuse reflectance; empty: estimated from the local image's floor pixels.
    std::optional<glm::dvec3> albedo;
};

/// Everything one composite needs, in memory. load_composite_job() fills it from a job file;
/// `name` (the job file) and the JSON field names start every error message.
struct CompositeJob {
    std::string name = "job";
    Image local;  ///< The local image: linear RGB, the photograph the object goes into.
    /// Pose and vertical field of view of the local image's camera (principal point at the centre).
    Camera camera;
    /// The size the camera was calibrated for; when set, it must equal the local image's.
    std::optional<glm::ivec2> image_size;
    /// When the job gives camera.points: the camera solved from them (or, with camera.solve false,
    /// the given camera checked against them) and its reprojection errors. `camera` is its camera.
    std::optional<CameraFit> camera_fit;
    std::optional<Probe> distant;  ///< The distant image; empty: no distant light.
    /// Centre of the distant hemisphere; empty: the floor's centre, on the floor.
    std::optional<glm::dvec3> probe_position;
    std::vector<CompositeObject> objects;
    std::vector<CompositeLamp> lamps;
    CompositeFloor floor;
    /// Scale of the lamps' and the distant hemisphere's E1; empty: "auto", chosen so the
    /// unoccluded floor's radiosity agrees with the local image's floor pixels.
    std::optional<double> near_weight = 1.0;
    std::optional<double> distant_weight = 1.0;
    double patch_size = 0.1;          ///< Metres (RadiosityModel).
    double threshold = 1e-4;          ///< RadiositySolveOptions::threshold.
    int hemisphere_subdivision = 3;   ///< DistantHemisphereOptions::subdivision.
    /// Rays per pixel along each axis for the object mask's coverage (supersampling² a pixel).
    int supersampling = 3;
    /// Blinn-Phong highlights on the objects (docs/compositing.md): the distant probe's lights
    /// (median cut, a power of two; 0: none) and about this many points on each lamp's light part
    /// (0: none).
    int specular_probe_lights = 64;
    int specular_lamp_samples = 64;
};

/// Reads a job file (JSON; docs/compositing.md gives its fields) and the images and models it
/// names, paths relative to the file's folder. Throws ibl::Error naming the file and the field,
/// e.g. "job.json: lamps[0].model: ...".
IBL_API CompositeJob load_composite_job(const std::filesystem::path& path);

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
    /// Per lamp: the local image's mean RGB where the camera sees its light part (its E1 is
    /// near_weight × π × this).
    std::vector<glm::dvec3> lamp_rgb;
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
