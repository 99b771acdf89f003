// Scenes (textures, materials, meshes, nodes, their lists), cameras, model import.
#include <filesystem>
#include <optional>
#include <string>
#include <type_traits>

#include <pybind11/stl_bind.h>

#include "bind.hpp"
#include "ibl/camera.hpp"
#include "ibl/scene.hpp"

namespace {

/// A glm::vec3 (float) field as a property of tuples of floats.
template <typename C>
auto vec3f_getter(glm::vec3 C::*member) {
    return [member](const C& c) { return glm::dvec3(c.*member); };
}
template <typename C>
auto vec3f_setter(glm::vec3 C::*member) {
    return [member](C& c, const glm::dvec3& v) { c.*member = glm::vec3(v); };
}

/// A dmat4 as a row-major numpy (4, 4) array M, so that numpy's M @ p is glm's m * p.
py::array_t<double> matrix4_array(const glm::dmat4& m) {
    py::array_t<double> a({4, 4});
    auto r = a.mutable_unchecked<2>();
    for (int row = 0; row < 4; ++row)
        for (int col = 0; col < 4; ++col) r(row, col) = m[col][row];
    return a;
}

glm::dmat4 array_matrix4(const py::array_t<double, py::array::c_style | py::array::forcecast>& a) {
    if (a.ndim() != 2 || a.shape(0) != 4 || a.shape(1) != 4) throw ibl::Error("a transform needs shape (4, 4)");
    glm::dmat4 m;
    auto r = a.unchecked<2>();
    for (int row = 0; row < 4; ++row)
        for (int col = 0; col < 4; ++col) m[col][row] = r(row, col);
    return m;
}

py::array_t<double> matrix3_from_float(const glm::mat3& m) { return matrix_array(glm::dmat3(m)); }

glm::mat3 array_matrix3(const py::array_t<double, py::array::c_style | py::array::forcecast>& a) {
    if (a.ndim() != 2 || a.shape(0) != 3 || a.shape(1) != 3) throw ibl::Error("a uv transform needs shape (3, 3)");
    glm::mat3 m;
    auto r = a.unchecked<2>();
    for (int row = 0; row < 3; ++row)
        for (int col = 0; col < 3; ++col) m[col][row] = float(r(row, col));
    return m;
}

}  // namespace

