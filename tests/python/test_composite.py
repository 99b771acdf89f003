"""`python -m ibl composite` end to end: the example job, its outputs, a bad job naming its field, and
the progress a composite reports (to a Python callable and on the command's stderr)."""

import json
import math
import pathlib
import re
import subprocess
import sys
import warnings

import numpy as np
import pytest

import ibl

EXAMPLE = pathlib.Path(__file__).resolve().parents[2] / "examples" / "composite_scene.py"


def test_the_example_finds_the_weight_it_was_made_with(tmp_path, blender_probe, run_cli):
    probe = blender_probe("courtyard")
    env_root = str(pathlib.Path(ibl.__file__).resolve().parents[1])
    made = subprocess.run([sys.executable, str(EXAMPLE), str(tmp_path), "--probe", str(probe)],
                          capture_output=True, text=True, env={"PYTHONPATH": env_root}, timeout=600)
    assert made.returncode == 0, made.stderr
    assert "near weight found: 20.000" in made.stdout

    result = run_cli("composite", tmp_path / "job.json", "--out", tmp_path / "cli.png", "--exr", tmp_path / "cli.exr")
    assert result.returncode == 0, result.stderr
    assert "weights: near 20" in result.stdout
    png = ibl.read_image(tmp_path / "cli.png").image
    assert (png.width, png.height) == (320, 240)
    assert (tmp_path / "cli.exr").stat().st_size > 0


def test_a_bad_job_names_its_field(tmp_path, run_cli):
    ibl.write_image(ibl.Image.from_array(np.full((48, 64, 3), 0.2, np.float32)), tmp_path / "local.exr")
    job = {"local_image": "local.exr",
           "camera": {"position": [0, 2.5, 3.5], "target": [0, 0.3, 0], "vertical_fov_degrees": 45,
                      "image_size": [640, 480]},
           "floor": {"albedo": [0.5, 0.5, 0.5]}}
    (tmp_path / "job.json").write_text(json.dumps(job))
    result = run_cli("composite", tmp_path / "job.json", "--out", tmp_path / "out.png")
    assert result.returncode == 2
    assert "job.json: camera.image_size" in result.stderr
    assert "Traceback" not in result.stderr


def small_job(folder: pathlib.Path) -> pathlib.Path:
    """A quick job: a 0.4 m box on a grey floor under a uniform sky, 64x48 pixels."""
    ibl.write_image(ibl.Image.from_array(np.full((48, 64, 3), 0.2, np.float32)), folder / "local.exr")
    ibl.write_image(ibl.Image.from_array(np.full((16, 32, 3), 0.05, np.float32)), folder / "sky.exr")
    corners = [(x, y, z) for x in (-0.2, 0.2) for y in (0.0, 0.4) for z in (-0.2, 0.2)]
    faces = ["1 2 4 3", "5 7 8 6", "1 5 6 2", "3 4 8 7", "1 3 7 5", "2 6 8 4"]  # Outwards.
    (folder / "box.mtl").write_text("newmtl stone\nKd 0.6 0.6 0.6\n")
    (folder / "box.obj").write_text("mtllib box.mtl\nusemtl stone\n" + "".join(f"v {x} {y} {z}\n" for x, y, z in corners) +
                                    "".join(f"f {f}\n" for f in faces))
    job = {"local_image": "local.exr",
           "camera": {"position": [0, 2.5, 3.5], "target": [0, 0.3, 0], "vertical_fov_degrees": 45},
           "distant": {"image": "sky.exr", "layout": "latlong"},
           "objects": [{"model": "box.obj"}],
           "floor": {"albedo": [0.5, 0.5, 0.5]},
           "radiosity": {"patch_size": 0.3}, "supersampling": 1}
    (folder / "job.json").write_text(json.dumps(job))
    return folder / "job.json"


def test_progress_reaches_one_without_going_back(tmp_path):
    calls = []
    ibl.composite_job(small_job(tmp_path), progress=lambda stage, fraction: calls.append((stage, fraction)))
    fractions = [fraction for _, fraction in calls]
    assert fractions == sorted(fractions)
    assert calls[-1] == ("done", 1.0)
    stages = list(dict.fromkeys(stage for stage, _ in calls))
    assert stages == ["with-objects solve", "without-objects solve", "shading", "done"]


def test_an_exception_in_the_progress_callable_stops_the_composite(tmp_path):
    job = small_job(tmp_path)

    def cancel(stage, fraction):
        if stage == "shading":
            raise KeyboardInterrupt  # What Ctrl-C raises in the callable.

    with pytest.raises(KeyboardInterrupt):
        ibl.composite_job(job, png=tmp_path / "out.png", progress=cancel)
    assert not (tmp_path / "out.png").exists()
    with pytest.raises(TypeError, match="progress: expected a callable"):
        ibl.composite_job(job, progress=42)
    # The module is still fine afterwards.
    assert ibl.composite_job(job)["layers"]["mask"].width == 64


