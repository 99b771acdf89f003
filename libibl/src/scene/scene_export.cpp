// save_scene: a Scene through Assimp's exporter, as Wavefront OBJ with its MTL beside it, so that
// another process (the GLFW viewer a front end starts) reads it back with load_scene.
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <system_error>

#include <unistd.h>

#include <assimp/Exporter.hpp>
#include <assimp/material.h>
#include <assimp/scene.h>

#include "ibl/error.hpp"
#include "ibl/log.hpp"
#include "ibl/scene.hpp"

namespace ibl {

namespace fs = std::filesystem;

namespace {

aiColor3D to_ai(const glm::vec3& c) { return {c.r, c.g, c.b}; }

/// The scene as Assimp holds one: a root node with every mesh, a material each. aiScene's
/// destructor frees what is allocated here with new, as Assimp's importers allocate it.
std::unique_ptr<aiScene> to_assimp(const Scene& scene, const std::string& label) {
    auto out = std::make_unique<aiScene>();
    out->mNumMaterials = unsigned(scene.materials.size());
    out->mMaterials = new aiMaterial*[out->mNumMaterials];
    bool dropped_textures = false;
    for (std::size_t i = 0; i < scene.materials.size(); ++i) {
        const Material& m = scene.materials[i];
        auto* material = new aiMaterial();
        const aiString name(m.name.empty() ? "material " + std::to_string(i) : m.name);
        material->AddProperty(&name, AI_MATKEY_NAME);
        const aiColor3D diffuse = to_ai(m.diffuse), specular = to_ai(m.specular), emission = to_ai(m.emission);
        material->AddProperty(&diffuse, 1, AI_MATKEY_COLOR_DIFFUSE);
        material->AddProperty(&specular, 1, AI_MATKEY_COLOR_SPECULAR);
        material->AddProperty(&emission, 1, AI_MATKEY_COLOR_EMISSIVE);
        material->AddProperty(&m.shininess, 1, AI_MATKEY_SHININESS);
        material->AddProperty(&m.opacity, 1, AI_MATKEY_OPACITY);
        const auto texture = [&](int index, aiTextureType type) {
            if (index < 0) return;
            const fs::path& file = scene.textures[std::size_t(index)].path;
            if (file.empty()) {
                dropped_textures = true;  // made in code: no file to name
                return;
            }
            const aiString path(fs::absolute(file).string());
            material->AddProperty(&path, AI_MATKEY_TEXTURE(type, 0));
        };
        texture(m.diffuse_texture, aiTextureType_DIFFUSE);
        texture(m.specular_texture, aiTextureType_SPECULAR);
        texture(m.bump_texture, aiTextureType_HEIGHT);
        texture(m.normal_texture, aiTextureType_NORMALS);
        out->mMaterials[i] = material;
    }
    if (dropped_textures) warn(label + ": textures made in code have no file and are not saved");

    // OBJ has no standard vertex colours (Assimp reads its readers' extension as display values).
    for (const Mesh& mesh : scene.meshes)
        if (!mesh.colors.empty()) {
            warn(label + ": vertex colours are not saved (OBJ has none); the materials' colours stand");
            break;
        }
    out->mNumMeshes = unsigned(scene.meshes.size());
    out->mMeshes = new aiMesh*[out->mNumMeshes];
    out->mRootNode = new aiNode("scene");
    out->mRootNode->mNumMeshes = out->mNumMeshes;
    out->mRootNode->mMeshes = new unsigned[out->mNumMeshes];
    for (std::size_t i = 0; i < scene.meshes.size(); ++i) {
        const Mesh& mesh = scene.meshes[i];
        auto* m = new aiMesh();
        m->mName = aiString(mesh.name);
        m->mMaterialIndex = unsigned(mesh.material);
        m->mPrimitiveTypes = aiPrimitiveType_TRIANGLE;
        m->mNumVertices = unsigned(mesh.positions.size());
        m->mVertices = new aiVector3D[m->mNumVertices];
        m->mNormals = new aiVector3D[m->mNumVertices];
        if (!mesh.uvs.empty()) {
            m->mTextureCoords[0] = new aiVector3D[m->mNumVertices];
            m->mNumUVComponents[0] = 2;
        }
        for (std::size_t v = 0; v < mesh.positions.size(); ++v) {
            const glm::vec3& p = mesh.positions[v];
            m->mVertices[v] = {p.x, p.y, p.z};
            const glm::vec3 n = v < mesh.normals.size() ? mesh.normals[v] : glm::vec3(0.0f, 1.0f, 0.0f);
            m->mNormals[v] = {n.x, n.y, n.z};
            if (!mesh.uvs.empty()) m->mTextureCoords[0][v] = {mesh.uvs[v].x, mesh.uvs[v].y, 0.0f};
        }
        m->mNumFaces = unsigned(mesh.indices.size() / 3);
        m->mFaces = new aiFace[m->mNumFaces];
        for (unsigned f = 0; f < m->mNumFaces; ++f) {
            aiFace& face = m->mFaces[f];
            face.mNumIndices = 3;
            face.mIndices = new unsigned[3];
            for (unsigned k = 0; k < 3; ++k) face.mIndices[k] = mesh.indices[std::size_t(f) * 3 + k];
        }
        out->mMeshes[i] = m;
        out->mRootNode->mMeshes[i] = unsigned(i);
    }
    return out;
}

}  // namespace

void save_scene(const Scene& scene, const fs::path& path) {
    const std::string label = path.string();
    std::string extension = path.extension().string();
    for (char& c : extension) c = char(std::tolower(static_cast<unsigned char>(c)));
    if (extension != ".obj") throw Error(label + ": scenes are saved as Wavefront OBJ (.obj), not '" + extension + "'");
    if (scene.triangle_count() == 0) throw Error(label + ": the scene has no faces to save");
    for (const Mesh& mesh : scene.meshes)
        if (mesh.material < 0 || std::size_t(mesh.material) >= scene.materials.size())
            throw Error(label + ": mesh '" + mesh.name + "' names material " + std::to_string(mesh.material) + " of " +
                        std::to_string(scene.materials.size()));
    const fs::path folder = path.parent_path().empty() ? fs::path(".") : path.parent_path();
    if (!fs::is_directory(folder)) throw Error(label + ": the folder " + folder.string() + " does not exist");
    const std::unique_ptr<aiScene> exported = to_assimp(scene, label);

    // Whole or not at all: the OBJ names its MTL by its own file name, so both are written under
    // their final names into a scratch folder beside them, then moved, the OBJ last.
    const fs::path scratch = folder / (".ibl-save-" + std::to_string(::getpid()) + "-" + path.stem().string());
    std::error_code ignored;
    fs::remove_all(scratch, ignored);
    if (!fs::create_directory(scratch, ignored)) throw Error(label + ": cannot write into " + folder.string());
    const fs::path obj = scratch / path.filename();
    const fs::path mtl = scratch / path.stem().concat(".mtl");
    Assimp::Exporter exporter;
    if (exporter.Export(exported.get(), "obj", obj.string()) != AI_SUCCESS) {
        const std::string why = exporter.GetErrorString();
        fs::remove_all(scratch, ignored);
        throw Error(label + ": cannot save the scene: " + why);
    }
    std::error_code moved;
    if (fs::exists(mtl)) fs::rename(mtl, folder / mtl.filename(), moved);
    if (!moved) fs::rename(obj, path, moved);
    fs::remove_all(scratch, ignored);
    if (moved) throw Error(label + ": cannot save the scene: " + moved.message());
}

}  // namespace ibl
