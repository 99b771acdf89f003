#include "demo_geometry.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include <glm/geometric.hpp>
#include <glm/mat3x3.hpp>

#include "scene/mesh_tangents.hpp"

namespace ibl::demo {

namespace {
constexpr float pi = std::numbers::pi_v<float>;
}

std::uint32_t MeshBuilder::vertex(const glm::vec3& local_position, const glm::vec3& local_normal, const glm::vec2& uv) {
    positions_.push_back(glm::vec3(transform_ * glm::vec4(local_position, 1.0f)));
    normals_.push_back(glm::normalize(glm::mat3(transform_) * local_normal));
    uvs_.push_back(uv);
    return std::uint32_t(positions_.size() - 1);
}

void MeshBuilder::triangle(std::uint32_t a, std::uint32_t b, std::uint32_t c) {
    const glm::vec3 face = glm::cross(positions_[b] - positions_[a], positions_[c] - positions_[a]);
    if (glm::length(face) < 1e-10f) return;  // Where a lathe profile meets its axis.
    if (glm::dot(face, normals_[a] + normals_[b] + normals_[c]) < 0.0f) std::swap(b, c);
    indices_.insert(indices_.end(), {a, b, c});
}

void MeshBuilder::quad(const glm::vec3& a, const glm::vec3& b, const glm::vec3& c, const glm::vec3& d,
                       const glm::vec3& normal, const glm::vec3& u_axis, const glm::vec3& v_axis) {
    auto add = [&](const glm::vec3& p) { return vertex(p, normal, {glm::dot(p, u_axis), glm::dot(p, v_axis)}); };
    const std::uint32_t ia = add(a), ib = add(b), ic = add(c), id = add(d);
    triangle(ia, ib, ic);
    triangle(ia, ic, id);
}

void MeshBuilder::box(const glm::vec3& lo, const glm::vec3& hi, unsigned faces) {
    const glm::vec3 X(1, 0, 0), Y(0, 1, 0), Z(0, 0, 1);
    if (faces & NegX) quad({lo.x, lo.y, lo.z}, {lo.x, lo.y, hi.z}, {lo.x, hi.y, hi.z}, {lo.x, hi.y, lo.z}, -X, Z, Y);
    if (faces & PosX) quad({hi.x, lo.y, lo.z}, {hi.x, lo.y, hi.z}, {hi.x, hi.y, hi.z}, {hi.x, hi.y, lo.z}, X, -Z, Y);
    if (faces & NegY) quad({lo.x, lo.y, lo.z}, {hi.x, lo.y, lo.z}, {hi.x, lo.y, hi.z}, {lo.x, lo.y, hi.z}, -Y, X, Z);
    if (faces & PosY) quad({lo.x, hi.y, lo.z}, {hi.x, hi.y, lo.z}, {hi.x, hi.y, hi.z}, {lo.x, hi.y, hi.z}, Y, X, Z);
    if (faces & NegZ) quad({lo.x, lo.y, lo.z}, {hi.x, lo.y, lo.z}, {hi.x, hi.y, lo.z}, {lo.x, hi.y, lo.z}, -Z, -X, Y);
    if (faces & PosZ) quad({lo.x, lo.y, hi.z}, {hi.x, lo.y, hi.z}, {hi.x, hi.y, hi.z}, {lo.x, hi.y, hi.z}, Z, X, Y);
}

void MeshBuilder::lathe(const glm::vec3& centre, const std::vector<ProfileRun>& profile, int segments) {
    for (const ProfileRun& run : profile) {
        const auto n = int(run.size());
        // u runs along the circumference at the run's mean radius, v along the profile: both metres.
        float mean_radius = 0.0f;
        for (const ProfilePoint& p : run) mean_radius += p.radius / float(n);
        mean_radius = std::max(mean_radius, 0.05f);
        std::vector<std::uint32_t> rings;
        float arc = 0.0f;
        for (int i = 0; i < n; ++i) {
            if (i > 0) arc += std::hypot(run[i].radius - run[i - 1].radius, run[i].height - run[i - 1].height);
            // The profile's outward normal, (dh, -dr) of its tangent, central differences inside the run.
            const ProfilePoint& prev = run[std::size_t(std::max(i - 1, 0))];
            const ProfilePoint& next = run[std::size_t(std::min(i + 1, n - 1))];
            const glm::vec2 normal = glm::normalize(glm::vec2(next.height - prev.height, prev.radius - next.radius));
            for (int j = 0; j <= segments; ++j) {
                const float phi = 2.0f * pi * float(j) / float(segments);
                const glm::vec3 radial(std::cos(phi), 0.0f, -std::sin(phi));
                const glm::vec3 position = centre + run[i].radius * radial + glm::vec3(0.0f, run[i].height, 0.0f);
                const std::uint32_t v = vertex(position, normal.x * radial + glm::vec3(0.0f, normal.y, 0.0f),
                                               {phi * mean_radius, arc});
                if (j == 0) rings.push_back(v);
            }
        }
        for (int i = 0; i + 1 < n; ++i)
            for (int j = 0; j < segments; ++j) {
                const std::uint32_t a = rings[std::size_t(i)] + std::uint32_t(j), b = rings[std::size_t(i + 1)] + std::uint32_t(j);
                triangle(a, b, b + 1);
                triangle(a, b + 1, a + 1);
            }
    }
}

void MeshBuilder::arch_bay(float x0, float x1, float z0, float z1, float springing, float top, float radius,
                           int segments) {
    const float centre = 0.5f * (x0 + x1), half_width = 0.5f * (x1 - x0), height = top - springing;
    // The arch's angles, from the right springing (0) over the crown to the left one (π), with the
    // directions of the bay's two upper corners added so the faces' outer edges are exact.
    std::vector<float> angles;
    for (int k = 0; k <= segments; ++k) angles.push_back(pi * float(k) / float(segments));
    const float corner = std::atan2(height, half_width);
    angles.insert(angles.end(), {corner, pi - corner});
    std::sort(angles.begin(), angles.end());

    auto on_arch = [&](float a) { return glm::vec2(centre + radius * std::cos(a), springing + radius * std::sin(a)); };
    auto on_bay_edge = [&](float a) {
        const float c = std::cos(a), s = std::sin(a);
        float t = std::abs(c) > 1e-6f ? half_width / std::abs(c) : height / s;
        if (s > 1e-6f) t = std::min(t, height / s);
        return glm::vec2(centre + t * c, springing + t * s);
    };
    const glm::vec3 X(1, 0, 0), Y(0, 1, 0), Z(0, 0, 1);
    for (std::size_t k = 0; k + 1 < angles.size(); ++k) {
        if (angles[k + 1] - angles[k] < 1e-6f) continue;
        const glm::vec2 i0 = on_arch(angles[k]), i1 = on_arch(angles[k + 1]);
        const glm::vec2 o0 = on_bay_edge(angles[k]), o1 = on_bay_edge(angles[k + 1]);
        for (const float z : {z0, z1})
            quad({i0, z}, {o0, z}, {o1, z}, {i1, z}, z == z0 ? -Z : Z, z == z0 ? -X : X, Y);
        // The intrados: its normals point at the arch's axis; v runs along the arch.
        auto inner = [&](float a, float z) {
            return vertex({on_arch(a), z}, -glm::vec3(std::cos(a), std::sin(a), 0.0f), {z, radius * a});
        };
        const std::uint32_t a = inner(angles[k], z0), b = inner(angles[k], z1);
        const std::uint32_t c = inner(angles[k + 1], z1), d = inner(angles[k + 1], z0);
        triangle(a, b, c);
        triangle(a, c, d);
    }
}

Mesh MeshBuilder::finish(std::string name, int material, int node) const {
    Mesh mesh;
    mesh.name = std::move(name);
    mesh.material = material;
    mesh.node = node;
    mesh.positions = positions_;
    mesh.normals = normals_;
    mesh.uvs = uvs_;
    mesh.indices = indices_;

    // The renderer's tangents (Lengyel 2001), along the raw metre uvs: a demo material's
    // uv_transform is a uniform scale (demo_scene.cpp), which turns no tangent and flips no
    // handedness, so these are the ones the renderer would compute for the material.
    mesh.tangents = detail::compute_tangents(mesh, glm::mat3(1.0f));
    return mesh;
}

}  // namespace ibl::demo
