"""The renderer from Python and `python3 -m ibl render` / `demo`: the known answer of a plane under
a uniform probe, the context's lifetime and thread rules, the command line end to end on the demo
and on a real model, and its bad input. Images are written under pytest's tmp_path; a person can
look at them there."""

import json
import math
import os
import pathlib
import subprocess
import sys
import threading
import warnings

import numpy as np
import pytest

import ibl

CORNELL = "models/cornellbox_obj/CornellBox-Original.obj"


@pytest.fixture
def current(gl):
    gl.make_current()
    return gl


def quad(half: float = 2.0) -> ibl.Mesh:
    """A square in the z = 0 plane facing +Z, spanning +-half."""
    mesh = ibl.Mesh()
    mesh.name = "plane"
    mesh.positions = [[-half, -half, 0], [half, -half, 0], [half, half, 0], [-half, half, 0]]
    mesh.normals = [[0, 0, 1]] * 4
    mesh.uvs = [[0, 0], [1, 0], [1, 1], [0, 1]]
    mesh.indices = [[0, 1, 2], [0, 2, 3]]
    return mesh


def plane_scene(albedo) -> ibl.Scene:
    material = ibl.Material()
    material.diffuse = albedo
    material.specular = (0, 0, 0)
    scene = ibl.Scene()
    scene.meshes.append(quad())
    scene.materials.append(material)
    return scene


def uniform_rig(radiance) -> ibl.LightRig:
    """A rig with no lights and the ambient of a uniform probe of `radiance` (irradiance pi L)."""
    probe = ibl.Probe.from_array(np.broadcast_to(np.float32(radiance), (32, 64, 3)), "latlong")
    rig = ibl.LightRig()
    rig.ambient = ibl.project_probe(probe)
    return rig


def luminance(rgb: np.ndarray) -> np.ndarray:
    return rgb @ np.array([0.2126, 0.7152, 0.0722])


# --- the renderer from Python --------------------------------------------------------------------


def test_uniform_probe_renders_radiance_times_albedo(current):
    radiance, albedo = np.array([0.5, 1.0, 2.0]), np.array([0.8, 0.5, 0.25])
    renderer = ibl.Renderer(ibl.RenderOptions(width=64, height=48))
    renderer.set_scene(plane_scene(albedo))
    renderer.set_lights(uniform_rig(radiance))
    image = renderer.render(ibl.Camera(position=(0, 0, 3), target=(0, 0, 0)))
    assert isinstance(image, ibl.Image) and (image.width, image.height, image.channels) == (64, 48, 3)
    pixels = image.array
    assert pixels.shape == (48, 64, 3) and pixels.dtype == np.float32
    relative = np.abs(pixels / (radiance * albedo) - 1.0)
    assert relative.max() < 0.02, relative.max()


def test_vertex_colours_multiply_the_albedo_across_the_triangles(current):
    # Under a uniform probe of radiance 1 a white Lambertian plane shows its albedo: with vertex
    # colours, each corner's colour, and their blend between.
    scene = plane_scene((1.0, 1.0, 1.0))
    mesh = scene.meshes[0]
    mesh.colors = [[0.8, 0.1, 0.1], [0.1, 0.8, 0.1], [0.1, 0.1, 0.8], [0.8, 0.8, 0.1]]
    scene.meshes[0] = mesh
    renderer = ibl.Renderer(ibl.RenderOptions(width=64, height=64))
    renderer.set_scene(scene)
    renderer.set_lights(uniform_rig((1, 1, 1)))
    # The plane spans +-2 m; a 90-degree view from 2 m shows exactly it.
    image = renderer.render(ibl.Camera(position=(0, 0, 2), vertical_fov_degrees=90)).array
    corners = {(63, 0): 0, (63, 63): 1, (0, 63): 2, (0, 0): 3}  # (row, column): vertex
    for (row, column), vertex in corners.items():
        np.testing.assert_allclose(image[row, column], mesh.colors[vertex], rtol=0.06, atol=0.01)
    middle = np.asarray(mesh.colors)[[0, 2]].mean(axis=0)  # on the diagonal the two triangles share
    np.testing.assert_allclose(image[32, 32], middle, rtol=0.06, atol=0.01)
    with pytest.raises(ibl.Error, match="3 colours for 4 vertices"):
        bad = plane_scene((1.0, 1.0, 1.0))
        m = bad.meshes[0]
        m.colors = [[1, 0, 0]] * 3
        bad.meshes[0] = m
        renderer.set_scene(bad)


