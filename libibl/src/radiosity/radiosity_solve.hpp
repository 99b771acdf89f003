#pragma once
// Internal: what the two radiosity solvers (progressive_solver.cpp, hierarchical_solver.cpp) share:
// irradiance deposited linearly over nodes of the patch trees, the values a solve hands back, and
// its progress reports.
#include <array>
#include <cstdint>
#include <vector>

#include <glm/vec3.hpp>

#include "ibl/radiosity.hpp"
#include "patch_mesh.hpp"
#include "radiosity_model.hpp"

namespace ibl::detail {

/// Irradiance deposited at a node's three corners, linear over it; a patch's own deposits are uniform.
using CornerIrradiance = std::array<glm::dvec3, 3>;

/// Adds each node's deposits to its quarters' corners (barycentric interpolation), down to the
/// patches, on top of `inherited` at the node's corners: a patch's irradiance is the mean of its
/// corners' (the value at its centroid).
void push_down(const PatchMesh& mesh, std::uint32_t node, const CornerIrradiance& inherited,
               const std::vector<CornerIrradiance>& deposits, std::vector<glm::dvec3>& irradiance);

/// What a solver computes: per patch radiosity B and irradiance E (zero for excluded patches), the
/// display-only ambient term and the report.
struct SolvedPatches {
    std::vector<glm::dvec3> radiosity, irradiance;
    glm::dvec3 ambient{0.0};
    RadiosityReport report;
};

/// Area-weighted means at each vertex of the radiosity and irradiance of the patches sharing it
/// (the excluded groups' left out): at every vertex, or, given `which`, only at the vertices it
/// marks, the others keeping their values. A vertex no patch counts for is 0 (or kept).
void vertex_means(const PatchMesh& mesh, std::uint32_t excluded, const std::vector<glm::dvec3>& radiosity,
                  const std::vector<glm::dvec3>& irradiance, const std::vector<char>* which,
                  std::vector<glm::dvec3>& vertex_radiosity, std::vector<glm::dvec3>& vertex_irradiance);

SolvedPatches solve_progressive(const RadiosityModelData& data, const RadiositySolveOptions& options);
SolvedPatches solve_hierarchical(const RadiosityModelData& data, const RadiositySolveOptions& options);

/// Forwards a never decreasing fraction done to options.progress, when it has grown by half a
/// percent: the larger of the steps' share of max_steps and the solver's own measure of advance.
class SolveProgress {
public:
    explicit SolveProgress(const RadiositySolveOptions& options) : options_(options) {}
    void update(int steps, double advance);
    /// How far log(share) has come from 1 towards log(threshold), in [0, 1].
    double log_advance(double share) const;

private:
    const RadiositySolveOptions& options_;
    double last_ = 0.0;
};

}  // namespace ibl::detail
