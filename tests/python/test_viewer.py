"""`python -m ibl view` end to end: the GLFW viewer run for a few frames under xvfb-run, driven by
scripted keys, its last frame written as a PNG and checked; and the error without a display."""

import os
import pathlib
import subprocess
import sys

import numpy as np
import pytest

import ibl

MODELS = pathlib.Path("/usr/share/assimp/models")


@pytest.fixture
def view(run_cli_on_display):
    """view(*args): `python -m ibl view ARGS` under xvfb-run, the CompletedProcess."""
    return lambda *args: run_cli_on_display("view", *args)


def display_image(path) -> np.ndarray:
    """The PNG as (h, w, 3) linear values (read_image decodes its sRGB tag, with a warning)."""
    with pytest.warns(ibl.IblWarning, match="sRGB"):
        return np.array(ibl.read_image(path).image.array)


def test_views_a_model_under_a_probe_and_writes_the_last_frame(view, blender_probe, require_file, tmp_path):
    model = require_file(MODELS / "OBJ" / "spider.obj")
    out = tmp_path / "view.png"
    done = view(model, "--probe", blender_probe("courtyard"), "--frames", "3", "--size", "320x240",
                "--screenshot", out)
    assert done.returncode == 0, done.stderr
    assert "3 frames; libibl — 256 median-cut lights, shadows on — " in done.stdout
    assert done.stdout.splitlines()[0].endswith(" ms/frame")
    image = display_image(out)
    assert image.shape == (240, 320, 3)
    assert image.mean() > 0.1  # not black: the courtyard behind, the spider in front
    centre = image[80:160, 100:220].mean(axis=(0, 1))
    corner = image[:40, :40].mean(axis=(0, 1))
    assert np.abs(centre - corner).max() > 0.02  # a model stands in front of the background


def test_keys_switch_probe_method_lights_and_shadows(view, blender_probe, require_file, tmp_path):
    model = require_file(MODELS / "OBJ" / "spider.obj")
    out = tmp_path / "view.png"
    done = view(model, "--probe", blender_probe("courtyard"), "--probe", blender_probe("sunset"),
                "--frames", "5", "--size", "160x120", "--lights", "64", "--keys", "pm-s", "--no-background",
                "--screenshot", out)
    assert done.returncode == 0, done.stderr
    assert "5 frames; libibl — sunset.exr — 32 lloyd lights, shadows off — " in done.stdout
    image = display_image(out)
    assert image[:8, :8].max() == 0.0  # no background: black where the model is not
    assert image.max() > 0.1


def test_arrow_keys_orbit_in_smaller_frames_while_the_view_moves(view):
    # No frame keeps 1000 a second: after a full first move, half size, then a quarter.
    done = view("--frames", "4", "--size", "160x120", "--msaa", "1", "--keys", "→→→", "--moving-rate", "1000")
    assert done.returncode == 0, done.stderr
    assert done.stdout.splitlines()[0].endswith(" ms/frame at a quarter size"), done.stdout
    done = view("--frames", "4", "--size", "160x120", "--msaa", "1", "--keys", "→→→", "--moving-rate", "0")
    assert done.returncode == 0, done.stderr
    assert done.stdout.splitlines()[0].endswith(" ms/frame"), done.stdout


def test_a_job_file_gives_the_flags_view(view, blender_probe, require_file, tmp_path):
    model = require_file(MODELS / "OBJ" / "spider.obj")
    flags_out, job_out = tmp_path / "flags.png", tmp_path / "job.png"
    done = view(model, "--probe", blender_probe("sunset"), "--rotation", "40", "--lights", "32", "--shadows", "8",
                "--size", "160x120", "--camera", "0,2,4:0,0,0:40", "--no-background", "--exposure", "-1",
                "--frames", "2", "--screenshot", flags_out)
    assert done.returncode == 0, done.stderr
    job = ibl.RenderJob()
    job.model = model
    job.probe = blender_probe("sunset")
    job.probe_options.rotation_degrees = 40
    job.lights.count = 32
    job.render.shadowed_lights = 8
    job.render.width, job.render.height = 160, 120
    job.camera = "0,2,4:0,0,0:40"
    job.background = False
    job.tone.exposure = -1
    ibl.save_render_job(job, tmp_path / "job.json")
    done = view("--job", tmp_path / "job.json", "--frames", "2", "--screenshot", job_out)
    assert done.returncode == 0, done.stderr
    assert "32 median-cut lights, shadows on" in done.stdout
    assert np.array_equal(display_image(job_out), display_image(flags_out))
    done = view("--job", tmp_path / "job.json", "--probe", blender_probe("courtyard"), "--frames", "1")
    assert done.returncode == 2
    assert "the job file sets the view; --probe cannot be given beside it" in done.stderr


def test_without_a_display_it_says_so(tmp_path):
    package_root = str(pathlib.Path(ibl.__file__).resolve().parents[1])
    env = {k: v for k, v in os.environ.items() if k not in ("DISPLAY", "WAYLAND_DISPLAY")}
    env["PYTHONPATH"] = os.pathsep.join([package_root, os.environ.get("PYTHONPATH", "")])
    done = subprocess.run([sys.executable, "-m", "ibl", "view", "--frames", "1"], capture_output=True, text=True,
                          env=env, timeout=120)
    assert done.returncode == 2
    assert "ibl: error: cannot open a window: no display (set DISPLAY or run under Xvfb)" in done.stderr


def test_bad_options_fail_before_any_window(view):
    done = view("--size", "0x10", "--frames", "1")
    assert done.returncode == 2 and "--size 0x10" in done.stderr
    done = view("--gamma", "0", "--frames", "1")
    assert done.returncode == 2 and "gamma" in done.stderr
    done = view("--moving-rate", "-1", "--frames", "1")
    assert done.returncode == 2 and "moving_frame_rate must be 0" in done.stderr
