#pragma once
// Internal: elements finer than the patches where a solve's irradiance changes across them.
#include <cstdint>
#include <functional>
#include <vector>

#include <glm/vec3.hpp>

#include "ibl/radiosity.hpp"
#include "radiosity_model.hpp"

namespace ibl::detail {

/// Trees of quarters below some patches, with the irradiance at their corners. A point is one of
/// the model's vertices (ids below its vertex count) or a corner made here (the rest).
struct RefinedElements {
    static constexpr std::uint32_t none = ~std::uint32_t(0);

    struct Element {
        std::uint32_t corner[3];
        /// Four quarters: at corner 0, 1 and 2 (each keeping that corner), then the middle one.
        std::uint32_t first_child = none;
    };

    std::uint32_t vertex_count = 0;
    /// Per patch, the root of its tree (its own corners), or `none`.
    std::vector<std::uint32_t> patch_element;
    std::vector<Element> elements;
    /// At points vertex_count, vertex_count + 1, ...
    std::vector<glm::dvec3> irradiance;
    std::size_t refined_patches = 0;

    bool empty() const noexcept { return elements.empty(); }
    /// The irradiance at barycentric weights `w` of patch `patch`, which has a tree;
    /// `vertex_irradiance` holds the model's vertices' values.
    glm::dvec3 irradiance_at(std::uint32_t patch, glm::dvec3 w, const std::vector<glm::dvec3>& vertex_irradiance) const;
};

/// Refines the patches where the solved irradiance departs from its mean over the patch by more
/// than options.refine_tolerance (at a corner or the centroid; values below a hundredth of the
/// scene's mean irradiance count as that), in quarters down to options.refine_levels levels, a
/// quarter again wherever its corners still differ so. Every corner of a refined patch takes the
/// irradiance gathered there from the solved radiosity of all shooters; `vertex_irradiance`
/// and `vertex_radiosity` change at the model's vertices among them, so that unrefined
/// neighbours meet the refined values without a seam. A corner in the middle of an edge whose
/// other side is not split takes the mean of the edge's ends for the same reason. Patches of other
/// surfaces near refined ones (within two patch sizes) then gather again at their centroid, from
/// the refined elements: `radiosity` and `irradiance` change there (and their vertices' means),
/// and the refined corners gather once more from that. `progress` (may be empty) hears the share
/// of the gathering done after each batch of it, short of 1.
RefinedElements refine_elements(const RadiosityModelData& data, const RadiositySolveOptions& options,
                                std::vector<glm::dvec3>& radiosity, std::vector<glm::dvec3>& irradiance,
                                std::vector<glm::dvec3>& vertex_irradiance, std::vector<glm::dvec3>& vertex_radiosity,
                                const std::function<void(double fraction_done)>& progress);

}  // namespace ibl::detail
