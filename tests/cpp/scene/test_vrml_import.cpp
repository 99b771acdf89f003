// VRML 2.0 through VTK's importer, on the second paper's format's real files.
#include <cstdlib>
#include <fstream>
#include <string>

#include <glm/geometric.hpp>
#include <gtest/gtest.h>

#include "ibl/error.hpp"
#include "ibl/log.hpp"
#include "ibl/scene.hpp"
#include "test_data.hpp"

namespace {

using ibl::test::in_ci;

// True when this build reads VRML (it has VTK). CI installs VTK, so there a build without it is a
// failure, not a reason to skip.
bool vrml_supported() {
    const auto dir = ibl::test::scratch_dir("vrml_probe_support");
    std::ofstream(dir / "empty.wrl") << "#VRML V2.0 utf8\n";
    try {
        ibl::load_scene(dir / "empty.wrl");
    } catch (const ibl::Error& e) {
        const bool supported = std::string(e.what()).find("no VTK") == std::string::npos;
        if (!supported && in_ci()) ADD_FAILURE() << "this build has no VTK, and CI installs it";
        return supported;
    }
    return true;
}

}  // namespace

TEST(VrmlImport, TeapotHasItsFacesAndUnitNormals) {
    if (!vrml_supported()) GTEST_SKIP() << "this build has no VTK";
    IBL_REQUIRE_FILE(path, ibl::test::data_file("models/cge_demo_models/vrml_2/teapot.wrl"));
    const ibl::Scene scene = ibl::load_scene(path);
    ASSERT_EQ(scene.meshes.size(), 1u);
    // SOURCES.md: 1,546 polygons, 3,014 triangles after fan triangulation.
    EXPECT_EQ(scene.triangle_count(), 3014u);
    for (const auto& n : scene.meshes[0].normals) ASSERT_NEAR(glm::length(n), 1.0f, 1e-4f);
    const ibl::Bounds b = scene.bounds();
    EXPECT_LT(b.min.y, b.max.y);
}

TEST(VrmlImport, TexturedHouseKeepsItsTextures) {
    if (!vrml_supported()) GTEST_SKIP() << "this build has no VTK";
    IBL_REQUIRE_FILE(path, ibl::test::data_file("models/cge_demo_models/sensors_environmental/deranged_house.wrl"));
    const ibl::Scene scene = ibl::load_scene(path);
    EXPECT_EQ(scene.meshes.size(), 2u);
    EXPECT_EQ(scene.triangle_count(), 268u);  // SOURCES.md: 164 polygons, 268 triangles
    ASSERT_EQ(scene.textures.size(), 2u);
    for (const auto& t : scene.textures) {
        EXPECT_EQ(t.image.width(), 512);
        EXPECT_EQ(t.image.height(), 512);
    }
    for (const auto& m : scene.meshes) {
        EXPECT_EQ(m.uvs.size(), m.positions.size());
        EXPECT_EQ(m.tangents.size(), m.positions.size());
    }
}

TEST(VrmlImport, TransformHierarchyIsApplied) {
    if (!vrml_supported()) GTEST_SKIP() << "this build has no VTK";
    const auto dir = ibl::test::scratch_dir("vrml_transform");
    // One unit triangle, moved by nested Transforms: translate (10, 0, 0) then scale 2.
    std::ofstream(dir / "nested.wrl") << R"(#VRML V2.0 utf8
Transform { translation 10 0 0 children [
  Transform { scale 2 2 2 children [
    Shape { geometry IndexedFaceSet { coord Coordinate { point [ 0 0 0, 1 0 0, 0 1 0 ] } coordIndex [ 0 1 2 -1 ] } }
  ] }
] }
)";
    const ibl::Scene scene = ibl::load_scene(dir / "nested.wrl");
    ASSERT_EQ(scene.triangle_count(), 1u);
    const ibl::Bounds b = scene.bounds();
    EXPECT_NEAR(b.min.x, 10.0, 1e-5);
    EXPECT_NEAR(b.max.x, 12.0, 1e-5);
    EXPECT_NEAR(b.max.y, 2.0, 1e-5);
}

TEST(VrmlImport, EmptyAndBrokenFilesAreErrorsNamingTheFile) {
    if (!vrml_supported()) GTEST_SKIP() << "this build has no VTK";
    const auto dir = ibl::test::scratch_dir("vrml_bad");
    std::ofstream(dir / "empty.wrl") << "#VRML V2.0 utf8\n";
    try {
        ibl::load_scene(dir / "empty.wrl");
        FAIL() << "an empty VRML file was accepted";
    } catch (const ibl::Error& e) {
        EXPECT_NE(std::string(e.what()).find("empty.wrl"), std::string::npos) << e.what();
        EXPECT_NE(std::string(e.what()).find("no faces"), std::string::npos) << e.what();
    }
    std::ofstream(dir / "broken.wrl") << "#VRML V2.0 utf8\nShape { geometry IndexedFaceSet { coord Coordinate { point [ 0 0";
    EXPECT_THROW(ibl::load_scene(dir / "broken.wrl"), ibl::Error);
}