def test_the_command_shows_progress_unless_quiet(tmp_path, run_cli):
    job = small_job(tmp_path)
    shown = run_cli("composite", job, "--out", tmp_path / "out.png")
    assert shown.returncode == 0, shown.stderr
    # Not a terminal: a plain line a stage, the last one done.
    lines = [line for line in shown.stderr.splitlines() if "%" in line]
    assert [line.split("% ", 1)[1] for line in lines] == ["with-objects solve", "without-objects solve", "shading", "done"]
    assert lines[-1] == "100% done"
    assert "\r" not in shown.stderr
    quiet = run_cli("composite", job, "--out", tmp_path / "out.png", "--quiet")
    assert quiet.returncode == 0, quiet.stderr
    assert quiet.stderr == ""
    assert "weights: near" in quiet.stdout


def test_a_lamp_whose_radiance_or_power_the_job_gives_emits_it(tmp_path):
    # A 0.2 m square bulb facing down 1.5 m above the floor beside the box, its radiance given
    # (the photograph's pixels there are the floor's 0.2): the result says what it emitted, and
    # the same power (Φ = π L A) is the same lamp.
    job = small_job(tmp_path)
    (tmp_path / "bulb.obj").write_text("o bulb\nv -0.1 0 -0.1\nv 0.1 0 -0.1\nv 0.1 0 0.1\nv -0.1 0 0.1\nf 1 2 3 4\n")
    spec = json.loads(job.read_text())
    lamp = {"model": "bulb.obj", "translation": [-0.8, 1.5, 0], "light_objects": ["bulb"]}
    results = []
    for emission in ({"radiance": [30, 20, 10]}, {"power": [30 * math.pi * 0.04, 20 * math.pi * 0.04, 10 * math.pi * 0.04]}):
        job.write_text(json.dumps({**spec, "lamps": [{**lamp, **emission}]}))
        results.append(ibl.composite_job(job))
    for facts in results:
        np.testing.assert_allclose(facts["lamp_rgb"][0], (30, 20, 10), rtol=1e-6)
    np.testing.assert_allclose(np.asarray(results[0]["layers"]["composite"]),
                               np.asarray(results[1]["layers"]["composite"]), rtol=1e-5, atol=1e-7)
    # The bulb lights the box: its layer is brighter than without the lamp, reddest where lit.
    job.write_text(json.dumps(spec))
    unlit = np.asarray(ibl.composite_job(job)["layers"]["object"])
    lit = np.asarray(results[0]["layers"]["object"])
    assert lit.mean() > 1.2 * unlit.mean()
    added = (lit - unlit).reshape(-1, 3).sum(axis=0)
    assert added[0] > added[1] > added[2] > 0


@pytest.mark.parametrize("emission, message", [
    ({"radiance": 1, "power": 1}, "lamps[0].power: give the lamp's radiance or its power, not both"),
    ({"radiance": [1, -1, 1]}, "lamps[0].radiance: must not be negative"),
    ({"power": 1e10}, "lamps[0].power: must be at most 1e9"),
    ({"radiance": [1, 2]}, "lamps[0].radiance: expected 3 numbers")])
def test_a_lamps_given_emission_is_checked(tmp_path, emission, message):
    job = small_job(tmp_path)
    (tmp_path / "bulb.obj").write_text("o bulb\nv -0.1 0 -0.1\nv 0.1 0 -0.1\nv 0.1 0 0.1\nv -0.1 0 0.1\nf 1 2 3 4\n")
    spec = json.loads(job.read_text())
    job.write_text(json.dumps({**spec, "lamps": [{"model": "bulb.obj", "light_objects": ["bulb"], **emission}]}))
    with pytest.raises(ibl.Error, match=re.escape(message)):
        ibl.composite_job(job)
    job.write_text(json.dumps({**spec, "weights": {"near": "auto"},
                               "lamps": [{"model": "bulb.obj", "light_objects": ["bulb"], "radiance": 1}]}))
    with pytest.raises(ibl.Error, match=re.escape('weights.near: "auto" would rescale the emission lamps[0] gives')):
        ibl.composite_job(job)


