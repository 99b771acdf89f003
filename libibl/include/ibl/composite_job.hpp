#pragma once
// A near-light composite's job (docs/compositing.md): the local image and its camera, the distant
// probe, the virtual objects, the near lamps, the real floor, the weights and the radiosity
// options, in memory, and load_composite_job() that reads them from a job file. composite()
// (ibl/compositor.hpp) makes the composite of a job.
#include <filesystem>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <glm/mat4x4.hpp>
#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

#include "ibl/camera.hpp"
#include "ibl/camera_calibration.hpp"
#include "ibl/export.hpp"
#include "ibl/image.hpp"
#include "ibl/probe.hpp"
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
    /// The light parts' emission when the job gives it, instead of the photograph's pixels (at
    /// most one of the two): `radiance`, Lambertian from their front sides, in the local image's
    /// units (W/(m² sr) for a calibrated HDR photograph); or `power` Φ (W there), which becomes
    /// the radiance Φ / (π A) over the light parts' area A as placed. `weights.near` still scales it.
    std::optional<glm::dvec3> radiance;
    std::optional<glm::dvec3> power;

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
    /// The job file and every file it names, as read: no output may be one of them
    /// (check_composite_outputs).
    std::vector<std::filesystem::path> files;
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
    int refine_levels = 3;            ///< RadiositySolveOptions::refine_levels.
    double refine_tolerance = 0.05;   ///< RadiositySolveOptions::refine_tolerance.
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

/// Refuses, with an ibl::Error naming it, an output (a path and what it is, e.g. {"out.exr",
/// "--exr"}) that is one of the job's files or another output's: an output never overwrites an
/// input. Empty paths are skipped.
IBL_API void check_composite_outputs(const CompositeJob& job,
                                     const std::vector<std::pair<std::filesystem::path, std::string>>& outputs);

}  // namespace ibl
