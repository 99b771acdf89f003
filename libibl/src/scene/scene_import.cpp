// load_scene through Assimp: the file's node hierarchy resolved to world space (+Y up), its
// materials mapped to Blinn-Phong, its textures decoded by kind, its cameras placed in the world.
#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <fstream>
#include <functional>
#include <map>
#include <memory>
#include <numbers>
#include <system_error>
#include <type_traits>
#include <unordered_map>
#include <unordered_set>
#include <utility>
#include <vector>

#include <assimp/Importer.hpp>
#include <assimp/config.h>
#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <glm/geometric.hpp>
#include <glm/gtc/matrix_inverse.hpp>
#include <glm/gtc/matrix_transform.hpp>
#include <glm/matrix.hpp>

#include "core/child_trial.hpp"
#include "ibl/color.hpp"
#include "ibl/error.hpp"
#include "ibl/log.hpp"
#include "ibl/scene.hpp"
#include "ply_header.hpp"
#include "texture_loading.hpp"
#ifdef IBL_HAVE_VTK
#include "vrml_import.hpp"
#endif
#include "three_ds_cameras.hpp"

namespace ibl {

namespace {

namespace fs = std::filesystem;

std::string lower(std::string s) {
    std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return char(std::tolower(c)); });
    return s;
}

// aiMatrix4x4 is row-major (a1..a4 is the first row); glm is column-major.
glm::dmat4 to_glm(const aiMatrix4x4& m) {
    return glm::dmat4(m.a1, m.b1, m.c1, m.d1, m.a2, m.b2, m.c2, m.d2,
                      m.a3, m.b3, m.c3, m.d3, m.a4, m.b4, m.c4, m.d4);
}

// The rotation that takes the axis `up` to +Y, right-handed.
glm::dmat4 up_to_y(char up) {
    switch (up) {
    case 'x':  // A quarter turn about +Z: (x, y, z) -> (-y, x, z).
        return glm::dmat4(0, 1, 0, 0, -1, 0, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1);
    case 'z':  // A quarter turn back about +X: (x, y, z) -> (x, z, -y).
        return glm::dmat4(1, 0, 0, 0, 0, 0, -1, 0, 0, 1, 0, 0, 0, 0, 0, 1);
    default:
        return glm::dmat4(1.0);
    }
}

// The up axis of the format, and whether Assimp already turned it to +Y. Its 3DS loader rotates
// the root node by (x, y, z) -> (x, z, -y): Sibenik's native z range -46.9..717.3 arrives as y.
struct FormatUp {
    char up = 'y';
    bool converted_by_assimp = false;
};

FormatUp format_up(const std::string& extension) {
    if (extension == ".3ds") return {'z', true};
    return {};
}

// Everything applied on top of the file's root: the up-axis change and the unit scale.
glm::dmat4 world_correction(const std::string& extension, const SceneLoadOptions& options,
                            const std::string& label) {
    const FormatUp format = format_up(extension);
    char up = format.up;
    if (options.up_axis) {
        up = char(std::tolower(static_cast<unsigned char>(*options.up_axis)));
        if (up != 'x' && up != 'y' && up != 'z')
            throw Error(label + ": up axis must be 'x', 'y' or 'z', not '" + std::string(1, *options.up_axis) + "'");
    }
    if (!(options.scale >= 0.0) || !std::isfinite(options.scale))
        throw Error(label + ": scale must be positive (or 0 to keep the file's units)");
    // Undo what Assimp did, then turn the axis the caller names to +Y.
    const glm::dmat4 already = format.converted_by_assimp ? up_to_y(format.up) : glm::dmat4(1.0);
    const glm::dmat4 rotation = up_to_y(up) * glm::transpose(already);
    const double scale = options.scale > 0.0 ? options.scale : 1.0;
    return glm::dmat4(glm::dmat3(scale)) * rotation;
}

