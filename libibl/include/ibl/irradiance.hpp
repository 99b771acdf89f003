#pragma once
#include <vector>

#include <glm/vec3.hpp>

#include "ibl/export.hpp"
#include "ibl/light_set.hpp"
#include "ibl/probe.hpp"
#include "ibl/spherical_harmonics.hpp"

namespace ibl {

/// Irradiance at unit normal n by direct integration of the probe: E(n) = Σ_pixels L max(0, n·d) dω.
IBL_API glm::dvec3 probe_irradiance(const Probe& probe, const glm::dvec3& n);

/// Projection of the probe's radiance onto nine spherical harmonics (Σ L Y_lm(d) dω).
IBL_API SphericalHarmonics9 project_probe(const Probe& probe);

/// N unit normals spread evenly over the sphere (a Fibonacci lattice), for error reports.
IBL_API std::vector<glm::dvec3> sphere_normals(int count);

/// How well a light set reproduces a probe's irradiance over a set of normals, on luminance.
/// Relative errors are taken against the probe's irradiance at each normal, with a floor of 1% of
/// the largest probe irradiance so that normals facing near-black regions do not dominate.
struct IrradianceError {
    double mean_relative = 0.0;
    double rms_relative = 0.0;
    double max_relative = 0.0;
    int normals = 0;
};

IBL_API IrradianceError irradiance_error(const Probe& probe, const LightSet& lights,
                                         const std::vector<glm::dvec3>& normals);

}  // namespace ibl
