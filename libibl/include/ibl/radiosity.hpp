#pragma once
#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <glm/vec3.hpp>

#include "ibl/export.hpp"
#include "ibl/probe.hpp"

namespace ibl {

/// What a surface is in the second paper's scene. Later stages solve "with" and "without" the
/// virtual objects by excluding SurfaceGroup::Object from one of the two solves.
enum class SurfaceGroup : std::uint8_t {
    Floor,       ///< The real floor the objects stand on (E1 = 0 in the paper).
    LampLight,   ///< The light-emitting part of a near lamp.
    LampBody,    ///< A lamp's non-light part (shade, stand): E1 = 0.
    Object,      ///< The virtual objects.
    Hemisphere,  ///< The distant hemisphere (distant_hemisphere()): emits, absorbs (albedo 0).
};

/// One surface of a radiosity scene: triangles in world space (+Y up, metres).
///
/// Units: emission (the paper's E1) and the solved radiosity B (its E2) are radiant exitance,
/// W/m² per channel of linear Rec.709 RGB: the power a square metre sends out into its front
/// hemisphere. A Lambertian surface of radiance L has exitance πL.
///
/// Surfaces are one-sided: a triangle emits, receives and reflects on its front, the side from
/// which its corners run counter-clockwise (normal (b - a) × (c - a)). It occludes from both
/// sides. A closed room seen from inside needs its triangles wound to face inwards.
struct IBL_API RadiositySurface {
    std::string name;  ///< Used in messages.
    SurfaceGroup group = SurfaceGroup::Object;
    std::vector<glm::dvec3> positions;
    std::vector<std::uint32_t> indices;  ///< Three a triangle.
    /// Diffuse reflectance per channel, each in [0, 1): 1 would reflect everything, and an
    /// enclosure of it would never converge.
    glm::dvec3 albedo{0.5};
    glm::dvec3 emission{0.0};  ///< E1, radiant exitance (W/m²) of every triangle.
    /// Empty, or E1 for each triangle (overrides `emission`): the distant hemisphere's triangles
    /// each carry the light of their part of the probe.
    std::vector<glm::dvec3> triangle_emission;
    /// true: triangles are split into patches no longer than the model's patch size. false: each
    /// triangle is one patch (the distant hemisphere, whose resolution is its subdivision level).
    bool subdivide = true;
};

/// The distant hemisphere (the second paper, step 1): a geodesic triangulation of the upper half
/// of a sphere (+Y up) around `center`, its rim on the horizontal plane through `center`.
struct DistantHemisphereOptions {
    glm::dvec3 center{0.0};
    /// Far enough that the scene is small beside it: a floor point off the centre then sees each
    /// triangle in nearly the direction the centre does.
    double radius = 1000.0;
    /// The four triangles of an octahedron's upper half are split into four, `subdivision` times:
    /// 4 * 4^subdivision triangles (3: 256, 4: 1024).
    int subdivision = 3;
    /// Each triangle's mean radiance averages samples x samples probe look-ups.
    int samples = 8;
    /// Directions (unit, world) in which the probe shows something the model holds itself, not
    /// the distant light: a lamp standing near where the probe was taken, which would otherwise
    /// be counted twice (its own emitter, and its pixels in the probe). Their look-ups are left
    /// out of each triangle's mean, which its other look-ups fill; a triangle hidden in all of
    /// them takes the solid-angle-weighted mean of the nearest triangles that are not.
    std::function<bool(const glm::dvec3& direction)> hidden;
};

/// Builds the distant hemisphere from a probe. Triangle k's E1 is π times the solid-angle-weighted
/// mean radiance of the probe over the directions the triangle covers seen from the centre, so a
/// point at the centre receives from it exactly the probe's irradiance over those directions
/// (a Lambertian emitter of exitance πL̄ has radiance L̄, and by Nusselt's analogue the irradiance
/// it gives is ∫ L̄ cos θ dω over the directions it covers), without the `hidden` directions.
/// Triangles face the centre; albedo 0 (the distant light is not bounced back);
/// group Hemisphere; not subdivided. Throws ibl::Error for a radius ≤ 0, subdivision outside 0..7
/// or samples outside 1..64.
IBL_API RadiositySurface distant_hemisphere(const Probe& probe, const DistantHemisphereOptions& options = {});

/// One patch of the meshed model: a triangle, its front normal and area, what it came from.
struct RadiosityPatch {
    std::uint32_t vertices[3];    ///< Into RadiosityModel::vertices().
    glm::dvec3 centroid{0.0};
    glm::dvec3 normal{0.0, 1.0, 0.0};  ///< Unit, front side.
    double area = 0.0;            ///< m².
    glm::dvec3 albedo{0.0};
    glm::dvec3 emission{0.0};     ///< E1, W/m².
    std::uint32_t surface = 0;    ///< Index of the input surface.
    std::uint32_t triangle = 0;   ///< The surface's triangle it was cut from (its corners at indices[3 triangle ...]).
    SurfaceGroup group = SurfaceGroup::Object;
};

/// Where a ray meets a patch: the patch, the distance, barycentric weights of its three vertices.
struct PatchHit {
    std::size_t patch = 0;
    double distance = 0.0;
    glm::dvec3 barycentric{1.0, 0.0, 0.0};
};

/// Which solver RadiosityModel::solve runs (docs/radiosity.md).
enum class RadiosityMethod : std::uint8_t {
    /// Progressive refinement with substructuring (Cohen et al. 1988, 1986): shooting patches shoot
    /// one by one. The default: on the scenes measured so far it is the faster (docs/radiosity.md).
    ProgressiveRefinement,
    /// Hierarchical radiosity with clustering (Hanrahan, Salzman & Aupperle 1991; Smits, Arvo &
    /// Greenberg 1994): links between clusters of surfaces, surfaces and their quarters, each at
    /// the level its error estimate allows, gathered in iterations. It meets the same known
    /// answers; its refinement still makes more links than it needs (docs/radiosity.md).
    Hierarchical,
};

/// How a solve runs.
struct RadiositySolveOptions {
    RadiosityMethod method = RadiosityMethod::ProgressiveRefinement;
    /// Groups left out of this solve: they neither emit, receive nor occlude. {Object} gives the
    /// paper's "without the virtual objects" solution.
    std::vector<SurfaceGroup> exclude;
    /// Converged when the unshot power (luminance, W) is at most this share of the reference power
    /// (RadiosityReport::reference_power): what the scene's own surfaces emit plus the distant
    /// light that reaches them. Hierarchical: when one iteration changes the reflected power by at
    /// most this share. Must lie in (0, 1).
    double threshold = 1e-3;
    int max_steps = 100000;  ///< At most this many shooting steps (gathering iterations); must be ≥ 1.
    /// Hierarchical: a link is refined (its receiver or source split) while its estimated error
    /// in irradiance exceeds this share of the scene's mean irradiance. Must lie in (0, 1).
    double tolerance = 0.01;
    /// After the solve, a patch across which the irradiance changes by more than refine_tolerance
    /// of its mean (a shadow's edge, an object's contact) is split into quarters, and those again,
    /// down to refine_levels levels (3: an eighth of the patch size), each corner gathering its
    /// irradiance from the solved radiosity (Cohen et al. 1986's adaptive subdivision;
    /// docs/radiosity.md). The values at surface points (radiosity_at, irradiance_at) come from the
    /// finest element there; patch values stay the solver's. 0 levels: no refinement. Levels must
    /// lie in 0..6, the tolerance in (0, 1).
    int refine_levels = 3;
    double refine_tolerance = 0.05;
    /// Called on the calling thread as the solve advances, with a fraction in [0, 1] that never
    /// decreases (the larger of the steps' share of max_steps and the solve's advance: the
    /// hemisphere's shots up to one half, then log(unshot share) on its way to log(threshold);
    /// with refinement, the solve takes the first 0.9 and the refinement's batches of gathering
    /// the rest); last with 1.
    std::function<void(double fraction_done)> progress;
};

/// What a solve did.
struct RadiosityReport {
    std::size_t patches = 0;      ///< Patches that took part (the excluded groups' not counted).
    std::size_t shooters = 0;     ///< Shooting patches among them (groups of up to 8×8 patches).
    int steps = 0;                ///< Shooting steps (hierarchical: gathering iterations).
    std::size_t links = 0;        ///< Hierarchical: links at the end (0 for progressive refinement).
    std::size_t refined_patches = 0;  ///< Patches split into finer elements after the solve.
    std::size_t elements = 0;         ///< Elements in their trees, the patches themselves included.
    /// Unshot power / reference power at the end (luminance). The distant hemisphere's triangles
    /// shoot first, once each; when max_steps stops the solve among them, this is the share of all
    /// emitted power left instead.
    double unshot_share = 0.0;
    bool converged = false;       ///< unshot_share ≤ threshold.
    double seconds = 0.0;
    glm::dvec3 emitted_power{0.0};  ///< Σ E1 A over the patches that took part (W), hemisphere included.
    /// Luminance (W) of Σ E1 A over the patches other than the hemisphere's plus the distant light
    /// they received: the power the unshot share is measured against.
    double reference_power = 0.0;
};

namespace detail {
struct RadiosityModelData;
struct RefinedElements;
}

class RadiositySolution;

/// A radiosity scene meshed into patches, with a BVH over them for visibility. Immutable; copies
/// share the meshing, so one model serves both the "with" and the "without" solve and the floor's
/// patches are the same in both (their ratio has no meshing noise).
class IBL_API RadiosityModel {
public:
    /// Meshes the surfaces into patches whose edges are at most `patch_size` metres (each triangle
    /// is split into n² by n = ceil(longest edge / patch_size); surfaces with subdivide = false are
    /// kept whole) and builds the BVH. Throws ibl::Error naming the parameter or surface for no
    /// surfaces, a patch size that is not a positive number, an albedo channel outside [0, 1), a
    /// negative or non-finite emission, a non-finite position, an index count not a multiple of three
    /// or an index out of range, or a model with no triangle of non-zero area.
    RadiosityModel(std::vector<RadiositySurface> surfaces, double patch_size);