void bind_scene(py::module_& m) {
    py::enum_<ibl::TextureKind>(m, "TextureKind", "What a texture's values mean.")
        .value("Color", ibl::TextureKind::Color, "sRGB-encoded colour in the file, linearised on load.")
        .value("Height", ibl::TextureKind::Height, "Bump map: one channel of height, used through its gradient.")
        .value("Normal", ibl::TextureKind::Normal, "Tangent-space normal map, values as stored (0..1 to -1..1).");

    py::class_<ibl::Texture>(m, "Texture", "A texture of a scene: its file, what it holds and its pixels.")
        .def(py::init<>())
        .def_property(
            "path",
            [](const ibl::Texture& t) -> std::optional<std::filesystem::path> {
                if (t.path.empty()) return std::nullopt;
                return t.path;
            },
            [](ibl::Texture& t, const std::optional<std::filesystem::path>& path) { t.path = path.value_or(""); },
            "The file it came from, or None for a texture made in code.")
        .def_readwrite("kind", &ibl::Texture::kind, "A TextureKind.")
        .def_readwrite("image", &ibl::Texture::image,
                       "The pixels, row 0 at the top: linear RGB(A) for Color, one channel in [0, 1] for Height, "
                       "RGB as stored for Normal.")
        .def("__repr__", [](const ibl::Texture& t) {
            static constexpr const char* kinds[] = {"color", "height", "normal"};
            return std::string("<ibl.Texture ") + kinds[int(t.kind)] + " " + std::to_string(t.image.width()) + "x" +
                   std::to_string(t.image.height()) + "x" + std::to_string(t.image.channels()) +
                   (t.path.empty() ? std::string(" (made in code)") : " '" + t.path.filename().string() + "'") + ">";
        });

    py::class_<ibl::Material>(m, "Material", R"doc(
A Blinn-Phong material (the first paper's shading model). Colours are linear Rec.709 RGB tuples;
where a texture is set (an index into Scene.textures, -1 for none) the colour multiplies it.)doc")
        .def(py::init<>())
        .def_readwrite("name", &ibl::Material::name)
        .def_property("diffuse", vec3f_getter(&ibl::Material::diffuse), vec3f_setter(&ibl::Material::diffuse),
                      "Diffuse albedo (RGB).")
        .def_property("specular", vec3f_getter(&ibl::Material::specular), vec3f_setter(&ibl::Material::specular),
                      "Specular colour (RGB).")
        .def_readwrite("shininess", &ibl::Material::shininess, "Blinn-Phong exponent.")
        .def_readwrite("opacity", &ibl::Material::opacity, "1 for opaque.")
        .def_property("emission", vec3f_getter(&ibl::Material::emission), vec3f_setter(&ibl::Material::emission),
                      "Emitted radiance (RGB).")
        .def_readwrite("diffuse_texture", &ibl::Material::diffuse_texture, "Index into Scene.textures, -1 for none.")
        .def_readwrite("specular_texture", &ibl::Material::specular_texture, "Index into Scene.textures, -1 for none.")
        .def_readwrite("bump_texture", &ibl::Material::bump_texture, "A Height texture's index, -1 for none.")
        .def_readwrite("bump_scale", &ibl::Material::bump_scale, "Height units per texture unit of the bump map.")
        .def_readwrite("normal_texture", &ibl::Material::normal_texture, "A Normal texture's index, -1 for none.")
        .def_property(
            "uv_transform", [](const ibl::Material& mat) { return matrix3_from_float(mat.uv_transform); },
            [](ibl::Material& mat, const py::array_t<double, py::array::c_style | py::array::forcecast>& a) {
                mat.uv_transform = array_matrix3(a);
            },
            "Homogeneous 2D transform of the texture coordinates, a (3, 3) array (a copy; assign to change).")
        .def("__repr__", [](const ibl::Material& mat) {
            return "<ibl.Material '" + mat.name + "' diffuse " + vec_repr(glm::dvec3(mat.diffuse)) + ">";
        });

    py::class_<ibl::Mesh>(m, "Mesh", R"doc(
A triangle mesh in world space (+Y up, metres; its node's transform applied). The per-vertex
arrays read as numpy copies: positions and normals (n, 3), uvs (n, 2) (OpenGL convention: v = 0
is the texture's bottom row), tangents (n, 4) and indices (triangles, 3) uint32. Assign an array
to change one.)doc")
        .def(py::init<>())
        .def_readwrite("name", &ibl::Mesh::name)
        .def_property(
            "positions", [](const ibl::Mesh& mesh) { return vectors_array(mesh.positions); },
            [](ibl::Mesh& mesh, const py::array_t<float, py::array::c_style | py::array::forcecast>& a) {
                mesh.positions = array_vectors<glm::vec3>(a, "positions");
            },
            "Vertex positions, an (n, 3) float32 array (a copy).")
        .def_property(
            "normals", [](const ibl::Mesh& mesh) { return vectors_array(mesh.normals); },
            [](ibl::Mesh& mesh, const py::array_t<float, py::array::c_style | py::array::forcecast>& a) {
                mesh.normals = array_vectors<glm::vec3>(a, "normals");
            },
            "Unit vertex normals, an (n, 3) float32 array (a copy).")
        .def_property(
            "uvs", [](const ibl::Mesh& mesh) { return vectors_array(mesh.uvs); },
            [](ibl::Mesh& mesh, const py::array_t<float, py::array::c_style | py::array::forcecast>& a) {
                mesh.uvs = array_vectors<glm::vec2>(a, "uvs");
            },
            "Texture coordinates, an (n, 2) float32 array, or (0, 2) when the mesh has none (a copy).")
        .def_property(
            "tangents", [](const ibl::Mesh& mesh) { return vectors_array(mesh.tangents); },
            [](ibl::Mesh& mesh, const py::array_t<float, py::array::c_style | py::array::forcecast>& a) {
                mesh.tangents = array_vectors<glm::vec4>(a, "tangents");
            },
            "Tangents (xyz, w the handedness), an (n, 4) float32 array, or (0, 4) (a copy).")
        .def_property(
            "colors", [](const ibl::Mesh& mesh) { return vectors_array(mesh.colors); },
            [](ibl::Mesh& mesh, const py::array_t<float, py::array::c_style | py::array::forcecast>& a) {
                mesh.colors = array_vectors<glm::vec3>(a, "colors");
            },
            "Vertex colours, linear RGB multiplying the material's diffuse colour, an (n, 3) float32 array, or (0, 3) "
            "when the mesh has none (a copy).")
        .def_property(
            "indirect_irradiance", [](const ibl::Mesh& mesh) { return vectors_array(mesh.indirect_irradiance); },
            [](ibl::Mesh& mesh, const py::array_t<float, py::array::c_style | py::array::forcecast>& a) {
                mesh.indirect_irradiance = array_vectors<glm::vec3>(a, "indirect_irradiance");
            },
            "Irradiance (W/m2, linear RGB) the scene's own surfaces reflect onto each vertex, which the renderer adds "
            "to its lights' (bake_indirect_light writes it), an (n, 3) float32 array, or (0, 3) (a copy).")
        .def_property(
            "indices", [](const ibl::Mesh& mesh) { return triangles_array(mesh.indices); },
            [](ibl::Mesh& mesh, const IndexArray& a) { mesh.indices = array_triangles(a); },
            "Vertex indices, three a triangle, as a (triangles, 3) uint32 array (a copy).")
        .def_readwrite("material", &ibl::Mesh::material, "Index into Scene.materials.")
        .def_readwrite("node", &ibl::Mesh::node, "Index into Scene.nodes, -1 for none.")
        .def_property_readonly("vertex_count", [](const ibl::Mesh& mesh) { return mesh.positions.size(); })
        .def_property_readonly("triangle_count", [](const ibl::Mesh& mesh) { return mesh.indices.size() / 3; })
        .def("__repr__", [](const ibl::Mesh& mesh) {
            return "<ibl.Mesh '" + mesh.name + "' " + std::to_string(mesh.indices.size() / 3) + " triangles>";
        });

    py::class_<ibl::SceneNode>(m, "SceneNode", "One node of the file's hierarchy, kept so objects can be picked by name.")
        .def(py::init<>())
        .def_readwrite("name", &ibl::SceneNode::name)
        .def_readwrite("parent", &ibl::SceneNode::parent, "Index of the parent node, -1 for the root.")
        .def_property(
            "local", [](const ibl::SceneNode& n) { return matrix4_array(n.local); },
            [](ibl::SceneNode& n, const py::array_t<double, py::array::c_style | py::array::forcecast>& a) {
                n.local = array_matrix4(a);
            },
            "Transform to the parent's frame, a (4, 4) array M (M @ p; a copy).")
        .def_property(
            "world", [](const ibl::SceneNode& n) { return matrix4_array(n.world); },
            [](ibl::SceneNode& n, const py::array_t<double, py::array::c_style | py::array::forcecast>& a) {
                n.world = array_matrix4(a);
            },
            "Transform to the world (+Y up, metres), a (4, 4) array (a copy). The meshes have it applied.")
        .def_readwrite("meshes", &ibl::SceneNode::meshes, "Indices into Scene.meshes (a list; a copy).")
        .def("__repr__", [](const ibl::SceneNode& n) {
            return "<ibl.SceneNode '" + n.name + "' " + std::to_string(n.meshes.size()) + " meshes>";
        });

    py::class_<ibl::Camera>(m, "Camera", R"doc(
A pinhole camera in world space (right-handed, +Y up, metres). near_plane and far_plane 0 let the
renderer fit the clip planes to the scene's bounds.)doc")
        .def(py::init([](const glm::dvec3& position, const glm::dvec3& target, const glm::dvec3& up,
                         double vertical_fov_degrees, double near_plane, double far_plane, std::string name,
                         double orthographic_height) {
                 ibl::Camera c;
                 c.position = position;
                 c.target = target;
                 c.up = up;
                 c.vertical_fov_degrees = vertical_fov_degrees;
                 c.orthographic_height = orthographic_height;
                 c.near_plane = near_plane;
                 c.far_plane = far_plane;
                 c.name = std::move(name);
                 return c;
             }),
             "position"_a = glm::dvec3(0.0, 0.0, 5.0), "target"_a = glm::dvec3(0.0), "up"_a = glm::dvec3(0.0, 1.0, 0.0),
             "vertical_fov_degrees"_a = 45.0, "near_plane"_a = 0.0, "far_plane"_a = 0.0, "name"_a = "",
             "orthographic_height"_a = 0.0)
        .def_readwrite("name", &ibl::Camera::name)
        .def_readwrite("position", &ibl::Camera::position, "Eye position.")
        .def_readwrite("target", &ibl::Camera::target, "The point looked at.")
        .def_readwrite("up", &ibl::Camera::up, "Up direction.")
        .def_readwrite("vertical_fov_degrees", &ibl::Camera::vertical_fov_degrees, "Vertical field of view.")
        .def_readwrite("orthographic_height", &ibl::Camera::orthographic_height,
                       "Above 0, an orthographic view this many metres tall (the field of view unused); 0: perspective.")
        .def_readwrite("near_plane", &ibl::Camera::near_plane, "Near clip distance; 0 fits it to the scene.")
        .def_readwrite("far_plane", &ibl::Camera::far_plane, "Far clip distance; 0 fits it to the scene.")
        .def("view_matrix", [](const ibl::Camera& c) { return matrix4_array(c.view_matrix()); },
             "World -> eye as a (4, 4) numpy array M (M @ p). Raises ibl.Error when position and target coincide.")
        .def(
            "projection_matrix",
            [](const ibl::Camera& c, double aspect, double near_plane, double far_plane) {
                return matrix4_array(c.projection_matrix(aspect, near_plane, far_plane));
            },
            "aspect"_a, "near_plane"_a, "far_plane"_a,
            "OpenGL projection (clip z in [-1, 1]) for aspect = width / height, as a (4, 4) numpy array.")
        .def_static("framing", &ibl::Camera::framing, "bounds"_a, "vertical_fov_degrees"_a = 45.0,
                    "A three-quarter view that frames the bounds: from the front-right (+X, +Z), above, looking at "
                    "the centre, far enough that the bounding sphere fills the vertical field of view.")
        .def("__repr__", [](const ibl::Camera& c) {
            return "Camera(position=" + vec_repr(c.position) + ", target=" + vec_repr(c.target) +
                   ", vertical_fov_degrees=" + py::repr(py::float_(c.vertical_fov_degrees)).cast<std::string>() +
                   ", name=" + py::repr(py::str(c.name)).cast<std::string>() + ")";
        });

    // The scene's lists are bound as references (MeshList, ...), so scene.meshes[0].name = "x"
    // changes the scene. Like any reference into a list, an element read before the list is
    // appended to may be left dangling: read it again after changing the list.
    const auto list = [&m](auto tag, const char* name, const char* items) {
        using List = typename decltype(tag)::type;
        py::bind_vector<List>(m, name, (std::string("The ") + items + " of a Scene (a reference to its list).").c_str())
            .def("__repr__", [name, items](const List& l) {
                return std::string("<ibl.") + name + " of " + std::to_string(l.size()) + " " + items + ">";
            });
    };
    list(std::type_identity<std::vector<ibl::Mesh>>{}, "MeshList", "meshes");
    list(std::type_identity<std::vector<ibl::Material>>{}, "MaterialList", "materials");
    list(std::type_identity<std::vector<ibl::Texture>>{}, "TextureList", "textures");
    list(std::type_identity<std::vector<ibl::SceneNode>>{}, "SceneNodeList", "nodes");
    list(std::type_identity<std::vector<ibl::Camera>>{}, "CameraList", "cameras");
    // Plain Python lists (any iterable) convert: scene.meshes = [mesh] replaces the list.
    py::implicitly_convertible<py::iterable, std::vector<ibl::Mesh>>();
    py::implicitly_convertible<py::iterable, std::vector<ibl::Material>>();
    py::implicitly_convertible<py::iterable, std::vector<ibl::Texture>>();
    py::implicitly_convertible<py::iterable, std::vector<ibl::SceneNode>>();
    py::implicitly_convertible<py::iterable, std::vector<ibl::Camera>>();

    py::class_<ibl::Scene>(m, "Scene", R"doc(
A model ready to render: meshes in world space (+Y up, metres), materials, textures, the node
hierarchy and the file's cameras. Its lists (meshes, materials, textures, nodes, cameras) are
references into the scene: scene.meshes[0].material = 1 changes it.)doc")
        .def(py::init<>(), "An empty scene.")
        .def_readwrite("meshes", &ibl::Scene::meshes, "The meshes (a MeshList).")
        .def_readwrite("materials", &ibl::Scene::materials, "The materials (a MaterialList).")
        .def_readwrite("textures", &ibl::Scene::textures, "The textures (a TextureList).")
        .def_readwrite("nodes", &ibl::Scene::nodes, "The node hierarchy (a SceneNodeList).")
        .def_readwrite("cameras", &ibl::Scene::cameras, "The file's cameras (a CameraList).")
        .def_readwrite("name", &ibl::Scene::name)
        .def("bounds", &ibl::Scene::bounds, "Axis-aligned Bounds of all vertices. Raises ibl.Error for a scene with none.")
        .def("triangle_count", &ibl::Scene::triangle_count, "Triangles in all meshes.")
        .def("vertex_count", &ibl::Scene::vertex_count, "Vertices in all meshes.")
        .def("__repr__", [](const ibl::Scene& s) {
            return "<ibl.Scene '" + s.name + "' " + std::to_string(s.meshes.size()) + " meshes, " +
                   std::to_string(s.triangle_count()) + " triangles, " + std::to_string(s.materials.size()) +
                   " materials, " + std::to_string(s.textures.size()) + " textures>";
        });

    py::class_<ibl::SceneLoadOptions>(m, "SceneLoadOptions", "How load_scene reads a model (RenderJob.model_options).")
        .def(py::init<>())
        .def_readwrite("up_axis", &ibl::SceneLoadOptions::up_axis,
                       "The file's up axis, 'x', 'y' or 'z'; None takes the format's (+Z for 3DS, +Y for OBJ/glTF).")
        .def_readwrite("scale", &ibl::SceneLoadOptions::scale, "Multiplies every length; 0 keeps the file's units.")
        .def_readwrite("crease_angle_degrees", &ibl::SceneLoadOptions::crease_angle_degrees,
                       "Smooth normals are split where faces meet at more than this angle.");
    m.def("default_camera", &ibl::default_camera, "scene"_a,
          "The view a scene is shown from when nobody chose one: its first camera, else a three-quarter view of its "
          "bounds (Camera.framing).");
    m.def(
        "load_scene",
        [](const std::filesystem::path& path, std::optional<std::string> up_axis, double scale, double crease_angle) {
            ibl::SceneLoadOptions options;
            if (up_axis) {
                if (up_axis->size() != 1)
                    throw ibl::Error(path.string() + ": up axis must be 'x', 'y' or 'z', not '" + *up_axis + "'");
                options.up_axis = (*up_axis)[0];
            }
            options.scale = scale;
            options.crease_angle_degrees = crease_angle;
            py::gil_scoped_release release;
            return ibl::load_scene(path, options);
        },
        "path"_a, "up_axis"_a = py::none(), "scale"_a = 0.0, "crease_angle"_a = 60.0, R"doc(
Imports a model: 3DS, OBJ/MTL, glTF 2.0, PLY, STL through Assimp; VRML 2.0 through VTK when the
build has it. Returns a Scene converted to +Y up. up_axis ("x", "y" or "z") overrides the format's
convention (+Z for 3DS, +Y for OBJ and glTF); scale multiplies every length (0.01 for
centimetres; 0 keeps the file's units); meshes without normals get smooth normals split at
crease_angle degrees. Raises ibl.Error naming the file for unreadable or truncated files, models
with no faces and textures that do not decode; a missing texture warns (ibl.IblWarning) and falls
back to the material's colour, and dropped degenerate faces are counted in a warning.)doc");
    m.def(
        "save_scene",
        [](const ibl::Scene& scene, const std::filesystem::path& path) {
            py::gil_scoped_release release;
            ibl::save_scene(scene, path);
        },
        "scene"_a, "path"_a, R"doc(
Saves a scene as Wavefront OBJ (path ends in .obj) with its MTL beside it, for load_scene to read
back as it was: meshes, normals, texture coordinates, colours, exponents, opacity, texture files.
Both files are written whole or not at all. Raises ibl.Error naming the file for another
extension, a scene without faces or a folder that cannot be written.)doc");
}
