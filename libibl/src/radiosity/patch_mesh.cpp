#include "patch_mesh.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <iomanip>
#include <sstream>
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
    double patches = 0.0;  // n² a triangle, n at least its longest edge over patch_size
    for (const RadiositySurface& surface : surfaces)
        for (std::size_t t = 0; surface.subdivide && t < surface.indices.size() / 3; ++t) {
            const dvec3 a = surface.positions[surface.indices[3 * t]], b = surface.positions[surface.indices[3 * t + 1]],
                        c = surface.positions[surface.indices[3 * t + 2]];
            const double n = std::ceil(std::max({glm::distance(a, b), glm::distance(b, c), glm::distance(c, a)}) / patch_size);
            patches += n * n;
        }
    if (patches > max_patches) {
        std::ostringstream message;
        message << "radiosity: patch_size " << patch_size << " m would make about " << std::setprecision(2) << patches
                << " patches, more than the " << std::setprecision(7) << max_patches
                << " a model may have: give a larger patch_size";
        throw Error(message.str());
    }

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
            const int needed = surface.subdivide ? std::max(1, int(std::ceil(longest / patch_size - 1e-9))) : 1;
            // Shooting patches of (2^levels)² patches: as many levels as rounding n up to a multiple
            // of 2^levels allows while adding at most a quarter along an edge (fewer, larger
            // shooters take fewer steps; more patches cost every step).
            int levels = max_shooter_levels;
            while (levels > 0 && 4 * (((needed + (1 << levels) - 1) >> levels) << levels) > 5 * needed) --levels;
            const int step = 1 << levels;
            const int n = (needed + step - 1) / step * step;
            // Grid corners a + (b - a) i/n + (c - a) j/n for i + j ≤ n, row j holding n - j + 1 of them.
            grid.clear();
            for (int j = 0; j <= n; ++j)
                for (int i = 0; i + j <= n; ++i) {
                    const double u = double(i) / n, v = double(j) / n;
                    grid.push_back(welder.add(a + (b - a) * u + (c - a) * v, normal, std::uint32_t(s)));
                }
            auto at = [&](int i, int j) { return grid[std::size_t(j * (n + 1) - j * (j - 1) / 2 + i)]; };
            const dvec3 emission = surface.triangle_emission.empty() ? surface.emission : surface.triangle_emission[t];
            const double patch_area = 0.5 * twice_area / (double(n) * n);

            // A node is an "up" triangle with corners (i, j), (i + size, j), (i, j + size) of the
            // grid, or a "down" one with corners (i + size, j), (i + size, j + size), (i, j + size).
            // Quartering keeps the winding: an up triangle holds three up quarters at its corners
            // and a down one in the middle, a down triangle the reverse. `index` is allocated by
            // the caller (the four quarters side by side); patches come out in depth-first order,
            // so every subtree's patches are contiguous.
            auto build = [&](auto& self, std::uint32_t index, bool up, int i, int j, int size) -> void {
                const std::uint32_t v[3] = {up ? at(i, j) : at(i + size, j), up ? at(i + size, j) : at(i + size, j + size),
                                            at(i, j + size)};
                PatchTreeNode node;
                for (int k = 0; k < 3; ++k) node.corners[k] = mesh.vertices[v[k]];
                node.normal = normal;
                node.area = patch_area * double(size) * size;
                node.first_patch = std::uint32_t(mesh.patches.size());
                if (size == 1) {
                    RadiosityPatch patch;
                    for (int k = 0; k < 3; ++k) patch.vertices[k] = v[k];
                    patch.centroid = (node.corners[0] + node.corners[1] + node.corners[2]) / 3.0;
                    patch.normal = normal;
                    patch.area = patch_area;
                    patch.albedo = surface.albedo;
                    patch.emission = emission;
                    patch.surface = std::uint32_t(s);
                    patch.triangle = std::uint32_t(t);
                    patch.group = surface.group;
                    mesh.patches.push_back(patch);
                    mesh.patch_shooter.push_back(std::uint32_t(mesh.shooters.size()));
                } else {
                    const int h = size / 2;
                    node.first_child = std::uint32_t(mesh.nodes.size());
                    mesh.nodes.resize(mesh.nodes.size() + 4);
                    const std::uint32_t q = node.first_child;
                    if (up) {
                        self(self, q, true, i, j, h), self(self, q + 1, true, i + h, j, h);
                        self(self, q + 2, true, i, j + h, h), self(self, q + 3, false, i, j, h);
                    } else {
                        self(self, q, false, i + h, j, h), self(self, q + 1, false, i + h, j + h, h);
                        self(self, q + 2, false, i, j + h, h), self(self, q + 3, true, i + h, j + h, h);
                    }
                }
                node.patch_count = std::uint32_t(mesh.patches.size()) - node.first_patch;
                mesh.nodes[index] = node;
            };
            auto root = [&](bool up, int i, int j) {
                const auto index = std::uint32_t(mesh.nodes.size());
                mesh.nodes.emplace_back();
                build(build, index, up, i, j, step);
                mesh.shooters.push_back(index);
            };
            const int roots = n / step;
            for (int j = 0; j < roots; ++j)
                for (int i = 0; i + j < roots; ++i) {
                    root(true, i * step, j * step);
                    if (i + j + 1 < roots) root(false, i * step, j * step);
                }
        }
    }
    if (mesh.patches.empty()) throw Error("radiosity: surfaces: no triangle has a non-zero area");
    return mesh;
}

}  // namespace ibl::detail