def test_an_orthographic_view_is_as_tall_as_it_says_from_any_distance(current):
    # The 4 m plane in an 8 m tall orthographic view fills the middle half of the picture, the
    # same from 3 m as from 30 m; in perspective the nearer view would show it larger.
    renderer = ibl.Renderer(ibl.RenderOptions(width=64, height=64))
    renderer.set_scene(plane_scene((0.5, 0.5, 0.5)))
    renderer.set_lights(uniform_rig((1, 1, 1)))
    pictures = [renderer.render(ibl.Camera(position=(0, 0, d), orthographic_height=8.0)).array for d in (3.0, 30.0)]
    np.testing.assert_allclose(pictures[0], pictures[1], atol=1e-3)
    covered = luminance(pictures[0]) > 0.25
    assert covered[16:48, 16:48].all() and not covered[:15].any() and not covered[:, 49:].any()
    np.testing.assert_allclose(pictures[0][20:44, 20:44], 0.5, rtol=0.02)


def test_one_directional_light_follows_the_cosine_law(current):
    albedo, irradiance, theta = 0.6, 3.0, math.radians(60)
    rig = ibl.LightRig()
    light = ibl.PlacedLight()
    light.direction = (math.sin(theta), 0.0, math.cos(theta))
    light.intensity = (irradiance,) * 3
    rig.lights = [light]
    renderer = ibl.Renderer(ibl.RenderOptions(width=32, height=32, shadowed_lights=0))
    renderer.set_scene(plane_scene((albedo,) * 3))
    renderer.set_lights(rig)
    pixels = renderer.render(ibl.Camera(position=(0, 0, 3), target=(0, 0, 0))).array
    np.testing.assert_allclose(pixels, albedo / math.pi * irradiance * math.cos(theta), rtol=0.01)


def test_options_can_change_between_renders(current):
    renderer = ibl.Renderer(ibl.RenderOptions(width=32, height=16))
    renderer.set_scene(plane_scene((0.5, 0.5, 0.5)))
    renderer.set_lights(uniform_rig((1, 1, 1)))
    camera = ibl.Camera(position=(0, 0, 3), target=(0, 0, 0))
    assert renderer.render(camera).array.shape == (16, 32, 3)
    renderer.options = ibl.RenderOptions(width=20, height=10, msaa_samples=1)
    assert renderer.options.width == 20
    assert renderer.render(camera).array.shape == (10, 20, 3)


def test_background_shows_the_probe(current):
    # Looking straight up past a plane far below: every pixel is the sky's radiance there.
    sky = ibl.make_sky_probe(ibl.SkyOptions(width=256))
    renderer = ibl.Renderer(ibl.RenderOptions(width=16, height=16, background=True))
    renderer.set_scene(plane_scene((0.5, 0.5, 0.5)))
    renderer.set_lights(uniform_rig((1, 1, 1)))
    renderer.set_probe(sky)
    camera = ibl.Camera(position=(0, 0, 100), target=(0, 1, 100), up=(0, 0, -1), vertical_fov_degrees=10)
    centre = renderer.render(camera).array[8, 8]
    np.testing.assert_allclose(centre, sky.radiance_at((0, 1, 0)), rtol=0.05)


