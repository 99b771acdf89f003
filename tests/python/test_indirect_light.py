"""The indirect-light bake (bake_indirect_light, docs/indirect-light.md) against known answers: the
furnace (a closed grey box lit inside by a point light), a lone floor that nothing reflects onto,
the form factor of a wall from the floor at its foot, the refined mesh's conformity, and what the
renderer adds of it. The path-traced comparison on a court is bench/compare_with_mitsuba.py."""

import collections
import math

import numpy as np
import pytest

import ibl

LUMINANCE = np.array([0.2126, 0.7152, 0.0722])


def quad(corners, material, name="quad") -> ibl.Mesh:
    """Two triangles over four corners, counter-clockwise seen from the side they face."""
    p = np.array(corners, float)
    normal = np.cross(p[1] - p[0], p[2] - p[0])
    mesh = ibl.Mesh()
    mesh.name = name
    mesh.positions = p
    mesh.normals = np.tile(normal / np.linalg.norm(normal), (4, 1))
    mesh.indices = [[0, 1, 2], [0, 2, 3]]
    mesh.material = material
    return mesh


def lambertian(albedo, opacity=1.0) -> ibl.Material:
    material = ibl.Material()
    material.diffuse = (albedo,) * 3 if np.isscalar(albedo) else tuple(albedo)
    material.specular = (0, 0, 0)
    material.opacity = opacity
    return material


def inside_of_cube(half, material) -> list:
    """The six faces of a cube of side 2 half about the origin, facing inwards."""
    h = half
    faces = [([(-h, -h, -h), (h, -h, -h), (h, -h, h), (-h, -h, h)], "floor"),
            ([(-h, h, -h), (-h, h, h), (h, h, h), (h, h, -h)], "ceiling"),
            ([(-h, -h, -h), (-h, -h, h), (-h, h, h), (-h, h, -h)], "left"),
            ([(h, -h, -h), (h, h, -h), (h, h, h), (h, -h, h)], "right"),
            ([(-h, -h, -h), (-h, h, -h), (h, h, -h), (h, -h, -h)], "back"),
            ([(-h, -h, h), (h, -h, h), (h, h, h), (-h, h, h)], "front")]
    # Wound so that each faces the centre.
    return [quad(c if np.dot(np.cross(np.subtract(c[1], c[0]), np.subtract(c[2], c[0])), c[0]) < 0 else c[::-1],
                 material, name) for c, name in faces]


def point_light(position, intensity) -> ibl.PlacedLight:
    light = ibl.PlacedLight()
    light.directional = False
    light.position = position
    light.direction = (0.0, 1.0, 0.0)
    light.intensity = (intensity,) * 3
    return light


def areas(mesh: ibl.Mesh) -> np.ndarray:
    """Each vertex's share of its mesh's area: a third of every triangle it is a corner of."""
    p, t = mesh.positions, mesh.indices
    a = 0.5 * np.linalg.norm(np.cross(p[t[:, 1]] - p[t[:, 0]], p[t[:, 2]] - p[t[:, 0]]), axis=1)
    share = np.zeros(len(p))
    for k in range(3):
        np.add.at(share, t[:, k], a / 3)
    return share


def furnace_box(albedo=0.5, intensity=1.0, half=1.0):
    scene = ibl.Scene()
    scene.materials.append(lambertian(albedo))
    for mesh in inside_of_cube(half, 0):
        scene.meshes.append(mesh)
    rig = ibl.LightRig()
    rig.lights = [point_light((0.0, 0.0, 0.0), intensity)]
    return scene, rig


@pytest.mark.parametrize("albedo", [0.5, 0.8])
def test_a_closed_box_lit_inside_reaches_the_furnace_answer(albedo):
    # Every watt the lamp sends, Φ = 4π I, lands on the walls, and each bounce returns ρ of it:
    # the walls' mean direct irradiance is Φ / A and their mean indirect irradiance ρ / (1 - ρ) times it.
    intensity, half = 1.0, 1.0
    scene, rig = furnace_box(albedo, intensity, half)
    baked, report = ibl.bake_indirect_light(scene, rig, ibl.IndirectLightOptions(spacing=0.2))
    direct_mean = 4 * math.pi * intensity / (24 * half * half)
    weights = np.concatenate([areas(m) for m in baked.meshes])
    indirect = np.concatenate([m.indirect_irradiance @ LUMINANCE for m in baked.meshes])
    mean = np.sum(indirect * weights) / np.sum(weights)
    expected = albedo / (1 - albedo) * direct_mean
    print(f"albedo {albedo}: mean indirect {mean:.4f}, furnace {expected:.4f}, {report.bounces} bounces, "
          f"{report.vertices} vertices")
    assert mean == pytest.approx(expected, rel=0.02)
    assert report.mean_direct == pytest.approx(direct_mean, rel=0.02)
    assert report.mean_indirect == pytest.approx(expected, rel=0.02)
    assert report.bounces >= 3