    const std::vector<RadiositySurface>& surfaces() const noexcept;
    double patch_size() const noexcept;
    const std::vector<RadiosityPatch>& patches() const noexcept;
    /// Patch corners. Corners of neighbouring patches on one surface are shared where their
    /// normals differ by less than 30°, so per-vertex values interpolate without seams there.
    const std::vector<glm::dvec3>& vertices() const noexcept;

    /// F from patch `receiver`'s centroid to every patch, each patch taken as a shooter of its own:
    /// the exact unoccluded factor times the share of it visibility rays find visible (the
    /// solver's estimator where a shaft is occupied; 0 for excluded groups and for the receiver
    /// itself). Over a closed enclosure the values sum to 1.
    std::vector<double> form_factors_from(std::size_t receiver, const std::vector<SurfaceGroup>& exclude = {}) const;

    /// The first patch a ray meets (patches of the excluded groups ignored), from either side.
    std::optional<PatchHit> trace(const glm::dvec3& origin, const glm::dvec3& direction,
                                  const std::vector<SurfaceGroup>& exclude = {}) const;
    /// Is anything (patches of the excluded groups ignored) on the segment from `from` to `to`? Both
    /// ends keep a small free length (a thousandth of a patch, or what single precision resolves at
    /// the scene's size), so a segment may start and end on surfaces.
    bool occluded(const glm::dvec3& from, const glm::dvec3& to, const std::vector<SurfaceGroup>& exclude = {}) const;
    /// The patch under a surface point: the nearest patch along -normal within a small tolerance
    /// of the point, whose front faces `normal`. Empty when there is none.
    std::optional<PatchHit> locate(const glm::dvec3& point, const glm::dvec3& normal,
                                   const std::vector<SurfaceGroup>& exclude = {}) const;