def test_bad_options_are_errors(current):
    for options, pattern in ((ibl.RenderOptions(width=0, height=10), "render size 0x10"),
                             (ibl.RenderOptions(width=100000, height=10), "render size 100000x10"),
                             (ibl.RenderOptions(msaa_samples=0), "msaa_samples")):
        with pytest.raises(ibl.Error, match=pattern):
            ibl.Renderer(options)
    renderer = ibl.Renderer(ibl.RenderOptions(width=8, height=8))
    with pytest.raises(ibl.Error, match="no scene"):
        renderer.render(ibl.Camera())
    with pytest.raises(ibl.Error, match="no vertices|no faces|empty"):
        renderer.set_scene(ibl.Scene())


def test_no_current_context_is_an_error():
    # A fresh thread has no context current; the renderer says what to do.
    errors = []

    def make():
        try:
            ibl.Renderer(ibl.RenderOptions(width=8, height=8))
        except ibl.Error as error:
            errors.append(str(error))

    thread = threading.Thread(target=make)
    thread.start()
    thread.join()
    assert errors and "no OpenGL context is current" in errors[0] and "HeadlessGLContext" in errors[0]


def test_a_renderer_is_bound_to_its_contexts_thread(current):
    renderer = ibl.Renderer(ibl.RenderOptions(width=8, height=8))
    renderer.set_scene(plane_scene((0.5, 0.5, 0.5)))
    errors = []

    def render_elsewhere():
        try:
            renderer.render(ibl.Camera())
        except ibl.Error as error:
            errors.append(str(error))

    thread = threading.Thread(target=render_elsewhere)
    thread.start()
    thread.join()
    assert errors and "one thread at a time" in errors[0]
    renderer.render(ibl.Camera(position=(0, 0, 3)))  # still fine here


def test_context_manager_closes_the_context_and_its_renderers():
    with ibl.HeadlessGLContext.create() as context:
        assert context.description and not context.closed
        renderer = ibl.Renderer(ibl.RenderOptions(width=8, height=8))
        renderer.set_scene(plane_scene((0.5, 0.5, 0.5)))
        renderer.render(ibl.Camera(position=(0, 0, 3)))
    assert context.closed
    with pytest.raises(ibl.Error, match="closed"):
        renderer.render(ibl.Camera(position=(0, 0, 3)))
    with pytest.raises(ibl.Error, match="closed"):
        context.make_current()
    context.close()  # twice: nothing


def test_release_leaves_the_thread_without_a_context(current):
    # For a host with a GLX window (VTK, FreeCAD): EGL's current context must be given up first.
    import ctypes
    egl = ctypes.CDLL("libEGL.so.1")
    egl.eglGetCurrentContext.restype = ctypes.c_void_p
    renderer = ibl.Renderer(ibl.RenderOptions(width=8, height=8))
    renderer.set_scene(plane_scene((0.5, 0.5, 0.5)))
    renderer.set_lights(uniform_rig((1, 1, 1)))
    assert egl.eglGetCurrentContext()
    current.release()
    assert not egl.eglGetCurrentContext()
    current.release()  # twice: nothing
    # The renderer takes its context up again.
    np.testing.assert_allclose(renderer.render(ibl.Camera(position=(0, 0, 3))).array, 0.5, rtol=0.02)
    assert egl.eglGetCurrentContext()


def test_two_contexts_keep_their_renderers_apart(current):
    # A renderer made in one context keeps drawing there after another one was made current.
    first = ibl.Renderer(ibl.RenderOptions(width=8, height=8))
    first.set_scene(plane_scene((0.5, 0.5, 0.5)))
    first.set_lights(uniform_rig((1, 1, 1)))
    with ibl.HeadlessGLContext.create():
        second = ibl.Renderer(ibl.RenderOptions(width=8, height=8))
        second.set_scene(plane_scene((0.2, 0.2, 0.2)))
        second.set_lights(uniform_rig((1, 1, 1)))
        camera = ibl.Camera(position=(0, 0, 3))
        np.testing.assert_allclose(first.render(camera).array, 0.5, rtol=0.02)
        np.testing.assert_allclose(second.render(camera).array, 0.2, rtol=0.02)
        del second