glm::vec3 colour(const aiMaterial& m, const char* key, unsigned type, unsigned index, glm::vec3 fallback) {
    aiColor3D c;
    return m.Get(key, type, index, c) == AI_SUCCESS ? glm::vec3(c.r, c.g, c.b) : fallback;
}

float number(const aiMaterial& m, const char* key, unsigned type, unsigned index, float fallback) {
    float v = 0.0f;
    return m.Get(key, type, index, v) == AI_SUCCESS ? v : fallback;
}

// aiUVTransform as Assimp's own TransformUVCoords step applies it: translate, then rotate and
// scale about the texture's centre (0.5, 0.5). glm is column-major: columns are images of x, y, 1.
glm::mat3 uv_matrix(const aiUVTransform& t) {
    const float c = std::cos(t.mRotation), s = std::sin(t.mRotation);
    const glm::mat3 to_centre(1, 0, 0, 0, 1, 0, -0.5f, -0.5f, 1);
    const glm::mat3 from_centre(1, 0, 0, 0, 1, 0, 0.5f, 0.5f, 1);
    const glm::mat3 scale(t.mScaling.x, 0, 0, 0, t.mScaling.y, 0, 0, 0, 1);
    const glm::mat3 rotate(c, s, 0, -s, c, 0, 0, 0, 1);
    const glm::mat3 translate(1, 0, 0, 0, 1, 0, t.mTranslation.x, t.mTranslation.y, 1);
    return from_centre * scale * rotate * to_centre * translate;
}

// Roughness (glTF, perceptual) to a Blinn-Phong exponent through the Beckmann relation
// n = 2 / alpha^2 - 2 with alpha = roughness^2; a mirror-smooth surface is capped.
float shininess_from_roughness(float roughness) {
    const float alpha = std::max(roughness * roughness, 1e-3f);
    return std::clamp(2.0f / (alpha * alpha) - 2.0f, 1.0f, 10000.0f);
}

// Assimp reads an OBJ's material libraries (`mtllib`, the rest of the line one file name, beside
// the OBJ) and says nothing of one that is missing: every material it names then takes Assimp's
// default grey, and the author's colours are silently lost.
void warn_missing_material_libraries(const fs::path& path, const std::string& label) {
    std::ifstream in(path);
    std::string line;
    while (std::getline(in, line)) {
        const std::size_t start = line.find_first_not_of(" \t");
        if (start == std::string::npos || line.compare(start, 6, "mtllib") != 0 || line.size() <= start + 6 ||
            (line[start + 6] != ' ' && line[start + 6] != '\t'))
            continue;
        std::string name = line.substr(start + 7);
        name.erase(0, std::min(name.find_first_not_of(" \t"), name.size()));
        while (!name.empty() && std::isspace(static_cast<unsigned char>(name.back()))) name.pop_back();
        if (name.empty()) continue;
        const fs::path library = path.parent_path() / name;
        std::error_code ec;
        if (!fs::is_regular_file(library, ec))
            warn(label + ": its material library '" + name + "' is not there (looked for " + library.string() +
                 "): the materials it would define are grey 0.6 diffuse");
    }
}

class Importer {
public:
    Importer(const fs::path& path, const aiScene& scene, const glm::dmat4& correction)
        : path_(path), folder_(path.parent_path()), label_(path.string()), ai_(scene),
          extension_(lower(path.extension().string())), correction_(correction) {}

    Scene run() {
        scene_.name = path_.stem().string();
        for (unsigned i = 0; i < ai_.mNumMaterials; ++i) scene_.materials.push_back(material(*ai_.mMaterials[i]));
        if (scene_.materials.empty()) scene_.materials.emplace_back();
        add_node(*ai_.mRootNode, -1);
        if (extension_ == ".3ds")
            for (const detail::ThreeDsCamera& camera : detail::read_3ds_cameras(path_)) add_camera(camera);
        else
            for (unsigned i = 0; i < ai_.mNumCameras; ++i) add_camera(*ai_.mCameras[i]);
        return std::move(scene_);
    }