    /// Radiosity to the steady exitance B (the paper's E2) by options.method (docs/radiosity.md).
    /// Throws ibl::Error for a threshold or tolerance outside (0, 1) or max_steps < 1.
    RadiositySolution solve(const RadiositySolveOptions& options = {}) const;

private:
    friend class RadiositySolution;
    std::shared_ptr<const detail::RadiosityModelData> data_;
};

/// The steady state of one solve: per patch and per vertex radiosity B (exitance, W/m²) and
/// irradiance E (incident W/m², B = E1 + ρE), plus the report.
class IBL_API RadiositySolution {
public:
    const std::vector<glm::dvec3>& radiosity() const noexcept { return radiosity_; }
    const std::vector<glm::dvec3>& irradiance() const noexcept { return irradiance_; }
    /// Area-weighted means of the adjacent patches' values at each vertex, for smooth display and
    /// for reading values between patch centres; at the corners of refined patches, the values
    /// gathered there (RadiositySolveOptions::refine_levels).
    const std::vector<glm::dvec3>& vertex_radiosity() const noexcept { return vertex_radiosity_; }
    const std::vector<glm::dvec3>& vertex_irradiance() const noexcept { return vertex_irradiance_; }
    /// Cohen et al. 1988's ambient term, an estimate of the exitance the unshot power would still
    /// add: for display only (add ρ·ambient to B); never part of B.
    const glm::dvec3& ambient() const noexcept { return ambient_; }
    const RadiosityReport& report() const noexcept { return report_; }
    const RadiosityModel& model() const noexcept { return model_; }

    /// Vertex values interpolated over the hit's patch with its barycentric weights; on a refined
    /// patch, over the finest element there.
    glm::dvec3 radiosity_at(const PatchHit& hit) const;
    glm::dvec3 irradiance_at(const PatchHit& hit) const;
    /// The same at a surface point (RadiosityModel::locate among the patches this solve used).
    /// Empty where no patch lies under the point.
    std::optional<glm::dvec3> radiosity_at(const glm::dvec3& point, const glm::dvec3& normal) const;
    std::optional<glm::dvec3> irradiance_at(const glm::dvec3& point, const glm::dvec3& normal) const;

private:
    friend class RadiosityModel;
    explicit RadiositySolution(RadiosityModel model) : model_(std::move(model)) {}

    RadiosityModel model_;
    std::vector<SurfaceGroup> exclude_;
    std::vector<glm::dvec3> radiosity_, irradiance_, vertex_radiosity_, vertex_irradiance_;
    glm::dvec3 ambient_{0.0};
    RadiosityReport report_;
    std::shared_ptr<const detail::RefinedElements> refined_;  ///< Null where no patch was refined.
};

}  // namespace ibl