def test_nothing_reflects_onto_a_lone_floor():
    scene = ibl.Scene()
    scene.materials.append(lambertian(0.7))
    scene.meshes.append(quad([(-5, 0, -5), (-5, 0, 5), (5, 0, 5), (5, 0, -5)], 0, "floor"))
    rig = ibl.LightRig()
    rig.ambient = ibl.project_probe(ibl.Probe.from_array(np.full((32, 64, 3), 1.0, np.float32), "latlong"))
    baked, report = ibl.bake_indirect_light(scene, rig)
    assert np.all(baked.meshes[0].indirect_irradiance == 0.0)
    # The ambient of a uniform sky of radiance 1 gives the open floor E = π, by the rays that leave.
    assert report.mean_direct == pytest.approx(math.pi, rel=0.02)


def test_the_floor_at_a_walls_foot_receives_the_walls_radiosity_by_its_form_factor():
    # A black floor in front of a wide sunlit wall of height H: at distance d from it the floor
    # sees the wall (a strip, infinite along z) by F = (1 - d / sqrt(d^2 + H^2)) / 2, so its
    # indirect irradiance is B_wall F with B_wall = rho E_wall (the black floor returns nothing).
    height, wall_albedo, sun = 2.0, 0.6, np.array([-1.0, 0.5, 0.0]) / math.sqrt(1.25)
    scene = ibl.Scene()
    scene.materials.append(lambertian(0.0))
    scene.materials.append(lambertian(wall_albedo))
    scene.meshes.append(quad([(-4, 0, -20), (-4, 0, 20), (0, 0, 20), (0, 0, -20)], 0, "floor"))
    scene.meshes.append(quad([(0, 0, -20), (0, 0, 20), (0, height, 20), (0, height, -20)], 1, "wall"))
    rig = ibl.LightRig()
    light = ibl.PlacedLight()
    light.direction, light.intensity = sun.tolist(), (3.0, 3.0, 3.0)
    rig.lights = [light]
    baked, _ = ibl.bake_indirect_light(scene, rig, ibl.IndirectLightOptions(spacing=0.25))
    b_wall = wall_albedo * 3.0 * sun[0] * -1.0  # E_wall = I (n . l), n = (-1, 0, 0)
    floor = baked.meshes[0]
    x, z = floor.positions[:, 0], floor.positions[:, 2]
    indirect = floor.indirect_irradiance @ LUMINANCE
    form_factor = 0.5 * (1 + x / np.hypot(x, height))  # x = -d
    for d in (0.25, 0.5, 1.0, 2.0, 3.0):
        band = (np.abs(x + d) < 0.125) & (np.abs(z) < 15)
        assert band.sum() >= 40
        expected = b_wall * form_factor[band].mean()
        print(f"d {d}: indirect {indirect[band].mean():.4f}, B F {expected:.4f}")
        assert indirect[band].mean() == pytest.approx(expected, rel=0.03)


def test_the_refined_mesh_has_no_t_junctions_and_keeps_its_area():
    scene, rig = furnace_box(0.5)
    # One mesh of all six faces, sharing corners: the box is closed, so every edge of the refined
    # mesh must lie on exactly two triangles.
    box = ibl.Mesh()
    box.name = "box"
    box.positions = np.concatenate([m.positions for m in scene.meshes])
    box.normals = np.concatenate([m.normals for m in scene.meshes])
    box.indices = np.concatenate([m.indices + 4 * k for k, m in enumerate(scene.meshes)])
    box.material = 0
    scene.meshes = [box]
    spacing = 0.3
    baked, report = ibl.bake_indirect_light(scene, rig, ibl.IndirectLightOptions(spacing=spacing))
    mesh = baked.meshes[0]
    p, t = mesh.positions, mesh.indices
    assert report.triangles == len(t) > 12 * 4
    assert np.sum(areas(mesh)) == pytest.approx(24.0, rel=1e-5)
    key = {tuple(np.round(v, 5)): None for v in p}
    ids = {k: i for i, k in enumerate(key)}
    vertex = np.array([ids[tuple(np.round(v, 5))] for v in p])
    edges = collections.Counter()
    for tri in vertex[t]:
        for a, b in ((tri[0], tri[1]), (tri[1], tri[2]), (tri[2], tri[0])):
            edges[(min(a, b), max(a, b))] += 1
    assert set(edges.values()) == {2}
    lengths = [np.linalg.norm(p[t[:, k]] - p[t[:, (k + 1) % 3]], axis=1) for k in range(3)]
    assert np.max(lengths) <= spacing * (1 + 1e-5)
    assert len(mesh.indirect_irradiance) == len(p)