    std::size_t zero_area_triangles() const noexcept { return zero_area_; }

private:
    Material material(const aiMaterial& m) {
        Material out;
        aiString name;
        if (m.Get(AI_MATKEY_NAME, name) == AI_SUCCESS) out.name = name.C_Str();
        out.diffuse = colour(m, AI_MATKEY_COLOR_DIFFUSE, out.diffuse);
        out.specular = colour(m, AI_MATKEY_COLOR_SPECULAR, out.specular) *
                       number(m, AI_MATKEY_SHININESS_STRENGTH, 1.0f);
        const float shininess = number(m, AI_MATKEY_SHININESS, 0.0f);
        // 0 means "not given" in 3DS and OBJ; an exponent of 0 would light the whole hemisphere.
        if (shininess > 0.0f) out.shininess = shininess;
        out.opacity = std::clamp(number(m, AI_MATKEY_OPACITY, 1.0f), 0.0f, 1.0f);
        out.emission = colour(m, AI_MATKEY_COLOR_EMISSIVE, out.emission);
        out.bump_scale = number(m, AI_MATKEY_BUMPSCALING, out.bump_scale);

        float metallic = 0.0f;
        const bool pbr = m.Get(AI_MATKEY_METALLIC_FACTOR, metallic) == AI_SUCCESS;
        if (pbr) {
            // glTF metallic-roughness to Blinn-Phong (docs/scene-import.md).
            aiColor4D base(1, 1, 1, 1);
            m.Get(AI_MATKEY_BASE_COLOR, base);
            const glm::vec3 base_colour(base.r, base.g, base.b);
            out.diffuse = base_colour * (1.0f - metallic);
            out.specular = glm::mix(glm::vec3(0.04f), base_colour, metallic);
            out.shininess = shininess_from_roughness(number(m, AI_MATKEY_ROUGHNESS_FACTOR, 1.0f));
            out.opacity = std::clamp(base.a, 0.0f, 1.0f);
        }

        const aiTextureType diffuse_type =
            pbr && m.GetTextureCount(aiTextureType_BASE_COLOR) > 0 ? aiTextureType_BASE_COLOR : aiTextureType_DIFFUSE;
        out.diffuse_texture = texture(m, diffuse_type, TextureKind::Color, out.name);
        out.specular_texture = texture(m, aiTextureType_SPECULAR, TextureKind::Color, out.name);
        out.bump_texture = texture(m, aiTextureType_HEIGHT, TextureKind::Height, out.name);
        if (out.bump_texture >= 0) {
            // A file's height map has no physical relief: take its full range as one texel of
            // height, so a black-to-white step tilts the normal by 45° (times the file's bump
            // amount) at any texture resolution. Read as height per texture unit, a 512-texel map
            // would otherwise tilt every normal nearly flat (Sibenik's stone looked like foil).
            const Image& height = scene_.textures[std::size_t(out.bump_texture)].image;
            out.bump_scale /= float(std::max(height.width(), height.height()));
        }
        out.normal_texture = texture(m, aiTextureType_NORMALS, TextureKind::Normal, out.name);
        // 3DS blends its map over the colour by the map's amount (replacing it at 100%); the
        // renderer multiplies, so the colour becomes what makes the product the file's intent.
        if (out.diffuse_texture >= 0 && extension_ == ".3ds")
            out.diffuse = glm::mix(out.diffuse, glm::vec3(1.0f), number(m, AI_MATKEY_TEXBLEND_DIFFUSE(0), 1.0f));

        // One transform a material: the diffuse map's, else the first map's that has one.
        for (aiTextureType type : {diffuse_type, aiTextureType_HEIGHT, aiTextureType_NORMALS, aiTextureType_SPECULAR}) {
            aiUVTransform t;
            if (m.GetTextureCount(type) > 0 && m.Get(AI_MATKEY_UVTRANSFORM(type, 0), t) == AI_SUCCESS) {
                out.uv_transform = uv_matrix(t);
                break;
            }
        }
        return out;
    }

