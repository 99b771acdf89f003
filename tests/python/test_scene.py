"""Scenes, cameras and the built-in sky from Python: load_scene on real models, the demo scene,
the scene's lists as references, mesh arrays, camera matrices and framing, the sky's sun."""

import math
import pathlib

import numpy as np
import pytest

import ibl

CORNELL = "models/cornellbox_obj/CornellBox-Original.obj"


# --- load_scene on real data ---------------------------------------------------------------------


def test_an_obj_whose_material_library_is_missing_says_so(data_file, tmp_path, recwarn):
    # Assimp gives the materials of a missing MTL its default grey without a word: the author's
    # colours are lost, which the user must hear. With its MTL beside it, no warning.
    source = pathlib.Path(data_file(CORNELL))
    (tmp_path / "box.obj").write_bytes(source.read_bytes())
    with pytest.warns(ibl.IblWarning, match=r"box.obj: its material library 'CornellBox-Original.mtl' is not there "
                                            r"\(looked for .*CornellBox-Original.mtl\): the materials it would define are grey"):
        scene = ibl.load_scene(tmp_path / "box.obj")
    assert all(material.diffuse == pytest.approx((0.6, 0.6, 0.6)) for material in scene.materials)
    recwarn.clear()
    scene = ibl.load_scene(source)
    assert not [w for w in recwarn if "material library" in str(w.message)]


def test_cornell_box_loads_with_its_triangles_and_emitter(data_file):
    scene = ibl.load_scene(data_file(CORNELL))
    assert scene.triangle_count() == 36
    assert scene.vertex_count() == sum(mesh.vertex_count for mesh in scene.meshes)
    materials = {material.name: material for material in scene.materials}
    assert materials["light"].emission == pytest.approx((17.0, 12.0, 4.0))
    assert materials["leftWall"].diffuse == pytest.approx((0.63, 0.065, 0.05), abs=1e-6)  # red
    names = {mesh.name for mesh in scene.meshes}
    assert {"floor", "ceiling", "backWall", "leftWall", "rightWall", "shortBox", "tallBox", "light"} <= names
    # OBJ is +Y up already: the box stands on y = 0 and reaches 1.99 (its ceiling).
    bounds = scene.bounds()
    assert bounds.min[1] == pytest.approx(0.0, abs=1e-6) and bounds.max[1] == pytest.approx(1.99, abs=1e-6)
    assert len(scene.cameras) == 0


def test_mesh_arrays_are_consistent(data_file):
    scene = ibl.load_scene(data_file(CORNELL))
    for mesh in scene.meshes:
        positions, normals, indices = mesh.positions, mesh.normals, mesh.indices
        assert positions.dtype == np.float32 and positions.shape == (mesh.vertex_count, 3)
        assert normals.shape == positions.shape
        np.testing.assert_allclose(np.linalg.norm(normals, axis=1), 1.0, atol=1e-5)
        assert indices.dtype == np.uint32 and indices.shape == (mesh.triangle_count, 3)
        assert indices.max() < mesh.vertex_count
        assert mesh.uvs.shape == (0, 2)  # the Cornell box has no texture coordinates
        assert 0 <= mesh.material < len(scene.materials)
        assert 0 <= mesh.node < len(scene.nodes)
    # Each node names its meshes, and those meshes name it back.
    for index, node in enumerate(scene.nodes):
        assert node.world.shape == (4, 4)
        for mesh in node.meshes:
            assert scene.meshes[mesh].node == index


def test_up_axis_turns_z_up_to_y_up(data_file):
    # Read as +Z up, the file's z extent (the box's depth) becomes the height and its y the depth.
    plain = ibl.load_scene(data_file(CORNELL)).bounds()
    turned = ibl.load_scene(data_file(CORNELL), up_axis="z").bounds()
    plain_size = np.subtract(plain.max, plain.min)
    turned_size = np.subtract(turned.max, turned.min)
    assert turned_size[1] == pytest.approx(plain_size[2], rel=1e-5)
    assert turned_size[2] == pytest.approx(plain_size[1], rel=1e-5)


def test_scale_multiplies_lengths(data_file):
    plain = ibl.load_scene(data_file(CORNELL)).bounds()
    scaled = ibl.load_scene(data_file(CORNELL), scale=0.01).bounds()
    np.testing.assert_allclose(scaled.max, np.multiply(plain.max, 0.01), rtol=1e-5)


def test_3ds_model_loads(data_file):
    # The first paper's kind of model: a 3DS interior with textures and a hierarchy.
    scene = ibl.load_scene(data_file("models/koupelna/koupelna4.3DS"))
    assert scene.triangle_count() > 1000
    assert len(scene.nodes) > 1 and len(scene.textures) > 0
    assert all(texture.image.width > 0 for texture in scene.textures)


def test_missing_model_is_an_error_naming_it(tmp_path):
    with pytest.raises(ibl.Error, match="no-such-model.obj"):
        ibl.load_scene(tmp_path / "no-such-model.obj")