def test_a_lamp_the_distant_image_shows_is_counted_once(tmp_path):
    # The distant image is taken beside the objects, where the job's lamp stands: its pixels there
    # are the lamp, which emits and hides light in the model itself. The floor's light without the
    # objects is the same whether the distant image shows the lamp (here at its own radiance,
    # 30, against a sky of 0.05) or not (measured: within 2e-4 of what the lamp adds). Counted,
    # as they were, the lamp's pixels added a quarter of what the lamp itself adds; left out
    # without a margin round its outline (the look-ups are bilinear), 6 %.
    job = small_job(tmp_path)
    (tmp_path / "bulb.obj").write_text("o bulb\nv -0.1 0 -0.1\nv 0.1 0 -0.1\nv 0.1 0 0.1\nv -0.1 0 0.1\nf 1 2 3 4\n")
    spec = json.loads(job.read_text())
    bulb_at = np.array([-0.8, 1.5, 0.0])
    ibl.write_image(ibl.Image.from_array(np.full((128, 256, 3), 0.05, np.float32)), tmp_path / "clear.exr")
    clear = ibl.Probe.load(tmp_path / "clear.exr", layout="latlong")
    showing = np.full((128, 256, 3), 0.05, np.float32)
    for y in range(128):
        for x in range(256):
            d = np.array(clear.pixel_direction(x, y))
            if d[1] > 0:  # where the ray from the probe's place (the floor's centre) meets the bulb's plane
                hit = d * (bulb_at[1] / d[1])
                if abs(hit[0] - bulb_at[0]) < 0.1 and abs(hit[2]) < 0.1:
                    showing[y, x] = 30.0
    assert (showing > 1).sum() >= 4
    ibl.write_image(ibl.Image.from_array(showing), tmp_path / "showing.exr")
    lamp = {"model": "bulb.obj", "translation": bulb_at.tolist(), "light_objects": ["bulb"], "radiance": 30}

    def floor_light(image, lamps):
        job.write_text(json.dumps({**spec, "distant": {"image": image, "layout": "latlong"}, "lamps": lamps}))
        return np.asarray(ibl.composite_job(job)["layers"]["e2_without"])

    with_lamp_shown, with_lamp = floor_light("showing.exr", [lamp]), floor_light("clear.exr", [lamp])
    dark_lamp = floor_light("clear.exr", [{**lamp, "radiance": 0}])
    lamp_adds = (with_lamp - dark_lamp).mean()
    assert lamp_adds > 0.1 * dark_lamp.mean()
    assert abs((with_lamp_shown - with_lamp).mean()) < 0.01 * lamp_adds


def test_an_object_without_materials_is_named_in_a_warning(tmp_path):
    # small_job's box with its MTL composes without a warning; the same OBJ without the MTL's
    # lines is shaded grey 0.6, which the user should know.
    job = small_job(tmp_path)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        ibl.composite_job(job)
    box = tmp_path / "box.obj"
    box.write_text("".join(line + "\n" for line in box.read_text().splitlines() if not line.startswith(("mtllib", "usemtl"))))
    with pytest.warns(ibl.IblWarning, match=r"job.json: objects\[0\].model: box.obj gives no material .* grey 0.6 diffuse"):
        ibl.composite_job(job)


def test_a_distant_image_assumed_far_from_the_objects_warns(tmp_path):
    # distant.position left out is the floor's centre: said in the result, and a warning when the
    # objects stand well away from it; given, it is what the job says and nothing is said.
    job = small_job(tmp_path)
    spec = json.loads(job.read_text())
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        assert ibl.composite_job(job)["distant_position"] == pytest.approx((0, 0, 0))
    job.write_text(json.dumps({**spec, "objects": [{"model": "box.obj", "translation": [1.2, 0, 0]}]}))
    with pytest.warns(ibl.IblWarning, match=r"job.json: distant.position is not given, so the distant image is taken to be "
                                            r"from the floor's centre \(0, 0, 0\), 1 m from the objects"):
        ibl.composite_job(job)
    job.write_text(json.dumps({**spec, "objects": [{"model": "box.obj", "translation": [1.2, 0, 0]}],
                               "distant": {**spec["distant"], "position": [1.2, 0, 0]}}))
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        assert ibl.composite_job(job)["distant_position"] == pytest.approx((1.2, 0, 0))


@pytest.mark.parametrize("floor, warning", [
    ("uniform", None),
    ("two-toned", r"the \"auto\" fit \(floor.albedo\) leaves [0-9]+ % of the floor's light unexplained"),
    ("overexposed", r"floor.albedo estimated as \(0.95, 0.95, 0.95\), outside what floors reflect")])
def test_an_auto_fit_says_how_well_it_explains_the_floor(tmp_path, floor, warning):
    # small_job's sky (0.05) gives the open floor E = π 0.05: a photographed floor of 0.02 is
    # albedo 0.4, fitted exactly; one of 0.005 and 0.035 in halves is a textured floor the fit
    # leaves 60 % unexplained; one of 0.2 would reflect 4 times what reaches it.
    job = small_job(tmp_path)
    local = np.full((48, 64, 3), 0.2 if floor == "overexposed" else 0.02, np.float32)
    if floor == "two-toned":
        local[:, :32], local[:, 32:] = 0.005, 0.035
    ibl.write_image(ibl.Image.from_array(local), tmp_path / "local.exr")
    spec = json.loads(job.read_text())
    job.write_text(json.dumps({**spec, "floor": {}}))
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        facts = ibl.composite_job(job)
    messages = [str(w.message) for w in caught if issubclass(w.category, ibl.IblWarning)]
    if warning is None:
        assert facts["floor_albedo"] == pytest.approx((0.4, 0.4, 0.4), rel=0.05) and facts["fit_residual"] < 0.05
        assert messages == []
    else:
        assert any(re.search(warning, m) for m in messages), messages
        assert facts["fit_residual"] > (0.5 if floor == "two-toned" else 0.0)