    // The index in Scene::textures of the material's first texture of `type`, decoded as `kind`;
    // -1 when it has none or the file is missing (which warns: the material's colour stands in).
    int texture(const aiMaterial& m, aiTextureType type, TextureKind kind, const std::string& material_name) {
        aiString name;
        if (m.GetTextureCount(type) == 0 || m.GetTexture(type, 0, &name) != AI_SUCCESS || name.length == 0)
            return -1;
        const std::string written = name.C_Str();
        const auto key = std::make_pair(written, kind);
        if (auto it = textures_.find(key); it != textures_.end()) return it->second;

        Texture texture;
        texture.kind = kind;
        if (const aiTexture* embedded = ai_.GetEmbeddedTexture(name.C_Str())) {
            texture.image = embedded_image(*embedded, kind, written);
        } else {
            const auto file = detail::find_texture_file(folder_, written);
            if (!file) {
                warn(label_ + ": material '" + material_name + "': texture '" + written + "' not found (looked for " +
                     (folder_ / written).string() + ", also ignoring case); using the material's colour");
                return textures_[key] = -1;
            }
            texture.path = *file;
            try {
                texture.image = detail::decode_texture_file(*file, kind);
            } catch (const Error& e) {
                throw Error(label_ + ": material '" + material_name + "': " + e.what());
            }
        }
        scene_.textures.push_back(std::move(texture));
        return textures_[key] = int(scene_.textures.size()) - 1;
    }

    Image embedded_image(const aiTexture& t, TextureKind kind, const std::string& written) {
        const std::string label = label_ + ": embedded texture " + written;
        if (t.mHeight == 0)  // Compressed: mWidth bytes of a png/jpg file.
            return detail::decode_texture_memory(t.pcData, t.mWidth, t.achFormatHint, kind, label);
        // Raw 8-bit texels, encoded as an image file's would be.
        std::vector<float> rgba(std::size_t(t.mWidth) * t.mHeight * 4);
        for (std::size_t i = 0; i < std::size_t(t.mWidth) * t.mHeight; ++i) {
            const aiTexel& texel = t.pcData[i];
            rgba[i * 4 + 0] = texel.r / 255.0f, rgba[i * 4 + 1] = texel.g / 255.0f;
            rgba[i * 4 + 2] = texel.b / 255.0f, rgba[i * 4 + 3] = texel.a / 255.0f;
        }
        return detail::texture_from_pixels(rgba.data(), int(t.mWidth), int(t.mHeight), 4, true, kind);
    }

    void add_node(const aiNode& node, int parent) {
        const int index = int(scene_.nodes.size());
        node_index_[&node] = index;
        SceneNode out;
        out.name = node.mName.C_Str();
        out.parent = parent;
        out.local = to_glm(node.mTransformation);
        if (parent < 0) out.local = correction_ * out.local;
        out.world = parent < 0 ? out.local : scene_.nodes[std::size_t(parent)].world * out.local;
        scene_.nodes.push_back(out);
        for (unsigned i = 0; i < node.mNumMeshes; ++i) {
            Mesh mesh = world_mesh(*ai_.mMeshes[node.mMeshes[i]], scene_.nodes[std::size_t(index)].world);
            if (mesh.indices.empty()) continue;
            mesh.node = index;
            scene_.nodes[std::size_t(index)].meshes.push_back(int(scene_.meshes.size()));
            scene_.meshes.push_back(std::move(mesh));
        }
        for (unsigned i = 0; i < node.mNumChildren; ++i) add_node(*node.mChildren[i], index);
    }