def test_the_renderer_adds_albedo_over_pi_times_the_baked_light(gl):
    albedo = 0.5
    scene, rig = furnace_box(albedo)
    baked, _ = ibl.bake_indirect_light(scene, rig, ibl.IndirectLightOptions(spacing=0.2))
    gl.make_current()
    renderer = ibl.Renderer(ibl.RenderOptions(width=64, height=64, msaa_samples=1))
    renderer.set_lights(rig)
    camera = ibl.Camera(position=(0, 0, 0.5), target=(0, 0, -1))
    camera.vertical_fov_degrees = 20.0
    renderer.set_scene(scene)
    without = renderer.render(camera).array.copy()
    renderer.set_scene(baked)
    with_indirect = renderer.render(camera).array.copy()
    # The middle of the back wall: what the bake left at the vertex nearest to it.
    back = next(m for m in baked.meshes if m.name == "back")
    nearest = np.argmin(np.linalg.norm(back.positions - np.array([0, 0, -1]), axis=1))
    expected = albedo / math.pi * back.indirect_irradiance[nearest]
    added = with_indirect[30:34, 30:34, :3].reshape(-1, 3) - without[30:34, 30:34, :3].reshape(-1, 3)
    np.testing.assert_allclose(added.mean(axis=0), expected, rtol=0.02)


def test_glass_neither_blocks_nor_receives_the_baked_light():
    # A glass pane between the sunlit wall and the floor changes nothing on the floor.
    scene = ibl.Scene()
    scene.materials.append(lambertian(0.5))
    scene.materials.append(lambertian(0.3, opacity=0.3))
    scene.meshes.append(quad([(-4, 0, -4), (-4, 0, 4), (4, 0, 4), (4, 0, -4)], 0, "floor"))
    scene.meshes.append(quad([(0, 0, -4), (0, 0, 4), (0, 2, 4), (0, 2, -4)], 0, "wall"))
    rig = ibl.LightRig()
    light = ibl.PlacedLight()
    light.direction, light.intensity = [-0.6, 0.8, 0.0], (3.0, 3.0, 3.0)
    rig.lights = [light]
    options = ibl.IndirectLightOptions(spacing=0.5)
    plain, _ = ibl.bake_indirect_light(scene, rig, options)
    scene.meshes.append(quad([(-0.5, 0, -4), (-0.5, 0, 4), (-0.5, 2, 4), (-0.5, 2, -4)], 1, "glass"))
    glazed, _ = ibl.bake_indirect_light(scene, rig, options)
    np.testing.assert_array_equal(glazed.meshes[0].indirect_irradiance, plain.meshes[0].indirect_irradiance)
    assert len(glazed.meshes[2].indirect_irradiance) == 0
    assert len(glazed.meshes[2].indices) == 2  # left as it was


@pytest.mark.parametrize("options, message", [
    (dict(rays=8), "rays must lie in 16..4096, not 8"),
    (dict(spacing=-1.0), "spacing must be 0 (automatic) or a positive length"),
    (dict(threshold=1.0), "threshold must lie in (0, 1)"),
])
def test_bad_options_are_refused_by_name(options, message):
    scene, rig = furnace_box()
    with pytest.raises(ibl.Error, match=message.replace("(", r"\(").replace(")", r"\)").replace(".", r"\.")):
        ibl.bake_indirect_light(scene, rig, ibl.IndirectLightOptions(**options))


def test_a_mesh_with_an_index_out_of_range_is_refused_by_name():
    scene, rig = furnace_box()
    mesh = scene.meshes[0]
    mesh.indices = [[0, 1, 7], [0, 2, 3]]
    scene.meshes[0] = mesh
    with pytest.raises(ibl.Error, match="mesh 'floor': index 7 is out of range \\(4 vertices\\)"):
        ibl.bake_indirect_light(scene, rig)


def test_a_scene_of_glass_alone_is_refused():
    scene = ibl.Scene()
    scene.materials.append(lambertian(0.3, opacity=0.5))
    scene.meshes.append(quad([(0, 0, 0), (1, 0, 0), (1, 1, 0), (0, 1, 0)], 0, "pane"))
    with pytest.raises(ibl.Error, match="no opaque triangles"):
        ibl.bake_indirect_light(scene, ibl.LightRig())


def test_the_render_job_bakes_by_default_and_its_file_keeps_the_choice(tmp_path):
    job = ibl.RenderJob()
    assert job.indirect
    job.indirect_light.spacing = 0.5
    job.indirect_light.rays = 64
    path = tmp_path / "job.json"
    ibl.save_render_job(job, path)
    again = ibl.load_render_job(path)
    assert again.indirect and again.indirect_light.spacing == 0.5 and again.indirect_light.rays == 64
    path.write_text('{"indirect": {"bake": false}}')
    assert not ibl.load_render_job(path).indirect
    path.write_text('{"indirect": {"rays": 8}}')
    with pytest.raises(ibl.Error, match="indirect.rays"):
        ibl.load_render_job(path)