def test_bad_up_axis_is_an_error(data_file):
    with pytest.raises(ibl.Error, match="up axis"):
        ibl.load_scene(data_file(CORNELL), up_axis="w")
    with pytest.raises(ibl.Error, match="up axis"):
        ibl.load_scene(data_file(CORNELL), up_axis="zz")


def test_model_without_faces_is_an_error(tmp_path):
    empty = tmp_path / "points.obj"
    empty.write_text("v 0 0 0\nv 1 0 0\nv 0 1 0\n")
    with pytest.raises(ibl.Error, match="points.obj"):
        ibl.load_scene(empty)


# --- the demo scene ------------------------------------------------------------------------------


@pytest.fixture(scope="module")
def demo():
    return ibl.make_demo_scene()


def test_demo_scene_is_a_textured_cloister(demo):
    assert 25_000 <= demo.triangle_count() <= 40_000
    assert [camera.name for camera in demo.cameras] == ["overview", "courtyard"]
    kinds = {texture.kind for texture in demo.textures}
    assert ibl.TextureKind.Color in kinds and ibl.TextureKind.Height in kinds  # textures and bump maps
    assert any(material.bump_texture >= 0 for material in demo.materials)
    bounds = demo.bounds()
    assert bounds.min[1] == pytest.approx(0.0, abs=1e-3)  # standing on the ground, +Y up
    assert bounds.center()[0] == pytest.approx(0.0, abs=0.5) and bounds.center()[2] == pytest.approx(0.0, abs=0.5)


def test_scene_lists_are_references(demo):
    scene = ibl.make_demo_scene()
    scene.meshes[0].name = "renamed"
    scene.materials[0].diffuse = (0.1, 0.2, 0.3)
    assert scene.meshes[0].name == "renamed"
    assert scene.materials[0].diffuse == pytest.approx((0.1, 0.2, 0.3))
    texture = scene.textures[0].image
    assert np.asarray(texture).shape == (texture.height, texture.width, texture.channels)
    assert demo.meshes[0].name != "renamed"  # another scene is untouched


# --- scenes built in Python ----------------------------------------------------------------------


def test_mesh_from_arrays_round_trips():
    mesh = ibl.Mesh()
    mesh.positions = np.array([[0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0]], dtype=np.float64)
    mesh.normals = [[0, 0, 1]] * 4
    mesh.uvs = [[0, 0], [1, 0], [1, 1], [0, 1]]
    mesh.indices = [0, 1, 2, 0, 2, 3]
    assert mesh.vertex_count == 4 and mesh.triangle_count == 2
    np.testing.assert_array_equal(mesh.indices, [[0, 1, 2], [0, 2, 3]])
    scene = ibl.Scene()
    scene.meshes.append(mesh)
    scene.materials = [ibl.Material()]  # a plain list converts
    assert len(scene.materials) == 1 and scene.triangle_count() == 2
    bounds = scene.bounds()
    assert bounds.min == pytest.approx((0, 0, 0)) and bounds.max == pytest.approx((1, 1, 0))


def test_bad_mesh_arrays_are_errors():
    mesh = ibl.Mesh()
    with pytest.raises(ibl.Error, match=r"positions need shape \(n, 3\)"):
        mesh.positions = np.zeros((4, 2))
    with pytest.raises(ibl.Error, match="indices"):
        mesh.indices = [0, 1]
    with pytest.raises(ibl.Error, match="out of range"):
        mesh.indices = [0, 1, -2]


def test_saved_scene_loads_back_as_it_was(data_file, tmp_path):
    original = ibl.load_scene(data_file(CORNELL))
    original.materials[0].specular = (0.25, 0.2, 0.15)
    original.materials[0].shininess = 77.0
    original.materials[1].opacity = 0.4
    path = tmp_path / "cornell.obj"
    ibl.save_scene(original, path)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["cornell.mtl", "cornell.obj"]  # no scratch left
    loaded = ibl.load_scene(path)
    assert loaded.triangle_count() == original.triangle_count()
    assert loaded.bounds().min == pytest.approx(original.bounds().min, abs=1e-5)
    assert loaded.bounds().max == pytest.approx(original.bounds().max, abs=1e-5)
    by_name = {m.name: m for m in loaded.materials}
    for m in original.materials:
        back = by_name[m.name]
        assert back.diffuse == pytest.approx(m.diffuse, abs=1e-5)
        assert back.specular == pytest.approx(m.specular, abs=1e-5)
        assert back.emission == pytest.approx(m.emission, abs=1e-5)
        assert back.shininess == pytest.approx(m.shininess, rel=1e-5)
        assert back.opacity == pytest.approx(m.opacity, abs=1e-5)
    # The triangles themselves: the same set of corner positions, the same normals at them.
    def corners(scene):
        rows = [np.concatenate([np.asarray(mesh.positions)[np.asarray(mesh.indices)].reshape(-1, 3),
                                np.asarray(mesh.normals)[np.asarray(mesh.indices)].reshape(-1, 3)], 1)
                for mesh in scene.meshes]
        return np.unique(np.round(np.concatenate(rows), 4), axis=0)
    np.testing.assert_allclose(corners(loaded), corners(original), atol=2e-4)