    Mesh world_mesh(const aiMesh& in, const glm::dmat4& world) {
        Mesh out;
        out.name = in.mName.C_Str();
        out.material = std::min(int(in.mMaterialIndex), int(scene_.materials.size()) - 1);
        const glm::dmat3 linear(world);
        const glm::dmat3 normal_matrix = glm::inverseTranspose(linear);
        const unsigned n = in.mNumVertices;
        out.positions.reserve(n);
        for (unsigned i = 0; i < n; ++i) {
            const aiVector3D& p = in.mVertices[i];
            out.positions.emplace_back(world * glm::dvec4(p.x, p.y, p.z, 1.0));
        }
        if (in.mNormals) {
            out.normals.reserve(n);
            for (unsigned i = 0; i < n; ++i) {
                const aiVector3D& v = in.mNormals[i];
                const glm::dvec3 w = normal_matrix * glm::dvec3(v.x, v.y, v.z);
                const double length = glm::length(w);
                out.normals.emplace_back(length > 0.0 ? w / length : glm::dvec3(0.0, 1.0, 0.0));
            }
        }
        if (in.mTextureCoords[0]) {
            out.uvs.reserve(n);
            for (unsigned i = 0; i < n; ++i) out.uvs.emplace_back(in.mTextureCoords[0][i].x, in.mTextureCoords[0][i].y);
        }
        if (in.mColors[0]) {
            // glTF's COLOR_0 is linear; the other formats' vertex colours are display values.
            const bool linear = extension_ == ".gltf" || extension_ == ".glb";
            out.colors.reserve(n);
            for (unsigned i = 0; i < n; ++i) {
                const aiColor4D& c = in.mColors[0][i];
                const auto channel = [&](float v) { return linear ? v : float(srgb_to_linear(std::clamp(v, 0.0f, 1.0f))); };
                out.colors.emplace_back(channel(c.r), channel(c.g), channel(c.b));
            }
        }
        if (in.mTangents && in.mBitangents && in.mNormals) {
            out.tangents.reserve(n);
            for (unsigned i = 0; i < n; ++i) {
                const aiVector3D &t = in.mTangents[i], &b = in.mBitangents[i];
                const glm::dvec3 tw = linear * glm::dvec3(t.x, t.y, t.z), bw = linear * glm::dvec3(b.x, b.y, b.z);
                const double length = glm::length(tw);
                const glm::dvec3 tangent = length > 0.0 ? tw / length : glm::dvec3(1.0, 0.0, 0.0);
                // The handedness after the transform, so mirrored nodes keep their bump direction.
                const double w = glm::dot(glm::cross(glm::dvec3(out.normals[i]), tangent), bw) < 0.0 ? -1.0 : 1.0;
                out.tangents.emplace_back(glm::vec3(tangent), float(w));
            }
        }
        // A mirroring transform turns the winding; swap two corners so front faces stay counter-clockwise.
        const bool mirrored = glm::determinant(linear) < 0.0;
        out.indices.reserve(std::size_t(in.mNumFaces) * 3);
        for (unsigned f = 0; f < in.mNumFaces; ++f) {
            const aiFace& face = in.mFaces[f];
            if (face.mNumIndices != 3) continue;
            const unsigned a = face.mIndices[0], b = face.mIndices[mirrored ? 2 : 1], c = face.mIndices[mirrored ? 1 : 2];
            // Assimp only drops faces with repeated corners; collinear ones would give NaN tangents.
            const glm::vec3 cross = glm::cross(out.positions[b] - out.positions[a], out.positions[c] - out.positions[a]);
            if (cross == glm::vec3(0.0f)) {
                ++zero_area_;
                continue;
            }
            out.indices.insert(out.indices.end(), {a, b, c});
        }
        return out;
    }

