#pragma once
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <glm/mat3x3.hpp>
#include <glm/mat4x4.hpp>
#include <glm/vec2.hpp>
#include <glm/vec3.hpp>
#include <glm/vec4.hpp>

#include "ibl/bounds.hpp"
#include "ibl/camera.hpp"
#include "ibl/export.hpp"
#include "ibl/image.hpp"

namespace ibl {

/// What a texture's values mean, which decides how it is decoded and sampled.
enum class TextureKind {
    Color,     ///< sRGB-encoded colour in the file, linearised on load (diffuse, specular colour).
    Height,    ///< Bump map: one channel of height, used through its gradient.
    Normal,    ///< Tangent-space normal map, values as stored (0..1 mapped to -1..1).
};

struct IBL_API Texture {
    std::filesystem::path path;  ///< Where it came from (empty for textures made in code).
    TextureKind kind = TextureKind::Color;
    /// Row 0 at the top. Color: linear RGB or RGBA (alpha as stored); Height: one channel, the
    /// file's raw values in [0,1]; Normal: RGB as stored.
    Image image;
};

/// Blinn-Phong material (the first paper's shading model). Colours are linear Rec.709, taken from
/// the file as they are. Where a texture is set, the colour multiplies it (importers set the
/// colour so that the product is what the file means).
struct IBL_API Material {
    std::string name;
    glm::vec3 diffuse{0.8f};
    glm::vec3 specular{0.04f};
    float shininess = 32.0f;     ///< Blinn-Phong exponent.
    float opacity = 1.0f;
    glm::vec3 emission{0.0f};
    int diffuse_texture = -1;    ///< Index into Scene::textures, -1 for none.
    int specular_texture = -1;
    int bump_texture = -1;       ///< TextureKind::Height.
    /// Height per texture unit for the bump map's gradient (height values times this are in uv
    /// units). Made in code, a physical relief over the texture's period; imported, the file's
    /// bump amount over the map's size in texels (docs/scene-import.md).
    float bump_scale = 1.0f;
    int normal_texture = -1;     ///< TextureKind::Normal.
    glm::mat3 uv_transform{1.0f};  ///< Applied to texture coordinates (homogeneous 2D).
};

/// A triangle mesh in world space (its node's transform applied).
struct IBL_API Mesh {
    std::string name;
    std::vector<glm::vec3> positions;
    std::vector<glm::vec3> normals;   ///< One a vertex, unit length.
    /// Empty, or one a vertex. OpenGL/OBJ convention: v = 0 is the BOTTOM row of the texture
    /// image and v = 1 its top row (row 0, since images store row 0 at the top), so the texel
    /// of (u, v) is at column u * width, row (1 - v) * height. glTF's top-down v is flipped on
    /// import to match.
    std::vector<glm::vec2> uvs;
    std::vector<glm::vec4> tangents;  ///< Empty, or one a vertex (xyz tangent, w handedness).
    /// Empty, or one a vertex: linear RGB that multiplies the material's diffuse colour (and its
    /// map) across the triangles — a file's vertex colours, VTK's colours mapped from scalars.
    std::vector<glm::vec3> colors;
    /// Empty, or one a vertex: the irradiance (W/m², linear RGB) that light reflected by the
    /// scene's own surfaces brings to the side the vertex normal faces, which the renderer adds
    /// to its lights' (bake_indirect_light, ibl/indirect_light.hpp, writes it).
    std::vector<glm::vec3> indirect_irradiance;
    std::vector<std::uint32_t> indices;  ///< Three a triangle.
    int material = 0;
    int node = -1;                    ///< Index into Scene::nodes, -1 for none.
};

/// One node of the file's hierarchy, kept so users can pick objects by name.
struct IBL_API SceneNode {
    std::string name;
    int parent = -1;
    glm::dmat4 local{1.0};
    glm::dmat4 world{1.0};
    std::vector<int> meshes;
};

/// A model ready to render: meshes in world space (+Y up, metres), materials, textures, the node
/// hierarchy and any cameras the file had.
struct IBL_API Scene {
    std::vector<Mesh> meshes;
    std::vector<Material> materials;
    std::vector<Texture> textures;
    std::vector<SceneNode> nodes;
    std::vector<Camera> cameras;
    std::string name;

    Bounds bounds() const;  ///< Throws ibl::Error when the scene has no vertices.
    std::size_t triangle_count() const noexcept;
    std::size_t vertex_count() const noexcept;
};

struct SceneLoadOptions {
    /// The file's up axis; empty takes the format's convention (+Z for 3DS, +Y for OBJ/glTF).
    std::optional<char> up_axis;
    /// Multiplies every length (e.g. 0.01 for centimetres); 0 keeps the file's units.
    double scale = 0.0;
    /// Meshes without normals get smooth normals, split where faces meet at more than this angle.
    double crease_angle_degrees = 60.0;
};

/// Imports a model: 3DS, OBJ/MTL, glTF 2.0, PLY, STL through Assimp; VRML 2.0 through VTK when
/// the build has it. Throws ibl::Error naming the file for unreadable or truncated files and
/// models with no faces, and for a texture file that is there but does not decode. A missing
/// texture warns with its path and falls back to the material's colour; degenerate faces are
/// dropped and counted in a warning.
IBL_API Scene load_scene(const std::filesystem::path& path, const SceneLoadOptions& options = {});

/// Saves a scene as Wavefront OBJ with its MTL beside it (`path` ends in .obj; the MTL takes its
/// name): world-space meshes with normals and texture coordinates, Blinn-Phong colours, exponent
/// and opacity, texture files by their absolute paths (a texture made in code, and vertex colours,
/// are left out with a warning). load_scene reads it back as it was. Both files are written whole or not at all.
/// Throws ibl::Error naming the file for another extension, a scene without faces or a folder
/// that is not there or not writable.
IBL_API void save_scene(const Scene& scene, const std::filesystem::path& path);

/// The view a scene is shown from when nobody chose one: its first camera (the one a 3DS file's
/// author saved), else a three-quarter view framing its bounds (Camera::framing).
IBL_API Camera default_camera(const Scene& scene);

}  // namespace ibl