def test_many_renders_keep_memory_flat(current):
    renderer = ibl.Renderer(ibl.RenderOptions(width=32, height=32, msaa_samples=1))
    renderer.set_scene(plane_scene((0.5, 0.5, 0.5)))
    renderer.set_lights(uniform_rig((1, 1, 1)))
    camera = ibl.Camera(position=(0, 0, 3))

    def rss_kib() -> int:
        with open("/proc/self/status") as status:
            return next(int(line.split()[1]) for line in status if line.startswith("VmRSS:"))

    for _ in range(20):
        renderer.render(camera)
    before = rss_kib()
    for _ in range(200):
        renderer.render(camera)
    assert rss_kib() - before < 20_000


# --- the command line ----------------------------------------------------------------------------


def read(path: pathlib.Path) -> np.ndarray:
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", ibl.IblWarning)  # an 8-bit PNG is linearised from sRGB
        return ibl.read_image(path).image.array


def test_render_demo_end_to_end(run_cli, tmp_path):
    png, exr = tmp_path / "render.png", tmp_path / "render.exr"
    result = run_cli("render", "--size", "320x180", "--out", png, "--exr", exr)
    assert result.returncode == 0, result.stderr
    for stage in ("building the demo cloister", "making the sky", "extracting 256 lights", "creating the OpenGL context",
                  "uploading", "rendering 320 x 180", "tone mapping (aces, on the GPU)", "writing"):
        assert stage in result.stderr, stage
    assert "llvmpipe" in result.stderr or "OpenGL" in result.stderr or "Core Profile" in result.stderr
    assert f"wrote {png}" in result.stdout and f"wrote {exr}" in result.stdout
    display, hdr = read(png), read(exr)
    assert display.shape == (180, 320, 3) and hdr.shape == (180, 320, 3)
    assert np.isfinite(hdr).all() and (hdr >= 0).all()
    # The overview camera looks down on the cloister: the probe's horizon behind it at the top
    # (the background is on for the built-in sky), the grass and the outer wall at the bottom.
    top, bottom = hdr[:10].reshape(-1, 3), hdr[-10:].reshape(-1, 3)
    assert luminance(top).min() > 1.0  # never the black of an empty background
    assert np.ptp(top, axis=0).max() < 0.2 * top.mean()  # smooth sky, no geometry
    background = np.abs(bottom - top.mean(axis=0)).max(axis=1) < 0.01
    assert background.mean() < 0.2  # the ground square ends only in the very corners
    green = (bottom[:, 1] > bottom[:, 0]) & (bottom[:, 1] > bottom[:, 2])
    assert green.mean() > 0.3
    # Well exposed: the display image is neither dark nor blown out.
    assert 0.15 < luminance(display).mean() < 0.7
    assert (display.max(axis=2) > 0.99).mean() < 0.02


def test_render_demo_courtyard_has_the_sky_up(run_cli, tmp_path):
    png = tmp_path / "courtyard.png"
    result = run_cli("render", "--camera", "courtyard", "--size", "160x90", "--shadow-map", "1024", "--out", png)
    assert result.returncode == 0, result.stderr
    image = read(png)
    sky, ground = image[:8].reshape(-1, 3), image[-8:].reshape(-1, 3)
    assert (sky[:, 2] > sky[:, 0]).all()  # blue above
    assert luminance(sky).mean() > luminance(ground).mean() * 0.8
    assert (ground[:, 1] > ground[:, 2]).mean() > 0.5  # grass and paving below, not sky


