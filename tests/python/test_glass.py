"""Transparent materials: a glass pane (opacity below 1) in front of a coloured wall lets the
wall's colour through by its opacity and casts no shadow on it. Images are written under pytest's
tmp_path; a person can look at them there."""

import math

import numpy as np

import ibl

SIZE = 96


def square(z, half, material) -> ibl.Mesh:
    """A square in the plane z, facing +Z, spanning +-half in x and y."""
    mesh = ibl.Mesh()
    mesh.name = f"square at z = {z}"
    mesh.positions = [[-half, -half, z], [half, -half, z], [half, half, z], [-half, half, z]]
    mesh.normals = [[0, 0, 1]] * 4
    mesh.uvs = [[0, 0], [1, 0], [1, 1], [0, 1]]
    mesh.indices = [[0, 1, 2], [0, 2, 3]]
    mesh.material = material
    return mesh


def lambertian(albedo, opacity=1.0) -> ibl.Material:
    material = ibl.Material()
    material.diffuse = albedo
    material.specular = (0, 0, 0)
    material.opacity = opacity
    return material


def test_a_glass_pane_lets_the_walls_colour_through_by_its_opacity(gl, tmp_path):
    wall_albedo, glass_albedo, opacity = np.array([0.8, 0.1, 0.1]), np.array([0.3, 0.3, 0.3]), 0.3
    scene = ibl.Scene()
    scene.materials.append(lambertian(tuple(wall_albedo)))
    scene.materials.append(lambertian(tuple(glass_albedo), opacity))
    scene.meshes.append(square(0.0, 2.0, 0))  # the wall
    scene.meshes.append(square(1.0, 0.5, 1))  # the pane, a metre in front of its middle
    # A sun from behind the camera, slanted so an opaque pane's shadow would fall on the wall
    # beside the pane's image, and a uniform sky of radiance 0.2.
    sky = 0.2
    rig = ibl.LightRig()
    rig.ambient = ibl.project_probe(ibl.Probe.from_array(np.full((32, 64, 3), sky, np.float32), "latlong"))
    sun = ibl.PlacedLight()
    to_sun = np.array([0.0, 0.6, 0.8])
    sun.direction, sun.intensity = to_sun.tolist(), (2.0, 2.0, 2.0)
    rig.lights = [sun]

    gl.make_current()
    renderer = ibl.Renderer(ibl.RenderOptions(width=SIZE, height=SIZE))
    renderer.set_scene(scene)
    renderer.set_lights(rig)
    camera = ibl.Camera(position=(0, 0, 6), target=(0, 0, 0))
    camera.vertical_fov_degrees = 40.0
    image = renderer.render(camera).array
    ibl.write_image(ibl.tonemap(image, "reinhard"), tmp_path / "glass.png")

    irradiance = math.pi * sky + 2.0 * to_sun[2]  # both squares face +Z
    wall = wall_albedo / math.pi * irradiance
    glass = glass_albedo / math.pi * irradiance
    # Pixels through the pane's middle, and the wall where the pane's shadow would be: the sun
    # puts it 0.75 m lower, y from -1.25 to -0.25 m, of which below -0.6 m (the pane's image on the
    # wall, 6 m from the camera where the pane is 5) is seen beside the pane.
    half = SIZE // 2
    through = image[half - 4:half + 4, half - 4:half + 4].reshape(-1, 3)
    blended = opacity * glass + (1 - opacity) * wall
    np.testing.assert_allclose(through, np.broadcast_to(blended, through.shape), rtol=0.02)
    metres_per_pixel = 2 * 6 * math.tan(math.radians(20)) / SIZE  # on the wall
    below = half + int(round(0.95 / metres_per_pixel))
    shadow_spot = image[below - 2:below + 2, half - 4:half + 4].reshape(-1, 3)
    np.testing.assert_allclose(shadow_spot, np.broadcast_to(wall, shadow_spot.shape), rtol=0.02)