    void add_camera(const aiCamera& in) {
        if (in.mOrthographicWidth > 0.0f) {
            warn(label_ + ": camera '" + in.mName.C_Str() + "' is orthographic, which ibl::Camera cannot hold; skipped");
            return;
        }
        const aiNode* node = ai_.mRootNode->FindNode(in.mName);
        const auto it = node ? node_index_.find(node) : node_index_.end();
        const glm::dmat4 world = it != node_index_.end() ? scene_.nodes[std::size_t(it->second)].world : correction_;
        const glm::dmat3 linear(world);
        const glm::dvec3 position(world * glm::dvec4(in.mPosition.x, in.mPosition.y, in.mPosition.z, 1.0));
        const glm::dvec3 look = linear * glm::dvec3(in.mLookAt.x, in.mLookAt.y, in.mLookAt.z);
        add_camera(in.mName.C_Str(), position, position + look, linear * glm::dvec3(in.mUp.x, in.mUp.y, in.mUp.z),
                   double(in.mHorizontalFOV) * 180.0 / std::numbers::pi, double(in.mAspect));
    }

    // A 3DS camera from the file's chunk: native +Z up, turned to the world like the geometry.
    void add_camera(const detail::ThreeDsCamera& in) {
        const glm::dmat4 native_to_world = correction_ * up_to_y('z');
        const glm::dvec3 position(native_to_world * glm::dvec4(in.position, 1.0));
        const glm::dvec3 target(native_to_world * glm::dvec4(in.target, 1.0));
        // Bank rolls the native up (+Z) about the view direction, counter-clockwise.
        const glm::dvec3 view = in.target - in.position;
        glm::dvec3 up(0.0, 0.0, 1.0);
        if (glm::length(view) > 0.0)
            up = glm::dmat3(glm::rotate(glm::dmat4(1.0), in.bank_degrees * std::numbers::pi / 180.0, glm::normalize(view))) * up;
        const double fov = in.lens_mm > 0.0 ? 2400.0 / in.lens_mm : 45.0;
        add_camera(in.name, position, target, glm::dmat3(native_to_world) * up, fov, 0.0);
    }

    void add_camera(const std::string& name, const glm::dvec3& position, const glm::dvec3& target, const glm::dvec3& up,
                    double horizontal_fov_degrees, double aspect) {
        const glm::dvec3 look = target - position;
        if (glm::length(glm::cross(look, up)) <= 1e-9 * glm::length(look) * glm::length(up) || glm::length(look) == 0.0) {
            warn(label_ + ": camera '" + name + "' has no view direction (its target is its position) or its up is "
                 "along it; skipped");
            return;
        }
        Camera camera;
        camera.name = name;
        camera.position = position;
        camera.target = target;
        camera.up = glm::normalize(up);
        // Without an aspect ratio (3DS has none) take 4:3, the classic 640x480 render size.
        const double half = std::clamp(horizontal_fov_degrees, 0.1, 179.0) * std::numbers::pi / 360.0;
        const double width_over_height = aspect > 0.0 ? aspect : 4.0 / 3.0;
        camera.vertical_fov_degrees = 2.0 * std::atan(std::tan(half) / width_over_height) * 180.0 / std::numbers::pi;
        scene_.cameras.push_back(camera);
    }

    fs::path path_;
    fs::path folder_;
    std::string label_;
    const aiScene& ai_;
    std::string extension_;
    glm::dmat4 correction_;
    Scene scene_;
    std::map<std::pair<std::string, TextureKind>, int> textures_;
    std::unordered_map<const aiNode*, int> node_index_;
    std::size_t zero_area_ = 0;
};

// Faces of each primitive type: lines and points are dropped, triangles whose corners repeat too.
struct FaceCounts {
    std::size_t triangles = 0;
    std::size_t points_and_lines = 0;
};

FaceCounts count_faces(const aiScene& scene) {
    FaceCounts counts;
    for (unsigned m = 0; m < scene.mNumMeshes; ++m)
        for (unsigned f = 0; f < scene.mMeshes[m]->mNumFaces; ++f)
            (scene.mMeshes[m]->mFaces[f].mNumIndices >= 3 ? counts.triangles : counts.points_and_lines) += 1;
    return counts;
}

