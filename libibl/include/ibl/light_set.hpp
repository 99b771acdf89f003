#pragma once
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include <glm/vec3.hpp>

#include "ibl/export.hpp"
#include "ibl/probe_layout.hpp"
#include "ibl/spherical_harmonics.hpp"

namespace ibl {

/// A rectangle of a lat-long parameterisation, u and v in [0,1] (u across, v down from +Y),
/// in the world frame of the probe's lat-long convention. Median cut's regions are such.
struct LatLongRect {
    double u0 = 0.0, v0 = 0.0, u1 = 1.0, v1 = 1.0;
};

/// One light found in a probe: a distant source in a world direction.
struct Light {
    glm::dvec3 direction{0.0, 1.0, 0.0};  ///< Unit world direction towards the light.
    /// Σ L dω over the probe pixels the light stands for (linear RGB): the irradiance it gives a
    /// surface facing it. A renderer uses it as a directional light's colour.
    glm::dvec3 irradiance{0.0};
    double solid_angle = 0.0;  ///< Solid angle (sr) of the probe region it stands for.
    /// The region it stands for when it is a lat-long rectangle (median cut); empty otherwise,
    /// in which case the region is the set of pixels closer to it than to any other light.
    std::vector<LatLongRect> region;
};

/// The result of light extraction: the lights, the residual ambient they leave, and where they
/// came from. Irradiance at normal n from the set is
///   E(n) = Σ_lights max(0, n·l) E_l + residual.irradiance(n),
/// which reproduces the probe's irradiance (see irradiance.hpp for how closely).
struct IBL_API LightSet {
    std::vector<Light> lights;
    /// The part of the probe the lights do not carry, projected to nine SH coefficients:
    /// SH(probe) - SH(lights as delta functions).
    SphericalHarmonics9 residual;

    std::string method;  ///< "brightest", "median-cut" or "lloyd".
    std::map<std::string, double> parameters;  ///< The method's parameters (count, radius, ...).

    // Provenance of the probe, so a saved set can be checked against its file.
    std::string probe_file;
    std::string probe_sha256;  ///< Of the file's bytes; empty for probes made in memory.
    ProbeLayout probe_layout = ProbeLayout::LatLong;
    int probe_width = 0;
    int probe_height = 0;
    double probe_rotation_degrees = 0.0;

    /// Total irradiance the lights carry (Σ E_l).
    glm::dvec3 light_power() const noexcept;

    /// Irradiance at unit normal n: lights (clamped cosine) plus residual.
    glm::dvec3 irradiance(const glm::dvec3& n) const noexcept;
};

/// Writes a light set as JSON (schema in docs/light-set.md), atomically. Throws ibl::Error.
IBL_API void save_light_set(const LightSet& set, const std::filesystem::path& path);
/// Reads a light set written by save_light_set. Throws ibl::Error naming the file and the field
/// for unreadable JSON, a missing field or a value of the wrong kind.
IBL_API LightSet load_light_set(const std::filesystem::path& path);
IBL_API std::string light_set_to_json(const LightSet& set);
IBL_API LightSet light_set_from_json(const std::string& text, const std::string& what = "JSON");

}  // namespace ibl
