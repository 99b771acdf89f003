"""Glossy reflections of the probe (RenderOptions.reflections): a mirror sphere shows a probe's
bright patch where the reflected rays meet it, and a glossy surface under a uniform probe of
radiance L reflects L times its specular colour, as the lights' highlights would (the two are one
or the other, never both). Images are written under pytest's tmp_path."""

import math

import numpy as np
import pytest

import ibl
from test_shadows import uv_sphere

SIZE, FOV, DISTANCE = 160, 25.0, 6.0


def patch_probe(towards, degrees=8.0):
    """Black, with a red patch of radiance 5 within `degrees` of `towards` (DESIGN.md's lat-long)."""
    v, u = np.mgrid[0:256, 0:512]
    theta, phi = math.pi * (v + 0.5) / 256, 2 * math.pi * ((u + 0.5) / 512 - 0.5)
    d = np.stack([np.sin(theta) * np.sin(phi), np.cos(theta), -np.sin(theta) * np.cos(phi)], -1)
    image = np.zeros((256, 512, 3), np.float32)
    image[d @ np.asarray(towards) > math.cos(math.radians(degrees))] = (5.0, 0.0, 0.0)
    return ibl.Probe.from_array(image, "latlong")


def sphere_scene(specular, shininess, diffuse=(0.0, 0.0, 0.0)):
    material = ibl.Material()
    material.diffuse, material.specular, material.shininess = diffuse, specular, shininess
    scene = ibl.Scene()
    scene.meshes.append(uv_sphere((0, 0, 0), 1.0, 128, 64))
    scene.materials.append(material)
    return scene


def render(gl, scene, probe, reflections, tmp_path, name):
    gl.make_current()
    renderer = ibl.Renderer(ibl.RenderOptions(width=SIZE, height=SIZE, reflections=reflections))
    renderer.set_scene(scene)
    renderer.set_probe(probe)
    renderer.set_lights(ibl.place_lights(ibl.extract_lights(probe), scene.bounds()))
    camera = ibl.Camera(position=(0, 0, DISTANCE), target=(0, 0, 0))
    camera.vertical_fov_degrees = FOV
    image = renderer.render(camera).array
    ibl.write_image(ibl.tonemap(image, "reinhard"), tmp_path / f"{name}.png")
    return image


def reflected_rays():
    """Per pixel: whether its ray meets the unit sphere (away from the silhouette) and where the
    mirror sends it."""
    t = math.tan(math.radians(FOV / 2))
    y, x = np.mgrid[0:SIZE, 0:SIZE]
    d = np.stack([((x + 0.5) / SIZE * 2 - 1) * t, (1 - (y + 0.5) / SIZE * 2) * t, -np.ones(x.shape)], -1)
    d /= np.linalg.norm(d, axis=-1, keepdims=True)
    o = np.array([0.0, 0.0, DISTANCE])
    b = d @ o
    disc = b * b - (o @ o - 1.0)
    hit = disc > 0.05
    s = -b - np.sqrt(np.maximum(disc, 0))
    n = o + d * s[..., None]
    r = d - 2 * np.sum(d * n, -1, keepdims=True) * n
    return hit, r


def test_a_mirror_sphere_shows_the_probe_where_its_reflected_rays_go(gl, tmp_path):
    towards = np.array([1.0, 0.3, 0.2]) / np.linalg.norm([1.0, 0.3, 0.2])
    image = render(gl, sphere_scene((1, 1, 1), 1e5), patch_probe(towards), True, tmp_path, "mirror")
    hit, r = reflected_rays()
    red = image[..., 0] > 1.0
    expected = hit & (r @ towards > math.cos(math.radians(7)))   # inside the patch, a little in
    outside = hit & (r @ towards < math.cos(math.radians(10)))   # clear of it
    print(f"{expected.sum()} pixels see the patch; {red[expected].mean():.0%} of them red, "
          f"{red[outside].mean():.2%} red elsewhere")
    assert expected.sum() > 30
    assert red[expected].mean() > 0.9
    assert red[outside].mean() < 0.01


def test_reflections_of_a_uniform_probe_are_as_bright_as_the_lights_highlights(gl, tmp_path):
    # The highlight comes from the lights or from the prefiltered probe, never both: the two agree
    # on a uniform probe, where the lights sample the probe well, and the sphere's diffuse part
    # (black here) does not change.
    radiance, ks = 0.8, np.array([0.9, 0.6, 0.3])
    probe = ibl.Probe.from_array(np.full((64, 128, 3), radiance, np.float32), "latlong")
    hit, _ = reflected_rays()
    for shininess in (16.0, 64.0, 512.0):
        scene = sphere_scene(tuple(ks), shininess)
        lights = render(gl, scene, probe, False, tmp_path, f"lights_{shininess:g}")[hit].mean(axis=0)
        reflected = render(gl, scene, probe, True, tmp_path, f"reflections_{shininess:g}")[hit].mean(axis=0)
        print(f"s = {shininess:g}: lights' highlights {lights}, reflections {reflected}")
        np.testing.assert_allclose(reflected, lights, rtol=0.08)
        assert reflected[0] / reflected[2] == pytest.approx(ks[0] / ks[2], rel=0.01)  # ks's colour