/// Drops the faces that repeat another's three corners in the same turn (a model of 10⁶ copies of
/// one triangle), and the vertices only they used, before Assimp joins vertices and smooths
/// normals: their searches for the vertices at a position take time quadratic in how many share
/// it. Two faces on the same corners in opposite turns are both kept (a sheet's two sides).
/// Meshes with bones or morph targets, which index their vertices, keep everything. Returns the
/// faces dropped.
std::size_t drop_duplicate_faces(aiMesh& mesh) {
    if (mesh.HasBones() || mesh.mNumAnimMeshes > 0) return 0;
    using Key = std::array<float, 9>;  // the corners' positions, the least corner first
    struct KeyHash {
        std::size_t operator()(const Key& key) const noexcept {
            std::size_t h = 0;
            for (float v : key) h = h * 1000003u ^ std::hash<float>{}(v);
            return h;
        }
    };
    std::unordered_set<Key, KeyHash> seen;
    std::vector<unsigned> kept;
    kept.reserve(mesh.mNumFaces);
    for (unsigned f = 0; f < mesh.mNumFaces; ++f) {
        const aiFace& face = mesh.mFaces[f];
        if (face.mNumIndices != 3) {
            kept.push_back(f);
            continue;
        }
        std::array<std::array<float, 3>, 3> corners;
        for (int k = 0; k < 3; ++k) {
            const aiVector3D& p = mesh.mVertices[face.mIndices[k]];
            corners[std::size_t(k)] = {p.x, p.y, p.z};
        }
        std::rotate(corners.begin(), std::min_element(corners.begin(), corners.end()), corners.end());
        Key key;
        for (std::size_t k = 0; k < 9; ++k) key[k] = corners[k / 3][k % 3];
        if (seen.insert(key).second) kept.push_back(f);
    }
    const std::size_t dropped = mesh.mNumFaces - kept.size();
    if (dropped == 0) return 0;
    std::vector<int> remap(mesh.mNumVertices, -1);
    unsigned vertices = 0;
    auto* faces = new aiFace[kept.size()];
    for (std::size_t i = 0; i < kept.size(); ++i) {
        faces[i] = mesh.mFaces[kept[i]];
        for (unsigned k = 0; k < faces[i].mNumIndices; ++k) {
            int& to = remap[faces[i].mIndices[k]];
            if (to < 0) to = int(vertices++);
            faces[i].mIndices[k] = unsigned(to);
        }
    }
    delete[] mesh.mFaces;
    mesh.mFaces = faces;
    mesh.mNumFaces = unsigned(kept.size());
    const auto compact = [&](auto*& values) {
        if (!values) return;
        auto* out = new std::remove_reference_t<decltype(*values)>[vertices];
        for (unsigned v = 0; v < mesh.mNumVertices; ++v)
            if (remap[v] >= 0) out[remap[v]] = values[v];
        delete[] values;
        values = out;
    };
    compact(mesh.mVertices);
    compact(mesh.mNormals);
    compact(mesh.mTangents);
    compact(mesh.mBitangents);
    for (auto*& colours : mesh.mColors) compact(colours);
    for (auto*& uvs : mesh.mTextureCoords) compact(uvs);
    mesh.mNumVertices = vertices;
    return dropped;
}

}  // namespace