def test_render_job_file_gives_the_flags_picture(run_cli, blender_probe, tmp_path):
    flags = tmp_path / "flags.exr"
    probe = blender_probe("sunset")
    result = run_cli("render", "--probe", probe, "--rotation", "30", "--method", "lloyd", "--lights", "24",
                     "--shadows", "-1", "--shadow-map", "512", "--size", "96x54", "--camera", "courtyard",
                     "--tonemap", "reinhard", "--out", tmp_path / "flags.png", "--exr", flags)
    assert result.returncode == 0, result.stderr
    job = tmp_path / "job.json"
    job.write_text(json.dumps({
        "probe": str(probe), "probe_options": {"rotation_degrees": 30},
        "lights": {"method": "lloyd", "count": 24},
        "render": {"width": 96, "height": 54, "shadowed_lights": -1, "shadow_map_size": 512},
        "camera": "courtyard", "tone": {"op": "reinhard", "auto_exposure": True},
        "image": "job.png", "hdr": "job.exr"}))
    result = run_cli("render", "--job", job)
    assert result.returncode == 0, result.stderr
    assert f"wrote {tmp_path / 'job.png'}" in result.stdout  # relative to the job file's folder
    assert np.array_equal(read(tmp_path / "job.exr"), read(flags))
    assert np.array_equal(read(tmp_path / "job.png"), read(tmp_path / "flags.png"))
    # Only where the images go may be said beside a job file.
    assert_user_error(run_cli("render", "--job", job, "--size", "64x64"), "--size cannot be given beside it")
    job.write_text(json.dumps({"lights": {"count": 49}}))
    assert_user_error(run_cli("render", "--job", job, "--out", tmp_path / "x.png"),
                      "job.json: lights: median-cut makes 2^k lights; 49 is not a power of two")


def test_a_saved_job_loads_back_as_the_same_job(tmp_path):
    job = ibl.RenderJob()
    job.model = tmp_path / "model.obj"
    job.model_options.up_axis = "z"
    job.model_options.scale = 0.001
    job.sky.latitude_degrees, job.sky.month, job.sky.hour_utc = 51.5, 12, 9.25
    job.probe_options.rotation_degrees, job.probe_options.intensity = 35.0, 2.5
    job.lights.method = ibl.parse_method("lloyd")
    job.lights.count = 24
    job.rig.radius_factor = 3.0
    job.rig.ambient = False
    job.render.width, job.render.height, job.render.shadowed_lights = 320, 200, 16
    job.render.reflections = True
    job.background = False
    job.view = ibl.Camera(position=(1, 2, 3), target=(0, 1, 0), up=(0, 1, 0), vertical_fov_degrees=35,
                          near_plane=0.5, far_plane=80, orthographic_height=6.5)
    job.tone.op = ibl.parse_tone_operator("reinhard-local")
    job.tone.exposure = -1.5
    job.image = tmp_path / "out.png"
    path = tmp_path / "job.json"
    ibl.save_render_job(job, path)
    back = ibl.load_render_job(path)
    assert ibl.render_job_to_json(back) == ibl.render_job_to_json(job)
    # And field by field, so that writer and reader cannot be wrong together.
    assert back.model == job.model and back.model_options.up_axis == "z" and back.model_options.scale == 0.001
    assert (back.sky.latitude_degrees, back.sky.month, back.sky.hour_utc) == (51.5, 12, 9.25)
    assert (back.probe_options.rotation_degrees, back.probe_options.intensity) == (35.0, 2.5)
    assert ibl.method_name(back.lights.method) == "lloyd" and back.lights.count == 24
    assert back.rig.radius_factor == 3.0 and back.rig.ambient is False
    assert (back.render.width, back.render.height, back.render.shadowed_lights) == (320, 200, 16)
    assert back.render.reflections and back.background is False
    assert back.view.position == pytest.approx((1, 2, 3)) and back.view.vertical_fov_degrees == 35
    assert (back.view.near_plane, back.view.far_plane, back.view.orthographic_height) == (0.5, 80, 6.5)
    assert ibl.tone_operator_name(back.tone.op) == "reinhard-local" and back.tone.exposure == -1.5
    assert back.image == job.image and back.hdr is None and back.probe is None
    # The defaults travel as well: a default job comes back as one.
    ibl.save_render_job(ibl.RenderJob(), path)
    assert ibl.render_job_to_json(ibl.load_render_job(path)) == ibl.render_job_to_json(ibl.RenderJob())
    assert sorted(p.name for p in tmp_path.iterdir()) == ["job.json"]  # no temporary left
    with pytest.raises(ibl.Error, match="nowhere"):
        ibl.save_render_job(job, tmp_path / "nowhere" / "job.json")


