// bake_indirect_light (ibl/indirect_light.hpp): the scene's interreflected light at the vertices of
// a refined copy of its meshes, for the renderer to add to its lights'.
#include "ibl/indirect_light.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <string>
#include <utility>

#include <glm/geometric.hpp>

#include "core/parallel_for.hpp"
#include "core/sampling.hpp"
#include "ibl/color.hpp"
#include "ibl/error.hpp"
#include "ibl/log.hpp"
#include "mesh_refinement.hpp"
#include "radiosity/ray_caster.hpp"
#include "scene/diffuse_albedo.hpp"

namespace ibl {
namespace {

using glm::dvec3;
constexpr double pi = std::numbers::pi;

/// Where a vertex's gather ray met a surface's front: the surface triangle and the barycentric
/// weights of its corners b and c.
struct RayHit {
    std::uint32_t triangle;
    float u, v;
};

/// A vertex of an opaque mesh in the refined scene, as the gather sees it.
struct GatherPoint {
    dvec3 position, normal;
    dvec3 origin{0.0};       // where its rays start: off the surface and in from the mesh's edges
    dvec3 albedo, emission;  // ρ and E1 (exitance, W/m²)
    double area = 0.0;       // a third of the adjacent triangles' area: the point's share of its surface
};

/// An orthonormal basis around unit n (Duff et al. 2017, "Building an Orthonormal Basis,
/// Revisited", JCGT 6(1)).
void basis(const dvec3& n, dvec3& t, dvec3& b) {
    const double sign = std::copysign(1.0, n.z);
    const double a = -1.0 / (sign + n.z), c = n.x * n.y * a;
    t = dvec3(1.0 + sign * n.x * n.x * a, sign * c, -sign * n.x);
    b = dvec3(c, sign + n.y * n.y * a, -n.y);
}

/// Radiance of the rig's ambient (spherical harmonics of the probe's residual) from direction d.
dvec3 ambient_radiance(const SphericalHarmonics9& sh, const dvec3& d) {
    const std::array<double, 9> y = SphericalHarmonics9::basis(d);
    dvec3 l(0.0);
    for (int k = 0; k < 9; ++k) l += sh.coefficients[std::size_t(k)] * y[std::size_t(k)];
    return glm::max(l, dvec3(0.0));
}

}  // namespace

void validate(const IndirectLightOptions& o) {
    if (!(o.spacing >= 0.0) || !std::isfinite(o.spacing))
        throw Error("indirect light: spacing must be 0 (automatic) or a positive length in metres, not " + std::to_string(o.spacing));
    if (o.rays < 16 || o.rays > 4096) throw Error("indirect light: rays must lie in 16..4096, not " + std::to_string(o.rays));
    if (!(o.threshold > 0.0 && o.threshold < 1.0))
        throw Error("indirect light: threshold must lie in (0, 1), not " + std::to_string(o.threshold));
    if (o.max_rays < 16) throw Error("indirect light: max_rays must be at least 16");
    if (o.max_triangles < 1) throw Error("indirect light: max_triangles must be at least 1");
}


Scene bake_indirect_light(const Scene& scene, const LightRig& rig, const IndirectLightOptions& options,
                          IndirectLightReport* report_out) {
    validate(options);
    const auto started = std::chrono::steady_clock::now();
    const auto progress = [&](double f) {
        if (options.progress) options.progress(f);
    };
    const Bounds bounds = scene.bounds();
    const double diagonal = glm::length(bounds.max - bounds.min);
    if (!(diagonal > 0.0)) throw Error("indirect light: the scene has no extent");
    const auto opaque = [&](const Mesh& mesh) {
        return mesh.material >= 0 && std::size_t(mesh.material) < scene.materials.size() &&
               scene.materials[std::size_t(mesh.material)].opacity >= 1.0f && !mesh.indices.empty();
    };

    // The bake reads every mesh before the renderer would check it.
    for (const Mesh& mesh : scene.meshes) {
        if (!opaque(mesh)) continue;
        const std::size_t n = mesh.positions.size();
        const auto fail = [&](const std::string& what) { throw Error("indirect light: mesh '" + mesh.name + "': " + what); };
        if (mesh.indices.size() % 3 != 0) fail(std::to_string(mesh.indices.size()) + " indices is not a whole number of triangles");
        for (std::uint32_t i : mesh.indices)
            if (i >= n) fail("index " + std::to_string(i) + " is out of range (" + std::to_string(n) + " vertices)");
        for (const auto& [size, what] : {std::pair{mesh.normals.size(), "normals"}, std::pair{mesh.uvs.size(), "uvs"},
                                         std::pair{mesh.tangents.size(), "tangents"}, std::pair{mesh.colors.size(), "colours"}})
            if (size != 0 && size != n) fail(std::to_string(size) + " " + what + " for " + std::to_string(n) + " vertices");
    }

    // The spacing, widened where refining to it would pass the triangle limit: longest-edge
    // bisection leaves about 2.5 triangles a spacing² of area (right triangles of legs ≥ s/√2).
    double spacing = options.spacing > 0.0 ? options.spacing : diagonal / 64.0;
    std::size_t opaque_triangles = 0, large = 0;
    double large_area = 0.0;
    for (const Mesh& mesh : scene.meshes) {
        if (!opaque(mesh)) continue;
        for (std::size_t t = 0; t + 2 < mesh.indices.size(); t += 3) {
            const dvec3 a(mesh.positions[mesh.indices[t]]), b(mesh.positions[mesh.indices[t + 1]]), c(mesh.positions[mesh.indices[t + 2]]);
            const double at = 0.5 * glm::length(glm::cross(b - a, c - a));
            ++opaque_triangles;
            if (2.5 * at > spacing * spacing) ++large, large_area += at;
        }
    }
    if (opaque_triangles == 0) throw Error("indirect light: the scene has no opaque triangles to reflect light");
    const double estimate = double(opaque_triangles - large) + 2.5 * large_area / (spacing * spacing);
    if (estimate > double(options.max_triangles)) {
        const double wider = spacing * std::sqrt(estimate / double(options.max_triangles));
        warn("indirect light: refining the scene to " + std::to_string(spacing) + " m would make about " +
             std::to_string(std::size_t(estimate)) + " triangles, more than max_triangles " + std::to_string(options.max_triangles) +
             "; refining to " + std::to_string(wider) + " m instead (coarser indirect light)");
        spacing = wider;
    }

    // The refined scene: each opaque mesh to the spacing, all within the triangle limit.
    Scene out = scene;
    std::size_t made = 0;
    bool complete = true;
    for (Mesh& mesh : out.meshes) {
        if (!opaque(mesh)) {
            mesh.indirect_irradiance.clear();
            made += mesh.indices.size() / 3;
            continue;
        }
        const std::size_t budget = std::max(mesh.indices.size() / 3, options.max_triangles - std::min(options.max_triangles, made));
        detail::RefinedMesh refined = detail::refine_mesh(mesh, spacing, budget);
        complete &= refined.complete;
        mesh = std::move(refined.mesh);
        made += mesh.indices.size() / 3;
    }
    if (!complete)
        warn("indirect light: refining the scene to " + std::to_string(spacing) + " m passed max_triangles " +
             std::to_string(options.max_triangles) + "; the last meshes keep longer edges (coarser indirect light there)");
    progress(0.05);

    // Points, and the triangles the rays meet, over every opaque mesh.
    std::vector<GatherPoint> points;
    std::vector<std::uint32_t> first_point;  // per mesh, its vertices' first point (opaque meshes)
    std::vector<glm::dvec3> corners;
    std::vector<std::array<std::uint32_t, 3>> triangle_points;
    for (const Mesh& mesh : out.meshes) {
        first_point.push_back(std::uint32_t(points.size()));
        if (!opaque(mesh)) continue;
        const Material& m = scene.materials[std::size_t(mesh.material)];
        // The material's diffuse colour times its map's mean, below 1 so that no closed room
        // reflects forever; the vertex colour multiplies it below.
        const dvec3 albedo = glm::clamp(detail::mean_diffuse(scene, m), dvec3(0.0), dvec3(0.98));
        const std::uint32_t base = std::uint32_t(points.size());
        for (std::size_t i = 0; i < mesh.positions.size(); ++i) {
            GatherPoint p;
            p.position = dvec3(mesh.positions[i]);
            const dvec3 n = i < mesh.normals.size() ? dvec3(mesh.normals[i]) : dvec3(0.0);
            p.normal = glm::length(n) > 0.0 ? glm::normalize(n) : dvec3(0.0);
            p.albedo = glm::clamp(albedo * (mesh.colors.empty() ? dvec3(1.0) : dvec3(mesh.colors[i])), dvec3(0.0), dvec3(0.98));
            p.emission = pi * dvec3(m.emission);
            points.push_back(p);
        }
        for (std::size_t t = 0; t + 2 < mesh.indices.size(); t += 3) {
            const std::array<std::uint32_t, 3> v{base + mesh.indices[t], base + mesh.indices[t + 1], base + mesh.indices[t + 2]};
            const double area = 0.5 * glm::length(glm::cross(points[v[1]].position - points[v[0]].position,
                                                             points[v[2]].position - points[v[0]].position));
            const dvec3 centroid = (points[v[0]].position + points[v[1]].position + points[v[2]].position) / 3.0;
            for (std::uint32_t k : v) {
                corners.push_back(points[k].position);
                points[k].area += area / 3.0;
                points[k].origin += (centroid - points[k].position) * area;
            }
            triangle_points.push_back(v);
        }
    }
    const detail::TriangleBvh bvh(corners, std::vector<std::uint8_t>(triangle_points.size(), 0));
    const std::size_t n_points = points.size();
    const int rays = int(std::clamp<std::size_t>(options.max_rays / std::max<std::size_t>(n_points, 1), 16, std::size_t(options.rays)));
    const double eps = 1e-5 * diagonal, far = 4.0 * diagonal + 4.0 * rig.radius;
    // A vertex on a mesh's edge lies in the plane of the surface beside it (a wall on the floor's
    // edge): rays from it into that surface would meet it at t = 0 and pass through. So rays
    // start a little in from the vertex towards its triangles, and eps off the surface.
    for (GatherPoint& p : points) {
        const dvec3 inwards = p.origin - glm::dot(p.origin, p.normal) * p.normal;
        const double length = glm::length(inwards);
        p.origin = p.position + p.normal * eps + (length > 0.0 ? inwards * (10.0 * eps / length) : dvec3(0.0));
    }

    // Lights a point takes shadow rays to: all, up to 64; beyond, 64 drawn by their unshadowed share.
    constexpr std::size_t shadow_rays = 64;
    const std::vector<PlacedLight>& lights = rig.lights;
    const auto unshadowed = [&](const PlacedLight& l, const dvec3& p, const dvec3& n, dvec3& to) {
        if (l.directional) {
            to = p + l.direction * far;
            return l.intensity * std::max(0.0, glm::dot(n, l.direction));
        }
        to = l.position;
        const dvec3 d = l.position - p;
        const double r2 = glm::dot(d, d);
        if (!(r2 > 0.0)) return dvec3(0.0);
        return l.intensity * std::max(0.0, glm::dot(n, d) / std::sqrt(r2)) / r2;
    };

    // The gather: per point its direct irradiance and the front hits of its rays.
    std::vector<dvec3> direct(n_points, dvec3(0.0));
    std::vector<std::vector<RayHit>> hits(n_points);
    const std::int64_t batch = std::max<std::int64_t>(1024, std::int64_t(n_points / 40) + 1);
    for (std::int64_t start = 0; start < std::int64_t(n_points); start += batch) {
        const std::int64_t stop = std::min<std::int64_t>(std::int64_t(n_points), start + batch);
        detail::parallel_for(
            stop - start,
            [&](std::int64_t begin, std::int64_t end) {
                std::vector<double> weights;
                for (std::int64_t k = start + begin; k < start + end; ++k) {
                    const GatherPoint& p = points[std::size_t(k)];
                    if (p.normal == dvec3(0.0)) continue;
                    const dvec3& o = p.origin;
                    dvec3 e(0.0), to;
                    if (lights.size() <= shadow_rays) {
                        for (const PlacedLight& l : lights) {
                            const dvec3 c = unshadowed(l, o, p.normal, to);
                            if (luminance(c) > 0.0 && !bvh.occluded(o, to, {}, {}, 0, eps)) e += c;
                        }
                    } else {
                        // Importance sampling by luminance, stratified: each of the 64 draws
                        // stands for 1 / (64 p) of its light.
                        weights.assign(lights.size(), 0.0);
                        double total = 0.0;
                        for (std::size_t i = 0; i < lights.size(); ++i) total += weights[i] = luminance(unshadowed(lights[i], o, p.normal, to));
                        if (total > 0.0) {
                            const double offset = double(detail::splitmix64_mix(std::uint64_t(k) * 2 + 1) >> 11) * 0x1p-53;
                            double below = 0.0;
                            std::size_t i = 0;
                            for (std::size_t s = 0; s < shadow_rays; ++s) {
                                const double target = (double(s) + offset) / double(shadow_rays) * total;
                                while (i + 1 < lights.size() && below + weights[i] <= target) below += weights[i++];
                                const dvec3 c = unshadowed(lights[i], o, p.normal, to);
                                if (!bvh.occluded(o, to, {}, {}, 0, eps)) e += c * (total / (weights[i] * double(shadow_rays)));
                            }
                        }
                    }
                    // Cosine-distributed rays from a Hammersley set, rotated for each point
                    // (Cranley-Patterson): those that leave bring the ambient's radiance, E = π/N Σ L.
                    dvec3 t, b;
                    basis(p.normal, t, b);
                    const std::uint64_t h = detail::splitmix64_mix(std::uint64_t(k));
                    const double ru = double(h >> 40) * 0x1p-24, rv = double((h >> 16) & 0xFFFFFF) * 0x1p-24;
                    std::vector<RayHit>& mine = hits[std::size_t(k)];
                    for (int r = 0; r < rays; ++r) {
                        double u = (double(r) + 0.5) / double(rays) + ru, v = detail::radical_inverse_2(std::uint32_t(r)) + rv;
                        u -= std::floor(u);
                        v -= std::floor(v);
                        const double s = std::sqrt(u), phi = 2.0 * pi * v;
                        const dvec3 d = glm::normalize(t * (s * std::cos(phi)) + b * (s * std::sin(phi)) + p.normal * std::sqrt(1.0 - u));
                        const auto hit = bvh.intersect(o, d, eps, far, 0, false);
                        if (!hit) {
                            e += ambient_radiance(rig.ambient, d) * (pi / double(rays));
                            continue;
                        }
                        // The back of a surface sends nothing: surfaces are one-sided to the bake.
                        const auto& tp = triangle_points[hit->triangle];
                        const dvec3 ns = points[tp[0]].normal * double(1.0f - hit->u - hit->v) + points[tp[1]].normal * double(hit->u) +
                                         points[tp[2]].normal * double(hit->v);
                        if (glm::dot(ns, d) < 0.0) mine.push_back({hit->triangle, hit->u, hit->v});
                    }
                    mine.shrink_to_fit();
                    direct[std::size_t(k)] = e;
                }
            },
            64);
        progress(0.05 + 0.85 * double(stop) / double(n_points));
    }

    // Jacobi iteration of B = E1 + ρ (E_direct + E_indirect), E_indirect = 1/N Σ B(hit): each
    // round adds one more bounce. The bounces still to come shrink by about the mean albedo ρ̄
    // each, so they add up to the last one's change times ρ̄ / (1 − ρ̄): that is held to the threshold.
    double albedo_sum = 0.0, area_sum = 0.0;
    for (const GatherPoint& p : points) albedo_sum += luminance(p.albedo) * p.area, area_sum += p.area;
    const double mean_albedo = area_sum > 0.0 ? albedo_sum / area_sum : 0.0;
    const double tail = mean_albedo / (1.0 - mean_albedo);
    std::vector<dvec3> indirect(n_points, dvec3(0.0)), next(n_points), radiosity(n_points);
    int bounces = 0;
    for (; bounces < 64;) {
        for (std::size_t k = 0; k < n_points; ++k)
            radiosity[k] = points[k].emission + points[k].albedo * (direct[k] + indirect[k]);
        double change = 0.0, sum = 0.0;
        detail::parallel_for(std::int64_t(n_points), [&](std::int64_t begin, std::int64_t end) {
            for (std::int64_t k = begin; k < end; ++k) {
                dvec3 gathered(0.0);
                for (const RayHit& hit : hits[std::size_t(k)]) {
                    const auto& tp = triangle_points[hit.triangle];
                    gathered += radiosity[tp[0]] * double(1.0f - hit.u - hit.v) + radiosity[tp[1]] * double(hit.u) +
                                radiosity[tp[2]] * double(hit.v);
                }
                next[std::size_t(k)] = gathered / double(rays);
            }
        });
        for (std::size_t k = 0; k < n_points; ++k) {
            change += std::abs(luminance(next[k]) - luminance(indirect[k])) * points[k].area;
            sum += luminance(next[k]) * points[k].area;
        }
        std::swap(indirect, next);
        ++bounces;
        progress(std::min(0.99, 0.9 + 0.01 * bounces));
        if (!(change * tail > options.threshold * sum)) {
            // The bounces left out, as estimated: the last one's change times ρ̄ / (1 − ρ̄).
            for (std::size_t k = 0; k < n_points; ++k) indirect[k] += (indirect[k] - next[k]) * tail;
            break;
        }
    }

    IndirectLightReport report;
    double area = 0.0;
    for (std::size_t k = 0; k < n_points; ++k) {
        report.mean_direct += luminance(direct[k]) * points[k].area;
        report.mean_indirect += luminance(indirect[k]) * points[k].area;
        area += points[k].area;
    }
    if (area > 0.0) report.mean_direct /= area, report.mean_indirect /= area;
    for (std::size_t m = 0; m < out.meshes.size(); ++m) {
        Mesh& mesh = out.meshes[m];
        if (!opaque(mesh)) continue;
        mesh.indirect_irradiance.resize(mesh.positions.size());
        for (std::size_t i = 0; i < mesh.positions.size(); ++i) mesh.indirect_irradiance[i] = glm::vec3(indirect[first_point[m] + i]);
        report.triangles += mesh.indices.size() / 3;
    }
    for (const Mesh& mesh : out.meshes)
        if (!opaque(mesh)) report.triangles += mesh.indices.size() / 3;
    report.vertices = n_points;
    report.rays = rays;
    report.bounces = bounces;
    report.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
    if (report_out) *report_out = report;
    progress(1.0);
    return out;
}

}  // namespace ibl