Scene load_scene(const fs::path& path, const SceneLoadOptions& options) {
    const std::string label = path.string();
    std::error_code ec;
    if (!fs::exists(path, ec)) throw Error(label + ": no such file");
    if (!fs::is_regular_file(path, ec)) throw Error(label + ": not a regular file");
    const std::string extension = lower(path.extension().string());
    if (!(options.crease_angle_degrees >= 0.0 && options.crease_angle_degrees <= 180.0))
        throw Error(label + ": crease angle must be between 0 and 180 degrees");
    const glm::dmat4 correction = world_correction(extension, options, label);
    if (extension == ".wrl" || extension == ".vrml" || extension == ".wrz") {
#ifdef IBL_HAVE_VTK
        return detail::import_vrml(path, options, correction);
#else
        throw Error(label + ": VRML 2.0 is read through VTK's vtkVRMLImporter, and this build of libibl has no VTK "
                            "(Assimp 5.2 cannot read VRML)");
#endif
    }

    if (extension == ".ply") detail::check_ply_header(path);
    if (extension == ".obj") warn_missing_material_libraries(path, label);

    FaceCounts before, after;
    std::size_t duplicates = 0;
    // Reads the file into `importer`, its faces counted before and after the clean-up.
    const auto read = [&](Assimp::Importer& importer) {
        importer.SetPropertyFloat(AI_CONFIG_PP_GSN_MAX_SMOOTHING_ANGLE, float(options.crease_angle_degrees));
        importer.SetPropertyBool(AI_CONFIG_PP_FD_REMOVE, true);
        // Assimp's area test uses an absolute epsilon, which drops real millimetre-sized faces of
        // models in metres; zero-area faces are dropped exactly while converting instead.
        importer.SetPropertyBool(AI_CONFIG_PP_FD_CHECKAREA, false);
        importer.SetPropertyInteger(AI_CONFIG_PP_SBP_REMOVE, aiPrimitiveType_POINT | aiPrimitiveType_LINE);
        const aiScene* read_scene = importer.ReadFile(path.string(), aiProcess_Triangulate | aiProcess_ValidateDataStructure);
        if (!read_scene)
            throw Error(label + ": cannot import (unreadable, truncated or not a model file): " + importer.GetErrorString());
        before = count_faces(*read_scene);
        // The importer's scene, changed in place as its own post-processing steps change it.
        for (unsigned m = 0; m < read_scene->mNumMeshes; ++m) duplicates += drop_duplicate_faces(*read_scene->mMeshes[m]);
        read_scene = importer.ApplyPostProcessing(aiProcess_FindDegenerates | aiProcess_SortByPType |
                                                  aiProcess_JoinIdenticalVertices | aiProcess_FindInvalidData |
                                                  aiProcess_GenSmoothNormals | aiProcess_CalcTangentSpace |
                                                  aiProcess_GenUVCoords);
        if (!read_scene) throw Error(label + ": cannot import: " + importer.GetErrorString());
        after = count_faces(*read_scene);
        return read_scene;
    };
    // Assimp 5.2 crashes on some malformed files (fuzz_scene: a PLY whose faces name points it
    // lacks, in a post-processing step): it reads the file once where a crash is an error.
    detail::try_in_child(
        [&] {
            Assimp::Importer trial;
            read(trial);
        },
        path, label, "import", "Assimp");
    Assimp::Importer importer;
    const aiScene* scene = nullptr;
    try {
        scene = read(importer);
    } catch (const Error&) {
        throw;
    } catch (const std::exception& e) {
        throw Error(label + ": cannot import: " + e.what());
    }
    if (!scene->mRootNode) throw Error(label + ": cannot import: the file has no node hierarchy");

    Importer converter(path, *scene, correction);
    Scene result = converter.run();
    if (result.triangle_count() == 0)
        throw Error(label + ": the model has no faces" +
                    (before.points_and_lines > 0 ? " (only " + std::to_string(before.points_and_lines) + " points and lines)"
                                                 : std::string()));
    const std::size_t degenerate = before.triangles - duplicates - after.triangles + converter.zero_area_triangles();
    const auto faces = [](std::size_t n, const char* kind) {
        return std::to_string(n) + " " + kind + " face" + (n == 1 ? "" : "s");
    };
    if (degenerate > 0 || duplicates > 0)
        warn(label + ": dropped " +
             (degenerate > 0 ? faces(degenerate, "degenerate") + " (zero area)" + (duplicates > 0 ? " and " : "") : "") +
             (duplicates > 0 ? faces(duplicates, "duplicate") + " (another's corners again)" : ""));
    if (before.points_and_lines > 0)
        warn(label + ": ignored " + std::to_string(before.points_and_lines) + " point and line primitives");
    return result;
}

}  // namespace ibl