def test_render_hdr_only_with_the_papers_brightest_lights(run_cli, tmp_path):
    exr = tmp_path / "render.exr"
    result = run_cli("render", "--method", "brightest", "--size", "64x36", "--shadow-map", "256", "--exr", exr)
    assert result.returncode == 0, result.stderr
    assert "extracting 49 lights (brightest)" in result.stderr  # the first paper's count, as `lights` takes
    # What the renderer used: 49 lights in 32 groups, every one shadowed.
    assert "32 light groups, 49 lights shadowed (32 shadow maps of 256^2), 4x MSAA" in result.stderr
    assert f"wrote {exr} (linear HDR RGB, 64 x 36, the demo scene, camera 'overview', 49 brightest lights;" in result.stdout
    assert read(exr).shape == (36, 64, 3)


def test_without_the_ambient_only_the_lights_light_the_scene(gl, run_cli, tmp_path):
    # The paper's 49 brightest pixels leave most of the sky's light to the residual ambient: the
    # rig without it has none, the picture is darker, and what remains is the lights' alone.
    probe = ibl.make_sky_probe()
    lights = ibl.extract_lights(probe, method="brightest")
    bounds = ibl.Bounds((-1, 0, -1), (1, 2, 1))
    with_ambient = ibl.place_lights(lights, bounds)
    options = ibl.RigOptions()
    options.ambient = False
    alone = ibl.place_lights(lights, bounds, options)
    assert np.abs(np.asarray(with_ambient.ambient.coefficients)).max() > 0
    assert np.abs(np.asarray(alone.ambient.coefficients)).max() == 0
    assert len(alone.lights) == len(with_ambient.lights)
    images = {}
    for flag in ("--ambient", "--no-ambient"):
        exr = tmp_path / f"{flag}.exr"
        result = run_cli("render", "--method", "brightest", "--size", "64x36", "--shadow-map", "256", flag, "--exr", exr)
        assert result.returncode == 0, result.stderr
        images[flag] = read(exr)
    assert images["--no-ambient"].mean() < 0.9 * images["--ambient"].mean()
    assert (images["--no-ambient"] <= images["--ambient"] + 1e-3).mean() > 0.99  # light only taken away


def test_probe_intensity_scales_the_linear_render(run_cli, tmp_path):
    # Light is linear: the probe twice as bright makes every pixel of the HDR image twice as bright,
    # for the built-in sky as for a file.
    plain, doubled = tmp_path / "plain.exr", tmp_path / "doubled.exr"
    common = ["--size", "64x36", "--shadow-map", "256"]
    assert run_cli("render", *common, "--exr", plain).returncode == 0
    assert run_cli("render", *common, "--intensity", "2", "--exr", doubled).returncode == 0
    np.testing.assert_allclose(read(doubled), 2 * read(plain), rtol=1e-4, atol=1e-6)
    assert_user_error(run_cli("render", *common, "--intensity", "0", "--exr", doubled),
                      "probe_options.intensity must be a positive number")


