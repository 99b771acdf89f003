// The distant hemisphere of the second paper (step 1): the distant probe's light carried by a
// geodesic triangulation of the upper half sphere far from the scene.
#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <vector>

#include <glm/geometric.hpp>

#include "ibl/error.hpp"
#include "ibl/radiosity.hpp"

namespace ibl {

using glm::dvec3;

namespace {

/// Solid angle of the triangle (a, b, c) seen from the origin (Van Oosterom & Strackee 1983, "The
/// Solid Angle of a Plane Triangle", IEEE Trans. Biomed. Eng. 30(2)):
///     tan(Ω/2) = |a · (b × c)| / (|a||b||c| + (a·b)|c| + (a·c)|b| + (b·c)|a|).
double solid_angle(const dvec3& a, const dvec3& b, const dvec3& c) {
    const double la = glm::length(a), lb = glm::length(b), lc = glm::length(c);
    const double numerator = std::abs(glm::dot(a, glm::cross(b, c)));
    const double denominator = la * lb * lc + glm::dot(a, b) * lc + glm::dot(a, c) * lb + glm::dot(b, c) * la;
    return 2.0 * std::atan2(numerator, denominator);
}

/// Solid-angle-weighted radiance over the triangle of unit directions (a, b, c), without the
/// hidden directions: the flat triangle is split samples² times and each piece's centre direction
/// weighted by its solid angle. `seen` is the solid angle of the pieces not hidden.
struct TriangleRadiance {
    dvec3 sum{0.0};
    double seen = 0.0;
};

TriangleRadiance triangle_radiance(const Probe& probe, const dvec3& a, const dvec3& b, const dvec3& c,
                                   const DistantHemisphereOptions& options) {
    const int samples = options.samples;
    TriangleRadiance r;
    auto corner = [&](int i, int j) { return a + (b - a) * (double(i) / samples) + (c - a) * (double(j) / samples); };
    auto add = [&](const dvec3& p, const dvec3& q, const dvec3& s) {
        const dvec3 d = glm::normalize(p + q + s);
        if (options.hidden && options.hidden(d)) return;
        const double w = solid_angle(p, q, s);
        r.sum += w * probe.radiance_at(d);
        r.seen += w;
    };
    for (int j = 0; j < samples; ++j)
        for (int i = 0; i + j < samples; ++i) {
            add(corner(i, j), corner(i + 1, j), corner(i, j + 1));
            if (i + j + 1 < samples) add(corner(i + 1, j), corner(i + 1, j + 1), corner(i, j + 1));
        }
    return r;
}

}  // namespace

RadiositySurface distant_hemisphere(const Probe& probe, const DistantHemisphereOptions& options) {
    if (!(options.radius > 0.0) || !std::isfinite(options.radius))
        throw Error("distant_hemisphere: radius must be a positive number of metres, got " + std::to_string(options.radius));
    if (options.subdivision < 0 || options.subdivision > 7)
        throw Error("distant_hemisphere: subdivision must lie in 0..7, got " + std::to_string(options.subdivision));
    if (options.samples < 1 || options.samples > 64)
        throw Error("distant_hemisphere: samples must lie in 1..64, got " + std::to_string(options.samples));

    // The upper half of an octahedron: its rim lies exactly on the horizon, so the hemisphere
    // closes on the floor plane without a gap or an overlap.
    std::vector<std::array<dvec3, 3>> triangles;
    const dvec3 top(0, 1, 0), rim[4] = {{1, 0, 0}, {0, 0, -1}, {-1, 0, 0}, {0, 0, 1}};
    for (int k = 0; k < 4; ++k) triangles.push_back({top, rim[k], rim[(k + 1) % 4]});
    for (int level = 0; level < options.subdivision; ++level) {
        std::vector<std::array<dvec3, 3>> finer;
        finer.reserve(4 * triangles.size());
        for (const auto& t : triangles) {
            const dvec3 ab = glm::normalize(t[0] + t[1]), bc = glm::normalize(t[1] + t[2]), ca = glm::normalize(t[2] + t[0]);
            finer.push_back({t[0], ab, ca});
            finer.push_back({ab, t[1], bc});
            finer.push_back({ca, bc, t[2]});
            finer.push_back({ab, bc, ca});
        }
        triangles = std::move(finer);
    }

    RadiositySurface surface;
    surface.name = "distant hemisphere";
    surface.group = SurfaceGroup::Hemisphere;
    surface.albedo = dvec3(0.0);
    surface.subdivide = false;
    surface.positions.reserve(3 * triangles.size());
    surface.indices.reserve(3 * triangles.size());
    surface.triangle_emission.reserve(triangles.size());
    std::vector<TriangleRadiance> radiance;
    std::vector<dvec3> centres;
    for (auto t : triangles) {
        // Wind every triangle to face the centre: it shines inwards.
        if (glm::dot(glm::cross(t[1] - t[0], t[2] - t[0]), t[0] + t[1] + t[2]) > 0.0) std::swap(t[1], t[2]);
        for (const dvec3& d : t) {
            surface.indices.push_back(std::uint32_t(surface.positions.size()));
            surface.positions.push_back(options.center + options.radius * d);
        }
        radiance.push_back(triangle_radiance(probe, t[0], t[1], t[2], options));
        centres.push_back(glm::normalize(t[0] + t[1] + t[2]));
    }
    // A triangle hidden whole takes its surroundings' light: the triangles not hidden whole
    // within a cone around it, widened until it holds some.
    std::vector<dvec3> mean(triangles.size(), dvec3(0.0));
    bool any_seen = false;
    for (std::size_t k = 0; k < triangles.size(); ++k) {
        any_seen = any_seen || radiance[k].seen > 0.0;
        if (radiance[k].seen > 0.0) mean[k] = radiance[k].sum / radiance[k].seen;
    }
    const double spacing = std::acos(std::clamp(glm::dot(centres[0], glm::normalize(triangles[0][0])), -1.0, 1.0));
    for (std::size_t k = 0; k < triangles.size() && any_seen; ++k) {
        if (radiance[k].seen > 0.0) continue;
        for (double cone = 2.0 * spacing;; cone *= 2.0) {
            TriangleRadiance around;
            for (std::size_t n = 0; n < triangles.size(); ++n)
                if (radiance[n].seen > 0.0 && glm::dot(centres[n], centres[k]) >= std::cos(std::min(cone, std::numbers::pi))) {
                    around.sum += radiance[n].sum;
                    around.seen += radiance[n].seen;
                }
            if (around.seen > 0.0) {
                mean[k] = around.sum / around.seen;
                break;
            }
        }
    }
    // A Lambertian emitter of exitance M = πL̄ gives the centre the irradiance of radiance L̄ over
    // the triangle's solid angle (Nusselt's analogue), whatever its distance.
    for (const dvec3& m : mean) surface.triangle_emission.push_back(std::numbers::pi * m);
    return surface;
}

}  // namespace ibl