def test_save_scene_refuses_what_it_cannot_write(tmp_path):
    scene = ibl.Scene()
    scene.meshes.append(ibl.Mesh())
    scene.materials.append(ibl.Material())
    with pytest.raises(ibl.Error, match=r"model\.gltf.*Wavefront OBJ"):
        ibl.save_scene(scene, tmp_path / "model.gltf")
    with pytest.raises(ibl.Error, match="no faces"):
        ibl.save_scene(scene, tmp_path / "model.obj")
    mesh = ibl.Mesh()
    mesh.positions = [[0, 0, 0], [1, 0, 0], [0, 1, 0]]
    mesh.normals = [[0, 0, 1]] * 3
    mesh.indices = [0, 1, 2]
    scene.meshes[0] = mesh
    with pytest.raises(ibl.Error, match="nowhere.*does not exist"):
        ibl.save_scene(scene, tmp_path / "nowhere" / "model.obj")
    assert list(tmp_path.iterdir()) == []


def test_a_plys_vertex_colours_come_in_linear(require_file, tmp_path):
    scene = ibl.load_scene(require_file(pathlib.Path("/usr/share/assimp/models/PLY/float-color.ply")))
    np.testing.assert_allclose(scene.meshes[0].colors, [[0, 0, 1]] * 3, atol=1e-6)
    # 8-bit colours are display values: 128 is sRGB's 0.2158 in linear light.
    ply = tmp_path / "grey.ply"
    ply.write_text("ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
                   "property uchar red\nproperty uchar green\nproperty uchar blue\nelement face 1\n"
                   "property list uchar int vertex_indices\nend_header\n"
                   "0 0 0 128 128 128\n1 0 0 255 0 0\n0 1 0 0 0 255\n3 0 1 2\n")
    colours = np.asarray(ibl.load_scene(ply).meshes[0].colors)
    np.testing.assert_allclose(sorted(colours.tolist()), sorted([[0.2158, 0.2158, 0.2158], [1, 0, 0], [0, 0, 1]]),
                               atol=2e-3)


def test_empty_scene_has_no_bounds():
    with pytest.raises(ibl.Error):
        ibl.Scene().bounds()


# --- cameras -------------------------------------------------------------------------------------


def test_view_matrix_puts_the_target_on_the_minus_z_axis():
    camera = ibl.Camera(position=(3, 4, 5), target=(1, 1, 1))
    view = camera.view_matrix()
    target = view @ np.array([1, 1, 1, 1.0])
    eye = view @ np.array([3, 4, 5, 1.0])
    np.testing.assert_allclose(eye[:3], 0, atol=1e-12)
    np.testing.assert_allclose(target[:2], 0, atol=1e-12)
    assert target[2] == pytest.approx(-math.sqrt(4 + 9 + 16))


def test_projection_matrix_maps_near_and_far_to_the_clip_range():
    projection = ibl.Camera(vertical_fov_degrees=60).projection_matrix(16 / 9, 0.5, 50.0)
    for z, ndc in ((-0.5, -1.0), (-50.0, 1.0)):
        clip = projection @ np.array([0, 0, z, 1.0])
        assert clip[2] / clip[3] == pytest.approx(ndc)
    # The top of the field of view at distance 1 lands on the top edge.
    clip = projection @ np.array([0, math.tan(math.radians(30)), -1, 1.0])
    assert clip[1] / clip[3] == pytest.approx(1.0)


def test_framing_looks_at_the_centre_from_front_right_above():
    bounds = ibl.Bounds((-1, 0, -2), (3, 2, 2))
    camera = ibl.Camera.framing(bounds)
    assert camera.target == pytest.approx(bounds.center())
    offset = np.subtract(camera.position, camera.target)
    assert offset[0] > 0 and offset[1] > 0 and offset[2] > 0
    radius = np.linalg.norm(np.subtract(bounds.max, bounds.min)) / 2
    assert np.linalg.norm(offset) == pytest.approx(radius / math.sin(math.radians(22.5)))


def test_coincident_camera_is_an_error():
    with pytest.raises(ibl.Error, match="coincide"):
        ibl.Camera(position=(1, 1, 1), target=(1, 1, 1)).view_matrix()


# --- the built-in sky ----------------------------------------------------------------------------


def test_sky_sun_is_where_sun_direction_says():
    options = ibl.SkyOptions(width=512)
    sun = ibl.sun_direction(options)
    assert np.linalg.norm(sun) == pytest.approx(1.0)
    # 15:00 UTC at 16.4 E in June: mid-afternoon, in the west (-X; north is -Z), high up.
    assert sun[0] < -0.5 and sun[1] > 0.3
    probe = ibl.make_sky_probe(options)
    assert (probe.width, probe.height) == (512, 256)
    brightest = ibl.compute_statistics(probe).brightest_direction
    assert math.degrees(math.acos(min(1.0, np.dot(brightest, sun)))) < 2.0
    zenith = probe.radiance_at((0, 1, 0))
    assert zenith[2] > zenith[0]  # a clear sky is blue overhead


def test_sky_at_night_has_the_sun_below_the_horizon():
    assert ibl.sun_direction(ibl.SkyOptions(hour_utc=1.0))[1] < 0