def test_render_with_reflections_from_the_command_line_and_a_job_file(run_cli, tmp_path):
    # The flag and the job's render.reflections reach the renderer: the same picture either way,
    # and not the one without reflections (the demo's tiles and stone have highlights).
    common = ["--size", "64x36", "--shadow-map", "256"]
    flag, job_exr, plain = tmp_path / "flag.exr", tmp_path / "job.exr", tmp_path / "plain.exr"
    assert run_cli("render", *common, "--reflections", "--exr", flag).returncode == 0
    assert run_cli("render", *common, "--exr", plain).returncode == 0
    job = tmp_path / "job.json"
    job.write_text(json.dumps({"render": {"width": 64, "height": 36, "shadow_map_size": 256, "reflections": True}}))
    result = run_cli("render", "--job", job, "--exr", job_exr)
    assert result.returncode == 0, result.stderr
    np.testing.assert_allclose(read(job_exr), read(flag), rtol=1e-5, atol=1e-6)
    assert np.abs(read(flag) - read(plain)).max() > 1e-3
    assert_user_error(run_cli("render", "--size", "64x36"), "give --out FILE", "--exr FILE")


def test_render_job_from_python_reports_every_stage(tmp_path):
    job = ibl.RenderJob()
    job.render.width, job.render.height = 64, 36
    job.render.shadow_map_size = 256
    job.lights.count = 8
    job.sky.width = 64
    job.hdr = tmp_path / "render.exr"
    assert job.image is None and job.model is None
    steps = []
    result = ibl.run_render_job(job, progress=steps.append)
    assert [s.done for s in steps] == [False, True] * 9  # the indirect light's bake among them
    assert result.report.shadow_map_size == 256 and result.report.shadow_map_updates == 1
    assert [s.fraction for s in steps[::2]] == [i / 9 for i in range(9)]
    assert result.model == "the demo scene" and len(result.lights) == 8
    assert np.array_equal(read(tmp_path / "render.exr"), np.asarray(result.hdr))
    job.lights.count = 6
    with pytest.raises(ibl.Error, match="lights: median-cut makes 2.k lights; 6 is not a power of two"):
        ibl.validate(job)


def test_render_job_renders_a_scene_the_caller_holds(tmp_path):
    # A front end's own model (FreeCAD's shapes): a white floor under the built-in sky, seen
    # from above; every pixel is floor, lit by the sky's whole upper hemisphere.
    floor = ibl.Mesh()
    floor.positions = [[-50, 0, -50], [50, 0, -50], [50, 0, 50], [-50, 0, 50]]
    floor.normals = [[0, 1, 0]] * 4
    floor.indices = [[0, 2, 1], [0, 3, 2]]
    scene = ibl.Scene()
    scene.name = "held floor"
    scene.materials.append(ibl.Material())
    scene.meshes.append(floor)
    job = ibl.RenderJob()
    job.render.width, job.render.height = 32, 24
    job.lights.count = 16
    job.sky.width = 64
    job.background = False
    job.view = ibl.Camera(position=(0, 10, 0.01), target=(0, 0, 0))
    steps = []
    result = ibl.run_render_job(job, progress=steps.append, scene=scene)
    assert steps[0].stage == "taking the scene 'held floor'" and result.model == "held floor"
    assert len(steps) == 18
    hdr = np.asarray(result.hdr)
    assert hdr.min() > 0.2 * hdr.max() > 0  # the floor fills the frame, lit
    empty = ibl.Scene()
    empty.name = "nothing"
    with pytest.raises(ibl.Error, match="the scene 'nothing' has no triangles"):
        ibl.run_render_job(job, scene=empty)
    job.model = tmp_path / "model.obj"
    with pytest.raises(ibl.Error, match="given with a scene to render; leave model empty"):
        ibl.run_render_job(job, scene=scene)


def test_render_real_model_with_a_probe(run_cli, data_file, blender_probe, tmp_path):
    png, exr = tmp_path / "cornell.png", tmp_path / "cornell.exr"
    result = run_cli("render", data_file(CORNELL), "--probe", blender_probe("sunrise"), "--size", "160x120",
                     "--lights", "16", "--shadows", "4", "--shadow-map", "512", "--msaa", "1",
                     "--tonemap", "gamma", "--out", png, "--exr", exr)
    assert result.returncode == 0, result.stderr
    assert "loading model" in result.stderr and "36 triangles" in result.stderr
    assert "three-quarter view" in result.stdout  # the file has no camera: framed from its bounds
    hdr = read(exr)
    covered = luminance(hdr) > 0
    # No background for a probe unless asked: the box covers the middle, the corners are empty.
    assert covered[60, 80] and not covered[0, 0]
    assert 0.2 < covered.mean() < 0.95
    assert read(png).shape == (120, 160, 3)


