#pragma once
// The objects' radiance where the camera's rays meet them: diffuse from the solved radiosity, and
// Blinn-Phong highlights from the lamps' light parts and the distant probe's lights.
#include <array>
#include <vector>

#include <glm/vec3.hpp>

#include "composite_scene.hpp"
#include "ibl/composite_job.hpp"
#include "ibl/radiosity.hpp"

namespace ibl::detail {

/// A small piece of a lamp's light part, for the highlights: a point, its front normal, and its
/// radiance times its area (L A, W/sr per channel).
struct EmitterSample {
    glm::dvec3 position, normal, radiance_area;
};

/// The objects' diffuse radiance where a camera ray meets them: the solved radiosity over π, or
/// for a textured material its colour times the texture at the hit times the solved irradiance
/// over π. (The solve gave the surface its texture's mean colour, so the light it sends into the
/// scene is right on the whole; the texture varies it across the surface.)
class ObjectDiffuse {
public:
    ObjectDiffuse(const PreparedScene& scene, const RadiositySolution& solution);

    glm::dvec3 radiance(const PatchHit& hit) const;

private:
    const RadiositySolution& solution_;
    const std::vector<ObjectMesh>& meshes_;
    std::vector<int> surface_mesh_;
};

/// The objects' Blinn-Phong specular (the first paper's shading model, the second paper's future
/// work), lit by the lamps' light parts as area emitters and by the distant probe's lights, with
/// shadow rays through the radiosity model. The lobe is the GL renderer's (blinn_phong.hpp).
/// Light from the floor and other objects is not reflected specularly; the diffuse part stays
/// the solved radiosity.
class ObjectSpecular {
public:
    ObjectSpecular(const CompositeJob& job, const PreparedScene& scene, const RadiosityModel& model, double distant_weight);

    /// Is there anything to reflect?
    bool lit() const noexcept { return !lamps_.empty() || !sky_.empty(); }

    /// One light's unshadowed share of a highlight; a thread's scratch space holds them.
    struct Candidate {
        glm::dvec3 value;      ///< Radiance (W/(m² sr)) it adds when nothing hides it.
        double weight;         ///< Its luminance.
        glm::dvec3 direction;  ///< Towards the light.
        double distance;       ///< To a lamp sample; infinity for a probe light.
    };

    /// Specular radiance towards the camera where its ray (unit `direction`) meets an object;
    /// exactly 0 for a material without specular colour.
    glm::dvec3 radiance(const PatchHit& hit, const glm::dvec3& direction, std::vector<Candidate>& candidates) const;

private:
    struct SkyLight {
        glm::dvec3 direction, irradiance;
    };

    /// Every object patch's shading normals at its corners: the mesh's vertex normals interpolated
    /// over the triangle the patch was cut from, turned to the patch's front (the side its
    /// winding gives); the patch normal where the mesh has none.
    void shading_normals();

    const RadiosityModel& model_;
    const std::vector<ObjectMesh>& meshes_;
    std::vector<int> surface_mesh_;  ///< For each model surface, its index in meshes_; -1: not an object.
    std::vector<EmitterSample> lamps_;
    std::vector<SkyLight> sky_;
    std::vector<std::array<glm::dvec3, 3>> corner_normals_;
};

}  // namespace ibl::detail
