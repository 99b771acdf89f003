#pragma once
// Internal: building triangle meshes in code for the demo scene. Texture coordinates are in
// metres along the surface, so a material's uv_transform (a scale by 1 / the texture's period)
// decides how often its texture repeats, the same on every object.
#include <cstdint>
#include <string>
#include <vector>

#include <glm/mat4x4.hpp>
#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

#include "ibl/scene.hpp"

namespace ibl::demo {

/// One point of a lathe profile: distance from the axis and height (metres).
struct ProfilePoint {
    float radius;
    float height;
};
/// A smooth run of a lathe profile; normals are shared along it, and creased between runs.
using ProfileRun = std::vector<ProfilePoint>;

/// Collects the triangles of one mesh. Every primitive is given in a local frame that the current
/// transform (a rigid motion) takes to the world; texture coordinates come from the local frame,
/// so the four sides of the cloister, built as one side turned about +Y, are textured alike.
class MeshBuilder {
public:
    void set_transform(const glm::mat4& local_to_world) { transform_ = local_to_world; }

    /// A planar quad a, b, c, d in order around it (either way), facing `normal`.
    /// uv = (dot(p, u_axis), dot(p, v_axis)) in local coordinates.
    void quad(const glm::vec3& a, const glm::vec3& b, const glm::vec3& c, const glm::vec3& d,
              const glm::vec3& normal, const glm::vec3& u_axis, const glm::vec3& v_axis);
    /// A box between two corners; `faces` picks which of its six faces to make (hidden faces,
    /// such as one standing on the ground, are left out).
    enum Face : unsigned { NegX = 1, PosX = 2, NegY = 4, PosY = 8, NegZ = 16, PosZ = 32, AllFaces = 63 };
    void box(const glm::vec3& min, const glm::vec3& max, unsigned faces = AllFaces);
    /// A surface of revolution about the local vertical axis through `centre`.
    void lathe(const glm::vec3& centre, const std::vector<ProfileRun>& profile, int segments);
    /// One bay of an arcade wall between local x0 and x1, z0 (front) to z1 (back), from the arch's
    /// springing height up to `top`: both faces pierced by a round arch of `radius` centred in the
    /// bay, and the arch's intrados.
    void arch_bay(float x0, float x1, float z0, float z1, float springing, float top, float radius, int segments);

    std::size_t triangle_count() const noexcept { return indices_.size() / 3; }

    /// The finished mesh, with tangents from the texture coordinates' gradients.
    Mesh finish(std::string name, int material, int node) const;

private:
    std::uint32_t vertex(const glm::vec3& local_position, const glm::vec3& local_normal, const glm::vec2& uv);
    /// Adds a triangle wound counter-clockwise around its vertices' mean normal; drops it when
    /// it has no area.
    void triangle(std::uint32_t a, std::uint32_t b, std::uint32_t c);

    glm::mat4 transform_{1.0f};
    std::vector<glm::vec3> positions_, normals_;
    std::vector<glm::vec2> uvs_;
    std::vector<std::uint32_t> indices_;
};

}  // namespace ibl::demo
