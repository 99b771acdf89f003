#pragma once
#include <glm/mat3x3.hpp>

#include "gl_name.hpp"
#include "ibl/scene.hpp"

namespace ibl::detail {

/// A mesh in GPU buffers, drawn with GL_TRIANGLES. Attribute locations, as the shaders declare
/// them: 0 position, 1 normal, 2 uv, 3 tangent (vec4).
struct GLMesh {
    GLName vertex_array;
    GLName vertices;
    GLName indices;
    GLsizei index_count = 0;
    int material = 0;

    void draw() const;
};

/// Uploads a mesh. Tangents are computed (mesh_tangents.hpp) when the material needs them and the
/// mesh has uvs but none. Throws ibl::Error naming the mesh when its arrays disagree in size or
/// an index is out of range.
GLMesh upload_mesh(const Mesh& mesh, const Material& material);

}  // namespace ibl::detail
