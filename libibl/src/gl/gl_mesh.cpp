#include "gl_mesh.hpp"

#include <cstddef>
#include <vector>

#include "ibl/error.hpp"
#include "scene/mesh_tangents.hpp"

namespace ibl::detail {
namespace {

struct Vertex {
    glm::vec3 position;
    glm::vec3 normal;
    glm::vec2 uv;
    glm::vec4 tangent;
    glm::vec3 colour;
    glm::vec3 indirect;
};

void check(const Mesh& mesh) {
    const std::size_t n = mesh.positions.size();
    const auto fail = [&](const std::string& what) { throw Error("mesh '" + mesh.name + "': " + what); };
    if (mesh.normals.size() != n) fail(std::to_string(mesh.normals.size()) + " normals for " + std::to_string(n) + " vertices");
    if (!mesh.uvs.empty() && mesh.uvs.size() != n) fail(std::to_string(mesh.uvs.size()) + " uvs for " + std::to_string(n) + " vertices");
    if (!mesh.tangents.empty() && mesh.tangents.size() != n)
        fail(std::to_string(mesh.tangents.size()) + " tangents for " + std::to_string(n) + " vertices");
    if (!mesh.colors.empty() && mesh.colors.size() != n)
        fail(std::to_string(mesh.colors.size()) + " colours for " + std::to_string(n) + " vertices");
    if (!mesh.indirect_irradiance.empty() && mesh.indirect_irradiance.size() != n)
        fail(std::to_string(mesh.indirect_irradiance.size()) + " indirect irradiances for " + std::to_string(n) + " vertices");
    if (mesh.indices.size() % 3 != 0) fail(std::to_string(mesh.indices.size()) + " indices is not a whole number of triangles");
    for (std::uint32_t i : mesh.indices)
        if (i >= n) fail("index " + std::to_string(i) + " is out of range (" + std::to_string(n) + " vertices)");
}

}  // namespace

void GLMesh::draw() const {
    glBindVertexArray(vertex_array.id());
    glDrawElements(GL_TRIANGLES, index_count, GL_UNSIGNED_INT, nullptr);
}

GLMesh upload_mesh(const Mesh& mesh, const Material& material) {
    check(mesh);
    const bool needs_tangents = material.bump_texture >= 0 || material.normal_texture >= 0;
    std::vector<glm::vec4> computed;
    if (needs_tangents && mesh.tangents.empty() && !mesh.uvs.empty())
        computed = compute_tangents(mesh, material.uv_transform);
    const std::vector<glm::vec4>& tangents = mesh.tangents.empty() ? computed : mesh.tangents;

    std::vector<Vertex> vertices(mesh.positions.size());
    for (std::size_t i = 0; i < vertices.size(); ++i)
        vertices[i] = {mesh.positions[i], mesh.normals[i], mesh.uvs.empty() ? glm::vec2(0.0f) : mesh.uvs[i],
                       tangents.empty() ? glm::vec4(1, 0, 0, 1) : tangents[i],
                       mesh.colors.empty() ? glm::vec3(1.0f) : mesh.colors[i],
                       mesh.indirect_irradiance.empty() ? glm::vec3(0.0f) : mesh.indirect_irradiance[i]};

    GLMesh gpu{make_vertex_array(), make_buffer(), make_buffer(), static_cast<GLsizei>(mesh.indices.size()), mesh.material};
    glBindVertexArray(gpu.vertex_array.id());
    glBindBuffer(GL_ARRAY_BUFFER, gpu.vertices.id());
    glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(vertices.size() * sizeof(Vertex)), vertices.data(), GL_STATIC_DRAW);
    glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, gpu.indices.id());
    glBufferData(GL_ELEMENT_ARRAY_BUFFER, static_cast<GLsizeiptr>(mesh.indices.size() * sizeof(std::uint32_t)),
                 mesh.indices.data(), GL_STATIC_DRAW);
    const auto attribute = [](GLuint location, GLint size, std::size_t offset) {
        glEnableVertexAttribArray(location);
        glVertexAttribPointer(location, size, GL_FLOAT, GL_FALSE, sizeof(Vertex), reinterpret_cast<const void*>(offset));
    };
    attribute(0, 3, offsetof(Vertex, position));
    attribute(1, 3, offsetof(Vertex, normal));
    attribute(2, 2, offsetof(Vertex, uv));
    attribute(3, 4, offsetof(Vertex, tangent));
    attribute(4, 3, offsetof(Vertex, colour));
    attribute(5, 3, offsetof(Vertex, indirect));
    glBindVertexArray(0);
    return gpu;
}

}  // namespace ibl::detail
