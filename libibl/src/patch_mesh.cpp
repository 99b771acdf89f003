#include "patch_mesh.hpp"

#include <cmath>
#include <cstdint>
#include <string>
#include <unordered_map>

#include <glm/geometric.hpp>

#include "ibl/error.hpp"

namespace ibl::detail {

namespace {

using glm::dvec3;

std::string surface_label(const RadiositySurface& s, std::size_t index) {
    return "radiosity surface " + std::to_string(index) + (s.name.empty() ? "" : " '" + s.name + "'");
}

bool finite(const dvec3& v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }

void check_emission(const dvec3& e, const std::string& what) {
    if (!finite(e) || e.x < 0.0 || e.y < 0.0 || e.z < 0.0)
        throw Error(what + " must be finite and ≥ 0 in every channel (W/m²)");
}

void check_surface(const RadiositySurface& s, std::size_t index) {
    const std::string label = surface_label(s, index);
    for (int c = 0; c < 3; ++c)
        if (!(s.albedo[c] >= 0.0 && s.albedo[c] < 1.0))
            throw Error(label + ": albedo must lie in [0, 1) in every channel, got (" + std::to_string(s.albedo.x) +
                        ", " + std::to_string(s.albedo.y) + ", " + std::to_string(s.albedo.z) + ")");
    check_emission(s.emission, label + ": emission");
    if (s.indices.empty()) throw Error(label + ": indices: no triangles");
    if (s.indices.size() % 3 != 0)
        throw Error(label + ": indices: " + std::to_string(s.indices.size()) + " is not a multiple of three");
    for (std::uint32_t i : s.indices)
        if (i >= s.positions.size())
            throw Error(label + ": indices: " + std::to_string(i) + " is out of range (" +
                        std::to_string(s.positions.size()) + " positions)");
    for (const dvec3& p : s.positions)
        if (!finite(p)) throw Error(label + ": positions: not finite");
    const std::size_t triangles = s.indices.size() / 3;
    if (!s.triangle_emission.empty() && s.triangle_emission.size() != triangles)
        throw Error(label + ": triangle_emission: " + std::to_string(s.triangle_emission.size()) + " values for " +
                    std::to_string(triangles) + " triangles");
    for (const dvec3& e : s.triangle_emission) check_emission(e, label + ": triangle_emission");
}

/// Shares patch corners: one entry per quantised position, holding the vertices made there with
/// their normals. A corner is reused when its surface matches and its normal is within the crease.
class VertexWelder {
public:
    VertexWelder(std::vector<dvec3>& vertices, double cell) : vertices_(vertices), inv_cell_(1.0 / cell) {}

    std::uint32_t add(const dvec3& p, const dvec3& normal, std::uint32_t surface) {
        const Key key{std::llround(p.x * inv_cell_), std::llround(p.y * inv_cell_), std::llround(p.z * inv_cell_)};
        auto& here = cells_[key];
        for (const Entry& e : here)
            if (e.surface == surface && glm::dot(e.normal, normal) > crease_cos) return e.vertex;
        const auto index = std::uint32_t(vertices_.size());
        vertices_.push_back(p);
        here.push_back({normal, surface, index});
        return index;
    }

private:
    static constexpr double crease_cos = 0.8660254037844386;  // cos 30°
    struct Key {
        long long x, y, z;
        bool operator==(const Key&) const = default;
    };
    struct KeyHash {
        std::size_t operator()(const Key& k) const noexcept {
            return std::size_t(k.x * 73856093LL ^ k.y * 19349663LL ^ k.z * 83492791LL);
        }
    };
    struct Entry {
        dvec3 normal;
        std::uint32_t surface, vertex;
    };
    std::vector<dvec3>& vertices_;
    double inv_cell_;
    std::unordered_map<Key, std::vector<Entry>, KeyHash> cells_;
};

}  // namespace

PatchMesh mesh_patches(const std::vector<RadiositySurface>& surfaces, double patch_size) {
    if (!(patch_size > 0.0) || !std::isfinite(patch_size))
        throw Error("radiosity: patch_size must be a positive number of metres, got " + std::to_string(patch_size));
    if (surfaces.empty()) throw Error("radiosity: surfaces: none given");
    for (std::size_t s = 0; s < surfaces.size(); ++s) check_surface(surfaces[s], s);

    PatchMesh mesh;
    // Positions closer than a thousandth of a patch are one corner; the same edge split from its two
    // triangles differs only by rounding.
    VertexWelder welder(mesh.vertices, patch_size * 1e-3);
    std::vector<std::uint32_t> grid;
    for (std::size_t s = 0; s < surfaces.size(); ++s) {
        const RadiositySurface& surface = surfaces[s];
        for (std::size_t t = 0; t < surface.indices.size() / 3; ++t) {
            const dvec3 a = surface.positions[surface.indices[3 * t]];
            const dvec3 b = surface.positions[surface.indices[3 * t + 1]];
            const dvec3 c = surface.positions[surface.indices[3 * t + 2]];
            const dvec3 cross = glm::cross(b - a, c - a);
            const double twice_area = glm::length(cross);
            if (!(twice_area > 0.0)) continue;
            const dvec3 normal = cross / twice_area;
            const double longest = std::max({glm::distance(a, b), glm::distance(b, c), glm::distance(c, a)});
            const int n = surface.subdivide ? std::max(1, int(std::ceil(longest / patch_size - 1e-9))) : 1;
            // Grid corners a + (b - a) i/n + (c - a) j/n for i + j ≤ n, row j holding n - j + 1 of them.
            grid.clear();
            for (int j = 0; j <= n; ++j)
                for (int i = 0; i + j <= n; ++i) {
                    const double u = double(i) / n, v = double(j) / n;
                    grid.push_back(welder.add(a + (b - a) * u + (c - a) * v, normal, std::uint32_t(s)));
                }
            auto at = [&](int i, int j) { return grid[std::size_t(j * (n + 1) - j * (j - 1) / 2 + i)]; };
            const dvec3 emission = surface.triangle_emission.empty() ? surface.emission : surface.triangle_emission[t];
            auto add_patch = [&](std::uint32_t p0, std::uint32_t p1, std::uint32_t p2) {
                RadiosityPatch patch;
                patch.vertices[0] = p0, patch.vertices[1] = p1, patch.vertices[2] = p2;
                const dvec3& q0 = mesh.vertices[p0];
                const dvec3& q1 = mesh.vertices[p1];
                const dvec3& q2 = mesh.vertices[p2];
                patch.centroid = (q0 + q1 + q2) / 3.0;
                patch.normal = normal;
                patch.area = 0.5 * twice_area / (double(n) * n);
                patch.albedo = surface.albedo;
                patch.emission = emission;
                patch.surface = std::uint32_t(s);
                patch.group = surface.group;
                mesh.patches.push_back(patch);
            };
            for (int j = 0; j < n; ++j)
                for (int i = 0; i + j < n; ++i) {
                    add_patch(at(i, j), at(i + 1, j), at(i, j + 1));
                    if (i + j + 1 < n) add_patch(at(i + 1, j), at(i + 1, j + 1), at(i, j + 1));
                }
        }
    }
    if (mesh.patches.empty()) throw Error("radiosity: surfaces: no triangle has a non-zero area");
    return mesh;
}

}  // namespace ibl::detail
