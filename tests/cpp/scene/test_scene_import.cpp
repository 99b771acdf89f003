// load_scene on real models: SOURCES.md's counts, +Y up, the 3DS hierarchy against the file's own
// chunks, the texture-orientation convention, missing textures and bad input.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iterator>
#include <map>
#include <regex>
#include <string>
#include <vector>

#include <glm/geometric.hpp>
#include <glm/matrix.hpp>

#include "ibl/error.hpp"
#include "ibl/image_io.hpp"
#include "ibl/log.hpp"
#include "ibl/scene.hpp"
#include "test_data.hpp"
#include "test_support.hpp"

namespace {

namespace fs = std::filesystem;

/// A model of Debian's assimp-testmodels; empty, with the test skipped or failed in CI
/// (test_data.hpp's rule), when it is absent.
fs::path assimp_model(const std::string& relative) {
    const fs::path path = fs::path("/usr/share/assimp/models") / relative;
    if (fs::exists(path)) return path;
    ibl::test::report_missing(path.string() + " (install assimp-testmodels)");
    return {};
}

#define REQUIRE_ASSIMP_MODEL(var, relative)                          \
    const fs::path var = assimp_model(relative);                    \
    if (var.empty()) return

using ibl::test::CapturedWarnings;

// The N of the importer's "dropped N degenerate faces" warning, 0 without one.
/// The faces a load dropped, degenerate and duplicate: "dropped 3 degenerate faces (zero area)
/// and 2 duplicate faces (...)".
std::size_t dropped_faces(const CapturedWarnings& warnings) {
    const std::regex count(R"((\d+) (degenerate|duplicate) faces?)");
    std::size_t dropped = 0;
    for (const std::string& m : warnings.messages)
        for (auto it = std::sregex_iterator(m.begin(), m.end(), count); it != std::sregex_iterator(); ++it)
            dropped += std::stoul((*it)[1].str());
    return dropped;
}

void write_text(const fs::path& path, const std::string& text) {
    std::ofstream(path, std::ios::binary) << text;
}

const ibl::Mesh* mesh_named(const ibl::Scene& scene, const std::string& name) {
    for (const ibl::Mesh& mesh : scene.meshes)
        if (scene.nodes[std::size_t(mesh.node)].name == name) return &mesh;
    return nullptr;
}

ibl::Bounds bounds_of(const std::vector<glm::dvec3>& points) {
    ibl::Bounds b{points.front(), points.front()};
    for (const glm::dvec3& p : points) b.min = glm::min(b.min, p), b.max = glm::max(b.max, p);
    return b;
}

void expect_near(const glm::dvec3& a, const glm::dvec3& b, double tolerance, const std::string& what) {
    EXPECT_NEAR(a.x, b.x, tolerance) << what;
    EXPECT_NEAR(a.y, b.y, tolerance) << what;
    EXPECT_NEAR(a.z, b.z, tolerance) << what;
}

// A named object of a 3DS file as its chunks store it, read here without Assimp: the vertices in
// world space (+Z up) and the object's frame (three axes and an origin, chunk 0x4160).
struct Raw3dsObject {
    std::vector<glm::dvec3> world_vertices;
    glm::dmat4 frame{1.0};
};

std::map<std::string, Raw3dsObject> read_3ds_objects(const fs::path& path) {
    std::ifstream in(path, std::ios::binary);
    const std::vector<char> d((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    auto u16 = [&](std::size_t at) { std::uint16_t v; std::memcpy(&v, d.data() + at, 2); return v; };
    auto u32 = [&](std::size_t at) { std::uint32_t v; std::memcpy(&v, d.data() + at, 4); return v; };
    auto f32 = [&](std::size_t at) { float v; std::memcpy(&v, d.data() + at, 4); return double(v); };
    std::map<std::string, Raw3dsObject> objects;
    // Main (0x4D4D) > editor (0x3D3D) > named object (0x4000) > triangle mesh (0x4100) > its chunks.
    auto walk = [&](auto&& self, std::size_t at, std::size_t end, const std::string& object) -> void {
        while (at + 6 <= end) {
            const std::uint16_t id = u16(at);
            const std::size_t length = u32(at + 2), body = at + 6;
            if (length < 6 || at + length > end) return;
            if (id == 0x4D4D || id == 0x3D3D || id == 0x4100) {
                self(self, body, at + length, object);
            } else if (id == 0x4000) {
                const std::string name(d.data() + body);
                self(self, body + name.size() + 1, at + length, name);
            } else if (id == 0x4110) {
                for (std::size_t i = 0, n = u16(body); i < n; ++i) {
                    const std::size_t v = body + 2 + 12 * i;
                    objects[object].world_vertices.emplace_back(f32(v), f32(v + 4), f32(v + 8));
                }
            } else if (id == 0x4160) {
                glm::dmat4& frame = objects[object].frame;
                for (int column = 0; column < 4; ++column)
                    for (int row = 0; row < 3; ++row) frame[column][row] = f32(body + 4 * (3 * column + row));
            }
            at += length;
        }
    };
    walk(walk, 0, d.size(), "");
    return objects;
}

glm::dvec3 z_up_to_y_up(const glm::dvec3& p) { return {p.x, p.z, -p.y}; }

}  // namespace

TEST(SceneImport, SibenikCountsTexturesAndYUp) {
    IBL_REQUIRE_FILE(path, ibl::test::data_file("models/sibenik/sibenik.3ds"));
    CapturedWarnings warnings;
    const ibl::Scene scene = ibl::load_scene(path);
    // SOURCES.md's count (assimp info) still holds the faces with zero area, which are dropped.
    EXPECT_EQ(scene.triangle_count() + dropped_faces(warnings), 76529u);
    EXPECT_LT(dropped_faces(warnings), 10u);
    EXPECT_EQ(scene.meshes.size(), 18u);
    EXPECT_EQ(scene.materials.size(), 11u);
    EXPECT_FALSE(warnings.any_containing("not found"));
    // Three images, each a colour texture and (the same file) a height map.
    EXPECT_EQ(scene.textures.size(), 6u);
    int bumped = 0;
    for (const ibl::Material& m : scene.materials)
        if (m.bump_texture >= 0) {
            ++bumped;
            EXPECT_EQ(scene.textures[std::size_t(m.bump_texture)].kind, ibl::TextureKind::Height);
            EXPECT_EQ(scene.textures[std::size_t(m.bump_texture)].image.channels(), 1);
            ASSERT_GE(m.diffuse_texture, 0);
            EXPECT_EQ(scene.textures[std::size_t(m.diffuse_texture)].path,
                      scene.textures[std::size_t(m.bump_texture)].path);
        }
    EXPECT_EQ(bumped, 3);
    // Native (Z up): x -1359.6..1594.1, y -1054.9..820.5, z -46.9..717.3; +Y up: (x, z, -y).
    const ibl::Bounds b = scene.bounds();
    expect_near(b.min, {-1359.6, -46.9, -820.5}, 0.1, "min");
    expect_near(b.max, {1594.1, 717.3, 1054.9}, 0.1, "max");
    for (const ibl::Mesh& mesh : scene.meshes) {
        ASSERT_EQ(mesh.normals.size(), mesh.positions.size());
        ASSERT_EQ(mesh.uvs.size(), mesh.positions.size()) << mesh.name;
    }
}

TEST(SceneImport, SponzaCountsBumpMapsAndCamera) {
    IBL_REQUIRE_FILE(path, ibl::test::data_file("models/sponza/sponza.3ds"));
    CapturedWarnings warnings;
    const ibl::Scene scene = ibl::load_scene(path);
    EXPECT_EQ(scene.triangle_count() + dropped_faces(warnings), 66450u);
    EXPECT_LT(dropped_faces(warnings), 10u);
    EXPECT_FALSE(warnings.any_containing("not found"));
    std::vector<std::string> bump_files;
    for (const ibl::Material& m : scene.materials)
        if (m.bump_texture >= 0) {
            const ibl::Texture& t = scene.textures[std::size_t(m.bump_texture)];
            EXPECT_EQ(t.kind, ibl::TextureKind::Height);
            EXPECT_EQ(t.image.channels(), 1);
            bump_files.push_back(t.path.filename().string());
            const ibl::Mesh* any = nullptr;
            for (const ibl::Mesh& mesh : scene.meshes)
                if (&scene.materials[std::size_t(mesh.material)] == &m) any = &mesh;
            if (any) EXPECT_EQ(any->tangents.size(), any->positions.size()) << "bump-mapped mesh needs tangents";
        }
    for (const char* separate : {"SP_LUK-B.JPG", "01_STUB-.JPG", "RELJEF-B.JPG", "KAMEN-BU.JPG"})
        EXPECT_NE(std::find(bump_files.begin(), bump_files.end(), separate), bump_files.end()) << separate;
    // Native z -1.0..15.6 is the height.
    const ibl::Bounds b = scene.bounds();
    EXPECT_NEAR(b.min.y, -0.9, 0.05);
    EXPECT_NEAR(b.max.y, 15.65, 0.05);
    // Its Camera01 has its target at its position (both 0,0,0 in the file): no view, so skipped.
    EXPECT_TRUE(scene.cameras.empty());
    EXPECT_TRUE(warnings.any_containing("camera 'Camera01' has no view direction"));
}

// CameraRollAnim.3ds: a camera at (-153.08, 3.27, 22.78) looking at (-37.23, -0.22, 22.78) (Z up,
// read from its chunk 0x4700), lens 53.33 mm, i.e. 45 degrees wide.
TEST(SceneImport, ThreeDsCameraInWorld) {
    REQUIRE_ASSIMP_MODEL(path, "3DS/CameraRollAnim.3ds");
    const ibl::Scene scene = ibl::load_scene(path);
    ASSERT_EQ(scene.cameras.size(), 1u);
    const ibl::Camera& camera = scene.cameras[0];
    expect_near(camera.position, z_up_to_y_up({-153.08, 3.27, 22.78}), 0.05, "position");
    const glm::dvec3 view = glm::normalize(camera.target - camera.position);
    expect_near(view, glm::normalize(z_up_to_y_up({-37.23 + 153.08, -0.22 - 3.27, 0.0})), 1e-3, "direction");
    EXPECT_NEAR(glm::dot(camera.up, glm::dvec3(0, 1, 0)), 1.0, 1e-3);
    const double expected_vertical = 2.0 * std::atan(std::tan(22.5 * M_PI / 180.0) * 3.0 / 4.0) * 180.0 / M_PI;
    EXPECT_NEAR(camera.vertical_fov_degrees, expected_vertical, 0.05);
}

TEST(SceneImport, CornellBoxObjWithEmissiveLight) {
    IBL_REQUIRE_FILE(path, ibl::test::data_file("models/cornellbox_obj/CornellBox-Original.obj"));
    const ibl::Scene scene = ibl::load_scene(path);
    EXPECT_EQ(scene.triangle_count(), 36u);
    const auto light = std::find_if(scene.materials.begin(), scene.materials.end(),
                                    [](const ibl::Material& m) { return m.name == "light"; });
    ASSERT_NE(light, scene.materials.end());
    expect_near(glm::dvec3(light->emission), {17.0, 12.0, 4.0}, 1e-5, "Ke");
    // The file has no normals: they are made, unit length.
    for (const ibl::Mesh& mesh : scene.meshes)
        for (const glm::vec3& n : mesh.normals) EXPECT_NEAR(glm::length(n), 1.0f, 1e-4f);
}

// Every node's world transform is the product of the locals up its parent chain, and each 3DS
// object lands where that product puts the shape the file stores in the object's own frame.
TEST(SceneImport, ThreeDsHierarchyResolvesToWorld) {
    REQUIRE_ASSIMP_MODEL(path, "3DS/CameraRollAnimWithChildObject.3ds");
    const ibl::Scene scene = ibl::load_scene(path);
    for (const ibl::SceneNode& node : scene.nodes) {
        glm::dmat4 product = node.local;
        for (int p = node.parent; p >= 0; p = scene.nodes[std::size_t(p)].parent)
            product = scene.nodes[std::size_t(p)].local * product;
        for (int c = 0; c < 4; ++c)
            for (int r = 0; r < 4; ++r) EXPECT_NEAR(product[c][r], node.world[c][r], 1e-9) << node.name;
    }
    const ibl::Mesh* child = mesh_named(scene, "Box02");
    ASSERT_NE(child, nullptr);
    const ibl::SceneNode& child_node = scene.nodes[std::size_t(child->node)];
    ASSERT_GE(child_node.parent, 0);
    EXPECT_EQ(scene.nodes[std::size_t(child_node.parent)].name, "Camera01");

    const auto raw = read_3ds_objects(path);
    for (const char* name : {"Box01", "Box02"}) {
        const ibl::Mesh* mesh = mesh_named(scene, name);
        ASSERT_NE(mesh, nullptr) << name;
        const Raw3dsObject& object = raw.at(name);
        const glm::dmat4 to_node = glm::inverse(scene.nodes[std::size_t(mesh->node)].world);
        std::vector<glm::dvec3> imported_local, file_local;
        for (const glm::vec3& p : mesh->positions) imported_local.emplace_back(to_node * glm::dvec4(glm::dvec3(p), 1.0));
        for (const glm::dvec3& p : object.world_vertices)
            file_local.emplace_back(glm::inverse(object.frame) * glm::dvec4(p, 1.0));
        const ibl::Bounds a = bounds_of(imported_local), b = bounds_of(file_local);
        expect_near(a.min, b.min, 1e-3, name);
        expect_near(a.max, b.max, 1e-3, name);
    }
    // Box01 is not animated: its world position is the file's stored one, turned to +Y up.
    std::vector<glm::dvec3> file_world, imported_world;
    for (const glm::dvec3& p : raw.at("Box01").world_vertices) file_world.push_back(z_up_to_y_up(p));
    for (const glm::vec3& p : mesh_named(scene, "Box01")->positions) imported_world.emplace_back(p);
    const ibl::Bounds a = bounds_of(imported_world), b = bounds_of(file_world);
    expect_near(a.min, b.min, 1e-3, "Box01 world");
    expect_near(a.max, b.max, 1e-3, "Box01 world");
    EXPECT_EQ(scene.cameras.size(), 1u);
}

// test1.3ds names IMAGE1.JPG, CWALL02.JPG and IMAGE2.JPG; the files are *.jpg. It has nine
// boxes; SOURCES.md's 5 meshes and 60 faces are `assimp info`'s, after its FindInstances step
// merged boxes that are equal in their own frames.
TEST(SceneImport, ThreeDsTextureNamesMatchIgnoringCase) {
    REQUIRE_ASSIMP_MODEL(path, "3DS/test1.3ds");
    CapturedWarnings warnings;
    const ibl::Scene scene = ibl::load_scene(path);
    EXPECT_FALSE(warnings.any_containing("not found"));
    EXPECT_EQ(scene.meshes.size(), 9u);
    EXPECT_EQ(scene.triangle_count(), 9u * 12u);
    EXPECT_EQ(scene.textures.size(), 3u);
    const auto raw = read_3ds_objects(path);
    for (const auto& [name, object] : raw) {
        const ibl::Mesh* mesh = mesh_named(scene, name);
        if (!mesh || object.world_vertices.empty()) continue;
        std::vector<glm::dvec3> file_world, imported_world;
        for (const glm::dvec3& p : object.world_vertices) file_world.push_back(z_up_to_y_up(p));
        for (const glm::vec3& p : mesh->positions) imported_world.emplace_back(p);
        const ibl::Bounds a = bounds_of(imported_world), b = bounds_of(file_world);
        expect_near(a.min, b.min, 1e-3, name);
        expect_near(a.max, b.max, 1e-3, name);
    }
}

// A 2x2 texture with a red top-left pixel on a quad whose top-left corner has uv (0,1): the
// convention of scene.hpp (v = 0 is the image's bottom row) puts that corner on image row 0.
TEST(SceneImport, TextureCornerLandsTheRightWayRound) {
    const fs::path dir = ibl::test::scratch_dir("SceneImport.TextureCorner");
    ibl::Image image(2, 2, 3);
    const float colours[4][3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {1, 1, 1}};  // rows top-down
    for (int i = 0; i < 4; ++i) std::copy(colours[i], colours[i] + 3, image.pixel(i % 2, i / 2));
    ibl::write_image(image, dir / "corner.png", ibl::ImageEncoding::Srgb);
    write_text(dir / "quad.mtl", "newmtl marked\nKd 1 1 1\nmap_Kd corner.png\n");
    write_text(dir / "quad.obj",
               "mtllib quad.mtl\nv 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\n"
               "vt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\nusemtl marked\nf 1/1 2/2 3/3 4/4\n");
    CapturedWarnings warnings;
    const ibl::Scene scene = ibl::load_scene(dir / "quad.obj");
    ASSERT_EQ(scene.meshes.size(), 1u);
    const ibl::Mesh& mesh = scene.meshes[0];
    const ibl::Material& material = scene.materials[std::size_t(mesh.material)];
    ASSERT_GE(material.diffuse_texture, 0);
    const ibl::Image& texture = scene.textures[std::size_t(material.diffuse_texture)].image;
    ASSERT_EQ(texture.width(), 2);
    auto texel = [&](glm::vec2 uv) {
        const int column = std::clamp(int(uv.x * float(texture.width())), 0, texture.width() - 1);
        const int row = std::clamp(int((1.0f - uv.y) * float(texture.height())), 0, texture.height() - 1);
        return glm::dvec3(texture.pixel(column, row)[0], texture.pixel(column, row)[1], texture.pixel(column, row)[2]);
    };
    int checked = 0;
    for (std::size_t i = 0; i < mesh.positions.size(); ++i) {
        if (mesh.uvs[i] == glm::vec2(0, 1)) {
            expect_near(glm::dvec3(mesh.positions[i]), {0, 1, 0}, 1e-6, "top-left corner");
            expect_near(texel(mesh.uvs[i]), {1, 0, 0}, 1e-3, "top-left is red");
            ++checked;
        }
        if (mesh.uvs[i] == glm::vec2(1, 0)) {
            expect_near(texel(mesh.uvs[i]), {1, 1, 1}, 1e-3, "bottom-right is white");
            ++checked;
        }
    }
    EXPECT_EQ(checked, 2);
}

TEST(SceneImport, MissingTextureWarnsAndKeepsTheColour) {
    const fs::path dir = ibl::test::scratch_dir("SceneImport.MissingTexture");
    write_text(dir / "tri.mtl", "newmtl painted\nKd 0.2 0.4 0.6\nmap_Kd nowhere.png\nbump nowhere_bump.png\n");
    write_text(dir / "tri.obj", "mtllib tri.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nvt 1 0\nvt 0 1\n"
                                "usemtl painted\nf 1/1 2/2 3/3\n");
    CapturedWarnings warnings;
    const ibl::Scene scene = ibl::load_scene(dir / "tri.obj");
    EXPECT_TRUE(warnings.any_containing((dir / "nowhere.png").string()));
    EXPECT_TRUE(warnings.any_containing("nowhere_bump.png"));
    const ibl::Material& m = scene.materials[std::size_t(scene.meshes.at(0).material)];
    EXPECT_EQ(m.diffuse_texture, -1);
    EXPECT_EQ(m.bump_texture, -1);
    expect_near(glm::dvec3(m.diffuse), {0.2, 0.4, 0.6}, 1e-6, "Kd");
}

TEST(SceneImport, UpAxisAndScaleOptions) {
    REQUIRE_ASSIMP_MODEL(path, "3DS/test1.3ds");
    const ibl::Bounds y_up = ibl::load_scene(path).bounds();
    ibl::SceneLoadOptions native;
    native.up_axis = 'y';  // "the file is already +Y up": Assimp's 3DS rotation is undone
    native.scale = 0.01;
    const ibl::Bounds raw = ibl::load_scene(path, native).bounds();
    // (x, y, z) -> (x, z, -y) was undone: native = (x, -z, y) of the +Y-up result, then scaled.
    expect_near(raw.min, glm::dvec3(y_up.min.x, -y_up.max.z, y_up.min.y) * 0.01, 1e-6, "min");
    expect_near(raw.max, glm::dvec3(y_up.max.x, -y_up.min.z, y_up.max.y) * 0.01, 1e-6, "max");

    ibl::SceneLoadOptions bad;
    bad.up_axis = 'w';
    EXPECT_THROW(ibl::load_scene(path, bad), ibl::Error);
}

TEST(SceneImport, ZUpObjIsTurned) {
    IBL_REQUIRE_FILE(path, ibl::test::data_file("models/cornellbox_obj/CornellBox-Original.obj"));
    const ibl::Bounds y_up = ibl::load_scene(path).bounds();
    ibl::SceneLoadOptions z;
    z.up_axis = 'Z';
    const ibl::Bounds turned = ibl::load_scene(path, z).bounds();
    expect_near(turned.min, {y_up.min.x, y_up.min.z, -y_up.max.y}, 1e-6, "min");
    expect_near(turned.max, {y_up.max.x, y_up.max.z, -y_up.min.y}, 1e-6, "max");
}

TEST(SceneImport, GltfPlyStl) {
    REQUIRE_ASSIMP_MODEL(gltf, "glTF2/BoxTextured-glTF/BoxTextured.gltf");
    const ibl::Scene box = ibl::load_scene(gltf);
    EXPECT_EQ(box.triangle_count(), 12u);
    const ibl::Material& m = box.materials[std::size_t(box.meshes.at(0).material)];
    ASSERT_GE(m.diffuse_texture, 0);
    EXPECT_EQ(box.textures[std::size_t(m.diffuse_texture)].path.filename(), "CesiumLogoFlat.png");
    // metallic 0, roughness 1: diffuse = base colour, specular the dielectric 0.04, the broadest lobe.
    expect_near(glm::dvec3(m.diffuse), {1, 1, 1}, 1e-6, "diffuse");
    expect_near(glm::dvec3(m.specular), {0.04, 0.04, 0.04}, 1e-6, "specular");
    EXPECT_FLOAT_EQ(m.shininess, 1.0f);

    REQUIRE_ASSIMP_MODEL(ply, "PLY/cube.ply");
    EXPECT_EQ(ibl::load_scene(ply).triangle_count(), 12u);
    REQUIRE_ASSIMP_MODEL(stl, "STL/sphereWithHole.stl");
    const ibl::Scene sphere = ibl::load_scene(stl);
    EXPECT_EQ(sphere.triangle_count(), 285u);
    EXPECT_EQ(sphere.meshes.at(0).normals.size(), sphere.meshes.at(0).positions.size());
}

TEST(SceneImport, BadInputIsAnErrorNamingTheFile) {
    const fs::path dir = ibl::test::scratch_dir("SceneImport.BadInput");
    auto expect_error = [](const fs::path& path, const std::string& problem) {
        try {
            ibl::load_scene(path);
            ADD_FAILURE() << path << " loaded";
        } catch (const ibl::Error& e) {
            const std::string message = e.what();
            EXPECT_NE(message.find(path.string()), std::string::npos) << message;
            EXPECT_NE(message.find(problem), std::string::npos) << message;
        }
    };
    expect_error(dir / "absent.3ds", "no such file");

    write_text(dir / "points.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\np 1 2 3\n");
    expect_error(dir / "points.obj", "");

    // Without VTK the error says VRML needs it; with VTK an empty file has no faces.
    write_text(dir / "house.wrl", "#VRML V2.0 utf8\n");
    expect_error(dir / "house.wrl", "");

    write_text(dir / "noise.3ds", std::string(4096, '\x5a'));
    expect_error(dir / "noise.3ds", "");

    IBL_REQUIRE_FILE(sibenik, ibl::test::data_file("models/sibenik/sibenik.3ds"));
    std::ifstream in(sibenik, std::ios::binary);
    std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    write_text(dir / "truncated.3ds", bytes.substr(0, bytes.size() / 2));
    expect_error(dir / "truncated.3ds", "");
}
