#include "mesh_refinement.hpp"

#include <array>
#include <bit>
#include <cstdint>
#include <unordered_map>
#include <unordered_set>

#include <glm/geometric.hpp>

namespace ibl::detail {
namespace {

using Triangle = std::array<std::uint32_t, 3>;

std::uint64_t pair_key(std::uint32_t a, std::uint32_t b) {
    return (std::uint64_t(std::min(a, b)) << 32) | std::max(a, b);
}

/// One id per distinct position: an edge is named by its corners' positions, not their indices.
class PositionIds {
public:
    std::uint32_t operator()(const glm::vec3& p) {
        const Key key{std::bit_cast<std::uint32_t>(p.x), std::bit_cast<std::uint32_t>(p.y), std::bit_cast<std::uint32_t>(p.z)};
        return ids_.try_emplace(key, std::uint32_t(ids_.size())).first->second;
    }

private:
    using Key = std::array<std::uint32_t, 3>;
    struct Hash {
        std::size_t operator()(const Key& k) const noexcept {
            return std::hash<std::uint64_t>()((std::uint64_t(k[0]) << 32 | k[1]) ^ (std::uint64_t(k[2]) * 0x9E3779B97F4A7C15ull));
        }
    };
    std::unordered_map<Key, std::uint32_t, Hash> ids_;
};

class Refiner {
public:
    explicit Refiner(const Mesh& mesh) : out_(mesh) {
        out_.indices.clear();
        for (std::size_t t = 0; t + 2 < mesh.indices.size(); t += 3)
            triangles_.push_back({mesh.indices[t], mesh.indices[t + 1], mesh.indices[t + 2]});
        for (const glm::vec3& p : out_.positions) position_id_.push_back(positions_(p));
    }

    /// Corner k of the longest edge (k, k+1): ties go to the lower k, so both ends agree.
    int longest(const Triangle& t) const {
        int best = 0;
        float length = -1.0f;
        for (int k = 0; k < 3; ++k) {
            const float l = edge_length(t, k);
            if (l > length) length = l, best = k;
        }
        return best;
    }
    float edge_length(const Triangle& t, int k) const {
        return glm::distance(out_.positions[t[k]], out_.positions[t[(k + 1) % 3]]);
    }
    std::uint64_t edge(const Triangle& t, int k) const {
        return pair_key(position_id_[t[k]], position_id_[t[(k + 1) % 3]]);
    }

    /// One round; false when no edge was longer than max_edge.
    bool round(double max_edge) {
        std::unordered_set<std::uint64_t> marked;
        for (const Triangle& t : triangles_) {
            const int k = longest(t);
            if (edge_length(t, k) > max_edge) marked.insert(edge(t, k));
        }
        if (marked.empty()) return false;
        for (bool changed = true; changed;) {
            changed = false;
            for (const Triangle& t : triangles_) {
                const std::uint64_t l = edge(t, longest(t));
                if (marked.count(l)) continue;
                if (marked.count(edge(t, 1)) || marked.count(edge(t, 2)) || marked.count(edge(t, 0))) changed |= marked.insert(l).second;
            }
        }
        std::vector<Triangle> next;
        next.reserve(triangles_.size() * 2);
        for (const Triangle& t : triangles_) {
            const int k = longest(t);
            if (!marked.count(edge(t, k))) {
                next.push_back(t);
                continue;
            }
            // (a, b) the longest edge, c opposite: the halves (m, c, a) and (m, b, c), each split
            // again at its old edge, (c, a) or (b, c), when that is marked.
            const std::uint32_t a = t[k], b = t[(k + 1) % 3], c = t[(k + 2) % 3];
            const std::uint32_t m = midpoint(a, b);
            const auto half = [&](std::uint32_t u, std::uint32_t v) {
                if (!marked.count(pair_key(position_id_[u], position_id_[v]))) {
                    next.push_back({m, u, v});
                    return;
                }
                const std::uint32_t q = midpoint(u, v);
                next.push_back({m, u, q});
                next.push_back({m, q, v});
            };
            half(c, a);
            half(b, c);
        }
        triangles_ = std::move(next);
        return true;
    }

    std::size_t triangles() const noexcept { return triangles_.size(); }

    Mesh finish() {
        out_.indices.reserve(triangles_.size() * 3);
        for (const Triangle& t : triangles_) out_.indices.insert(out_.indices.end(), t.begin(), t.end());
        return std::move(out_);
    }

private:
    /// The vertex halfway along (a, b), made once for the pair: the mean of their attributes.
    std::uint32_t midpoint(std::uint32_t a, std::uint32_t b) {
        const auto [it, made] = midpoints_.try_emplace(pair_key(a, b), std::uint32_t(out_.positions.size()));
        if (!made) return it->second;
        // a + b, not in the pair's order: both triangles of an edge get bit-identical positions.
        out_.positions.push_back((out_.positions[a] + out_.positions[b]) * 0.5f);
        position_id_.push_back(positions_(out_.positions.back()));
        const auto unit = [](const glm::vec3& v, const glm::vec3& fallback) {
            const float l = glm::length(v);
            return l > 0.0f ? v / l : fallback;
        };
        if (!out_.normals.empty()) out_.normals.push_back(unit(out_.normals[a] + out_.normals[b], out_.normals[a]));
        if (!out_.uvs.empty()) out_.uvs.push_back((out_.uvs[a] + out_.uvs[b]) * 0.5f);
        if (!out_.tangents.empty()) {
            const glm::vec4 ta = out_.tangents[a], tb = out_.tangents[b];
            out_.tangents.push_back(glm::vec4(unit(glm::vec3(ta) + glm::vec3(tb), glm::vec3(ta)), ta.w));
        }
        if (!out_.colors.empty()) out_.colors.push_back((out_.colors[a] + out_.colors[b]) * 0.5f);
        if (!out_.indirect_irradiance.empty())
            out_.indirect_irradiance.push_back((out_.indirect_irradiance[a] + out_.indirect_irradiance[b]) * 0.5f);
        return it->second;
    }

    Mesh out_;
    std::vector<Triangle> triangles_;
    PositionIds positions_;
    std::vector<std::uint32_t> position_id_;
    std::unordered_map<std::uint64_t, std::uint32_t> midpoints_;
};

}  // namespace

RefinedMesh refine_mesh(const Mesh& mesh, double max_edge, std::size_t max_triangles) {
    Refiner refiner(mesh);
    RefinedMesh out;
    for (;;) {
        // A round at most quadruples the triangles; stop before one could pass the limit.
        if (refiner.triangles() * 4 > max_triangles) {
            Refiner probe = refiner;
            if (!probe.round(max_edge)) break;
            if (probe.triangles() > max_triangles) {
                out.complete = false;
                break;
            }
            refiner = std::move(probe);
            continue;
        }
        if (!refiner.round(max_edge)) break;
    }
    out.mesh = refiner.finish();
    return out;
}

}  // namespace ibl::detail