def test_render_with_a_camera_view(run_cli, data_file, blender_probe, tmp_path):
    # Looking into the box's open front: the room fills the view, red wall left, green right.
    png, exr = tmp_path / "front.png", tmp_path / "front.exr"
    result = run_cli("render", data_file(CORNELL), "--probe", blender_probe("sunrise"), "--camera",
                     "0,1,3.5:0,1,0:40", "--size", "64x64", "--lights", "8", "--shadows", "0", "--out", png,
                     "--exr", exr)
    assert result.returncode == 0, result.stderr
    assert "camera 'command line'" in result.stdout
    hdr = read(exr)
    assert (luminance(hdr) > 0).all()  # the room fills the view
    left, right = hdr[32, 4], hdr[32, 59]
    assert left[0] > 2 * left[1]  # the red wall on the left
    assert right[1] > 2 * right[0]  # the green wall on the right


def assert_user_error(result, *fragments):
    assert result.returncode == 2, (result.returncode, result.stderr)
    assert "ibl: error:" in result.stderr
    for fragment in fragments:
        assert fragment in result.stderr, (fragment, result.stderr)
    assert "Traceback" not in result.stderr


def test_render_bad_input_exits_2_with_clear_messages(run_cli, tmp_path):
    out = tmp_path / "x.png"
    assert_user_error(run_cli("render", tmp_path / "missing.obj", "--out", out), "missing.obj")
    assert_user_error(run_cli("render", "--size", "0x0", "--out", out), "--size 0x0", "1 to 16384")
    assert_user_error(run_cli("render", "--size", "100000x10", "--out", out), "--size 100000x10")
    assert_user_error(run_cli("render", "--size", "big", "--out", out), "WIDTHxHEIGHT")
    assert_user_error(run_cli("render", "--camera", "1,2:3", "--out", out),
                      "px,py,pz:tx,ty,tz[:fov[:ux,uy,uz]]", "overview, courtyard")
    assert_user_error(run_cli("render", "--lights", "49", "--out", out), "lights: median-cut", "49", "32 or 64")
    assert_user_error(run_cli("render", "--out", tmp_path / "x.exr"), "display image")
    assert_user_error(run_cli("render", "--out", tmp_path / "no" / "x.png"), "does not exist")
    assert_user_error(run_cli("render", "--sky-date", "21.6.2026", "--out", out), "YYYY-MM-DD")
    assert not out.exists()


def test_render_without_a_gl_driver_says_so(tmp_path):
    # GLVND finds no vendor library: the context's own message, exit status 2.
    package_root = str(pathlib.Path(ibl.__file__).resolve().parents[1])
    env = {**os.environ, "__EGL_VENDOR_LIBRARY_FILENAMES": "/nonexistent.json",
           "PYTHONPATH": os.pathsep.join([package_root, os.environ.get("PYTHONPATH", "")])}
    result = subprocess.run([sys.executable, "-m", "ibl", "render", "--size", "32x18", "--out", tmp_path / "x.png"],
                            capture_output=True, text=True, env=env, timeout=600)
    assert_user_error(result, "no EGL display")


def test_demo_renders_the_cloister(run_cli, tmp_path):
    out = tmp_path / "demo"
    result = run_cli("demo", "--out", out, "--size", "160x90")
    assert result.returncode == 0, result.stderr
    for name in ("render.png", "render.exr", "lights.json", "lights.png"):
        assert (out / name).stat().st_size > 0, name
        assert str(out / name) in result.stdout
    lights = ibl.LightSet.load(out / "lights.json")
    assert lights.method == "median-cut" and len(lights) == 256
    assert read(out / "render.png").shape == (90, 160, 3)
