"""Antialiasing of the deferred renderer: every pixel is lit once, and each MSAA sample takes the
radiance of a pixel that saw its own surface. Where two meshes meet at equal depth the samples of
each keep their own colour, and a part thinner than a pixel, which the one-sample G-buffer
misses between pixel centres, still shows in every pixel it crosses. Images are written under
pytest's tmp_path."""

import math

import numpy as np

import ibl

SIZE = 96


def polygon(corners, material) -> ibl.Mesh:
    """A convex polygon in the plane z (the corners' third coordinate), facing +Z."""
    mesh = ibl.Mesh()
    mesh.positions = [list(c) for c in corners]
    mesh.normals = [[0, 0, 1]] * len(corners)
    mesh.uvs = [[0, 0]] * len(corners)
    mesh.indices = [[0, k, k + 1] for k in range(1, len(corners) - 1)]
    mesh.material = material
    return mesh


def lambertian(albedo) -> ibl.Material:
    material = ibl.Material()
    material.diffuse = albedo
    material.specular = (0, 0, 0)
    return material


def render(scene, msaa, tmp_path, name):
    """The scene under one unshadowed light of irradiance 3 from +Z, no ambient, seen from z = 6."""
    rig = ibl.LightRig()
    light = ibl.PlacedLight()
    light.direction, light.intensity = (0.0, 0.0, 1.0), (3.0, 3.0, 3.0)
    rig.lights = [light]
    renderer = ibl.Renderer(ibl.RenderOptions(width=SIZE, height=SIZE, msaa_samples=msaa, shadowed_lights=0))
    renderer.set_scene(scene)
    renderer.set_lights(rig)
    camera = ibl.Camera(position=(0, 0, 6), target=(0, 0, 0))
    camera.vertical_fov_degrees = 40.0
    image = renderer.render(camera).array
    ibl.write_image(ibl.tonemap(image, "reinhard"), tmp_path / f"{name}.png")
    return image


RED, GREEN = np.array([0.8, 0.0, 0.0]), np.array([0.0, 0.8, 0.0])
PURE = 3.0 / math.pi * 0.8  # a full pixel of either colour, in its own channel


def test_two_meshes_meeting_at_equal_depth_keep_their_own_samples(gl, tmp_path):
    # A red and a green polygon side by side in one plane, meeting along a slanted line: every
    # row of the image crosses the line in a pixel partly red and partly green.
    k = 0.35  # the line x = k y
    scene = ibl.Scene()
    scene.materials.append(lambertian(tuple(RED)))
    scene.materials.append(lambertian(tuple(GREEN)))
    scene.meshes.append(polygon([(-3, -3, 0), (-3 * k, -3, 0), (3 * k, 3, 0), (-3, 3, 0)], 0))
    scene.meshes.append(polygon([(-3 * k, -3, 0), (3, -3, 0), (3, 3, 0), (3 * k, 3, 0)], 1))
    gl.make_current()

    def rows_with_mixed_pixels(image):
        mixed = (image[..., 0] > 0.15 * PURE) & (image[..., 1] > 0.15 * PURE)
        return mixed.any(axis=1).mean()

    four = render(scene, 4, tmp_path, "meeting_4x")
    one = render(scene, 1, tmp_path, "meeting_1x")
    # Away from the line the colours are exact.
    np.testing.assert_allclose(four[SIZE // 2, 4], RED / math.pi * 3.0, rtol=1e-3)
    np.testing.assert_allclose(four[SIZE // 2, SIZE - 5], GREEN / math.pi * 3.0, rtol=1e-3)
    assert rows_with_mixed_pixels(one) == 0.0  # the control: one sample a pixel mixes nothing
    assert rows_with_mixed_pixels(four) >= 0.6  # a line between two samples mixes nothing either


def test_a_part_thinner_than_a_pixel_shows_in_every_pixel_it_crosses(gl, tmp_path):
    # A green rod a third of a pixel wide, nearly level, a metre in front of a red wall: most of
    # its length falls between pixel centres, where the G-buffer sees only the wall.
    metres_per_pixel = 2 * 5 * math.tan(math.radians(20)) / SIZE  # at the rod, 5 m away
    width = metres_per_pixel / 3
    scene = ibl.Scene()
    scene.materials.append(lambertian(tuple(RED)))
    scene.materials.append(lambertian(tuple(GREEN)))
    scene.meshes.append(polygon([(-3, -3, 0), (3, -3, 0), (3, 3, 0), (-3, 3, 0)], 0))
    rise = 0.1  # over the rod's length, so it crosses the pixel rows at every height
    scene.meshes.append(polygon([(-1, -width / 2, 1), (1, rise - width / 2, 1), (1, rise + width / 2, 1),
                                 (-1, width / 2, 1)], 1))
    gl.make_current()
    image = render(scene, 4, tmp_path, "thin_rod")
    columns = range(int(SIZE / 2 - 0.8 / metres_per_pixel), int(SIZE / 2 + 0.8 / metres_per_pixel))
    green = np.array([image[:, c, 1].sum() for c in columns])  # the rod's light in each column
    # At least one of the four samples in each column lies on a band a third of a pixel wide (the
    # samples' rows are a quarter of a pixel apart), lit as the wall behind it is (same normal,
    # same light): a quarter of the pure colour or more, where the rod crosses from one pixel row
    # to the next too.
    assert green.min() >= 0.2 * PURE
    # And on average the rod covers a third of a pixel in each column.
    assert abs(green.mean() / PURE - 1 / 3) < 0.05
